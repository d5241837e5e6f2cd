"""``analyze_sweep``: every table, figure and the report of a sweep directory."""
from __future__ import annotations

import json

import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm import tqdm

import rockfrag
from rockfrag.analysis import figures
from rockfrag.analysis.fit import SlopeFit, fit_residuals, fit_slope, fit_slope_probe
from rockfrag.analysis.force_chains import force_chain_figure, strongest_snapshot
from rockfrag.analysis.probability import fracture_delay_table, other_swept_keys, point_table
from rockfrag.analysis.relative_breakage import breakage_potential, relative_breakage
from rockfrag.analysis.report import write_report
from rockfrag.analysis.rockfall import sweep_inventory_analysis
from rockfrag.analysis.sizes import (characteristic_size, grading_statistics, mean_passing,
                                     passing_curve, relative_size_grid)
from rockfrag.analysis.sweep import Sweep, read_sweep
from rockfrag.model import write_k_file


@dataclass(frozen=True)
class AnalysisSettings:
    """Settings of :func:`analyze_sweep`.

    Attributes
    ----------
    cutoff_fraction : float
        Cutoff of the relative breakage as a fraction of the block size (0.05).
    ultimate : {"cutoff", "fractal"}
        Ultimate grading of B_r: everything at the cutoff, or (s/D)^(3 − alpha).
    alpha : float
        Fractal dimension of the "fractal" ultimate grading.
    confidence : float
        Level of the intervals (Wilson, k).
    n_bootstrap : int
        Bootstrap resamples for the interval of k (0: none).
    seed : int
        Seed of the bootstrap.
    plane : str
        Projection plane of the force-chain picture.
    fines : {"include", "ignore"}
        Booked fines (``breakage.fines = "book"``) in the gradings and B_r: counted as passing
        below the cutoff (``"include"``), or left out and the gradings normalised by the mass
        of the simulated fragments (``"ignore"``: the study's "values lower than such limit are
        ignored").
    """

    cutoff_fraction: float = 0.05
    ultimate: str = "cutoff"
    alpha: float = 2.5
    confidence: float = 0.95
    n_bootstrap: int = 1000
    seed: int = 0
    plane: str = "xz"
    fines: str = "include"

    def __post_init__(self):
        if self.fines not in FINES_TREATMENTS:
            raise ValueError(f"fines = {self.fines!r}: must be one of {', '.join(FINES_TREATMENTS)}")
        breakage_potential(self.cutoff_fraction, self.ultimate, self.alpha)  # checks those three
        if not 0 < self.confidence < 1:
            raise ValueError(f"confidence = {self.confidence!r}: must be between 0 and 1")
        if self.n_bootstrap < 0:
            raise ValueError(f"n_bootstrap = {self.n_bootstrap!r}: must be >= 0")
        if sorted(self.plane) not in (["x", "z"], ["y", "z"], ["x", "y"]):
            raise ValueError(f"plane = {self.plane!r}: must be two different letters of x, y, z "
                             "(e.g. 'xz')")

    def ultimate_label(self) -> str:
        """How the report names the ultimate grading."""
        if self.ultimate == "cutoff":
            return f"ultimate grading: all mass at the cutoff {self.cutoff_fraction:g}·D"
        return (f"ultimate grading: fractal (s/D)^(3−α), α = {self.alpha:g}, "
                f"cutoff {self.cutoff_fraction:g}·D")


@dataclass
class AnalysisResult:
    """What :func:`analyze_sweep` produced: the fit, the tables and every file written."""

    out_dir: Path
    fit: SlopeFit
    tables: dict[str, pd.DataFrame]
    files: list[Path] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    probe_fit: SlopeFit | None = None


_KEYS = ["point", "block_size", "drop_height", "bed_size"]

#: How the gradings treat booked fines (:class:`AnalysisSettings` ``fines``).
FINES_TREATMENTS = ("include", "ignore")


def _with_fines(fragments: pd.DataFrame, run) -> pd.DataFrame:
    """The fragments plus the mass booked as fines (``fines = "book"``), as one row below the
    smallest simulated size d_min = min_fragment_fraction·D: passing fractions at sizes ≥ d_min
    are then exact whatever the fines' own grading."""
    fines = float(run.get("fines_mass", 0.0) or 0.0)
    if fines <= 0.0:
        return fragments
    inputs = json.loads((run["run_dir"] / "result.json").read_text())["inputs"]
    d_min = inputs["breakage"]["min_fragment_fraction"] * run["block_size"]
    return pd.concat([fragments, pd.DataFrame({"size": [0.5 * d_min], "mass": [fines]})], ignore_index=True)


def read_fragments(sweep: Sweep, notes: list[str], fines: str = "include") -> dict[str, pd.DataFrame]:
    """fragments.parquet of every run that has one, with its booked fines unless ``fines`` is
    ``"ignore"`` (missing ones are noted, not fatal)."""
    out, missing = {}, []
    for _, run in tqdm(sweep.runs.iterrows(), total=len(sweep.runs), desc="fragments",
                       unit="run", disable=None):
        path = run["run_dir"] / "fragments.parquet"
        if path.is_file():
            frag = pd.read_parquet(path, columns=["size", "mass"])
            out[run["run_id"]] = _with_fines(frag, run) if fines == "include" else frag
        else:
            missing.append(str(run["run_id"]))
    if missing:
        notes.append(f"{len(missing)} run(s) without fragments.parquet: {', '.join(missing[:10])}"
                     + (" …" if len(missing) > 10 else ""))
    return out


def run_breakage_table(sweep: Sweep, fragments: dict, settings: AnalysisSettings) -> pd.DataFrame:
    """Per run with fragments: B_r, fragment count and d10/d50/d60/Cu of its own grading."""
    rows = []
    for _, run in sweep.runs.iterrows():
        frag = fragments.get(run["run_id"])
        if frag is None:
            continue
        s, m = frag["size"].to_numpy(float), frag["mass"].to_numpy(float)
        rows.append({"run_id": run["run_id"], **{k: run[k] for k in _KEYS}, "broke": bool(run["broke"]),
                     "n_fragments": len(frag),
                     "relative_breakage": relative_breakage(s, m, run["block_size"],
                                                            settings.cutoff_fraction,
                                                            settings.ultimate, settings.alpha),
                     **grading_statistics(*passing_curve(s, m))})
    return pd.DataFrame(rows, columns=["run_id", *_KEYS, "broke", "n_fragments", "relative_breakage",
                                       "d10", "d50", "d60", "cu"])


def breakage_points_table(run_table: pd.DataFrame) -> pd.DataFrame:
    """Per grid point: mean B_r over all runs (unbroken count 0) and over the broken runs (± SE),
    and the mean fragment count of the broken runs."""
    rows = []
    for point, g in run_table.groupby("point", sort=True):
        b = g.loc[g["broke"], "relative_breakage"].to_numpy(float)
        rows.append({**{k: g[k].iloc[0] for k in _KEYS}, "n_runs": len(g), "n_broken": b.size,
                     "br_mean_all": g["relative_breakage"].mean(),
                     "br_mean_broken": b.mean() if b.size else np.nan,
                     "br_se_broken": b.std(ddof=1) / np.sqrt(b.size) if b.size > 1 else np.nan,
                     "fragments_mean_broken": (g.loc[g["broke"], "n_fragments"].mean()
                                               if b.size else np.nan)})
    return pd.DataFrame(rows, columns=[*_KEYS, "n_runs", "n_broken", "br_mean_all",
                                       "br_mean_broken", "br_se_broken", "fragments_mean_broken"])


def passing_curves(sweep: Sweep, fragments: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Mean passing curves of the broken runs and their d10/d50/d60/Cu.

    Groups: ``point`` (one (D, h)), ``height`` (one h, pooled over D) and ``block`` (one D,
    pooled over h); runs are averaged on a common grid of relative sizes s/D
    (:func:`rockfrag.analysis.sizes.mean_passing`).

    Returns
    -------
    (curves, grading): the long table (grouping, block_size, drop_height, relative_size,
    passing, n_runs; NaN for a pooled key) and one row per group with d10_rel, d50_rel,
    d60_rel (fractions of D), d10, d50, d60 (m, when the group has one D) and cu.
    """
    grid = relative_size_grid()
    broken = sweep.runs[sweep.runs["broke"] & sweep.runs["run_id"].isin(list(fragments))]
    curve_rows, grade_rows = [], []
    for grouping, keys in (("point", ["block_size", "drop_height"]), ("height", ["drop_height"]),
                           ("block", ["block_size"])):
        for value, g in broken.groupby(keys, sort=True):
            value = value if isinstance(value, tuple) else (value,)
            labels = {"block_size": np.nan, "drop_height": np.nan, **dict(zip(keys, value))}
            F = mean_passing(grid, [(fragments[r]["size"], fragments[r]["mass"]) for r in g["run_id"]],
                             g["block_size"].to_numpy(float))
            curve_rows.append(pd.DataFrame({"grouping": grouping, **labels, "relative_size": grid,
                                            "passing": F, "n_runs": len(g)}))
            rel = characteristic_size(grid, F, [0.1, 0.5, 0.6])
            one_D = g["block_size"].nunique() == 1
            D = g["block_size"].iloc[0]
            grade_rows.append({"grouping": grouping, **labels, "n_runs": len(g),
                               "d10_rel": rel[0], "d50_rel": rel[1], "d60_rel": rel[2],
                               **{f"d{x}": (r * D if one_D else np.nan)
                                  for x, r in zip((10, 50, 60), rel)},
                               "cu": rel[2] / rel[0]})
    cols = ["grouping", "block_size", "drop_height", "relative_size", "passing", "n_runs"]
    curves = pd.concat(curve_rows, ignore_index=True) if curve_rows else pd.DataFrame(columns=cols)
    grading = pd.DataFrame(grade_rows, columns=["grouping", "block_size", "drop_height", "n_runs",
                                                "d10_rel", "d50_rel", "d60_rel", "d10", "d50",
                                                "d60", "cu"])
    return curves, grading


def write_table(table: pd.DataFrame, directory: Path, stem: str) -> list[Path]:
    """Write ``table`` as ``directory/stem.csv`` and ``.parquet``, each through a temporary file
    renamed into place (a reader never sees half a table); returns the paths."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext, write in (("csv", lambda t, p: t.to_csv(p, index=False)),
                       ("parquet", lambda t, p: t.to_parquet(p, index=False))):
        path = directory / f"{stem}.{ext}"
        tmp = directory / f".{stem}.tmp.{ext}"
        write(table, tmp)
        tmp.replace(path)
        paths.append(path)
    return paths


def analyze_sweep(sweep_dir, out_dir=None, settings: AnalysisSettings | None = None) -> AnalysisResult:
    """Analyse a sweep: tables (CSV + Parquet), figures (PNG + SVG), k.json and report.html.

    Parameters
    ----------
    sweep_dir : str or Path
        A sweep directory (docs/results.md).
    out_dir : str or Path, optional
        Where to write (default ``SWEEP_DIR/analysis``): ``tables/``, ``figures/``,
        ``k.json`` (for ``rockfrag model ... --k-file``) and ``report.html``.
    settings : AnalysisSettings, optional

    Returns
    -------
    AnalysisResult
    """
    settings = settings or AnalysisSettings()
    sweep = read_sweep(sweep_dir)
    out = Path(out_dir) if out_dir is not None else sweep.path / "analysis"
    tables_dir, fig_dir = out / "tables", out / "figures"
    notes: list[str] = []

    points = point_table(sweep.runs, settings.confidence)
    extra = other_swept_keys(sweep.runs)
    if extra:
        notes.append(f"swept besides D, h and d: {', '.join(extra)}; the fit of k and the "
                     "size distributions pool the points of all their values")
    fit = fit_slope(points["sqrt_velocity_ratio"], points["size_ratio"], points["broken"],
                    points["repeats"], settings.confidence, settings.n_bootstrap, settings.seed)
    probe_fit = _probe_fit(sweep.runs, points, settings)
    residuals = points[[*_KEYS, "size_ratio", "sqrt_velocity_ratio", "repeats", "broken",
                        "probability"]].assign(
        **fit_residuals(fit, points["sqrt_velocity_ratio"], points["size_ratio"],
                        points["broken"], points["repeats"]))
    fragments = read_fragments(sweep, notes, settings.fines)
    runs_br = run_breakage_table(sweep, fragments, settings)
    br_points = breakage_points_table(runs_br)
    curves, grading = passing_curves(sweep, fragments)
    delays = fracture_delay_table(sweep.runs)
    fits = [{"estimator": "binomial", **fit.as_dict()}]
    if probe_fit is not None:
        fits.append({"estimator": "probe", **probe_fit.as_dict()})
    tables = {"points": points, "fit": pd.DataFrame(fits), "residuals": residuals,
              "runs_breakage": runs_br, "relative_breakage": br_points, "grading": grading,
              "passing_curves": curves, "fracture_delay": delays}

    files: list[Path] = []
    for stem, table in tables.items():
        files += write_table(table, tables_dir, stem)
    best, method = fit, "Levenberg-Marquardt, P* = k sqrt(v*), binomial weights"
    if probe_fit is not None and (points["mode"] == "probe").all():
        best, method = probe_fit, ("Levenberg-Marquardt, P* = k sqrt(v*) on the probe estimator, "
                                   "weights from its standard errors")
    if best.k > 0:
        files.append(write_k_file(out / "k.json", best.k, ci95=[best.ci_low, best.ci_high],
                                  ci95_bootstrap=[best.bootstrap_low, best.bootstrap_high],
                                  r_squared=best.r_squared, n_points=best.n_points,
                                  method=method,
                                  sweep=str(sweep.path.resolve()),
                                  rockfrag_version=rockfrag.__version__))
    else:
        notes.append(f"fitted k = {best.k:g} (no run broke?): no k.json written")
        (out / "k.json").unlink(missing_ok=True)

    figs = [("probability_vs_velocity", "P against v* for each D*",
             figures.probability_vs_velocity_figure(points, probe_fit or fit)),
            ("probability_vs_size_ratio", "P against D* for each drop height",
             figures.probability_vs_size_ratio_figure(points)),
            ("normalised_fit", "P* against √v* with the fit",
             figures.normalised_fit_figure(points, fit, probe_fit)),
            ("size_distributions", "fragment size distributions",
             figures.size_distribution_figure(curves)),
            ("relative_breakage", "relative breakage against drop height",
             figures.relative_breakage_figure(br_points, settings.ultimate_label())),
            ("fracture_delay", "fracture delay", figures.fracture_delay_figure(delays))]
    order = pd.concat([sweep.runs[sweep.runs["broke"]], sweep.runs[~sweep.runs["broke"]]])
    snap = strongest_snapshot(order["run_dir"])
    force_chain = None
    if snap is None:
        notes.append("no contacts_<k>.parquet snapshot in any run: no force-chain picture")
    else:
        run_dir, k, table = snap
        t = float(table["time"].iloc[0]) if len(table) else float("nan")
        force_chain = {"run": str(run_dir.relative_to(sweep.path)), "snapshot": k, "time": t,
                       "contacts": len(table)}
        figs.append(("force_chains", f"force chains ({force_chain['run']}, snapshot {k})",
                     force_chain_figure(table, settings.plane,
                                        title=f"force chains: {force_chain['run']}, snapshot {k}, "
                                        f"t = {t:.4g} s\nline width ∝ normal force")))
    figure_files = []
    for stem, title, fig in figs:
        paths = figures.save_figure(fig, fig_dir, stem)
        files += paths
        figure_files.append((title, paths[0]))
    inventory_files, inventory_notes = sweep_inventory_analysis(sweep, tables_dir, fig_dir)
    files += inventory_files
    notes += inventory_notes
    figure_files += [(f"fragment inventory N(V ≥ v), {p.stem.split('_')[1]}", p)
                     for p in inventory_files if p.suffix == ".png"]

    report = write_report(out / "report.html", sweep=sweep, tables=tables, fit=fit, probe_fit=probe_fit,
                          figures=figure_files, settings=asdict(settings),
                          ultimate_label=settings.ultimate_label(), force_chain=force_chain,
                          notes=notes)
    files.append(report)
    for note in notes:
        warnings.warn(note, stacklevel=2)
    return AnalysisResult(out, fit, tables, files, notes, probe_fit)


def _probe_fit(runs: pd.DataFrame, points: pd.DataFrame, settings: AnalysisSettings) -> SlopeFit | None:
    """The fit of k on the probe estimator of the points that have probe runs (None if none)."""
    probe_points = points[points["probe_n"] > 0]
    if probe_points.empty:
        return None
    probe_runs = runs[runs["probe"]]
    samples = [probe_runs.loc[probe_runs["point"] == i, "p_run"].to_numpy(float) for i in probe_points["point"]]
    return fit_slope_probe(probe_points["sqrt_velocity_ratio"], probe_points["size_ratio"], samples,
                           settings.confidence, settings.n_bootstrap, settings.seed)
