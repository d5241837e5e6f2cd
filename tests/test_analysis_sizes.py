"""Passing curves, characteristic sizes and Cu against known distributions."""
import numpy as np
import pytest

from rockfrag.analysis.sizes import (characteristic_size, grading_statistics, mean_passing,
                                     passing_at, passing_curve, relative_size_grid)


def test_log_uniform_curve_exact():
    # F = ln(s/a)/ln(b/a) is linear in log s: d_x = a (b/a)^x exactly, Cu = (b/a)^0.5
    a, b = 0.01, 1.0
    s = np.geomspace(a, b, 7)
    F = np.log(s / a) / np.log(b / a)
    st = grading_statistics(s, F)
    assert st["d10"] == pytest.approx(a * (b / a) ** 0.1, rel=1e-12)
    assert st["d50"] == pytest.approx(0.1, rel=1e-12)
    assert st["cu"] == pytest.approx((b / a) ** 0.5, rel=1e-12)


def test_gaudin_schuhmann_fragments():
    # many fragments with F(s) = (s/s_max)^m, m = 0.8: d_x = s_max x^(1/m), Cu = 6^(1/m) = 9.39
    m, smax = 0.8, 0.5
    edges = np.geomspace(1e-4, smax, 4001)
    sizes = edges[1:]
    masses = np.diff((edges / smax) ** m)
    masses[0] += (edges[0] / smax) ** m
    st = grading_statistics(*passing_curve(sizes, masses))
    assert st["d10"] == pytest.approx(smax * 0.1 ** (1 / m), rel=1e-3)
    assert st["d60"] == pytest.approx(smax * 0.6 ** (1 / m), rel=1e-3)
    assert st["cu"] == pytest.approx(6 ** (1 / m), rel=2e-3)


def test_single_block_and_two_pieces():
    assert grading_statistics(*passing_curve([1.0], [7.0]))["cu"] == 1.0
    s, F = passing_curve([1.0, 2.0, 2.0, 4.0], [1, 1, 1, 1])
    np.testing.assert_allclose(s, [1, 2, 4])
    np.testing.assert_allclose(F, [0.25, 0.75, 1.0])
    # d50 between 1 (F = .25) and 2 (F = .75), half way in log size: sqrt(2)
    assert characteristic_size(s, F, 0.5) == pytest.approx(np.sqrt(2))
    assert characteristic_size(s, F, 0.1) == 1.0  # below the first step: the smallest fragment
    np.testing.assert_allclose(passing_at([0.5, 1.0, np.sqrt(2), 8.0], s, F), [0, 0.25, 0.5, 1.0])


def test_mean_passing_is_the_run_average():
    grid = relative_size_grid(0.01, 50)
    runs = [([0.5], [1.0]), ([0.1, 1.0], [1.0, 1.0])]
    F = mean_passing(grid, runs, [1.0, 1.0])
    expected = (passing_at(grid, *passing_curve([0.5], [1.0]))
                + passing_at(grid, *passing_curve([0.1, 1.0], [1, 1]))) / 2
    np.testing.assert_allclose(F, expected)
    assert F[-1] == 1.0


def test_bad_fragments():
    with pytest.raises(ValueError, match="sizes: must be finite and > 0"):
        passing_curve([0.1, -1.0], [1, 1])
    with pytest.raises(ValueError, match="masses"):
        passing_curve([0.1], [0.0])
    with pytest.raises(ValueError, match="fraction"):
        characteristic_size([1.0], [1.0], 0.0)


def test_booked_fines_count_below_the_smallest_simulated_size(tmp_path):
    # fines = "book": 2 kg finer than d_min = 0.05 D is not in fragments.parquet; the grading
    # must still pass 2/10 of the mass below d_min and (2 + 3)/10 at 0.3 m.
    import json

    import pandas as pd

    from rockfrag.analysis.pipeline import _with_fines

    (tmp_path / "result.json").write_text(json.dumps({"inputs": {"breakage": {"min_fragment_fraction": 0.05}}}))
    run = pd.Series({"run_dir": tmp_path, "block_size": 1.0, "fines_mass": 2.0})
    fragments = pd.DataFrame({"size": [0.3, 0.6], "mass": [3.0, 5.0]})
    both = _with_fines(fragments, run)
    assert both["mass"].sum() == 10.0 and both["size"].min() < 0.05
    sizes, passing = passing_curve(both["size"], both["mass"])
    assert sizes[0] < 0.05 and list(passing) == pytest.approx([0.2, 0.5, 1.0])
    assert _with_fines(fragments, run.drop("fines_mass")) is fragments
