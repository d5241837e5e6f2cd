"""The fit of the normalised probability P* = P / [1 − exp(−D*)] = k · sqrt(v*) (spec §5).

The model is the study's, clipped like :func:`rockfrag.model.breakage_probability`:

    P_model = min(1, k · sqrt(v*) · f),   f = 1 − exp(−D*),   so   P*_model = min(k sqrt(v*), 1/f)

with sqrt(v*) = v_imp / sqrt(g D) = sqrt(2 h / D). The slope k is found by Levenberg–Marquardt
(``scipy.optimize.least_squares(method="lm")``) on the residuals (P*_obs − P*_model) / σ*, with
σ* = σ_P / f and σ_P the binomial standard error of each point, or — where P is 0 or 1 and the
binomial error vanishes — the one-sigma Wilson half-width (:func:`probability_sigma`).

The 95 % interval of k comes from the covariance of the fit (Student t with n − 1 degrees of
freedom) and, separately, from a bootstrap over runs. σ is treated as known unless the points
scatter about the fitted model by more than their errors: then the standard error is widened by
the Birge ratio sqrt(χ²/(n − 1)) (R. T. Birge 1932; the Particle Data Group's scale factor;
``scipy.optimize.curve_fit`` with ``absolute_sigma=False``), so that a model that misfits — the
probe estimator's small errors make χ²/(n − 1) ≫ 1 then — does not get an interval that only
its errors, not its misfit, set.

:func:`fit_slope_probe` fits the same model to the probe estimator P̂ of each point
(:mod:`rockfrag.analysis.probability`), weighted by its standard error (floored,
:func:`rockfrag.analysis.probability.probe_sigma`), with a bootstrap over each point's runs.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy import optimize, stats

from rockfrag.analysis.probability import probability_sigma, probe_sigma


@dataclass(frozen=True)
class SlopeFit:
    """Result of :func:`fit_slope`.

    Attributes
    ----------
    k : float
        Fitted slope of P* = k sqrt(v*).
    k_se : float
        Its standard error from the covariance (J^T J)^-1 of the weighted fit, times
        ``error_scale``.
    ci_low, ci_high : float
        Confidence interval of k from the covariance (Student t, n − 1 dof; normal for a
        single point).
    confidence : float
        Level of the intervals.
    r_squared : float
        1 − Σ(P* − P*_fit)² / Σ(P* − mean P*)², unweighted, over all points (NaN when all P*
        are equal, e.g. a single point).
    chi2 : float
        Σ((P* − P*_fit)/σ*)².
    dof : int
        Number of points − 1.
    n_points : int
    bootstrap_low, bootstrap_high : float
        Percentile bootstrap interval (NaN if no bootstrap was made).
    n_bootstrap : int
    error_scale : float
        The Birge ratio max(1, sqrt(χ²/dof)) that widened k_se (1 for a single point).
    """

    k: float
    k_se: float
    ci_low: float
    ci_high: float
    confidence: float
    r_squared: float
    chi2: float
    dof: int
    n_points: int
    bootstrap_low: float = np.nan
    bootstrap_high: float = np.nan
    n_bootstrap: int = 0
    error_scale: float = 1.0

    def as_dict(self) -> dict:
        return {k: (float(v) if isinstance(v, (float, np.floating)) else v)
                for k, v in asdict(self).items()}


def normalised_probability(probability, size_ratio):
    """P* = P / [1 − exp(−D*)] (dimensionless)."""
    return np.asarray(probability, float) / -np.expm1(-np.asarray(size_ratio, float))


def model_normalised(k: float, sqrt_velocity_ratio, size_ratio):
    """P*_model = min(k sqrt(v*), 1/[1 − exp(−D*)]): the clipped model in normalised form."""
    return np.minimum(k * np.asarray(sqrt_velocity_ratio, float),
                      1.0 / -np.expm1(-np.asarray(size_ratio, float)))


def _normalised(broken, repeats, size_ratio):
    """(P*, σ*, 1/f) per point, f = 1 − exp(−D*), σ* = probability_sigma / f."""
    k_b, n = np.asarray(broken, float), np.asarray(repeats, float)
    f = -np.expm1(-np.asarray(size_ratio, float))
    return (k_b / n) / f, probability_sigma(k_b, n) / f, 1.0 / f


def _lm_slope(x, y, cap, sigma) -> tuple[float, float]:
    """LM fit of y = min(k x, cap) weighted by 1/sigma; returns (k, standard error of k)."""
    w = 1.0 / sigma
    k0 = np.sum(w * w * x * y) / np.sum(w * w * x * x)  # linear weighted LS start

    def residuals(p):
        return (y - np.minimum(p[0] * x, cap)) * w

    def jacobian(p):
        return (-np.where(p[0] * x < cap, x, 0.0) * w)[:, None]

    sol = optimize.least_squares(residuals, [k0], jac=jacobian, method="lm")
    jtj = float(sol.jac[:, 0] @ sol.jac[:, 0])
    return float(sol.x[0]), (1.0 / np.sqrt(jtj) if jtj > 0 else np.inf)


def _model_sigma(k, x, cap, n):
    """σ* from the model's own P: sqrt(P(1 − P)/n)/f, P kept within half a count of 0 and 1."""
    p = np.clip(np.minimum(k * x, cap) / cap, 0.5 / n, 1 - 0.5 / n)
    return np.sqrt(p * (1 - p) / n) * cap


def _reweighted_slope(x, y, cap, sigma0, n, iterations: int = 50, rtol: float = 1e-10):
    """Iteratively reweighted LM: start from ``sigma0`` (observed errors), then weight by the
    binomial errors of the fitted model until k settles. Returns (k, k_se, sigma)."""
    k, k_se = _lm_slope(x, y, cap, sigma0)
    sigma = sigma0
    for _ in range(iterations):
        sigma = _model_sigma(k, x, cap, n)
        k_new, k_se = _lm_slope(x, y, cap, sigma)
        if abs(k_new - k) <= rtol * abs(k):
            return k_new, k_se, sigma
        k = k_new
    return k, k_se, sigma


def fit_slope(sqrt_velocity_ratio, size_ratio, broken, repeats, confidence: float = 0.95,
              n_bootstrap: int = 0, seed: int = 0) -> SlopeFit:
    """Fit k of P* = k sqrt(v*) to per-point breakage counts.

    Parameters
    ----------
    sqrt_velocity_ratio : array
        sqrt(v*) = v_imp / sqrt(g D) = sqrt(2 h / D) of each grid point.
    size_ratio : array
        D* = D / d of each point.
    broken, repeats : int arrays
        Broken runs and runs of each point.
    confidence : float
        Level of the intervals of k.
    n_bootstrap : int
        Bootstrap resamples over runs (0: none). Each resample draws, for every point, its
        ``repeats`` runs with replacement from that point's runs; the broken count of such a
        draw is Binomial(repeats, broken/repeats), which is how it is drawn.
    seed : int
        Seed of the bootstrap generator.

    Returns
    -------
    SlopeFit

    References
    ----------
    Spec §5–6; K. Levenberg (1944), D. Marquardt (1963) via MINPACK in scipy; B. Efron and
    R. Tibshirani (1993), An Introduction to the Bootstrap (percentile interval).
    """
    x = np.asarray(sqrt_velocity_ratio, float)
    Dstar = np.asarray(size_ratio, float)
    k_b, n = (np.asarray(a, float) for a in (broken, repeats))
    if not (x.shape == Dstar.shape == k_b.shape == n.shape) or x.ndim != 1:
        raise ValueError("sqrt_velocity_ratio, size_ratio, broken, repeats: need 1-d arrays of "
                         f"one length (got shapes {x.shape}, {Dstar.shape}, {k_b.shape}, {n.shape})")
    if x.size < 1:
        raise ValueError("need at least 1 grid point to fit k (got none)")
    if np.any(~np.isfinite(x) | (x <= 0)) or np.any(~np.isfinite(Dstar) | (Dstar <= 0)):
        raise ValueError("sqrt_velocity_ratio and size_ratio must be finite and > 0")
    y, sigma0, cap = _normalised(k_b, n, Dstar)
    k, k_se, sigma = _reweighted_slope(x, y, cap, sigma0, n)
    boot = (np.nan, np.nan)
    if n_bootstrap > 0:
        rng = np.random.default_rng(seed)
        draws = np.empty(n_bootstrap)
        for i in range(n_bootstrap):
            yb, _, _ = _normalised(rng.binomial(n.astype(int), k_b / n), n, Dstar)
            draws[i] = _reweighted_slope(x, yb, cap, sigma, n, rtol=1e-6)[0]
        boot = _percentiles(draws, confidence)
    return _slope_fit(k, k_se, x, y, cap, sigma, confidence, boot, n_bootstrap)


def _percentiles(draws, confidence: float) -> tuple[float, float]:
    a = (1 - confidence) / 2
    return tuple(float(q) for q in np.quantile(draws, [a, 1 - a]))


def _slope_fit(k, k_se, x, y, cap, sigma, confidence, boot, n_bootstrap) -> SlopeFit:
    """The SlopeFit of slope ``k`` (± ``k_se`` for known ``sigma``) fitted to P* = ``y`` ± ``sigma``
    at sqrt(v*) = ``x``; ``k_se`` widened by the Birge ratio when χ²/dof > 1 (module docstring)."""
    dof = x.size - 1
    t = stats.t.ppf(0.5 + confidence / 2, dof) if dof > 0 else stats.norm.ppf(0.5 + confidence / 2)
    y_fit = np.minimum(k * x, cap)
    ss_tot = np.sum((y - y.mean()) ** 2)
    r2 = 1.0 - np.sum((y - y_fit) ** 2) / ss_tot if ss_tot > 0 else np.nan
    chi2 = float(np.sum(((y - y_fit) / sigma) ** 2))
    scale = float(np.sqrt(max(1.0, chi2 / dof))) if dof > 0 else 1.0
    k_se = k_se * scale
    return SlopeFit(k=k, k_se=k_se, ci_low=k - t * k_se, ci_high=k + t * k_se,
                    confidence=confidence, r_squared=float(r2), chi2=chi2, dof=dof,
                    n_points=int(x.size), bootstrap_low=float(boot[0]),
                    bootstrap_high=float(boot[1]), n_bootstrap=int(n_bootstrap), error_scale=scale)


def fit_slope_probe(sqrt_velocity_ratio, size_ratio, run_probabilities, confidence: float = 0.95,
                    n_bootstrap: int = 0, seed: int = 0) -> SlopeFit:
    """Fit k of P* = k sqrt(v*) to the probe estimator P̂ of each point.

    Parameters
    ----------
    sqrt_velocity_ratio, size_ratio : array
        sqrt(v*) and D* of each grid point.
    run_probabilities : sequence of arrays
        Per point, P(E_cum,end) of each of its probe runs (at least one each).
    confidence : float
        Level of the intervals of k.
    n_bootstrap : int
        Bootstrap resamples (0: none): each draws every point's runs with replacement.
    seed : int
        Seed of the bootstrap generator.

    Returns
    -------
    SlopeFit, with σ_P = :func:`~rockfrag.analysis.probability.probe_sigma` of each point's
    standard error s/sqrt(n) (weights 1/σ*², σ* = σ_P/[1 − exp(−D*)]).
    """
    x = np.asarray(sqrt_velocity_ratio, float)
    Dstar = np.asarray(size_ratio, float)
    runs = [np.asarray(p, float) for p in run_probabilities]
    if not (x.shape == Dstar.shape == (len(runs),)) or x.size < 1:
        raise ValueError("sqrt_velocity_ratio, size_ratio, run_probabilities: need one entry per "
                         f"grid point and at least one point (got {x.shape}, {Dstar.shape}, {len(runs)})")
    if any(p.size == 0 for p in runs):
        raise ValueError("every point needs at least one probe run")
    if np.any(~np.isfinite(x) | (x <= 0)) or np.any(~np.isfinite(Dstar) | (Dstar <= 0)):
        raise ValueError("sqrt_velocity_ratio and size_ratio must be finite and > 0")
    f = -np.expm1(-Dstar)
    cap = 1.0 / f

    def normalised(samples):
        mean = np.array([p.mean() for p in samples])
        se = np.array([p.std(ddof=1) / np.sqrt(p.size) if p.size > 1 else np.nan for p in samples])
        return mean / f, probe_sigma(se) / f

    y, sigma = normalised(runs)
    k, k_se = _lm_slope(x, y, cap, sigma)
    boot = (np.nan, np.nan)
    if n_bootstrap > 0:
        rng = np.random.default_rng(seed)
        draws = np.empty(n_bootstrap)
        for i in range(n_bootstrap):
            yb, sb = normalised([rng.choice(p, p.size) for p in runs])
            draws[i] = _lm_slope(x, yb, cap, sb)[0]
        boot = _percentiles(draws, confidence)
    return _slope_fit(k, k_se, x, y, cap, sigma, confidence, boot, n_bootstrap)


def fit_residuals(fit: SlopeFit, sqrt_velocity_ratio, size_ratio, broken, repeats):
    """Per-point P*, its σ*, the fitted P* and the residuals (absolute and in units of σ*).

    Returns
    -------
    dict of arrays: ``normalised_probability``, ``normalised_sigma``, ``normalised_fit``,
    ``residual``, ``residual_normalised``.
    """
    y, _, cap = _normalised(broken, repeats, size_ratio)
    sigma = _model_sigma(fit.k, np.asarray(sqrt_velocity_ratio, float), cap,
                         np.asarray(repeats, float))
    y_fit = model_normalised(fit.k, sqrt_velocity_ratio, size_ratio)
    return {"normalised_probability": y, "normalised_sigma": sigma, "normalised_fit": y_fit,
            "residual": y - y_fit, "residual_normalised": (y - y_fit) / sigma}
