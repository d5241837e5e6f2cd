"""laguerre_cells through the bindings: conservation, power diagram membership, degeneracies."""
import numpy as np
import pytest

from rockfrag.geometry import ConvexPolyhedron, laguerre_cells, random_rock

CUBE = np.indices((2, 2, 2)).reshape(3, -1).T.astype(float)


def _inside(poly, x, margin):
    return bool(np.all(poly.face_normals @ x - poly.face_offsets < margin))


def test_closed_form_bisector():
    cube = ConvexPolyhedron.from_points(CUBE)
    cells = laguerre_cells(cube, [[0.25, 0.5, 0.5], [0.75, 0.5, 0.5]], [0.1, 0.0])
    assert [c.volume for c in cells] == pytest.approx([0.6, 0.4], rel=1e-14)


def test_rock_tessellation_conserves_volume_and_is_a_power_diagram():
    rock = random_rock(1.0, 3)
    rng = np.random.default_rng(1)
    pts = rng.uniform(-0.5, 0.5, size=(300, 3))
    w = rng.uniform(0, 0.003, size=300)
    cells = laguerre_cells(rock, pts, w)
    assert len(cells) == 300
    vols = [c.volume for c in cells if c is not None]
    assert abs(sum(vols) - rock.volume) <= 1e-10 * rock.volume
    for x in rng.uniform(-0.5, 0.5, size=(200, 3)):
        if not _inside(rock, x, -1e-6):
            continue
        power = ((pts - x) ** 2).sum(axis=1) - w
        owner = int(np.argmin(power))
        holders = [i for i, c in enumerate(cells) if c is not None and _inside(c, x, -1e-9)]
        assert holders in ([], [owner])
        if np.sort(power)[1] - power[owner] > 1e-6:
            assert _inside(cells[owner], x, 1e-9)


def test_degenerate_generators():
    cube = ConvexPolyhedron.from_points(CUBE)
    one = laguerre_cells(cube, [[5.0, 5.0, 5.0]], [0.0])
    assert one[0].volume == pytest.approx(1.0, rel=1e-14)
    same = laguerre_cells(cube, [[0.5, 0.5, 0.5]] * 4, [0.0] * 4)
    assert [c is not None for c in same] == [True, False, False, False]
    heavy = laguerre_cells(cube, [[0.1, 0.1, 0.1], [0.9, 0.9, 0.9]], [0.0, 1e9])
    assert heavy[0] is None and heavy[1].volume == pytest.approx(1.0, rel=1e-12)
    assert laguerre_cells(cube, np.zeros((0, 3)), []) == []
    with pytest.raises(ValueError, match="2 points but 1 weights"):
        laguerre_cells(cube, [[0, 0, 0], [1, 1, 1]], [0.0])
    with pytest.raises(ValueError, match="weight 0"):
        laguerre_cells(cube, [[0, 0, 0]], [np.inf])
