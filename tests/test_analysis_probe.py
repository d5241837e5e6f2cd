"""The probe estimator P̂ = mean P(E_cum,end) against broken/repeats on synthetic sweeps with a
known answer: a run's end energy is drawn, its strength U ~ U(0, 1), and it breaks iff
U < P(E_cum,end) — the rule of the engine (spec §4)."""
import json
import math

import numpy as np
import pandas as pd
import pytest

from rockfrag import model
from rockfrag.analysis.fit import fit_slope, fit_slope_probe
from rockfrag.analysis.probability import point_table, probe_estimate, probe_sigma
from rockfrag.cli import main


def _end_probabilities(rng, P, n, spread=0.5):
    """n runs' P(E_cum,end) with mean P: P·Gamma(1/spread², spread²) clipped below 1 (a
    log-normal-like spread of E_cum between runs), rescaled to mean P exactly in expectation."""
    shape = 1.0 / spread**2
    return np.clip(P * rng.gamma(shape, 1.0 / shape, n), 0.0, 1.0)


def test_probe_estimate_formulas():
    e = probe_estimate([0.2, 0.4, 0.6])
    assert e["probe_n"] == 3 and e["probe_mean"] == pytest.approx(0.4)
    assert e["probe_se"] == pytest.approx(0.2 / math.sqrt(3))
    half = 4.302652729911275 * e["probe_se"]  # t(0.975, 2)
    assert e["probe_low"] == pytest.approx(0.4 - half if 0.4 - half > 0 else 0.0)
    assert e["probe_high"] == pytest.approx(min(1.0, 0.4 + half))
    assert probe_estimate([0.3])["probe_n"] == 1 and np.isnan(probe_estimate([0.3])["probe_se"])
    assert probe_estimate([])["probe_n"] == 0
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        probe_estimate([0.2, 1.2])
    np.testing.assert_allclose(probe_sigma([0.0, 0.02, np.nan]), [0.005, 0.02, 0.005])


def test_probe_and_binomial_estimators_agree_and_probe_has_less_variance():
    rng = np.random.default_rng(7)
    P, n, sweeps = 0.3, 20, 4000
    p_end = _end_probabilities(rng, P, (sweeps, n))
    broke = rng.random((sweeps, n)) < p_end
    probe, binom = p_end.mean(axis=1), broke.mean(axis=1)
    truth = p_end.mean()  # the clip lowers the mean a little below P: the estimand is this
    # both unbiased for the same P (means of 4000 sweeps agree to their standard errors)
    assert abs(binom.mean() - truth) < 4 * binom.std() / math.sqrt(sweeps)
    assert abs(probe.mean() - truth) < 4 * probe.std() / math.sqrt(sweeps)
    # the variance ratio is Var(p)/[P(1 − P)] (Rao–Blackwell), well below 1 here
    ratio = probe.var() / binom.var()
    expected = p_end.var() / (truth * (1 - truth))
    assert ratio == pytest.approx(expected, rel=0.1) and ratio < 0.5
    # per sweep, the two estimates differ by less than their combined standard errors mostly
    se = np.sqrt(probe.var() + binom.var())
    assert np.mean(np.abs(probe - binom) < 2 * se) > 0.9


def _probe_sweep(root, rng, k=0.1, bed=0.2, repeats=12, blocks=(0.2, 0.4, 1.0), heights=(1.0, 5.0, 20.0)):
    """A synthetic probe sweep on disk (docs/results.md): per run P(E_cum,end) around the
    model's P, strength U, would_break = U < p_run."""
    points = [{"block.size": D, "drop.height": h} for D in blocks for h in heights]
    (root / "runs").mkdir(parents=True)
    (root / "sweep.json").write_text(json.dumps({"sweep_file": {}, "seed": 1, "repeats": repeats,
                                                 "swept_keys": ["block.size", "drop.height"],
                                                 "fixed": {"bed": {"particle_size": bed}}, "points": points}))
    rows = []
    for i, pt in enumerate(points):
        D, h = pt["block.size"], pt["drop.height"]
        P = model.breakage_probability(h, D, bed, k)
        p_end = _end_probabilities(rng, P, repeats, spread=0.3)
        for r in range(repeats):
            run_id = f"p{i}-r{r}"
            u = float(rng.random())
            (root / "runs" / run_id).mkdir()
            outcome = {"broke": False, "t_imp": 1e-4, "t_frac": None, "e_cum_final": 1.0,
                       "p_run": float(p_end[r]), "n_fragments": 1, "end_reason": "at_rest",
                       "block_size": D, "bed_particle_size": bed, "drop_height": h}
            (root / "runs" / run_id / "result.json").write_text(json.dumps({"outcome": outcome}))
            rows.append({"run_id": run_id, "point": i, "repeat": r, "seed": r, "block.size": D,
                         "drop.height": h, "broke": False, "t_imp": 1e-4, "t_frac": np.nan,
                         "e_cum_final": 1.0, "p_run": float(p_end[r]), "n_fragments": 1,
                         "fines_mass": 0.0, "end_reason": "at_rest", "probe": True, "strength": u,
                         "would_break": u < p_end[r], "t_would_break": 2e-3 if u < p_end[r] else np.nan,
                         "wall_s": 1.0, "path": f"runs/{run_id}"})
    runs = pd.DataFrame(rows)
    runs.to_parquet(root / "runs.parquet", index=False)
    return runs


def test_point_table_of_a_probe_sweep(tmp_path):
    runs = _probe_sweep(tmp_path, np.random.default_rng(3))
    runs["block_size"], runs["drop_height"], runs["bed_size"] = runs["block.size"], runs["drop.height"], 0.2
    t = point_table(runs)
    assert (t["mode"] == "probe").all() and (t["probe_n"] == 12).all()
    for _, p in t.iterrows():
        g = runs[runs["point"] == p["point"]]
        assert p["probe_mean"] == pytest.approx(g["p_run"].mean())
        assert p["broken"] == g["would_break"].sum()  # a probe run counts as it would have broken


def test_probe_fit_recovers_k_with_a_narrower_interval():
    rng = np.random.default_rng(11)
    k, bed, n = 0.1, 0.2, 20
    x, Dstar, samples, broken = [], [], [], []
    for D in (0.2, 0.4, 1.0, 2.0):
        for h in (1.0, 2.0, 5.0, 10.0):
            P = model.breakage_probability(h, D, bed, k)
            p = _end_probabilities(rng, P, n, spread=0.3)
            x.append(math.sqrt(2 * h / D)), Dstar.append(D / bed), samples.append(p)
            broken.append(int((rng.random(n) < p).sum()))
    probe = fit_slope_probe(x, Dstar, samples, n_bootstrap=200, seed=1)
    binom = fit_slope(x, Dstar, broken, [n] * len(x))
    assert probe.ci_low < k < probe.ci_high and probe.bootstrap_low < k < probe.bootstrap_high
    assert probe.k == pytest.approx(k, abs=0.01)
    assert probe.ci_high - probe.ci_low < 0.6 * (binom.ci_high - binom.ci_low)


def test_a_misfitting_model_widens_the_interval_by_the_birge_ratio():
    """P̂ that rises as v* (not sqrt(v*)) with small errors: χ²/dof >> 1; the covariance
    interval, widened by sqrt(χ²/dof), holds the misfit and is wider than the bootstrap's, which
    resamples the runs' noise only; without the widening it would be narrower than that."""
    rng = np.random.default_rng(3)
    x, Dstar, samples = [], [], []
    for D in (0.2, 0.4, 1.0):
        for h in (1.0, 2.0, 5.0, 10.0):
            v = 2 * h / D
            P = min(0.95, 0.004 * v * (1 - math.exp(-D / 0.2)))
            x.append(math.sqrt(v)), Dstar.append(D / 0.2), samples.append(_end_probabilities(rng, P, 20, spread=0.1))
    fit = fit_slope_probe(x, Dstar, samples, n_bootstrap=300, seed=2)
    assert fit.chi2 / fit.dof > 10 and fit.error_scale == pytest.approx(math.sqrt(fit.chi2 / fit.dof))
    covariance, bootstrap = fit.ci_high - fit.ci_low, fit.bootstrap_high - fit.bootstrap_low
    assert covariance > 2 * bootstrap
    assert covariance / fit.error_scale < bootstrap


def test_analyze_a_probe_sweep(tmp_path, capsys):
    root = tmp_path / "sweep"
    _probe_sweep(root, np.random.default_rng(5))
    out = tmp_path / "analysis"
    assert main(["analyze", str(root), "--out", str(out), "--bootstrap", "50"]) == 0
    fits = pd.read_csv(out / "tables" / "fit.csv")
    assert list(fits["estimator"]) == ["binomial", "probe"]
    printed = capsys.readouterr().out          # both fits, each named
    for name, k in zip(["broken/repeats", "probe P̂"], fits["k"]):
        assert f"k ({name}) = {k:.4f}" in printed
    k_file = model.read_k_file(out / "k.json")
    assert k_file == pytest.approx(fits.loc[fits["estimator"] == "probe", "k"].iloc[0])
    assert json.loads((out / "k.json").read_text())["method"].startswith("Levenberg-Marquardt, P* = k sqrt(v*) on the probe")
    points = pd.read_csv(out / "tables" / "points.csv")
    assert {"probe_mean", "probe_se", "probe_low", "probe_high"} <= set(points.columns)
    assert "probe P̂" in (out / "report.html").read_text()
