"""Probe runs against breaking runs with the same seeds (the probe estimator's premise, spec §4):
a breaking run is the probe run up to its breakage and its breakage is decided at the first
instant P(E_cum(t)) > U, so it breaks exactly when the probe run says it would: at that time
with ``t10_energy = "crossing"``, at the peak of that stressing event, no earlier, with
``"event_peak"`` (the default; docs/fragmentation.md)."""
from pathlib import Path

import numpy as np
import pytest

import rockfrag
from rockfrag import breakage

DATA = Path(__file__).parent / "data"
SEEDS = range(1, 7)


@pytest.fixture(scope="module", params=["crossing", "event_peak"])
def pairs(request, tmp_path_factory):
    cache = tmp_path_factory.mktemp("beds")
    base = rockfrag.load_scenario(DATA / "run_tiny.toml").replace({"output.vtk_interval": 0.0,
                                                                     "output.contacts_interval": 0.0,
                                                                     "breakage.t10_energy": request.param})
    out = []
    for seed in SEEDS:
        probe = rockfrag.run(base.replace({"breakage.probe": True}), seed=seed, progress=False, cache_dir=cache)
        real = rockfrag.run(base, seed=seed, progress=False, cache_dir=cache)
        out.append((probe.outcome, real.outcome, real.result["breakage_events"]))
    return request.param, out


def test_probe_runs_say_which_breaking_runs_break_and_when(pairs):
    t10_energy, pairs = pairs
    for probe, real, events in pairs:
        assert probe["probe"] and not probe["broke"] and not real["probe"]
        assert probe["strength"] == real["strength"]            # the same strength U
        assert probe["p_run"] == pytest.approx(breakage.breakage_probability(probe["e_cum_final"], 0.3))
        assert probe["would_break"] == (probe["strength"] < probe["p_run"])
        assert probe["would_break"] == real["broke"]
        if real["broke"]:
            if t10_energy == "crossing":
                assert probe["t_would_break"] == real["t_frac"]     # the same step
            else:
                assert probe["t_would_break"] <= real["t_frac"]     # decided there, replaced at the peak
            e_break = events[0]["e_cum"]                            # P(E) above U there
            assert breakage.breakage_probability(e_break, 0.3) > real["strength"]
            assert e_break <= probe["e_cum_final"]
        else:
            assert probe["t_would_break"] is None
            assert probe["e_cum_final"] == pytest.approx(real["e_cum_final"], rel=1e-12)
    broke = [real["broke"] for _, real, _ in pairs]
    assert any(broke) and not all(broke), broke     # both outcomes among the seeds


def test_the_probe_estimate_agrees_with_broken_over_repeats(pairs):
    _, pairs = pairs
    p_hat = np.array([probe["p_run"] for probe, _, _ in pairs])
    broke = np.array([real["broke"] for _, real, _ in pairs], float)
    se = np.sqrt(p_hat.var(ddof=1) / len(p_hat) + broke.var(ddof=1) / len(broke))
    assert abs(p_hat.mean() - broke.mean()) < 3 * se
