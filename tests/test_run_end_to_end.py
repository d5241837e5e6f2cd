"""``rockfrag run`` on a tiny scenario: the files of docs/results.md, consistent and reproducible."""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rockfrag
from rockfrag import breakage
from rockfrag.results import CONTACT_COLUMNS, FRAGMENT_COLUMNS, TIMESERIES_COLUMNS

DATA = Path(__file__).parent / "data"
OUTCOME_KEYS = {"broke", "t_imp", "t_frac", "e_cum_final", "e_cum_peak", "p_run", "n_fragments", "end_reason",
                "fines_mass", "probe", "strength", "would_break", "t_would_break", "block_size", "bed_particle_size", "drop_height", "impact_velocity", "size_measure"}


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("beds")


@pytest.fixture(scope="module")
def first(tmp_path_factory, cache):
    out = tmp_path_factory.mktemp("run") / "a"
    scenario = rockfrag.load_scenario(DATA / "run_tiny.toml")
    return rockfrag.run(scenario, out=out, progress=False, cache_dir=cache), out


def test_every_documented_file_is_written(first):
    result, out = first
    names = sorted(p.name for p in out.iterdir())
    assert {"result.json", "fragments.parquet", "timeseries.parquet", "vtk"} <= set(names)
    assert not [n for n in names if n.startswith(".tmp")]
    assert sorted(p.name for p in out.glob("contacts_*.parquet"))[0] == "contacts_0.parquet"
    assert (out / "vtk" / "run.pvd").exists() and list((out / "vtk").glob("*.vtu"))


def test_result_json_has_the_documented_schema(first):
    _, out = first
    r = json.loads((out / "result.json").read_text())
    assert r["schema_version"] == 1 and r["status"] == "complete" and r["rockfrag_version"] == rockfrag.__version__
    assert set(r["outcome"]) == OUTCOME_KEYS
    assert set(r["energy"]) == {"kinetic", "potential", "elastic", "dissipated_normal", "dissipated_friction",
                                "dissipated_numerical", "restructured", "total_initial", "total_final",
                                "relative_drift"}
    inputs = r["inputs"]
    assert inputs["block"]["size"] == 0.3 and inputs["run"]["seed"] == 3 == r["seed"]
    assert inputs["material"]["density"] == rockfrag.Material.ore().density        # preset filled in
    assert inputs["bed"]["seed"] is not None and r["wall_s"] > 0


def test_tables_have_the_documented_columns(first):
    _, out = first
    assert list(pd.read_parquet(out / "fragments.parquet").columns) == FRAGMENT_COLUMNS
    ts = pd.read_parquet(out / "timeseries.parquet")
    assert list(ts.columns) == TIMESERIES_COLUMNS and ts["time"].is_monotonic_increasing
    assert ts["awake"].between(1, 6 + 40).all()     # the block at least; 6 bed rocks and fragments
    assert list(pd.read_parquet(out / "contacts_0.parquet").columns) == CONTACT_COLUMNS


def test_outcome_is_consistent_with_events_and_tables(first):
    result, out = first
    o, r = result.outcome, result.result
    events = r["breakage_events"]
    assert o["broke"] == bool(events) == result.broke
    fragments = pd.read_parquet(out / "fragments.parquet")
    assert o["n_fragments"] == len(fragments)
    if events:
        assert o["t_frac"] == events[0]["time"] and o["t_imp"] <= o["t_frac"]
        assert o["end_reason"] == "broke"
    else:
        assert o["t_frac"] is None and (fragments["generation"] == 0).all() and o["end_reason"] != "broke"
    block_mass = rockfrag.Material.ore().density * math.pi * 0.3**3 / 6
    assert fragments["mass"].sum() + o["fines_mass"] == pytest.approx(block_mass, rel=1e-9)
    ts = pd.read_parquet(out / "timeseries.parquet")
    e_block = events[0]["e_cum"] if events else o["e_cum_final"]
    # the true peak (every step), not the largest sample: at least the E_cum that broke the block
    assert o["e_cum_final"] == ts["block_e_cum"].iloc[-1] and o["e_cum_peak"] >= ts["block_e_cum"].max()
    assert o["e_cum_peak"] >= e_block
    assert not o["probe"] and 0 <= o["strength"] < 1 and o["would_break"] == o["broke"]
    assert o["p_run"] == pytest.approx(breakage.breakage_probability(e_block, 0.3))
    assert e_block > 0      # the block took loading work from the bed
    assert o["impact_velocity"] == pytest.approx(math.sqrt(2 * 9.81 * 10.0))
    assert o["t_imp"] is not None and 0 < o["t_imp"] < 0.15   # 3 mm gap at 14 m/s, then the bed
    # the block was moving down at sqrt(2 g h) at t = 0: its kinetic energy is the first row's
    assert ts["kinetic"].iloc[0] == pytest.approx(0.5 * block_mass * 2 * 9.81 * 10.0, rel=1e-9)
    assert math.isfinite(r["energy"]["relative_drift"])


def test_the_tiny_run_breaks_into_fragments_of_the_block(first):
    # seed 3 breaks (its strength is below P(E_cum)): fragments are the block's children
    result, out = first
    fragments = pd.read_parquet(out / "fragments.parquet")
    event = result.result["breakage_events"][0]
    assert result.broke and len(fragments) > 1 and result.end_reason == "broke"
    assert event["parent_id"] == fragments["parent_id"].iloc[0] and (fragments["generation"] >= 1).all()
    assert sorted(fragments["body_id"]) == sorted(event["fragment_ids"]) or len(result.result["breakage_events"]) > 1
    assert result.p_run == pytest.approx(breakage.breakage_probability(event["e_cum"], 0.3))
    assert (fragments["size"] >= 0.3 * 0.3 * (1 - 1e-9)).all()   # min_fragment_fraction = 0.3


def test_probe_mode_records_energy_and_never_breaks(cache):
    scenario = rockfrag.load_scenario(DATA / "run_tiny.toml").replace({"breakage.probe": True})
    result = rockfrag.run(scenario, progress=False, cache_dir=cache)
    o = result.outcome
    assert not result.broke and o["n_fragments"] == 1 and result.result["breakage_events"] == []
    assert o["e_cum_final"] > 0 and o["p_run"] == pytest.approx(breakage.breakage_probability(o["e_cum_final"], 0.3))
    assert o["end_reason"] in {"at_rest", "rebounded", "max_time"}


@pytest.mark.parametrize("seed", [8, 9])
def test_decided_window_ends_the_run_once_e_cum_cannot_grow(cache, seed):
    """With solver.decided_window the run stops once E_cum has not grown for that long and the
    block is slower than its E_min allows: earlier than the run without it, and with the E_cum
    that run ends with (it never grew again). Seeds whose block stays on the tiny bed long enough
    to be decided: most blocks of this 6-rock bed bounce off it first (`rebounded`; of seeds
    1–14 on the bed deposited since 2026-12-18, 8, 9 and 10 are decided)."""
    scenario = rockfrag.load_scenario(DATA / "run_tiny.toml").replace({"breakage.probe": True, "solver.max_time": 0.3})
    full = rockfrag.run(scenario, seed=seed, progress=False, cache_dir=cache)
    short = rockfrag.run(scenario.replace({"solver.decided_window": 0.02}), seed=seed, progress=False, cache_dir=cache)
    assert short.outcome["end_reason"] == "decided"
    assert short.timeseries["time"].iloc[-1] < full.timeseries["time"].iloc[-1]
    assert short.outcome["e_cum_final"] == full.outcome["e_cum_final"] > 0
    assert short.outcome["would_break"] == full.outcome["would_break"]
    # the window: E_cum unchanged over the last 0.02 s of the short run
    ts = short.timeseries
    last = ts[ts["time"] >= ts["time"].iloc[-1] - 0.02 + 1e-9]["block_e_cum"]
    assert last.nunique() == 1


def test_same_seed_gives_identical_files(first, tmp_path, cache):
    _, out = first
    again = tmp_path / "b"
    rockfrag.run(rockfrag.load_scenario(DATA / "run_tiny.toml"), out=again, progress=False, cache_dir=cache)
    for name in ["fragments.parquet", "timeseries.parquet", "contacts_0.parquet"]:
        assert (out / name).read_bytes() == (again / name).read_bytes(), name
    a, b = (json.loads((d / "result.json").read_text()) for d in (out, again))
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b
    vtu = sorted(p.name for p in (out / "vtk").iterdir())
    assert vtu == sorted(p.name for p in (again / "vtk").iterdir())
    assert all((out / "vtk" / n).read_bytes() == (again / "vtk" / n).read_bytes() for n in vtu)


def test_another_seed_gives_another_run(first, tmp_path, cache):
    result, _ = first
    other = rockfrag.run(rockfrag.load_scenario(DATA / "run_tiny.toml"), seed=4, progress=False, cache_dir=cache)
    assert other.seed == 4 and other.result["inputs"]["bed"]["seed"] != result.result["inputs"]["bed"]["seed"]
    assert not np.array_equal(other.timeseries["kinetic"].to_numpy()[:5], result.timeseries["kinetic"].to_numpy()[:5]) \
        or other.t_imp != result.t_imp


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "rockfrag.cli", *args], capture_output=True, text=True, **kw)


def test_cli_run_writes_the_run(tmp_path, cache):
    proc = _cli("run", str(DATA / "run_tiny.toml"), "--out", str(tmp_path / "cli"), "--seed", "5", "--quiet",
                env={**__import__("os").environ, "ROCKFRAG_CACHE": str(cache)})
    assert proc.returncode == 0, proc.stderr
    assert "broke = " in proc.stdout
    assert json.loads((tmp_path / "cli" / "result.json").read_text())["seed"] == 5


def test_cli_refuses_a_bad_scenario_with_exit_2_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[block]\nsize = -1.0\n[drop]\nheight = -2.0\n")
    proc = _cli("run", str(bad), "--out", str(tmp_path / "never"))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 2 and "block.size = -1.0" in lines[0] and "drop.height = -2.0" in lines[1]
    assert "Traceback" not in proc.stderr and not (tmp_path / "never").exists()
    check = _cli("check", str(bad))
    assert check.returncode == 2 and "block.size" in check.stderr


def test_a_run_the_engine_cannot_finish_keeps_its_files_and_says_why(tmp_path, cache):
    # dt = 1e-4 s is stable for the bed and block at f_s = 0.01 but not for the fragments
    # of a breakage: the engine stops, the run writes what it recorded and the CLI exits 1.
    scenario = tmp_path / "fixed_dt.toml"
    scenario.write_text((DATA / "run_tiny.toml").read_text().replace("[solver]", "[solver]\ndt = 1e-4"))
    proc = _cli("run", str(scenario), "--out", str(tmp_path / "failed"), "--quiet",
                env={**__import__("os").environ, "ROCKFRAG_CACHE": str(cache)})
    assert proc.returncode == 1 and "dt" in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    r = json.loads((tmp_path / "failed" / "result.json").read_text())
    assert r["status"] == "failed" and "engine stopped" in r["error"] and "solver.dt" in r["error"]
    assert len(pd.read_parquet(tmp_path / "failed" / "timeseries.parquet")) > 0
