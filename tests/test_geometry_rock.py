"""random_rock through the bindings: exact size, reproducibility, named parameter errors."""
import numpy as np
import pytest

from rockfrag.geometry import ROCK_DEFAULTS, random_rock


def test_size_exact_and_defaults_of_the_spec():
    assert ROCK_DEFAULTS["fractal_dimension"] == 2.3 and ROCK_DEFAULTS["max_degree"] == 15
    assert ROCK_DEFAULTS["elongation"] == 0.8 and ROCK_DEFAULTS["flatness"] == 0.8
    for size in (0.01, 0.2, 1.0):
        r = random_rock(size, 11)
        assert abs(r.size - size) <= 1e-9 * size
        assert 20 <= len(r.vertices) <= 60
        np.testing.assert_allclose(r.centroid, 0.0, atol=1e-12 * size)


def test_same_seed_same_rock_and_other_seeds_differ():
    a, b, c = random_rock(1.0, 5), random_rock(1.0, 5), random_rock(1.0, 6)
    assert a.vertices.tobytes() == b.vertices.tobytes()
    assert a.vertices.shape != c.vertices.shape or not np.array_equal(a.vertices, c.vertices)
    rough = random_rock(1.0, 5, roughness=0.3, fractal_dimension=2.8, max_vertices=30)
    assert len(rough.vertices) <= 30


@pytest.mark.parametrize("kwargs, message", [
    (dict(fractal_dimension=3.2), r"fractal_dimension = 3\.2 is not allowed: must be in \[2, 3\]"),
    (dict(elongation=1.5), r"elongation = 1\.5 is not allowed: must be in \(0, 1\]"),
    (dict(flatness=0.0), r"flatness = 0 is not allowed"),
    (dict(max_degree=-2), r"max_degree = -2 is not allowed"),
    (dict(max_degree=2.5), r"max_degree = 2\.5 is not allowed: must be an integer"),
    (dict(spectral_exponent=11.0), r"spectral_exponent = 11 is not allowed"),
    (dict(directions=10), r"directions = 10 is not allowed"),
])
def test_bad_parameters_raise_value_error_naming_them(kwargs, message):
    with pytest.raises(ValueError, match=message):
        random_rock(1.0, 0, **kwargs)


def test_bad_size_and_seed():
    with pytest.raises(ValueError, match="size = 0"):
        random_rock(0.0, 1)
    with pytest.raises(ValueError, match="seed = -1"):
        random_rock(1.0, -1)
