"""The drop-weight scenario (spec §7): runs, the least-squares fit of S and E_min,ref, the CLI."""
import subprocess
import sys

import numpy as np
import pytest

from rockfrag import breakage, scenarios


def test_fit_recovers_known_constants_from_bernoulli_outcomes():
    rng = np.random.default_rng(4)
    n = 3000
    size = rng.uniform(0.00475, 0.0063, n)
    energy = rng.uniform(0.0, 1500.0, n)
    p_true = breakage.breakage_probability(np.maximum(energy - breakage.minimum_energy(size), 0), size)
    broke = rng.uniform(size=n) < p_true
    fit = scenarios.fit_breakage(energy, broke, size, start=[0.005, 50.0])
    assert abs(fit["selection"] - 0.002) < 3 * fit["stderr"][0] and abs(fit["selection"] / 0.002 - 1) < 0.15
    assert abs(fit["min_energy_ref"] - 100.0) < 3 * fit["stderr"][1]
    with pytest.raises(ValueError, match="equal length"):
        scenarios.fit_breakage([1.0, 2.0], [0, 1], [0.005, 0.005])


@pytest.fixture(scope="module")
def probe_runs():
    return scenarios.drop_weight(speeds=[0.2, 0.6], repeats=4, seed=3, probe=True, max_time=0.005)


def test_probe_runs_record_energy_and_probability(probe_runs):
    r = probe_runs
    assert list(r.columns[:len(scenarios.DROP_WEIGHT_COLUMNS)]) == list(scenarios.DROP_WEIGHT_COLUMNS)
    assert not r["broke"].any()
    assert ((r["particle_size"] >= 0.00475) & (r["particle_size"] <= 0.0063)).all()
    np.testing.assert_allclose(r["specific_energy"], 0.5 * 2.78 * r["speed"] ** 2 / r["particle_mass"], rtol=1e-12)
    np.testing.assert_allclose(r["p_run"], breakage.breakage_probability(r["e_cum"], r["particle_size"]), rtol=1e-12, atol=1e-15)
    assert (r["would_break"] == (r["strength"] < r["p_run"])).all()
    assert (r["t_contact"] > 0).all()
    mean_p = r.groupby("speed")["p_run"].mean()
    assert mean_p[0.6] > mean_p[0.2]


def test_a_broken_particle_conserves_its_volume():
    r = scenarios.drop_weight(speeds=[2.5], repeats=3, seed=0, max_time=0.005)
    broken = r[r["broke"]]
    assert len(broken) >= 1
    for _, row in broken.iterrows():
        volume = row["particle_mass"] / 2930.0
        total = np.sum(row["fragment_volumes"]) + row["fines_volume"]
        assert total == pytest.approx(volume, rel=1e-12)
        assert row["t_frac"] >= row["t_contact"]
        assert 0 < row["t10"] <= 0.67
    with pytest.raises(ValueError, match="speeds"):
        scenarios.drop_weight(speeds=[-1.0], repeats=1)


def test_cli_writes_table_fit_and_figure(tmp_path):
    out = tmp_path / "dw"
    cmd = [sys.executable, "-m", "rockfrag.cli", "dropweight", "--speeds", "0.3", "0.6", "--repeats", "2",
           "--probe", "--max-time", "0.004", "--out", str(out)]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    for name in ["runs.parquet", "summary.csv", "fit.json", "dropweight.png"]:
        assert (out / name).stat().st_size > 0
    assert "E_min,ref" in res.stdout
