"""The breakage formulas (spec §4) through Python, against closed forms, the spec's reference
table, scipy, and a numpy re-derivation."""
import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator
from scipy.special import betainc

from rockfrag import breakage
from rockfrag.breakage import BreakageParams

ORE = BreakageParams.ore()
G = 9.81


def test_reference_table_of_the_spec():
    d = 0.1
    e = G * np.array([1.0, 2.0, 5.0, 10.0])
    p = breakage.breakage_probability(e - breakage.minimum_energy(d), d)
    np.testing.assert_allclose(p, [0.175, 0.443, 0.828, 0.976], atol=5e-4)
    # The spec's form P = 1 - exp[-S (e d/d_ref - E_min,ref)] to round-off.
    np.testing.assert_allclose(p, 1 - np.exp(-0.002 * (e * d / 0.005 - 100.0)), rtol=1e-13)


def test_minimum_energy_scales_inversely_with_size():
    sizes = np.array([0.005, 0.01, 0.1, 1.0, 2.0])
    e_min = breakage.minimum_energy(sizes)
    np.testing.assert_allclose(e_min * sizes, 100.0 * 0.005, rtol=1e-14)
    assert breakage.minimum_energy(0.005) == pytest.approx(100.0, rel=1e-14)


def test_tn_matches_scipy_betainc():
    t10 = np.linspace(0.001, 0.67, 50)
    for n, a, b in ORE.tn:
        np.testing.assert_allclose(breakage.tn(t10, n), betainc(a, b, t10), rtol=1e-12, atol=1e-14)
    np.testing.assert_array_equal(breakage.tn(t10, 10), t10)


def test_bad_inputs_are_named():
    with pytest.raises(ValueError, match="n = 3"):
        breakage.tn(0.2, 3)
    with pytest.raises(ValueError, match="t10 = 1.5"):
        breakage.tn(1.5, 4)
    with pytest.raises(ValueError, match="material"):
        breakage.minimum_energy(0.1, material="granite")
    with pytest.raises(ValueError, match="selection"):
        BreakageParams(selection=-1.0)
    with pytest.raises(ValueError, match="parent_size"):
        breakage.progeny_distribution(0.2, 0.0)


def _numpy_progeny(t10, d, params, sizes):
    """Independent re-derivation of the progeny curve: scipy betainc + scipy PCHIP in ln d,
    power law (log-log slope of the two finest nodes) below d/75."""
    rows = sorted(params.tn + [(10.0, None, None)], key=lambda r: -r[0])
    y = np.maximum.accumulate([t10 if a is None else betainc(a, b, t10) for n, a, b in rows])
    x = np.log([d / n for n, _, _ in rows] + [d])
    y = np.minimum(np.append(y, 1.0), 1.0)
    curve = PchipInterpolator(x, y)
    m = np.log(y[1] / y[0]) / (x[1] - x[0])
    ls = np.log(sizes)
    return np.where(ls < x[0], y[0] * np.exp(m * (ls - x[0])),
                    np.where(ls > x[-1], 1.0, curve(np.clip(ls, x[0], x[-1]))))


@pytest.mark.parametrize("e_cum", [50.0, 400.0, 3000.0])
def test_rust_equals_numpy_rederivation(e_cum):
    d = 0.2
    t = breakage.t10(e_cum, d)
    assert t == pytest.approx(0.67 * (1 - np.exp(-0.002 * e_cum * d / 0.005)), rel=1e-13)
    sizes = d * np.geomspace(1e-3, 1.2, 400)
    _, rust = breakage.progeny_distribution(t, d, sizes=sizes)
    np.testing.assert_allclose(rust, _numpy_progeny(t, d, ORE, sizes), rtol=1e-12, atol=1e-14)
    nodes, passing = breakage.progeny_distribution(t, d)
    assert nodes[-1] == pytest.approx(d) and passing[-1] == 1.0
    assert np.all(np.diff(passing) >= 0)
    assert passing[list(np.isclose(nodes, d / 10)).index(True)] == pytest.approx(t, rel=1e-14)
