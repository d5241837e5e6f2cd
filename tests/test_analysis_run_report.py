"""The one-run report on a run directory laid out as docs/results.md says."""
import json
from html.parser import HTMLParser

import numpy as np
import pandas as pd
import pytest

from rockfrag.analysis.run_report import load_run, write_run_report
from rockfrag.cli import main


def _run_dir(root, broke=True):
    root.mkdir(parents=True, exist_ok=True)
    t = np.linspace(0.0, 0.02, 41)
    e_cum = np.where(t > 0.004, 900.0 * (1 - np.exp(-(t - 0.004) / 0.002)), 0.0)
    p = 1 - np.exp(-0.002 * e_cum * 1.0 / 0.005)
    pd.DataFrame({"time": t, "block_e_cum": e_cum, "block_p": p, "kinetic": 1e5 * (1 - t / 0.02),
                  "potential": np.zeros_like(t), "elastic": np.zeros_like(t),
                  "dissipated_normal": 1e5 * t / 0.02, "dissipated_friction": np.zeros_like(t),
                  "total": np.full_like(t, 1e5), "contacts": np.arange(t.size)}
                 ).to_parquet(root / "timeseries.parquet")
    sizes = np.array([0.8, 0.5, 0.3, 0.1]) if broke else np.array([1.0])
    pd.DataFrame({"body_id": np.arange(sizes.size), "generation": [1] * sizes.size if broke else [0],
                  "parent_id": [0] * sizes.size if broke else [-1], "volume": np.pi / 6 * sizes**3,
                  "size": sizes, "mass": 2930 * np.pi / 6 * sizes**3, "x": sizes, "y": sizes,
                  "z": sizes, "vx": sizes, "vy": sizes, "vz": sizes}).to_parquet(root / "fragments.parquet")
    pd.DataFrame({"time": [0.006] * 3, "body_a": [0, 1, 2], "body_b": [1, 2, -1],
                  "xa": [0.0, 0.1, 0.2], "ya": [0.0] * 3, "za": [0.5, 0.4, 0.3],
                  "xb": [0.1, 0.2, 0.2], "yb": [0.0] * 3, "zb": [0.4, 0.3, 0.0],
                  "px": [0.05, 0.15, 0.2], "py": [0.0] * 3, "pz": [0.45, 0.35, 0.0],
                  "normal_force": [1e5, 5e4, 2e4], "tangential_force": [1e3, 0.0, 0.0]}
                 ).to_parquet(root / "contacts_0.parquet")
    outcome = {"broke": broke, "t_imp": 0.004, "t_frac": 0.007 if broke else None,
               "e_cum_final": float(e_cum[-1]), "e_cum_peak": float(e_cum.max()),
               "p_run": float(p[-1]), "n_fragments": int(sizes.size),
               "end_reason": "broke" if broke else "at_rest", "block_size": 1.0,
               "bed_particle_size": 0.2, "drop_height": 10.0, "impact_velocity": 14.007,
               "size_measure": "volume_equivalent_diameter"}
    (root / "result.json").write_text(json.dumps(
        {"schema_version": 1, "rockfrag_version": "0.1.0", "seed": 1, "inputs": {"drop": {"height": 10.0}},
         "outcome": outcome, "energy": {"total_initial": 1e5, "total_final": 1e5, "relative_drift": 0.0},
         "breakage_events": [], "wall_s": 1.0, "status": "complete"}))
    return root


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.sources = []

    def handle_starttag(self, tag, attrs):
        self.sources += [v for k, v in attrs if k in ("src", "href")]


@pytest.mark.parametrize("broke", [True, False])
def test_report_files_and_self_contained(tmp_path, broke):
    run = _run_dir(tmp_path / "run", broke)
    report = write_run_report(run)
    for stem in ("block_energy", "energy_balance", "grading", "force_chains"):
        for ext in ("png", "svg"):
            assert (run / "figures" / f"{stem}.{ext}").stat().st_size > 1000
    page = report.read_text()
    assert ("the block broke" if broke else "did not break") in page
    parser = _Links()
    parser.feed(page)
    assert parser.sources and all(s.startswith("data:image/png;base64,") for s in parser.sources)


def test_cli_report_and_missing_files(tmp_path, capsys):
    run = _run_dir(tmp_path / "run")
    assert main(["report", str(run), "--out", str(tmp_path / "rep")]) == 0
    assert (tmp_path / "rep" / "report.html").is_file()
    (run / "timeseries.parquet").unlink()
    assert main(["report", str(run)]) == 2
    assert "timeseries.parquet" in capsys.readouterr().err
    with pytest.raises(ValueError, match="timeseries.parquet"):
        load_run(run)


def _snapshot(time, force):
    return pd.DataFrame({"time": [time] * 2, "body_a": [0, 1], "body_b": [1, -1],
                         "xa": [0.0, 0.1], "ya": [0.0] * 2, "za": [0.5, 0.4],
                         "xb": [0.1, 0.1], "yb": [0.0] * 2, "zb": [0.4, 0.0],
                         "px": [0.05, 0.1], "py": [0.0] * 2, "pz": [0.45, 0.0],
                         "normal_force": [force, 0.5 * force], "tangential_force": [0.0, 0.0]})


def test_force_chain_sequence_from_first_contact_to_quasi_static(tmp_path):
    from rockfrag.analysis.force_chains import sequence_snapshots

    times = np.arange(1, 11) * 0.002                     # 2 ... 20 ms
    forces = np.exp(-((times - 0.008) / 0.003) ** 2) * 1e5 + 1e3   # peak at 8 ms
    snaps = [(k, _snapshot(t, f)) for k, (t, f) in enumerate(zip(times, forces))]
    chosen = sequence_snapshots(snaps, t_imp=0.0035, count=4)
    assert [round(t["time"].iloc[0], 4) for _, t in chosen] == [0.004, 0.008, 0.014, 0.02]
    assert len(sequence_snapshots(snaps[:3], t_imp=0.0)) == 3      # fewer than asked: all of them
    empty = _snapshot(0.0, 1.0).iloc[:0]                           # t = 0, before the first step
    assert sequence_snapshots([(0, empty)] + snaps, t_imp=None, count=4)[0][1]["time"].iloc[0] == 0.002
    with pytest.raises(ValueError, match="at least 3"):
        sequence_snapshots(snaps, 0.0, count=2)
    # the run report draws the sequence, one force scale for every panel
    run = _run_dir(tmp_path / "run")
    for k, table in snaps:
        table.to_parquet(run / f"contacts_{k}.parquet")
    write_run_report(run)
    assert (run / "figures" / "force_chain_sequence.png").stat().st_size > 1000
