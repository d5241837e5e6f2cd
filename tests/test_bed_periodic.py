"""bed.periodic: a periodic cell (no side walls) tiled by translation carries its contacts and
their springs, so that the tiled bed starts in the cell's balance: each rock has the contact
force of its original in the cell, and held undamped the tiled bed is as still as the cell; the
scenario key reaches the deposition and the impact."""
import numpy as np
import pytest

import rockfrag
from rockfrag.bed import rest_bed
from rockfrag.config import Scenario

SOFT_ORE = rockfrag.Material.ore().replace(stiffness_scale=0.01)
CELL = dict(particle_size=0.2, material=SOFT_ORE, seed=3)
TILES = (2, 3)


@pytest.fixture(scope="module")
def beds(tmp_path_factory):
    cache = tmp_path_factory.mktemp("beds")
    cell = rest_bed(rockfrag.deposit_bed(24, length=1.0, width=1.0, **CELL, cache_dir=cache, periodic=True), cache)
    tiled = rockfrag.deposit_bed(24 * 6, length=2.0, width=3.0, **CELL, cache_dir=cache, periodic=True, tile=TILES)
    return cell, tiled, cache


def _loaded(bed):
    sim = rockfrag.Simulation()
    ids = sim.add_bed(bed)
    sim.sleep = False
    return sim, ids


def _resultants(sim, ids):
    """Per rock (in bed order): the sum of its contact forces after one step, N."""
    sim.step(1)
    c = sim.contacts()
    index = {int(i): k for k, i in enumerate(ids)}
    total = np.zeros((len(ids), 3))
    for (a, b), f in zip(c["pairs"], c["forces"]):
        total[index[int(a)]] += f
        if b >= 0:
            total[index[int(b)]] -= f
    return total


def test_the_tiled_bed_is_the_cell_translated_with_its_contacts(beds):
    cell, tiled, cache = beds
    assert cell.periodic and tiled.periodic and tiled.inputs["tile"] == list(TILES)
    assert (tiled.count, tiled.length, tiled.width) == (6 * 24, 2.0, 3.0)
    n = cell.count
    for i in range(2):
        for j in range(3):
            t = i * 3 + j
            offset = [(i - 0.5) * 1.0, (j - 1.0) * 1.0, 0.0]
            np.testing.assert_array_equal(tiled.positions[t * n:(t + 1) * n], cell.positions + offset)
            np.testing.assert_array_equal(tiled.orientations[t * n:(t + 1) * n], cell.orientations)
    assert len(tiled.contacts["pairs"]) == 6 * len(cell.contacts["pairs"])
    # The cell touches itself across its boundaries; in the tiled bed those are contacts between tiles.
    p = tiled.positions
    pairs = tiled.contacts["pairs"]
    rocks = pairs[pairs[:, 1] >= 0]
    between = (rocks[:, 0] // n) != (rocks[:, 1] // n)
    assert between.sum() >= 6
    reach = np.abs(p[rocks[:, 0], :2] - p[rocks[:, 1], :2])
    wrapped = np.minimum(reach, [2.0, 3.0] - reach)
    assert wrapped.max() < 0.3, "every contact joins the nearest images"
    assert len(list(cache.glob("bed-*.npz"))) == 3      # the cell, the rested cell, the tiled bed


def test_each_rock_of_the_tiled_bed_has_the_force_of_its_original(beds):
    cell, tiled, _ = beds
    sim_cell, ids_cell = _loaded(cell)
    sim_tiled, ids_tiled = _loaded(tiled)
    assert sim_tiled.periodic == (2.0, 3.0) and sim_cell.periodic == (1.0, 1.0)
    f_cell = _resultants(sim_cell, ids_cell)
    f_tiled = _resultants(sim_tiled, ids_tiled).reshape(6, cell.count, 3)
    weight = 9.81 * sim_cell.masses.min()
    worst = np.abs(f_tiled - f_cell[None]).max() / weight
    print(f"largest difference of a rock's contact force from its original's: {worst:.2e} of the lightest weight")
    assert np.abs(f_cell).max() > weight
    assert worst < 1e-6


def test_the_tiled_bed_holds_still_as_the_cell_does(beds):
    cell, tiled, _ = beds
    moved = {}
    for name, bed in (("cell", cell), ("tiled", tiled)):
        sim, _ = _loaded(bed)
        start = sim.positions.copy()
        sim.step(1000)
        moved[name] = np.linalg.norm(sim.positions - start, axis=1).max()
    print(f"1000 steps undamped: the cell's rocks moved at most {moved['cell']:.2e} m, the tiled bed's {moved['tiled']:.2e} m")
    assert moved["tiled"] < 1e-4 and moved["tiled"] <= 2.0 * moved["cell"] + 1e-9


def test_a_periodic_bed_runs_an_impact_without_side_walls(tmp_path):
    scenario = Scenario.from_dict({
        "run": {"seed": 5}, "material": {"preset": "ore"},
        "bed": {"particle_size": 0.2, "length": 1.0, "width": 1.0, "count": 24, "seed": 3, "periodic": True},
        "block": {"size": 0.2}, "drop": {"height": 1.0},
        "solver": {"stiffness_scale": 0.01, "max_time": 0.06}})
    result = rockfrag.run(scenario, out=tmp_path / "run", progress=False, cache_dir=tmp_path / "beds")
    assert result.result["inputs"]["bed"]["periodic"] is True
    assert result.t_imp is not None
    bed = rockfrag.deposit_bed(24, length=1.0, width=1.0, **CELL, cache_dir=tmp_path / "beds", periodic=True)
    assert bed.periodic and (np.abs(bed.positions[:, :2]) <= 0.5).all()
