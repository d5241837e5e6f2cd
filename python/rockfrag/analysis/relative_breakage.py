"""Relative breakage B_r (Einav 2007) of a broken block (spec §5).

    B_r = B_t / B_p,   B_t = ∫ (F − F0) d(ln s),   B_p = ∫ (F_u − F0) d(ln s),

both integrals over the sizes from the cutoff c (5 % of the block size D by default) to D.
F0 is the initial grading: the single block, so F0 = 0 below D. F is the final grading (the
exact passing of the fragment list, a step at each fragment size) and F_u the ultimate
grading, a setting:

- ``"cutoff"``: everything at the cutoff, F_u = 1 on [c, D]: B_p = ln(D/c);
- ``"fractal"``: F_u = (s/D)^(3 − α) (α the fractal dimension, Einav uses about 2.5):
  B_p = [1 − (c/D)^(3 − α)] / (3 − α).

B_r = 0 for an unbroken block; B_r = 1 when all mass sits at (or below) the cutoff with the
``"cutoff"`` ultimate grading.

Reference: I. Einav (2007), Breakage mechanics — Part I: Theory, J. Mech. Phys. Solids 55,
1274–1297; after Hardin (1985).
"""
from __future__ import annotations

import numpy as np

from rockfrag.analysis.sizes import fragment_arrays

ULTIMATE_GRADINGS = ("cutoff", "fractal")


def _check(cutoff_fraction: float, ultimate: str, alpha: float) -> None:
    if not 0 < cutoff_fraction < 1:
        raise ValueError(f"cutoff_fraction = {cutoff_fraction!r}: must be between 0 and 1 (exclusive)")
    if ultimate not in ULTIMATE_GRADINGS:
        raise ValueError(f"ultimate = {ultimate!r}: must be one of {', '.join(ULTIMATE_GRADINGS)}")
    if ultimate == "fractal" and not 0 < alpha < 3:
        raise ValueError(f"alpha = {alpha!r}: the fractal dimension must be between 0 and 3")


def breakage_potential(cutoff_fraction: float = 0.05, ultimate: str = "cutoff",
                       alpha: float = 2.5) -> float:
    """B_p = ∫_c^D (F_u − F0) d(ln s) for a single-size initial grading (dimensionless).

    Parameters
    ----------
    cutoff_fraction : float
        c / D, in (0, 1).
    ultimate : {"cutoff", "fractal"}
        Ultimate grading (module docstring).
    alpha : float
        Fractal dimension of the ``"fractal"`` ultimate grading, in (0, 3).
    """
    _check(cutoff_fraction, ultimate, alpha)
    if ultimate == "cutoff":
        return float(-np.log(cutoff_fraction))
    e = 3.0 - alpha
    return float((1.0 - cutoff_fraction ** e) / e)


def total_breakage(sizes, masses, block_size: float, cutoff_fraction: float = 0.05) -> float:
    """B_t = ∫_c^D F d(ln s) (F0 = 0 below D) of a set of fragments.

    F is the exact passing of the fragment list, F(s) = Σ_{s_i <= s} w_i with w_i the mass
    fractions, so the integral is a sum: B_t = Σ_i w_i · ln(D / max(s_i, c)) over s_i < D.

    Parameters
    ----------
    sizes, masses : arrays
        Fragment sizes (m) and masses (kg) of one run.
    block_size : float
        The original block size D (m).
    cutoff_fraction : float
        c / D.
    """
    if not np.isfinite(block_size) or block_size <= 0:
        raise ValueError(f"block_size = {block_size!r} m: must be a finite number > 0")
    _check(cutoff_fraction, "cutoff", 0.0)
    s, m = fragment_arrays(sizes, masses)
    rel = np.maximum(s / block_size, cutoff_fraction)
    return float(np.sum(m / m.sum() * np.maximum(-np.log(rel), 0.0)))


def relative_breakage(sizes, masses, block_size: float, cutoff_fraction: float = 0.05,
                      ultimate: str = "cutoff", alpha: float = 2.5) -> float:
    """B_r = B_t / B_p of one run (module docstring).

    Parameters
    ----------
    sizes, masses : arrays
        Fragment sizes (m) and masses (kg); the unbroken block gives B_r = 0.
    block_size : float
        The original block size D (m).
    cutoff_fraction : float
        Cutoff c as a fraction of D (0.05: the minimum fragment size of spec §4).
    ultimate : {"cutoff", "fractal"}
        Ultimate grading.
    alpha : float
        Fractal dimension for ``ultimate="fractal"``.

    Returns
    -------
    float, >= 0 (<= 1 with the ``"cutoff"`` ultimate grading).
    """
    return (total_breakage(sizes, masses, block_size, cutoff_fraction)
            / breakage_potential(cutoff_fraction, ultimate, alpha))
