"""Relative breakage B_r (Einav 2007) against closed-form gradings."""
import math

import numpy as np
import pytest

from rockfrag.analysis.relative_breakage import (breakage_potential, relative_breakage,
                                                 total_breakage)


def test_unbroken_block_is_zero():
    assert relative_breakage([1.0], [2930.0], 1.0) == 0.0
    assert relative_breakage([2.0 * (1 + 1e-12)], [1.0], 2.0, ultimate="fractal") == 0.0


def test_all_mass_at_the_cutoff_is_one():
    assert relative_breakage(np.full(20, 0.05), np.ones(20), 1.0) == pytest.approx(1.0, rel=1e-14)
    assert relative_breakage([0.01, 0.02], [1, 1], 1.0) == pytest.approx(1.0)  # finer still counts as cutoff


def test_tends_to_one_as_mass_moves_to_the_cutoff():
    values = [relative_breakage([0.05 * (1 + e)], [1.0], 1.0) for e in (1.0, 0.1, 0.01, 0.0)]
    assert np.all(np.diff(values) > 0) and values[-1] == pytest.approx(1.0)
    # one fragment at s: B_r = ln(D/s)/ln(D/c)
    assert values[0] == pytest.approx(math.log(10) / math.log(20))


def test_half_at_the_cutoff_half_intact():
    assert relative_breakage([0.05, 1.0], [1.0, 1.0], 1.0) == pytest.approx(0.5)


def test_fractal_ultimate_grading_gives_one():
    # fragments following F = (s/D)^(3-alpha) down to the cutoff (finer mass lumped at c)
    alpha, D, c = 2.5, 2.0, 0.05
    edges = np.geomspace(c * D, D, 20001)
    masses = np.diff((edges / D) ** (3 - alpha))
    sizes = edges[1:]
    masses = np.r_[c ** (3 - alpha), masses]
    sizes = np.r_[c * D, sizes]
    assert relative_breakage(sizes, masses, D, ultimate="fractal", alpha=alpha) == pytest.approx(1.0, rel=1e-3)
    assert breakage_potential(0.05, "fractal", 2.5) == pytest.approx((1 - 0.05 ** 0.5) / 0.5)
    assert breakage_potential(0.05) == pytest.approx(math.log(20))


def test_scale_free():
    s, m = np.array([0.1, 0.3, 0.6]), np.array([1.0, 2.0, 3.0])
    assert total_breakage(s, m, 1.0) == pytest.approx(total_breakage(10 * s, m, 10.0))


@pytest.mark.parametrize("kwargs, match", [
    ({"cutoff_fraction": 1.5}, "cutoff_fraction = 1.5"),
    ({"ultimate": "sieve"}, "ultimate = 'sieve'"),
    ({"ultimate": "fractal", "alpha": 3.5}, "alpha = 3.5"),
])
def test_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        relative_breakage([0.5], [1.0], 1.0, **kwargs)
