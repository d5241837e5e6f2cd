"""bed.tile: a bed made of a deposited cell's mirror images keeps the cell's rocks, meets at its
seams without deeper overlaps than the cell's own contacts, is at rest by the default criteria,
and is cached; bad tile counts are named."""
import numpy as np
import pytest

import rockfrag
from rockfrag.bed import DEPOSIT_DEFAULTS
from rockfrag.config import ConfigError, load_scenario
from rockfrag.geometry import ConvexPolyhedron

SOFT_ORE = rockfrag.Material.ore().replace(stiffness_scale=0.01)
#: 2 x 2 cells of 24 rocks in 1 m x 1 m (the cell of tests/test_simulation_bed.py).
TILED = dict(count=96, particle_size=0.2, length=2.0, width=2.0, material=SOFT_ORE, seed=3)


@pytest.fixture(scope="module")
def beds(tmp_path_factory):
    cache = tmp_path_factory.mktemp("beds")
    tiled = rockfrag.deposit_bed(**TILED, cache_dir=cache, tile=(2, 2))
    cell = rockfrag.deposit_bed(24, 0.2, 1.0, 1.0, SOFT_ORE, 3, cache_dir=cache)
    return tiled, cell, cache


def _invariants(vertices):
    """Volume-free shape invariants under rotations and reflections: sorted vertex distances from
    the centroid (the body frame's origin) and the sorted principal moments of the vertex cloud."""
    radii = np.sort(np.linalg.norm(vertices, axis=1))
    moments = np.sort(np.linalg.eigvalsh(vertices.T @ vertices))
    return radii, moments


def test_the_tiled_bed_holds_the_cells_rocks_mirrored(beds):
    tiled, cell, cache = beds
    assert cell.count == 24 and tiled.count == 4 * 24
    assert (tiled.length, tiled.width) == (2.0, 2.0) and tiled.inputs["tile"] == [2, 2]
    # The cell is cached on its own, as any bed of its inputs; the tiled bed beside it.
    assert len(list(cache.glob("bed-*.npz"))) == 2
    for t in range(4):
        for k in range(24):
            mine, theirs = tiled.vertices[t * 24 + k], cell.vertices[k]
            assert mine.shape == theirs.shape
            for a, b in zip(_invariants(mine), _invariants(theirs)):
                np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-13)
            volume = ConvexPolyhedron.from_points(mine).volume
            assert volume == pytest.approx(ConvexPolyhedron.from_points(theirs).volume, rel=1e-12)
    # Tile (1, 1) is the cell moved by (+0.5, +0.5) m; tile (0, 0) its image through both walls.
    # The relax moves the rocks by no more than the seams' settling: a rock that rested on a
    # wall of the cell by friction slides down its mirror image. Two rocks per tile do, by 1.6 and
    # 2.1 cm (this cell, deposited since 2026-12-18; 2–4 mm with the cell before); the others
    # stay within 2e-5 m. A rock mapped to the wrong place would be off by 0.2 m or more.
    moved = tiled.positions[3 * 24:] - (cell.positions + [0.5, 0.5, 0.0])
    mirrored = tiled.positions[:24] - cell.positions * [-1, -1, 1] - [-0.5, -0.5, 0.0]
    for shift in (moved, mirrored):
        distance = np.linalg.norm(shift, axis=1)
        assert distance.max() < 0.15 * 0.2 and np.sum(distance > 1e-3 * 0.2) <= 2, np.sort(distance)


def _contacts(bed):
    sim = rockfrag.Simulation()
    ids = sim.add_bed(bed)
    sim.step(1)
    c = sim.contacts()
    bodies = c["walls"] < 0
    return {int(i): k for k, i in enumerate(ids)}, c["pairs"][bodies], c["overlaps"][bodies]


def test_the_seams_overlap_no_deeper_than_the_cells_own_contacts(beds):
    tiled, cell, _ = beds
    _, _, cell_overlaps = _contacts(cell)
    index, pairs, overlaps = _contacts(tiled)
    tile_of = np.array([index[int(a)] // 24 for a in pairs[:, 0]]), np.array([index[int(b)] // 24 for b in pairs[:, 1]])
    seam = tile_of[0] != tile_of[1]
    assert seam.sum() >= 4, "rocks touch their images across the seams"
    print(f"seam contacts {seam.sum()}, deepest {overlaps[seam].max():.3e} m; cell's deepest {cell_overlaps.max():.3e} m")
    assert overlaps[seam].max() <= cell_overlaps.max()


def test_the_tiled_bed_is_at_rest_by_the_default_criteria(beds):
    tiled = beds[0]
    parts = [s["part"] for s in tiled.stages]
    assert parts == sorted(parts) and set(parts) == {"cell", "tiled"}      # the cell's stages, then the tiling's
    stages = [s for s in tiled.stages if s["part"] == "tiled"]
    assert stages[0]["stage"] == "relax" and stages[-1]["stage"] == "hold"
    relaxed = [s for s in stages if s["stage"] == "relax"][-1]
    assert relaxed["kinetic_ratio"] <= DEPOSIT_DEFAULTS["kinetic_tolerance"]
    assert relaxed["drift_speed"] <= DEPOSIT_DEFAULTS["max_speed"]
    assert stages[-1]["displacement"] <= DEPOSIT_DEFAULTS["hold_displacement"] * 0.2
    # Loaded again, it stays where it was, up to the hold's creep.
    sim = rockfrag.Simulation()
    sim.add_bed(tiled)
    sim.run(0.05)
    assert np.abs(sim.positions - tiled.positions).max() < DEPOSIT_DEFAULTS["hold_displacement"] * 0.2


def test_the_cache_returns_the_tiled_bed(beds):
    tiled, _, cache = beds
    calls = []
    again = rockfrag.deposit_bed(**TILED, cache_dir=cache, tile=(2, 2), progress=calls.append)
    assert calls == [] and np.array_equal(again.positions, tiled.positions)


@pytest.mark.parametrize("tile", [(0, 2), (2,), (2.0, 2), "2x2"])
def test_bad_tile_counts_are_named(tile):
    with pytest.raises(ValueError, match=r"bed\.tile = .*two whole numbers >= 1"):
        rockfrag.deposit_bed(**TILED, tile=tile)


def test_the_scenario_key_is_checked(tmp_path):
    def scenario(tile: str):
        path = tmp_path / "s.toml"
        path.write_text(f"[bed]\nlength = 2.0\nlayer_height = 0.4\ntile = {tile}\n[block]\nsize = 0.4\n")
        return load_scenario(path)
    assert scenario("[2, 2]")["bed.tile"] == [2, 2]
    with pytest.raises(ConfigError, match=r"bed\.tile = \[2, 0\]: must be a list of 2 integers, each in \[1, 1000\]"):
        scenario("[2, 0]")
    with pytest.raises(ConfigError, match=r"bed\.tile = \[20, 2\]: the cell's bed\.length/20 = 0\.1 m must be >= "
                                          r"2·bed\.particle_size = 0\.4 m"):
        scenario("[20, 2]")


def test_tile_cell_gives_the_tile_counts_and_one_cell_for_every_bed_size(tmp_path):
    """bed.tile_cell: the counts follow the bed's size; the cell of a bed of several cells has the
    rock count (and so, with the seed, the rocks) of the bed of one cell."""
    def scenario(text: str):
        path = tmp_path / "s.toml"
        path.write_text(f"[bed]\nlayer_height = 0.4\n{text}\n[block]\nsize = 0.4\n")
        return load_scenario(path)
    one = scenario("length = 2.4\ntile_cell = 2.4")
    assert one["bed.tile"] is None
    for n in (3, 5):
        several = scenario(f"length = {2.4 * n}\ntile_cell = 2.4")
        assert several["bed.tile"] == [n, n]
        assert -(-several["bed.count"] // (n * n)) == one["bed.count"]
    # odd counts, the nearest to L / c (ties down): the cell itself under the block
    assert scenario("length = 6.0\nwidth = 2.0\ntile_cell = 2.4")["bed.tile"] == [3, 1]
    assert scenario("length = 4.8\ntile_cell = 2.4")["bed.tile"] is None
    assert scenario("length = 9.6\ntile_cell = 2.4")["bed.tile"] == [3, 3]
    with pytest.raises(ConfigError, match=r"bed\.tile_cell = 1\.0: not allowed together with bed\.tile = \[2, 2\]"):
        scenario("length = 2.0\ntile = [2, 2]\ntile_cell = 1.0")


def test_bed_span_derives_the_box_and_rounds_it_to_odd_cells(tmp_path):
    """bed.span = [a, b]: the derived side is max(a·d, b·D); with bed.tile_cell it is rounded up to
    an odd number of cells, so every block size of a sweep falls on the same cell."""
    def side(size: float, text: str) -> tuple[float, list | None]:
        path = tmp_path / "s.toml"
        path.write_text(f"[bed]\nlayer_height = 1.0\n{text}\n[block]\nsize = {size}\n")
        s = load_scenario(path)
        assert s["bed.width"] == s["bed.length"]
        return s["bed.length"], s["bed.tile"]
    assert side(1.0, "") == (pytest.approx(3.0), None)                 # default [10, 3]
    assert side(0.1, "") == (pytest.approx(2.0), None)
    assert side(1.0, "span = [12, 2.4]") == (pytest.approx(2.4), None)
    assert side(0.4, "span = [12, 2.4]") == (pytest.approx(2.4), None)  # 12 d: 2.4 m
    cell = "span = [12, 2.4]\ntile_cell = 2.4"
    assert side(0.1, cell) == (pytest.approx(2.4), None)
    assert side(1.0, cell) == (pytest.approx(2.4), None)               # exactly one cell: no rounding up
    assert side(2.0, cell) == (pytest.approx(7.2), [3, 3])             # 4.8 m: up to 3 cells, not 1
    assert side(1.2, "tile_cell = 2.4") == (pytest.approx(7.2), [3, 3])  # 3.6 m: up to 3 cells
    with pytest.raises(ConfigError, match=r"bed\.span = \[12, 0\]: must be a list of 2 numbers, each > 0"):
        side(1.0, "span = [12, 0]")


def test_a_bed_loaded_asleep_sleeps_until_something_touches_it(beds):
    tiled = beds[0]
    awake = rockfrag.Simulation()
    awake.add_bed(tiled)
    awake.run(0.05)
    # Loaded awake, the rocks ring on their fresh contacts (no tangential springs yet) and most
    # stay awake; loaded asleep they sleep on, unmoved, until a block lands.
    assert np.count_nonzero(~awake.asleep) > tiled.count // 2
    sim = rockfrag.Simulation()
    sim.add_bed(tiled, asleep=True)
    sim.run(0.05)
    assert sim.asleep.all() and np.array_equal(sim.positions, tiled.positions)
    block = rockfrag.geometry.random_rock(0.3, seed=5).vertices
    sim.add_body(block, SOFT_ORE, (0.0, 0.0, tiled.height + 0.2), velocity=(0.0, 0.0, -5.0))
    sim.run(0.05)
    woken = np.count_nonzero(~sim.asleep[:-1])
    assert 0 < woken < tiled.count
