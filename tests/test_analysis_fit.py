"""The fit of k in P* = k sqrt(v*) recovers k from sweeps simulated from the model."""
import warnings

import numpy as np
import pytest

from rockfrag import model
from rockfrag.analysis.fit import fit_residuals, fit_slope, normalised_probability

D = np.array([0.1, 0.2, 0.4, 1.0, 2.0])
H = np.array([1.0, 2.0, 5.0, 10.0, 20.0, 25.0])
BED = 0.2
HH, DD = (a.ravel() for a in np.meshgrid(H, D))
X = np.sqrt(2 * HH / DD)
DSTAR = DD / BED


def _probabilities(k, bed=BED):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", model.ProbabilityClippedWarning)
        return model.breakage_probability(HH, DD, bed, k)


def test_exact_data_gives_exact_k():
    # counts exactly proportional to the model (no noise): n = 10^6 runs per point
    n = np.full(X.shape, 10 ** 6)
    broken = np.round(_probabilities(0.1) * n)
    fit = fit_slope(X, DSTAR, broken, n)
    assert fit.k == pytest.approx(0.1, rel=1e-5)
    assert fit.r_squared == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("k_true, repeats", [(0.1, 15), (0.05, 20), (0.2, 15)])
def test_k_inside_its_interval_in_90_percent_of_100_sweeps(k_true, repeats):
    # k = 0.2 clips at the small blocks and large heights: the fit uses the clipped model
    p = _probabilities(k_true)
    rng = np.random.default_rng(int(k_true * 1000) + repeats)
    n = np.full(p.shape, repeats)
    fits = [fit_slope(X, DSTAR, rng.binomial(repeats, p), n) for _ in range(100)]
    inside = sum(f.ci_low <= k_true <= f.ci_high for f in fits)
    assert inside >= 90
    ks = np.array([f.k for f in fits])
    # unbiased within the scatter, and the standard error matches the scatter
    assert abs(ks.mean() - k_true) < 3 * ks.std() / 10
    assert np.median([f.k_se for f in fits]) == pytest.approx(ks.std(), rel=0.25)


def test_bootstrap_interval_covers_k():
    # 60 sweeps x 100 resamples (percentile interval; kept small for time)
    p = _probabilities(0.1)
    rng = np.random.default_rng(7)
    n = np.full(p.shape, 15)
    inside = 0
    for i in range(60):
        f = fit_slope(X, DSTAR, rng.binomial(15, p), n, n_bootstrap=100, seed=i)
        inside += f.bootstrap_low <= 0.1 <= f.bootstrap_high
    assert inside >= 51  # >= 85 % (binomial scatter of 60 draws around 95 %)


def test_points_with_p_zero_and_one_are_fitted():
    broken = np.array([0, 3, 8, 15])
    n = np.full(4, 15)
    x = np.array([1.0, 3.0, 6.0, 12.0])
    fit = fit_slope(x, np.full(4, 5.0), broken, n)
    assert 0.05 < fit.k < 0.15 and np.isfinite(fit.k_se) and fit.k_se > 0
    res = fit_residuals(fit, x, np.full(4, 5.0), broken, n)
    assert np.all(res["normalised_sigma"] > 0)
    np.testing.assert_allclose(res["normalised_probability"],
                               normalised_probability(broken / n, 5.0))


def test_bad_fit_inputs():
    with pytest.raises(ValueError, match="at least 1 grid point"):
        fit_slope([], [], [], [])
    with pytest.raises(ValueError, match="finite and > 0"):
        fit_slope([0.0, 1.0], [1.0, 1.0], [1, 1], [2, 2])
    with pytest.raises(ValueError, match="one length"):
        fit_slope([1.0, 2.0], [1.0], [1, 1], [2, 2])
