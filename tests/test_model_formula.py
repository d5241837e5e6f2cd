"""The engineering model (spec §6) against hand-computed values, its inverses and its errors."""
import math
import warnings

import numpy as np
import pytest

from rockfrag import model

# Study grid (spec §1): D in {0.1, 0.2, 0.4, 1, 2} m, d = 0.2 m, h in {1, 2, 5, 10, 20, 25} m.
GRID_D = np.array([0.1, 0.2, 0.4, 1.0, 2.0])
GRID_H = np.array([1.0, 2.0, 5.0, 10.0, 20.0, 25.0])
BED = 0.2

# Worked by hand: P = 0.1 sqrt(2h/D) (1 - e^(-D/d)).
#  h=10, D=1:   sqrt(20) = 4.4721360, 1 - e^-5   = 0.9932621  -> 0.4442003
#  h=1,  D=0.1: sqrt(20) = 4.4721360, 1 - e^-0.5 = 0.3934693  -> 0.1759648
#  h=5,  D=0.4: sqrt(25) = 5,         1 - e^-2   = 0.8646647  -> 0.4323324
#  h=2,  D=0.2: sqrt(20) = 4.4721360, 1 - e^-1   = 0.6321206  -> 0.2826929
#  h=25, D=2:   sqrt(25) = 5,         1 - e^-10  = 0.9999546  -> 0.4999773
HAND = [(10, 1.0, 0.4442003), (1, 0.1, 0.1759648), (5, 0.4, 0.4323324),
        (2, 0.2, 0.2826929), (25, 2.0, 0.4999773)]


@pytest.mark.parametrize("h, D, expected", HAND)
def test_hand_computed_values(h, D, expected):
    assert model.breakage_probability(h, D, BED) == pytest.approx(expected, abs=5e-8)


def test_whole_study_grid_vectorised():
    H, D = np.meshgrid(GRID_H, GRID_D)
    P = model.breakage_probability(H, D, BED)
    assert P.shape == (5, 6)
    for i, j in np.ndindex(P.shape):
        h, dd = H[i, j], D[i, j]
        assert P[i, j] == pytest.approx(0.1 * math.sqrt(2 * h / dd) * (1 - math.exp(-dd / BED)),
                                        rel=1e-14)
    # no clipping on the study grid with k = 0.1 (largest value: D = 0.2, h = 25 -> 0.99936)
    assert P.max() == pytest.approx(0.1 * math.sqrt(250) * (1 - math.exp(-1)), rel=1e-12)
    assert P.max() < 1


def test_k_scales_linearly():
    assert model.breakage_probability(10, 1, 0.2, k=0.05) == pytest.approx(0.4442003 / 2, abs=1e-7)


def test_clipping_warns_and_clips():
    with pytest.warns(model.ProbabilityClippedWarning, match="exceeds 1 for 1 of 2"):
        P = model.breakage_probability([25.0, 1.0], 0.1, 0.02)
    assert P[0] == 1.0
    assert P[1] == pytest.approx(0.1 * math.sqrt(20) * (1 - math.exp(-5)))
    assert model.raw_probability(25.0, 0.1, 0.02) == pytest.approx(0.1 * math.sqrt(500) * (1 - math.exp(-5)))


def test_no_warning_without_clipping():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model.breakage_probability(GRID_H, 1.0, BED)


def test_height_round_trip_over_grid():
    H, D = np.meshgrid(GRID_H, GRID_D)
    P = model.breakage_probability(H, D, BED)
    np.testing.assert_allclose(model.height_for_probability(P, D, BED), H, rtol=1e-12)


def test_height_closed_form_and_ends():
    # h = D/2 (P / (k (1 - e^-D/d)))^2: P = 0.5, D = 1, d = 0.2 -> 0.5 (0.5/0.09932621)^2 = 12.670
    assert model.height_for_probability(0.5, 1.0, 0.2) == pytest.approx(
        0.5 * (0.5 / (0.1 * (1 - math.exp(-5)))) ** 2, rel=1e-14)
    assert model.height_for_probability(0.0, 1.0, 0.2) == 0.0
    h1 = model.height_for_probability(1.0, 1.0, 0.2)
    assert model.raw_probability(h1, 1.0, 0.2) == pytest.approx(1.0, rel=1e-12)


def test_height_range():
    lo, hi = model.height_range_for_probability(0.3, 0.6, 1.0, 0.2)
    assert lo < hi
    assert model.breakage_probability(lo, 1.0, 0.2) == pytest.approx(0.3)
    assert model.breakage_probability(hi, 1.0, 0.2) == pytest.approx(0.6)
    with pytest.raises(ValueError, match="probability_low = 0.6 > probability_high = 0.3"):
        model.height_range_for_probability(0.6, 0.3, 1.0, 0.2)


def test_bed_size_round_trip():
    beds = np.array([0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 3.0])
    for h in GRID_H:
        for D in GRID_D:
            # D/d <= 20 (P still depends on d in double precision), unclipped
            d = beds[(D / beds <= 20) & (model.raw_probability(h, D, beds) < 1)]
            P = model.breakage_probability(h, D, d)
            # conditioning: relative error of d ~ eps e^(D/d) d/D
            np.testing.assert_allclose(model.bed_size_for_probability(P, h, D), d, rtol=1e-7)


def test_bed_size_closed_form():
    # P = 0.3, h = 10, D = 1: x = 0.3 / (0.1 sqrt 20) = 0.670820, d = -1 / ln(1 - x) = 0.90000
    assert model.bed_size_for_probability(0.3, 10, 1) == pytest.approx(
        -1 / math.log(1 - 0.3 / (0.1 * math.sqrt(20))), rel=1e-14)
    assert model.bed_size_for_probability(0.3, 10, 1) == pytest.approx(0.9000, abs=5e-4)


def test_bed_size_unreachable_says_the_range():
    # k sqrt(2h/D) = 0.1 sqrt(20) = 0.4472 < 0.6: no bed gives 0.6
    with pytest.raises(model.UnreachableTargetError, match=r"0 < P < k·sqrt\(2h/D\) = 0.4472"):
        model.bed_size_for_probability(0.6, 10, 1)
    with pytest.raises(model.UnreachableTargetError, match="reachable range"):
        model.bed_size_for_probability(0.0, 10, 1)
    with pytest.raises(model.UnreachableTargetError, match=r"element \[1\]"):
        model.bed_size_for_probability([0.2, 0.9], 10, 1)
    assert model.reachable_probability_range(10, 1) == (0.0, pytest.approx(0.1 * math.sqrt(20)))


def test_bed_size_for_certain_breakage_when_clipped():
    # k sqrt(2h/D) = 0.1 sqrt(500) = 2.236 > 1: P = 1 reachable; d is the largest bed giving 1
    d = model.bed_size_for_probability(1.0, 25, 0.1)
    assert model.raw_probability(25, 0.1, d) == pytest.approx(1.0, rel=1e-12)
    assert model.reachable_probability_range(25, 0.1) == (0.0, 1.0)


@pytest.mark.parametrize("call, match", [
    (lambda: model.breakage_probability(-1, 1, 0.2), r"height = -1 m: must be a finite number >= 0"),
    (lambda: model.breakage_probability(1, 0, 0.2), r"block_size = 0 m: must be a finite number > 0"),
    (lambda: model.breakage_probability(1, 1, np.nan), r"bed_size = nan m"),
    (lambda: model.breakage_probability(1, 1, 0.2, k=-0.1), r"k = -0.1: must be a finite number > 0"),
    (lambda: model.breakage_probability([1, 2, -3], 1, 0.2), r"height = -3 m \(element \[2\]\)"),
    (lambda: model.height_for_probability(1.5, 1, 0.2), r"probability = 1.5: must be between 0 and 1"),
    (lambda: model.bed_size_for_probability(-0.1, 1, 1), r"probability = -0.1"),
    (lambda: model.breakage_probability("ten", 1, 0.2), r"height = 'ten': must be a number"),
])
def test_bad_inputs_name_parameter_and_value(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_scalar_in_float_out():
    assert isinstance(model.breakage_probability(10, 1, 0.2), float)
    assert isinstance(model.height_for_probability(0.5, 1, 0.2), float)
    assert isinstance(model.bed_size_for_probability(0.3, 10, 1), float)


def test_k_file_round_trip(tmp_path):
    path = model.write_k_file(tmp_path / "k.json", 0.0873, ci95=[0.08, 0.095])
    assert model.read_k_file(path) == 0.0873
    (tmp_path / "bad.json").write_text('{"k": 1}')
    with pytest.raises(ValueError, match="expected a JSON object"):
        model.read_k_file(tmp_path / "bad.json")
    (tmp_path / "neg.json").write_text('{"kind": "rockfrag.k", "k": -2}')
    with pytest.raises(ValueError, match="k = -2: must be a finite number > 0"):
        model.read_k_file(tmp_path / "neg.json")
