"""Convergence studies (spec §1, §3): one setting varied at a time, with common random numbers.

A study file is a sweep file (its lists are the *cases*, e.g. ``drop.height = [5.0, 25.0]``)
plus a ``[converge]`` section::

    [converge]
    tolerance = 0.05            # in P: a value is converged when its paired difference to the
                                # reference lies within ±tolerance (its whole interval)
    modes = ["probe", "break"]  # probe runs (P̂ and P from the same runs) and/or breaking runs
                                # (fragments: count, B_r, Cu)

    [[converge.vary]]
    key = "bed.layer_height"
    values = [2, 3, 5, 10]      # coarse to refined: the last is the reference unless
    unit = "d"                  # `reference` names another; unit "d" (bed.particle_size),
                                # "D" (block.size) or "" (SI, default)

    [[converge.vary]]
    key = "solver.contact_energy"   # a key of named choices: its values are names, no unit
    values = ["depth", "volume"]

Each varied setting is a sweep of its own in ``OUT/<key>/`` (docs/results.md), run by
:func:`rockfrag.sweep` (restartable), with the setting (and the mode) among its *common* keys:
the runs of one repeat share their run seed, so every value sees the same block shape,
orientation and strength, and the same bed seed (common random numbers, which make the paired
difference to the reference far less noisy than the difference of two independent estimates).
Beds are cached in ``OUT/beds`` by their inputs, so a bed is deposited again only where the
varied setting changes it (bed size, stiffness, shapes).

:func:`analyze_convergence` reads every study and writes, per (setting, case, value): P̂
(probe) and P with intervals, mean E_cum, fragment count, B_r and Cu (breaking runs), wall time
per run; the paired difference of P to the reference value with its interval; and a verdict
per setting and case: "converged from X on" when every value from X to the reference is
within the tolerance.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from rockfrag.config import ConfigError, SweepSpec
from rockfrag.config.scenario import read_toml
from rockfrag.config.schema import BY_NAME

#: Units a varied setting's values may be given in: the scenario key they multiply.
UNITS = {"": None, "d": "bed.particle_size", "D": "block.size"}
MODES = ("probe", "break")
#: Keys that cannot change a run's result: where its beds are cached, how many threads step it
#: (1 and 2 threads are bit-identical), whether breakage events are checked as they happen.
RESULT_NEUTRAL_KEYS = ("bed.cache_dir", "solver.threads", "breakage.check_invariants")
_CONVERGE_KEYS = {"tolerance", "modes", "vary"}
_VARY_KEYS = {"key", "values", "unit", "reference"}


@dataclass(frozen=True)
class Varied:
    """One varied setting: its key, values (as given and in SI), unit and reference value;
    the values of a key of named choices (e.g. ``solver.contact_energy``) are its names."""

    key: str
    values: tuple
    unit: str
    si_values: tuple
    reference: float | str

    @property
    def directory(self) -> str:
        """Its sweep directory's name inside the study directory."""
        return self.key


@dataclass(frozen=True)
class ConvergenceStudy:
    """A validated study file: the base sweep document, the varied settings, tolerance, modes."""

    base: dict
    varied: tuple[Varied, ...]
    tolerance: float
    modes: tuple[str, ...]
    source: str | None = None

    def sweep_spec(self, varied: Varied, cache_dir: str | os.PathLike) -> SweepSpec:
        """The sweep of one varied setting: the base with the setting's values (and the modes)
        as lists, both common keys, beds in ``cache_dir``."""
        data = json.loads(json.dumps(self.base))
        section, name = varied.key.split(".", 1)
        data.setdefault(section, {})[name] = list(varied.si_values)
        data.setdefault("breakage", {})["probe"] = [m == "probe" for m in self.modes]
        data.setdefault("bed", {})["cache_dir"] = str(cache_dir)
        spec = SweepSpec.from_dict(data, self.source)
        return replace(spec, common=(varied.key, "breakage.probe"))


def load_study(path: str | os.PathLike) -> ConvergenceStudy:
    """Read and validate a study file (ConfigError: one message per problem)."""
    return study_from_dict(read_toml(path), str(Path(path)))


def study_from_dict(data: dict, source: str | None = None) -> ConvergenceStudy:
    """A study from a parsed study file; ConfigError listing every problem."""
    data = dict(data)
    conv = data.pop("converge", None)
    problems: list[str] = []
    if not isinstance(conv, dict):
        raise ConfigError(["[converge]: missing; a study file needs a [converge] section with "
                           "[[converge.vary]] tables (key, values, unit)"], source)
    for k in set(conv) - _CONVERGE_KEYS:
        problems.append(f"converge.{k}: unknown key; [converge] has {', '.join(sorted(_CONVERGE_KEYS))}")
    tolerance = conv.get("tolerance", 0.05)
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not 0 < tolerance < 1:
        problems.append(f"converge.tolerance = {tolerance!r}: must be a number in (0, 1) (a difference in P)")
    modes = conv.get("modes", list(MODES))
    if not isinstance(modes, list) or not modes or any(m not in MODES for m in modes) or len(set(modes)) != len(modes):
        problems.append(f"converge.modes = {modes!r}: must be a non-empty list of distinct values of "
                        f"{', '.join(repr(m) for m in MODES)}")
    vary = conv.get("vary", [])
    if not isinstance(vary, list) or not vary:
        problems.append("converge.vary: needs at least one [[converge.vary]] table (key, values)")
        vary = []
    varied, seen = [], set()
    for i, table in enumerate(vary):
        where = f"converge.vary[{i}]"
        if not isinstance(table, dict):
            problems.append(f"{where}: must be a table with key, values, unit")
            continue
        for k in set(table) - _VARY_KEYS:
            problems.append(f"{where}.{k}: unknown key; [[converge.vary]] has {', '.join(sorted(_VARY_KEYS))}")
        v, more = _varied(table, where, data)
        problems += more
        if v is not None:
            if v.key in seen:
                problems.append(f"{where}.key = {v.key!r}: varied twice")
            seen.add(v.key)
            varied.append(v)
    if problems:
        raise ConfigError(problems, source)
    study = ConvergenceStudy(data, tuple(varied), float(tolerance), tuple(modes), source)
    for v in varied:  # every sweep validates (every grid point of every value)
        study.sweep_spec(v, "beds")
    return study


def _varied(table: dict, where: str, base: dict) -> tuple[Varied | None, list[str]]:
    key, values, unit = table.get("key"), table.get("values"), table.get("unit", "")
    problems = []
    schema = BY_NAME.get(key) if isinstance(key, str) else None
    if schema is not None and schema.choices is not None and schema.sweepable:
        return _varied_choice(table, where, schema)
    if schema is None or not schema.sweepable or schema.kind not in (int, float) or key.startswith("sweep."):
        problems.append(f"{where}.key = {key!r}: must name a numeric scenario key that a sweep may vary "
                        "(e.g. \"bed.layer_height\", \"solver.stiffness_scale\") or a key of named "
                        "choices (e.g. \"solver.contact_energy\")")
    if unit not in UNITS:
        problems.append(f"{where}.unit = {unit!r}: must be one of "
                        + ", ".join(repr(u) for u in UNITS) + " (SI, bed rock size d, block size D)")
    numeric = isinstance(values, list) and len(values) >= 2 and all(
        isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x) for x in values)
    if not numeric or len(set(values)) != len(values):
        problems.append(f"{where}.values = {values!r}: must be a list of at least two distinct numbers, "
                        "coarse to refined")
    if problems:
        return None, problems
    scale = 1.0
    if UNITS[unit] is not None:
        section, name = UNITS[unit].split(".")
        given = base.get(section, {}).get(name, BY_NAME[UNITS[unit]].default)
        if isinstance(given, list):
            return None, [f"{where}.unit = {unit!r}: {UNITS[unit]} must be a single value in the base "
                          f"(it is {given!r})"]
        scale = float(given)
    # 12 significant digits: 3 d of 0.2 m is the 0.6 m a user writes (the same bed in the cache)
    si = tuple(int(x) if schema.kind is int else float(f"{float(x) * scale:.12g}") for x in values)
    if schema.kind is int and unit:
        return None, [f"{where}.unit = {unit!r}: {key} is a count, give it without a unit"]
    reference = table.get("reference", values[-1])
    if reference not in values:
        return None, [f"{where}.reference = {reference!r}: must be one of the values {values!r}"]
    return Varied(key, tuple(values), unit, si, float(reference)), []


def _varied_choice(table: dict, where: str, schema) -> tuple[Varied | None, list[str]]:
    """A varied key of named choices: at least two distinct names of ``schema.choices``, no unit;
    the reference is the last unless ``reference`` names another."""
    values, problems = table.get("values"), []
    if "unit" in table:
        problems.append(f"{where}.unit = {table['unit']!r}: {schema.dotted} is a choice of names, give it "
                        "without a unit")
    named = isinstance(values, list) and len(values) >= 2 and all(
        isinstance(x, str) and x in schema.choices for x in values)
    if not named or len(set(values)) != len(values):
        problems.append(f"{where}.values = {values!r}: must be a list of at least two distinct values of "
                        f"{schema.dotted}, {schema.allowed()}")
    if problems:
        return None, problems
    reference = table.get("reference", values[-1])
    if reference not in values:
        return None, [f"{where}.reference = {reference!r}: must be one of the values {values!r}"]
    return Varied(schema.dotted, tuple(values), "", tuple(values), reference), []


def _show(value) -> str:
    """A varied setting's value in a verdict: a number as %g, a name as it is."""
    return value if isinstance(value, str) else f"{value:g}"


def _at(column: pd.Series, value) -> pd.Series:
    """Where ``column`` (a varied setting's values in SI) holds ``value``: equal names, close numbers."""
    return column == value if isinstance(value, str) else pd.Series(np.isclose(column, value), index=column.index)


def run_study(study: ConvergenceStudy, out: str | os.PathLike, *, only: list[str] | None = None,
              workers: int | None = None, scheduler: str | None = None, progress: bool = True,
              repeats: list[int] | None = None) -> dict:
    """Run every varied setting's sweep (or those named in ``only``) into ``out``.

    Each sweep is restartable like any sweep; the study file is copied to ``out/study.json``
    and a study directory holding another study is refused. ``repeats`` runs only these repeats
    of every value (a study grown a few repeats at a time: the paired differences use the
    repeats finished at every value). Returns {key: runs DataFrame}.
    """
    from rockfrag.sweeper import SweepError, sweep

    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    _check_same_study(study, out)
    keys = [v.key for v in study.varied]
    unknown = [k for k in (only or []) if k not in keys]
    if unknown:
        raise ValueError(f"--only {', '.join(unknown)}: not varied in this study; it varies {', '.join(keys)}")
    done, failures = {}, {}
    for v in study.varied:
        if only and v.key not in only:
            continue
        if progress:
            print(f"converge: {v.key} = {list(v.values)}"
                  f"{'' if isinstance(v.reference, str) else ' ' + (v.unit or '(SI)')}", flush=True)
        spec = study.sweep_spec(v, out / "beds")
        donors = [out / w.directory for w in study.varied if w is not v] + _previous_directories(out, v)
        shared = share_runs(spec, out / v.directory, donors)
        if progress and shared:
            print(f"converge: {shared} run(s) of {v.key} taken from the other settings' identical runs", flush=True)
        try:
            done[v.key] = sweep(spec, out / v.directory, workers=workers, scheduler=scheduler, progress=progress,
                                repeats=repeats)
        except SweepError as err:
            failures.update({f"{v.key}/{k}": m for k, m in err.failures.items()})
    if failures:
        raise SweepError(failures)
    return done


def share_runs(spec: SweepSpec, out: Path, others: list[Path]) -> int:
    """Copy into ``out/runs/`` every finished run of the ``others`` sweep directories that is
    the same run as one of ``spec``'s pending runs (the same scenario and seed: every setting's
    sweep holds the base value, whose runs are identical under common random numbers); returns
    how many. Each is copied to a temporary directory and renamed, like a finished run."""
    import shutil

    from rockfrag.results import commit_run_dir, is_finished, read_result, temporary_run_dir
    from rockfrag.runner import resolved_inputs

    def identity(inputs: dict) -> str:
        """The run's resolved inputs (result.json ``inputs``) without the keys that cannot change
        its result (:data:`RESULT_NEUTRAL_KEYS`): a run made before such a key existed is still
        the same run."""
        inputs = json.loads(json.dumps(inputs, default=str))
        for dotted in RESULT_NEUTRAL_KEYS:
            section, name = dotted.split(".", 1)
            inputs.get(section, {}).pop(name, None)
        return json.dumps(inputs, sort_keys=True)

    donors = {}
    for other in others:
        for run_dir in sorted((other / "runs").glob("p*")):
            if is_finished(run_dir):
                result = read_result(run_dir)
                if result.get("status") == "complete":
                    donors.setdefault(identity(result["inputs"]), run_dir)
    if not donors:
        return 0
    runs_dir = out / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    copied = 0
    for r in spec.runs():
        final = runs_dir / r.run_id
        donor = donors.get(identity(resolved_inputs(r.scenario)))
        if donor is None or is_finished(final):
            continue
        tmp = temporary_run_dir(runs_dir, r.run_id)
        shutil.copytree(donor, tmp, dirs_exist_ok=True)
        copied += commit_run_dir(tmp, final)
    return copied


def _study_description(study: ConvergenceStudy) -> dict:
    """What ``out/study.json`` holds: base, tolerance, modes and the varied settings."""
    return json.loads(json.dumps({"base": study.base, "tolerance": study.tolerance,
                                  "modes": list(study.modes),
                                  "vary": [{"key": v.key, "values": list(v.values), "unit": v.unit,
                                            "reference": v.reference} for v in study.varied]}))


def _extended_settings(held: dict, description: dict) -> list[str] | None:
    """The keys whose values ``description`` extends, when it is ``held`` with values (or
    settings) added: the same base, tolerance and modes, and every held setting kept with its
    unit and all its values. None when it is another study."""
    if any(held.get(k) != description.get(k) for k in ("base", "tolerance", "modes")):
        return None
    new = {v["key"]: v for v in description["vary"]}
    extended = []
    for v in held["vary"]:
        w = new.get(v["key"])
        if w is None or w["unit"] != v["unit"] or not set(v["values"]) <= set(w["values"]):
            return None
        if w != v:
            extended.append(v["key"])
    return extended


def _previous_directories(out: Path, varied: Varied) -> list[Path]:
    """The earlier sweep directories of a setting whose values were extended."""
    return sorted(out.glob(f"{varied.directory}.before-*"))


def _check_same_study(study: ConvergenceStudy, out: Path) -> None:
    """Write ``out/study.json``, or check that ``out`` holds this study or one it extends.

    A study file may add values to a varied setting (or add settings): the setting's earlier
    sweep directory is kept as ``<key>.before-N`` and its runs are taken into the new sweep
    (:func:`share_runs`), so nothing finished is run again."""
    from rockfrag.results import write_json

    description = _study_description(study)
    path = out / "study.json"
    if path.exists():
        held = json.loads(path.read_text())
        if held == description:
            return
        extended = _extended_settings(held, description)
        if extended is None:
            raise ValueError(f"{out} holds another study (its study.json differs from "
                             f"{study.source or 'this study'} in more than added values): use another --out")
        for key in extended:
            directory = out / next(v.directory for v in study.varied if v.key == key)
            if directory.exists():
                n = len(list(out.glob(f"{directory.name}.before-*"))) + 1
                directory.rename(out / f"{directory.name}.before-{n}")
    write_json(path, description)


# -- analysis -------------------------------------------------------------------------------
def paired_difference(values, reference, confidence: float = 0.95) -> dict:
    """Mean of the paired differences ``values − reference`` (one pair per repeat, NaN pairs
    dropped) with its standard error and Student-t interval."""
    d = np.asarray(values, float) - np.asarray(reference, float)
    d = d[np.isfinite(d)]
    n = d.size
    if n == 0:
        return {"diff_n": 0, "diff": np.nan, "diff_se": np.nan, "diff_low": np.nan, "diff_high": np.nan}
    mean = float(d.mean())
    if n == 1:
        return {"diff_n": 1, "diff": mean, "diff_se": np.nan, "diff_low": np.nan, "diff_high": np.nan}
    se = float(d.std(ddof=1) / np.sqrt(n))
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1) * se)
    return {"diff_n": n, "diff": mean, "diff_se": se, "diff_low": mean - half, "diff_high": mean + half}


def value_status(row: dict, tolerance: float) -> str:
    """"reference", "within" (the paired difference's interval inside ±tolerance), "outside"
    (its interval entirely outside) or "undecided" (neither: more repeats needed)."""
    if row.get("is_reference"):
        return "reference"
    lo, hi, mean = row["diff_low"], row["diff_high"], row["diff"]
    if np.isfinite(lo) and np.isfinite(hi):
        if -tolerance <= lo and hi <= tolerance:
            return "within"
        if lo > tolerance or hi < -tolerance:
            return "outside"
        return "undecided"
    if np.isfinite(mean) and mean == 0.0:   # identical runs (e.g. a setting without effect)
        return "within"
    return "undecided"


def verdict(statuses: list[str], values: list, unit: str, tolerance: float) -> str:
    """The verdict of one setting for one case, from its values' statuses in coarse-to-refined
    order (the reference among them)."""
    label = f" {unit}" if unit else ""
    first = len(statuses)
    for i in range(len(statuses) - 1, -1, -1):
        if statuses[i] in ("within", "reference"):
            first = i
        else:
            break
    if first == 0:
        return f"converged from {_show(values[0])}{label} on (all values), within {tolerance:g} in P"
    if first < len(statuses) and statuses[first] != "reference":
        return (f"converged from {_show(values[first])}{label} on, within {tolerance:g} in P; "
                f"{_show(values[first - 1])}{label} is {statuses[first - 1]}")
    return (f"not shown converged: no value below the reference is within {tolerance:g} in P "
            f"(next to it: {statuses[first - 1] if first > 0 else 'none'})")


def analyze_convergence(out: str | os.PathLike, study: ConvergenceStudy, confidence: float = 0.95,
                        write: bool = True) -> dict:
    """The tables, figures and report of a study directory (after :func:`run_study`).

    Returns {"values": per (setting, case, value) table, "verdicts": per (setting, case),
    "files": written paths}. Settings without finished runs are left out (noted).
    """
    from rockfrag.analysis.pipeline import AnalysisSettings, read_fragments, run_breakage_table
    from rockfrag.analysis.probability import breaks, probe_estimate, wilson_interval
    from rockfrag.analysis.sweep import read_sweep

    out = Path(out)
    rows, verdicts, notes = [], [], []
    for v in study.varied:
        directory = out / v.directory
        if not (directory / "runs.parquet").exists() or pd.read_parquet(directory / "runs.parquet").empty:
            notes.append(f"{v.key}: no finished runs")
            continue
        sweep = read_sweep(directory)
        runs = sweep.runs.copy()
        named = isinstance(v.reference, str)
        runs["value"] = (runs[v.key].astype(str if named else float) if v.key in runs
                         else v.si_values[0] if named else float(v.si_values[0]))
        runs["breaks"] = breaks(runs)
        frag = run_breakage_table(sweep, read_fragments(sweep, notes), AnalysisSettings(n_bootstrap=0))
        runs = runs.merge(frag[["run_id", "relative_breakage", "cu"]], on="run_id", how="left")
        cases = [c for c in sweep.meta.get("swept_keys", []) if c not in (v.key, "breakage.probe")]
        groups = runs.groupby(cases, sort=True) if cases else [((), runs)]
        ref_si = v.si_values[list(v.values).index(v.reference)]
        for case, g in groups:
            case = case if isinstance(case, tuple) else (case,)
            case_label = ", ".join(f"{k} = {x:g}" for k, x in zip(cases, case)) or "base"
            probe = g[g["probe"]]
            ref_probe = probe[_at(probe["value"], ref_si)].set_index("repeat")
            ref_all = g[_at(g["value"], ref_si)].groupby("repeat")["breaks"].first()
            case_rows = []
            for value, si in zip(v.values, v.si_values):
                at = g[_at(g["value"], si)]
                if at.empty:
                    continue
                pr = at[at["probe"]]
                br = at[~at["probe"]]
                n, k = len(at.groupby("repeat")), int(at.groupby("repeat")["breaks"].first().sum())
                lo, hi = wilson_interval(k, n, confidence)
                row = {"setting": v.key, "unit": v.unit, "case": case_label, "value": value, "value_si": si,
                       "is_reference": bool(si == ref_si if named else np.isclose(si, ref_si)), "repeats": n, "broken": k,
                       "probability": k / n, "wilson_low": float(lo), "wilson_high": float(hi),
                       **probe_estimate(pr["p_run"], confidence),
                       "e_cum_mean": float(pr["e_cum_final"].mean()) if len(pr) else np.nan,
                       "n_fragments_mean": float(br.loc[br["broke"], "n_fragments"].mean()) if br["broke"].any() else np.nan,
                       "br_mean": float(br.loc[br["broke"], "relative_breakage"].mean()) if br["broke"].any() else np.nan,
                       "cu_mean": float(br.loc[br["broke"], "cu"].mean()) if br["broke"].any() else np.nan,
                       "wall_s_mean": float(at["wall_s"].mean())}
                if len(pr) and len(ref_probe):
                    p = pr.set_index("repeat")["p_run"]
                    common = p.index.intersection(ref_probe.index)
                    row.update(estimator="probe", **paired_difference(p[common], ref_probe.loc[common, "p_run"], confidence))
                else:
                    b = at.groupby("repeat")["breaks"].first().astype(float)
                    common = b.index.intersection(ref_all.index)
                    row.update(estimator="binomial", **paired_difference(b[common], ref_all[common].astype(float), confidence))
                row["status"] = value_status(row, study.tolerance)
                case_rows.append(row)
            rows += case_rows
            if case_rows and not any(r["is_reference"] for r in case_rows):
                for r in case_rows:
                    r["status"] = "no reference"
                verdicts.append({"setting": v.key, "case": case_label, "tolerance": study.tolerance,
                                 "reference": v.reference, "unit": v.unit,
                                 "verdict": f"incomplete: the reference value {_show(v.reference)}{' ' + v.unit if v.unit else ''} "
                                            "has no finished runs yet"})
            elif case_rows:
                verdicts.append({"setting": v.key, "case": case_label, "tolerance": study.tolerance,
                                 "reference": v.reference, "unit": v.unit,
                                 "verdict": verdict([r["status"] for r in case_rows],
                                                    [r["value"] for r in case_rows], v.unit, study.tolerance)})
    values = pd.DataFrame(rows)
    if not values.empty and values["value"].map(type).nunique() > 1:   # numbers and names: a table of text
        values[["value", "value_si"]] = values[["value", "value_si"]].astype(str)
    verdict_table = pd.DataFrame(verdicts, columns=["setting", "case", "tolerance", "reference", "unit", "verdict"])
    files: list[Path] = []
    if write and not values.empty:
        files = _write_outputs(out / "analysis", values, verdict_table, study, notes)
    return {"values": values, "verdicts": verdict_table, "files": files, "notes": notes}


def _write_outputs(directory: Path, values: pd.DataFrame, verdicts: pd.DataFrame,
                   study: ConvergenceStudy, notes: list[str]) -> list[Path]:
    from rockfrag.analysis.figures import save_figure
    from rockfrag.analysis.pipeline import write_table

    files = write_table(values, directory, "values") + write_table(verdicts, directory, "verdicts")
    figures = []
    for key, g in values.groupby("setting", sort=False):
        paths = save_figure(convergence_figure(g, study.tolerance), directory / "figures", key.replace(".", "_"))
        files += paths
        figures.append((key, paths[0]))
    files.append(_write_markdown(directory / "summary.md", values, verdicts, figures, notes))
    return files


def convergence_figure(values: pd.DataFrame, tolerance: float):
    """One setting: P̂ (or P) against its value per case (left) and the paired difference to the
    reference with its interval and the ±tolerance band (right)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 4.0), layout="constrained")
    left, right = fig.subplots(1, 2)
    numbers = pd.to_numeric(values["value"], errors="coerce")
    numeric = bool(numbers.notna().all())
    values = values.assign(value=numbers if numeric else values["value"].astype(str))
    unit = values["unit"].iloc[0]
    for i, (case, g) in enumerate(values.groupby("case", sort=True)):
        colour = f"C{i}"
        probe = g["probe_n"].fillna(0) > 0
        if probe.any():
            q = g[probe]
            left.errorbar(q["value"], q["probe_mean"], yerr=np.nan_to_num([q["probe_mean"] - q["probe_low"],
                          q["probe_high"] - q["probe_mean"]]), marker="s", capsize=3, color=colour,
                          label=f"{case}: P̂ (probe)")
        left.errorbar(g["value"], g["probability"], yerr=[g["probability"] - g["wilson_low"],
                      g["wilson_high"] - g["probability"]], marker="o", mfc="none", ls=":", capsize=2,
                      color=colour, label=f"{case}: broken/repeats (Wilson)")
        d = g[~g["is_reference"]]
        right.errorbar(d["value"], d["diff"], yerr=np.nan_to_num([d["diff"] - d["diff_low"], d["diff_high"] - d["diff"]]),
                       marker="o", capsize=3, color=colour, label=case)
    xlabel = f"{values['setting'].iloc[0]} ({unit})" if unit else values["setting"].iloc[0]
    for ax in (left, right):
        ax.set_xlabel(xlabel)
        ax.grid(True, alpha=0.3)
        if numeric and values["value"].min() > 0 and values["value"].max() / values["value"].min() > 20:
            ax.set_xscale("log")
    left.set_ylabel("breakage probability")
    left.set_ylim(-0.03, 1.03)
    left.legend(fontsize=7)
    right.axhspan(-tolerance, tolerance, color="0.85", label=f"±{tolerance:g}")
    right.axhline(0.0, color="k", lw=0.8)
    right.set_ylabel("paired difference to the reference (P)")
    right.legend(fontsize=7)
    fig.suptitle(f"convergence in {values['setting'].iloc[0]} (common random numbers)", fontsize=10)
    return fig


def _write_markdown(path: Path, values: pd.DataFrame, verdicts: pd.DataFrame, figures, notes) -> Path:
    cols = ["case", "value", "repeats", "probe_mean", "probe_se", "probability", "diff", "diff_low",
            "diff_high", "status", "e_cum_mean", "n_fragments_mean", "br_mean", "cu_mean", "wall_s_mean"]
    lines = ["# Convergence study", ""]
    lines += [f"> {n}" for n in notes]
    for key, g in values.groupby("setting", sort=False):
        unit = g["unit"].iloc[0]
        lines += [f"## {key}" + (f" (in units of {unit})" if unit else ""), ""]
        for _, v in verdicts[verdicts["setting"] == key].iterrows():
            lines.append(f"- **{v['case']}**: {v['verdict']}")
        lines += ["", _markdown_table(g[cols]), ""]
        lines += [f"![{k}](figures/{Path(p).name})" for k, p in figures if k == key] + [""]
    path.write_text("\n".join(lines))
    return path


def _markdown_table(df: pd.DataFrame) -> str:
    def cell(x):
        if isinstance(x, float):
            return "–" if not np.isfinite(x) else f"{x:.4g}"
        return str(x)
    head = "| " + " | ".join(df.columns) + " |"
    rule = "|" + "---|" * len(df.columns)
    body = ["| " + " | ".join(cell(x) for x in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, rule, *body])


__all__ = ["ConvergenceStudy", "Varied", "load_study", "study_from_dict", "run_study",
           "analyze_convergence", "paired_difference", "value_status", "verdict", "UNITS", "MODES"]
