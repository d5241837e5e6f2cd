"""The breakage formulas of the study (spec §4), computed by the Rust core.

Every function takes a ``material``: ``None`` (the ore of spec §8), a
``rockfrag.BreakageParams``, or a ``rockfrag.Material`` carrying breakage constants. Sizes are
volume-equivalent diameters (m), energies specific (J/kg). Array arguments broadcast; scalars
give floats.

- ``minimum_energy(size)``: E_min = E_min,ref · d_ref / d.
- ``breakage_probability(e_cum, size)``: P = 1 − exp(−S · E_cum · d / d_ref).
- ``t10(e_cum, size)``: A · P.
- ``tn(t10, n)``: t_n = I_{t10}(α_n, β_n) (regularised incomplete beta; t_10 = t10).
- ``progeny_distribution(t10, parent_size)``: the cumulative passing curve.

Example::

    >>> from rockfrag import breakage
    >>> round(breakage.breakage_probability(9.81 * 1.0 - breakage.minimum_energy(0.1), 0.1), 3)
    0.175
"""
from __future__ import annotations

import numpy as np

from rockfrag import _core
from rockfrag._core import BreakageParams


def _params(material) -> BreakageParams:
    """The breakage constants of ``material`` (None: the ore)."""
    if material is None:
        return BreakageParams.ore()
    if isinstance(material, BreakageParams):
        return material
    params = getattr(material, "breakage", None)
    if isinstance(params, BreakageParams):
        return params
    raise ValueError(f"material = {material!r} is not allowed: must be None, a BreakageParams "
                     "or a Material with breakage constants (e.g. Material.ore())")


def _broadcast(func, a, b, material):
    """Call the elementwise core function ``func`` on broadcast ``a``, ``b``."""
    a_arr, b_arr = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    out = func(np.ascontiguousarray(a_arr.ravel()), np.ascontiguousarray(b_arr.ravel()),
               _params(material)).reshape(a_arr.shape)
    return float(out) if out.ndim == 0 else out


def minimum_energy(size, material=None):
    """Minimum specific energy E_min(d) = E_min,ref · d_ref / d (J/kg) of particles of ``size`` (m).

    Size × minimum energy is constant (spec §4; the published d/d_ref is a typo).
    """
    size_arr = np.asarray(size, dtype=float)
    out = _core.breakage_minimum_energy(np.ascontiguousarray(size_arr.ravel()),
                                        _params(material)).reshape(size_arr.shape)
    return float(out) if out.ndim == 0 else out


def breakage_probability(e_cum, size, material=None):
    """Breakage probability P = 1 − exp(−S · E_cum · d / d_ref) after a cumulative specific
    energy ``e_cum`` (J/kg) for particles of ``size`` (m); 0 for E_cum ≤ 0."""
    return _broadcast(_core.breakage_probability, e_cum, size, material)


def t10(e_cum, size, material=None):
    """Progeny fraction passing d/10: t10 = A · [1 − exp(−S · E_cum · d / d_ref)]."""
    return _broadcast(_core.breakage_t10, e_cum, size, material)


def tn(t10, n, material=None):
    """Progeny fraction passing d/n: t_n = I_{t10}(α_n, β_n), the regularised incomplete beta
    function with the material's (α_n, β_n); ``n`` must be 10 or in the material's table.

    Raises ValueError naming ``n`` or ``t10`` when out of range.
    """
    return _broadcast(_core.breakage_tn, t10, n, material)


def progeny_distribution(t10, parent_size, material=None, sizes=None):
    """Cumulative mass fraction of the progeny passing a size, for a parent of ``parent_size``
    (m) broken with ``t10``.

    The curve passes through (d_i, 1) and (d_i/n, t_n), monotone cubic (PCHIP) in log size,
    power law below d_i/75, 1 above d_i. Returns ``(sizes, passing)``: the nodes (ascending)
    if ``sizes`` is None, else the curve at the given sizes.
    """
    if sizes is not None:
        sizes = np.ascontiguousarray(np.asarray(sizes, dtype=float).ravel())
    return _core.breakage_progeny(float(t10), float(parent_size), _params(material), sizes)


__all__ = ["BreakageParams", "minimum_energy", "breakage_probability", "t10", "tn",
           "progeny_distribution"]
