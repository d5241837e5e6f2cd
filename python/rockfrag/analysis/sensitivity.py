"""Sensitivity of the fragmentation to the breakage choices: several sweeps of the same grid that
differ in one setting (docs/fragmentation.md), compared point by point.

:func:`compare_sweeps` reads each sweep (a label and its directory) and writes, per label and
grid point (D, h): runs, broken, P with its Wilson interval, the model
P = k·sqrt(2h/D)·[1 − exp(−D/d)] (k = 0.1) and whether it lies in that interval, the mean
fragment count of the broken runs, d10/d50/d60 (fractions of D) and Cu = d60/d10 of their mean
passing curve, B_r (Einav 2007) over the broken runs with both ultimate gradings (all mass at
the cutoff, fractal); per label the trends of Cu and B_r with h (least-squares slope against
ln h); and figures of Cu and B_r against h and of the passing curves.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from rockfrag.analysis import figures
from rockfrag.analysis.pipeline import AnalysisSettings, read_fragments, write_table, passing_curves
from rockfrag.analysis.probability import point_table
from rockfrag.analysis.relative_breakage import relative_breakage
from rockfrag.analysis.sweep import read_sweep
from rockfrag.model import DEFAULT_K, breakage_probability

_POINT = ["block_size", "drop_height", "bed_size"]


def _breakage(sweep, fragments, settings: AnalysisSettings) -> pd.DataFrame:
    """Per broken run: fragment count and B_r with both ultimate gradings."""
    rows = []
    for _, run in sweep.runs[sweep.runs["broke"]].iterrows():
        frag = fragments.get(run["run_id"])
        if frag is None:
            continue
        s, m = frag["size"].to_numpy(float), frag["mass"].to_numpy(float)
        rows.append({**{k: run[k] for k in _POINT}, "n_fragments": len(frag),
                     **{f"br_{u}": relative_breakage(s, m, run["block_size"], settings.cutoff_fraction,
                                                     u, settings.alpha) for u in ("cutoff", "fractal")}})
    return pd.DataFrame(rows, columns=[*_POINT, "n_fragments", "br_cutoff", "br_fractal"])


def sweep_summary(label: str, sweep_dir, settings: AnalysisSettings | None = None,
                  k: float = DEFAULT_K) -> tuple[pd.DataFrame, pd.DataFrame]:
    """One sweep's rows of the comparison (see the module doc) and its mean passing curves."""
    settings = settings or AnalysisSettings(n_bootstrap=0)
    sweep = read_sweep(sweep_dir)
    points = point_table(sweep.runs, settings.confidence)
    fragments = read_fragments(sweep, [], settings.fines)
    curves, grading = passing_curves(sweep, fragments)
    grading = grading[grading["grouping"] == "point"]
    curves = curves[curves["grouping"] == "point"].drop(columns="grouping").assign(label=label)
    broken = _breakage(sweep, fragments, settings)
    rows = []
    for _, p in points.iterrows():
        D, h, d = p["block_size"], p["drop_height"], p["bed_size"]
        g = grading[(grading["block_size"] == D) & (grading["drop_height"] == h)]
        b = broken[(broken["block_size"] == D) & (broken["drop_height"] == h)]
        model = float(breakage_probability(h, D, d, k))
        rows.append({"label": label, "block_size": D, "drop_height": h, "bed_size": d,
                     "runs": int(p["repeats"]), "broken": int(p["broken"]), "probability": p["probability"],
                     "wilson_low": p["wilson_low"], "wilson_high": p["wilson_high"], "model": model,
                     "model_in_interval": bool(p["wilson_low"] <= model <= p["wilson_high"]),
                     "fragments": b["n_fragments"].mean() if len(b) else np.nan,
                     **{c: (float(g[c].iloc[0]) if len(g) else np.nan)
                        for c in ("d10_rel", "d50_rel", "d60_rel", "cu")},
                     "br_cutoff": b["br_cutoff"].mean() if len(b) else np.nan,
                     "br_cutoff_se": b["br_cutoff"].std(ddof=1) / np.sqrt(len(b)) if len(b) > 1 else np.nan,
                     "br_fractal": b["br_fractal"].mean() if len(b) else np.nan})
    return pd.DataFrame(rows), curves


def trends(table: pd.DataFrame) -> pd.DataFrame:
    """Per label and block size: least-squares slopes of Cu and B_r against ln h (points with
    broken runs; NaN with fewer than two)."""
    rows = []
    for (label, D), g in table.groupby(["label", "block_size"], sort=False):
        row = {"label": label, "block_size": D, "heights": ", ".join(f"{h:g}" for h in g["drop_height"])}
        for c in ("cu", "br_cutoff", "br_fractal"):
            ok = g[np.isfinite(g[c])]
            row[f"{c}_slope_per_ln_h"] = (float(np.polyfit(np.log(ok["drop_height"]), ok[c], 1)[0])
                                          if len(ok) >= 2 else np.nan)
        rows.append(row)
    return pd.DataFrame(rows)


def compare_sweeps(sweeps: dict[str, Path], out, settings: AnalysisSettings | None = None,
                   k: float = DEFAULT_K) -> dict[str, pd.DataFrame]:
    """Compare sweeps (label -> sweep directory) and write ``comparison``, ``trends`` and
    ``passing_curves`` tables (CSV + Parquet) and the figures ``cu_vs_height``,
    ``br_vs_height`` and ``passing_curves`` (PNG + SVG) to ``out``; return the tables."""
    out = Path(out)
    parts = [sweep_summary(label, path, settings, k) for label, path in sweeps.items()]
    table = pd.concat([p[0] for p in parts], ignore_index=True)
    curves = pd.concat([p[1] for p in parts], ignore_index=True)
    tables = {"comparison": table, "trends": trends(table), "passing_curves": curves}
    for stem, t in tables.items():
        write_table(t, out, stem)
    for stem, fig in (("cu_vs_height", _against_height(table, "cu", "Cu = d60/d10")),
                      ("br_vs_height", _against_height(table, "br_cutoff", "B_r (ultimate: all at the cutoff)")),
                      ("passing_curves", _curves_figure(curves))):
        figures.save_figure(fig, out, stem)
    return tables


def _against_height(table: pd.DataFrame, column: str, ylabel: str):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.subplots()
    for (label, D), g in table.groupby(["label", "block_size"], sort=False):
        ax.plot(g["drop_height"], g[column], "o-", label=f"{label} (D = {D:g} m)")
    ax.set_xscale("log")
    ax.set_xlabel("drop height h (m)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    return fig


def _curves_figure(curves: pd.DataFrame):
    from matplotlib.figure import Figure
    heights = sorted(curves["drop_height"].dropna().unique())
    fig = Figure(figsize=(4.2 * max(len(heights), 1), 4.0))
    axes = np.atleast_1d(fig.subplots(1, max(len(heights), 1), sharey=True))
    for ax, h in zip(axes, heights):
        for (label, D), g in curves[curves["drop_height"] == h].groupby(["label", "block_size"], sort=False):
            ax.plot(g["relative_size"], g["passing"], label=f"{label} (D = {D:g} m, {int(g['n_runs'].iloc[0])} runs)")
        ax.set_xscale("log")
        ax.set_xlim(0.01, 1.0)
        ax.set_title(f"h = {h:g} m")
        ax.set_xlabel("size / D")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("mass fraction passing")
    axes[0].legend(fontsize=6)
    return fig
