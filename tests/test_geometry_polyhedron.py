"""ConvexPolyhedron through the bindings: closed-form mass properties, clipping, motion."""
import math
import pickle

import numpy as np
import pytest

from rockfrag.geometry import ConvexPolyhedron

CUBE = np.indices((2, 2, 2)).reshape(3, -1).T.astype(float)


def test_unit_cube_properties():
    c = ConvexPolyhedron.from_points(CUBE)
    assert c.vertices.shape == (8, 3)
    assert len(c.faces) == 6 and all(len(f) == 4 for f in c.faces)
    assert c.edges.shape == (12, 2)
    assert c.volume == pytest.approx(1.0, rel=1e-14)
    np.testing.assert_allclose(c.centroid, [0.5, 0.5, 0.5], atol=1e-14)
    np.testing.assert_allclose(c.inertia, np.eye(3) / 6.0, atol=1e-14)
    assert c.size == pytest.approx((6 / math.pi) ** (1 / 3), rel=1e-14)
    assert c.bounding_radius == pytest.approx(math.sqrt(0.75), rel=1e-14)
    assert c.sphericity == pytest.approx(math.pi ** (1 / 3) * 6 ** (2 / 3) / 6, rel=1e-14)
    assert c.surface_area == pytest.approx(6.0, rel=1e-14)
    # Faces are counter-clockwise seen from outside: the loop's area vector is the normal.
    v = c.vertices
    for face, n in zip(c.faces, c.face_normals):
        p = v[face]
        area = 0.5 * np.cross(p - p[0], np.roll(p, -1, axis=0) - p[0]).sum(axis=0)
        np.testing.assert_allclose(area, n, atol=1e-14)


def test_octahedron_and_principal_axes_of_a_rotated_box():
    octa = ConvexPolyhedron.from_points(np.vstack([np.eye(3), -np.eye(3)]))
    assert octa.volume == pytest.approx(4 / 3, rel=1e-14)
    np.testing.assert_allclose(octa.inertia, np.eye(3) * 4 / 15, atol=1e-14)
    box = ConvexPolyhedron.from_points(CUBE * [3.0, 2.0, 0.5])
    w, x, y, z = math.cos(0.4), math.sin(0.4) * 0.6, 0.0, math.sin(0.4) * 0.8
    moved = box.transformed([w, x, y, z], [1.0, 2.0, 3.0])
    moments, axes = moved.principal_inertia
    V = 3.0
    expected = sorted([V * (4 + 0.25) / 12, V * (9 + 0.25) / 12, V * (9 + 4) / 12])
    np.testing.assert_allclose(moments, expected, rtol=1e-12)
    assert np.linalg.det(axes) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(axes @ np.diag(moments) @ axes.T, moved.inertia, atol=1e-12)
    np.testing.assert_allclose(moved.principal_dimensions, [3.0, 2.0, 0.5], atol=1e-12)
    assert moved.sieve_size == pytest.approx(2.0, abs=1e-12)
    assert moved.volume == pytest.approx(box.volume, rel=1e-13)


def test_transformed_matches_rotation_matrix():
    rng = np.random.default_rng(4)
    p = ConvexPolyhedron.from_points(rng.normal(size=(30, 3)))
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    t = np.array([0.3, -1.0, 2.0])
    m = p.transformed(q * 3.0, t)  # normalised inside
    np.testing.assert_allclose(m.vertices, p.vertices @ R.T + t, atol=1e-13)
    np.testing.assert_allclose(m.inertia, R @ p.inertia @ R.T, atol=1e-13)
    s = p.scaled(2.0)
    assert s.volume == pytest.approx(8 * p.volume, rel=1e-13)


def test_clip_cube_and_halves_add_up():
    c = ConvexPolyhedron.from_points(CUBE)
    slab = c.clip([1.0, 0.0, 0.0], 0.25)
    assert slab.volume == pytest.approx(0.25, rel=1e-14)
    assert c.clip([1.0, 1.0, 1.0], 0.0) is None
    assert c.clip([1.0, 0.0, 0.0], 2.0).volume == pytest.approx(1.0)
    rng = np.random.default_rng(0)
    for _ in range(50):
        p = ConvexPolyhedron.from_points(rng.normal(size=(25, 3)))
        n, d = rng.normal(size=3), rng.normal() * 0.5
        parts = [x for x in (p.clip(n, d), p.clip(-n, -d)) if x is not None]
        assert sum(x.volume for x in parts) == pytest.approx(p.volume, rel=1e-13)


def test_sphere_hull_approaches_the_sphere():
    n = 2000
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = math.pi * (3 - math.sqrt(5)) * k
    r = np.sqrt(1 - z * z)
    s = ConvexPolyhedron.from_points(np.c_[r * np.cos(phi), r * np.sin(phi), z])
    assert s.volume == pytest.approx(4 / 3 * math.pi, rel=3e-3)
    assert s.volume < 4 / 3 * math.pi
    assert s.sphericity > 0.99


def test_pickle_round_trip():
    c = ConvexPolyhedron.from_points(CUBE * 2.0)
    d = pickle.loads(pickle.dumps(c))
    assert d.volume == pytest.approx(8.0) and len(d.faces) == 6
    assert "8 vertices" in repr(d)


@pytest.mark.parametrize("points, message", [
    (CUBE[:3], "at least 4"),
    (np.c_[CUBE[:, :2], np.zeros(8)], "plane"),
    (np.zeros((4, 2)), "(n, 3)"),
    (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, np.nan]]), "not finite"),
])
def test_bad_points_raise_value_error(points, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        ConvexPolyhedron.from_points(np.asarray(points, dtype=float))


def test_bad_arguments_name_themselves():
    c = ConvexPolyhedron.from_points(CUBE)
    with pytest.raises(ValueError, match="normal"):
        c.clip([1.0, 0.0], 0.0)
    with pytest.raises(ValueError, match="quaternion"):
        c.transformed([0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="factor"):
        c.scaled(-1.0)
