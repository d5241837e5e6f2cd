"""Convergence studies (rockfrag.convergence): the study file, common random numbers, the
paired differences and verdicts, and a tiny study run end to end by ``rockfrag converge``."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rockfrag.cli import main
from rockfrag.config import ConfigError
from rockfrag.convergence import (load_study, paired_difference, share_runs, study_from_dict,
                                  value_status, verdict)
from rockfrag.config.scenario import read_toml

DATA = Path(__file__).parent / "data"
STUDY = DATA / "converge_tiny.toml"


def test_study_file_values_in_units_of_d_and_common_seeds():
    study = load_study(STUDY)
    width = study.varied[1]
    assert width.key == "bed.width" and width.si_values == pytest.approx((0.6, 0.8)) and width.reference == 4
    spec = study.sweep_spec(width, "beds")
    runs = spec.runs()
    assert len(runs) == 2 * 2 * 3   # 2 widths x probe/break x 3 repeats
    by_repeat = {}
    for r in runs:
        by_repeat.setdefault(r.repeat, set()).add((r.seed, r.scenario["bed.seed"]))
    # every value and mode of one repeat: the same run seed (block, strengths) and bed seed
    assert all(len(s) == 1 for s in by_repeat.values()) and len(by_repeat) == 3
    assert spec.describe()["common_seeds"] == ["bed.width", "breakage.probe"]


def test_bad_study_files_name_the_key_and_what_is_allowed():
    data = read_toml(STUDY)
    data["converge"] = {"tolerance": 2.0, "modes": ["probe", "smash"], "colour": 1,
                        "vary": [{"key": "bed.colour", "values": [1, 2]},
                                 {"key": "bed.width", "values": [3], "unit": "m"},
                                 {"key": "solver.max_time", "values": [0.1, 0.2], "reference": 0.3}]}
    with pytest.raises(ConfigError) as err:
        study_from_dict(data, "study.toml")
    text = str(err.value)
    for expected in ("converge.tolerance = 2.0", "converge.modes", "converge.colour: unknown key",
                     "converge.vary[0].key = 'bed.colour'", "converge.vary[1].unit = 'm'",
                     "converge.vary[1].values = [3]"):
        assert expected in text, (expected, text)
    data["converge"] = {"vary": [{"key": "solver.max_time", "values": [0.1, 0.2], "reference": 0.3}]}
    with pytest.raises(ConfigError, match=r"reference = 0.3: must be one of the values"):
        study_from_dict(data)
    del data["converge"]
    with pytest.raises(ConfigError, match=r"\[converge\]: missing"):
        study_from_dict(data)


def test_paired_difference_and_statuses():
    d = paired_difference([0.3, 0.5, 0.4, 0.6], [0.3, 0.4, 0.4, 0.5])
    assert d["diff_n"] == 4 and d["diff"] == pytest.approx(0.05)
    assert d["diff_se"] == pytest.approx(np.std([0, 0.1, 0, 0.1], ddof=1) / 2)
    assert d["diff_low"] < 0.05 < d["diff_high"]
    assert value_status({"diff": 0.01, "diff_low": -0.02, "diff_high": 0.04}, 0.05) == "within"
    assert value_status({"diff": 0.2, "diff_low": 0.1, "diff_high": 0.3}, 0.05) == "outside"
    assert value_status({"diff": 0.03, "diff_low": -0.02, "diff_high": 0.08}, 0.05) == "undecided"
    assert value_status({"is_reference": True}, 0.05) == "reference"
    assert verdict(["outside", "within", "within", "reference"], [1, 2, 3, 4], "d", 0.05) == \
        "converged from 2 d on, within 0.05 in P; 1 d is outside"
    assert verdict(["within", "reference"], [1, 2], "", 0.05).startswith("converged from 1 on (all values)")
    assert verdict(["within", "undecided", "reference"], [1, 2, 3], "", 0.05).startswith("not shown converged")


def test_rockfrag_converge_runs_and_analyses_a_tiny_study(tmp_path, capsys):
    out = tmp_path / "study"
    assert main(["converge", str(STUDY), "--out", str(out), "--workers", "2"]) == 0
    printed = capsys.readouterr().out
    # the base value's runs (time_step_safety 0.2 = its default, width 3 d = 0.6 m) are the same
    # runs in both settings' sweeps: run once, copied into the second
    assert "converge: 6 run(s) of bed.width taken from the other settings' identical runs" in printed
    a, b = out / "solver.time_step_safety" / "runs", out / "bed.width" / "runs"
    assert (a / "p0000-r000" / "result.json").read_text() == (b / "p0000-r000" / "result.json").read_text()
    assert "solver.time_step_safety [base]:" in printed and "bed.width [base]:" in printed
    values = pd.read_csv(out / "analysis" / "values.csv")
    assert len(values) == 4 and (values["repeats"] == 3).all() and (values["probe_n"] == 3).all()
    ref = values[values["is_reference"]]
    assert (ref["diff"] == 0).all() and set(ref["status"]) == {"reference"}
    # a breaking run breaks exactly when its probe twin would (same seed): P from both agree
    for key in ("solver.time_step_safety", "bed.width"):
        runs = pd.read_parquet(out / key / "runs.parquet")
        probe, real = runs[runs["probe"]].set_index(["repeat", key]), runs[~runs["probe"]].set_index(["repeat", key])
        assert (probe.loc[real.index, "would_break"] == real["broke"]).all()
    verdicts = pd.read_csv(out / "analysis" / "verdicts.csv")
    assert len(verdicts) == 2 and verdicts["verdict"].str.len().gt(10).all()
    assert (out / "analysis" / "figures" / "bed_width.png").read_bytes()[:4] == b"\x89PNG"
    assert "## bed.width (in units of d)" in (out / "analysis" / "summary.md").read_text()
    # the bed is deposited once per distinct bed: one width's beds are reused by the other study
    assert len(list((out / "beds").glob("bed-*.npz"))) == 3 + 3   # 3 repeats x (0.6 m, 0.8 m)
    # a setting whose reference value has no runs yet (a study still running) says so
    import shutil
    partial = tmp_path / "partial"
    shutil.copytree(out, partial)
    runs = pd.read_parquet(partial / "bed.width" / "runs.parquet")
    runs[runs["bed.width"] < 0.7].to_parquet(partial / "bed.width" / "runs.parquet", index=False)
    assert main(["converge", str(STUDY), "--out", str(partial), "--analyze-only"]) == 0
    assert "bed.width [base]: incomplete: the reference value 4 d has no finished runs yet" in capsys.readouterr().out
    # a setting without any finished run is noted, the others analysed
    runs[runs["bed.width"] > 9].to_parquet(partial / "bed.width" / "runs.parquet", index=False)
    assert main(["converge", str(STUDY), "--out", str(partial), "--analyze-only"]) == 0
    assert "note: bed.width: no finished runs" in capsys.readouterr().err
    # started again: nothing to run, the same tables
    assert main(["converge", str(STUDY), "--out", str(out), "--quiet"]) == 0
    pd.testing.assert_frame_equal(pd.read_csv(out / "analysis" / "values.csv"), values)
    # values added to a setting extend the study: the setting's earlier sweep is kept aside as
    # <key>.before-1 and its finished runs are taken into the new sweep, not run again
    bigger = tmp_path / "bigger.toml"
    bigger.write_text(STUDY.read_text().replace("values = [0.2, 0.1]", "values = [0.2, 0.1, 0.05]"))
    assert main(["converge", str(bigger), "--out", str(out), "--only", "bed.width", "--quiet"]) == 0
    before = out / "solver.time_step_safety.before-1"
    assert len(list((before / "runs").glob("p*"))) == 12 and not (out / "solver.time_step_safety").exists()
    study = load_study(bigger)
    step = study.varied[0]
    # a run made before a key entered the schema (inputs without it) is the same run when the
    # key's default is the value
    import json
    donor = before / "runs" / "p0000-r000" / "result.json"
    result = json.loads(donor.read_text())
    assert result["inputs"]["breakage"].pop("check_invariants") is False
    donor.write_text(json.dumps(result))
    assert share_runs(study.sweep_spec(step, out / "beds"), out / step.directory, [before]) == 12
    # another base is another study: refused, naming the way out
    other = tmp_path / "other.toml"
    other.write_text(STUDY.read_text().replace("repeats = 3", "repeats = 4"))
    assert main(["converge", str(other), "--out", str(out), "--quiet"]) != 0
    assert "holds another study" in capsys.readouterr().err


def test_a_study_grows_a_few_repeats_at_a_time(tmp_path, capsys):
    out = tmp_path / "study"
    args = ["converge", str(STUDY), "--out", str(out), "--only", "solver.time_step_safety", "--quiet"]
    assert main(args + ["--repeats", "0"]) == 0
    runs = pd.read_parquet(out / "solver.time_step_safety" / "runs.parquet")
    assert set(runs["repeat"]) == {0} and len(runs) == 4      # 2 values x probe and breaking runs
    values = pd.read_csv(out / "analysis" / "values.csv")
    assert (values["repeats"] == 1).all() and values["diff_low"].isna().all()   # one pair: no interval
    assert main(args + ["--repeats", "1-2"]) == 0
    grown = pd.read_parquet(out / "solver.time_step_safety" / "runs.parquet")
    assert set(grown["repeat"]) == {0, 1, 2} and len(grown) == 12
    first = runs.set_index("run_id")["e_cum_final"]
    assert (grown.set_index("run_id").loc[first.index, "e_cum_final"] == first).all()   # kept, not rerun
    values = pd.read_csv(out / "analysis" / "values.csv")
    assert (values["repeats"] == 3).all() and values.loc[~values["is_reference"], "diff_low"].notna().all()


def test_rockfrag_check_validates_a_study_file(capsys, tmp_path):
    assert main(["check", str(STUDY)]) == 0
    assert "convergence study of solver.time_step_safety, bed.width (24 runs" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text(STUDY.read_text().replace('unit = "d"', 'unit = "mm"'))
    assert main(["check", str(bad)]) == 2
    assert "converge.vary[1].unit = 'mm'" in capsys.readouterr().err
