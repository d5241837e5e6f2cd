"""Analysis of a sweep (spec §5): plain functions on arrays and DataFrames.

- :mod:`.sweep`: ``read_sweep`` (docs/results.md layout).
- :mod:`.probability`: binomial standard error, Wilson interval, the per-point table.
- :mod:`.fit`: ``fit_slope`` — k of P* = k sqrt(v*) by Levenberg–Marquardt with intervals.
- :mod:`.sizes`: passing curves, d_x, Cu.
- :mod:`.relative_breakage`: B_r (Einav 2007).
- :mod:`.force_chains`: the contact network picture.
- :mod:`.figures`, :mod:`.report`: figures and report.html.
- :mod:`.pipeline`: ``analyze_sweep`` (``rockfrag analyze``), everything at once.

The names below are imported on first use, so that ``rockfrag`` commands start quickly.
"""
import importlib

_EXPORTS = {
    "AnalysisSettings": "pipeline", "analyze_sweep": "pipeline",
    "SlopeFit": "fit", "fit_slope": "fit", "normalised_probability": "fit",
    "binomial_standard_error": "probability", "point_table": "probability",
    "wilson_interval": "probability", "relative_breakage": "relative_breakage",
    "characteristic_size": "sizes", "grading_statistics": "sizes", "passing_curve": "sizes",
    "read_sweep": "sweep",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"rockfrag.analysis.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module 'rockfrag.analysis' has no attribute {name!r}")
