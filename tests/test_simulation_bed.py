"""rockfrag.deposit_bed / Bed: a small bed settles, saves, loads, is cached and goes into a Simulation."""
import numpy as np
import pytest

import rockfrag

SOFT_ORE = rockfrag.Material.ore().replace(stiffness_scale=0.01)
SMALL = dict(count=24, particle_size=0.2, length=1.0, width=1.0, material=SOFT_ORE, seed=3)


@pytest.fixture(scope="module")
def bed_and_reports(tmp_path_factory):
    reports = []
    cache = tmp_path_factory.mktemp("beds")
    bed = rockfrag.deposit_bed(**SMALL, cache_dir=cache, progress=reports.append)
    return bed, reports, cache


def test_a_small_bed_settles_inside_its_box(bed_and_reports):
    bed, reports, _ = bed_and_reports
    assert bed.count == 24 and bed.positions.shape == (24, 3) and bed.orientations.shape == (24, 4)
    np.testing.assert_allclose(np.linalg.norm(bed.orientations, axis=1), 1.0, rtol=1e-12)
    world = [v @ _rotation(q).T + p for v, p, q in zip(bed.vertices, bed.positions, bed.orientations)]
    top = max(w[:, 2].max() for w in world)
    assert bed.height == pytest.approx(top, rel=1e-12)
    tol = 0.01 * 0.2
    assert all(np.all(np.abs(w[:, :2]) <= 0.5 + tol) and w[:, 2].min() >= -tol for w in world)
    assert 0.2 < bed.packing_fraction < 0.7
    names = [s["stage"] for s in bed.stages]
    poured = names.index("settle")
    assert poured >= 2 and names[:poured] == ["fall", "land"] * (poured // 2)     # waves: fall, then land
    assert names[poured:poured + 3] == ["settle", "stiffen", "relax"] and names[-1] == "hold"
    assert bed.stages[-1]["stiffness_scale"] == 0.01 and bed.stages[poured]["stiffness_scale"] == 1e-3
    assert bed.stages[-1]["displacement"] <= rockfrag.bed.DEPOSIT_DEFAULTS["hold_displacement"] * 0.2
    assert all(s["kinetic_ratio"] <= 1e-6 and s["drift_speed"] <= 5e-3 for s in bed.stages
               if s["stage"] in ("settle", "relax"))
    assert reports and {"stage", "time", "steps", "kinetic_ratio", "max_speed", "drift_speed"} <= set(reports[-1])


def _rotation(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_save_load_round_trip_is_exact(bed_and_reports, tmp_path):
    bed = bed_and_reports[0]
    back = rockfrag.Bed.load(bed.save(tmp_path / "bed.npz"))
    assert back.inputs == bed.inputs and back.height == bed.height
    assert back.packing_fraction == bed.packing_fraction
    assert np.array_equal(back.positions, bed.positions) and np.array_equal(back.orientations, bed.orientations)
    assert all(np.array_equal(a, b) for a, b in zip(back.vertices, bed.vertices))
    (tmp_path / "junk.npz").write_bytes(b"")
    with pytest.raises(Exception):
        rockfrag.Bed.load(tmp_path / "junk.npz")


def test_the_cache_returns_the_same_bed_without_depositing_again(bed_and_reports):
    bed, _, cache = bed_and_reports
    assert len(list(cache.glob("bed-*.npz"))) == 1
    calls = []
    again = rockfrag.deposit_bed(**SMALL, cache_dir=cache, progress=calls.append)
    assert calls == [] and np.array_equal(again.positions, bed.positions)


def test_add_bed_puts_the_rocks_at_rest_where_they_settled(bed_and_reports):
    bed = bed_and_reports[0]
    sim = rockfrag.Simulation()
    ids = sim.add_bed(bed)
    assert len(ids) == 24
    np.testing.assert_allclose(sim.positions, bed.positions, atol=1e-12)
    sim.run(0.05)
    # The bed passed the deposition's hold test (no rock moving more than hold_displacement·d
    # in 0.1 s undamped from a fresh rebuild): loaded again it stays in place, up to that creep.
    assert np.abs(sim.positions - bed.positions).max() < rockfrag.bed.DEPOSIT_DEFAULTS["hold_displacement"] * 0.2
    assert np.linalg.norm(sim.velocities, axis=1).max() < 0.02


def test_bad_settings_and_an_aborting_progress_are_reported():
    with pytest.raises(ValueError, match="damping"):
        rockfrag.deposit_bed(**SMALL, settings={"damping": -1.0})
    with pytest.raises(ValueError, match="not a setting"):
        rockfrag.deposit_bed(**SMALL, settings={"dampnig": 0.1})
    with pytest.raises(ValueError, match="length"):
        rockfrag.deposit_bed(24, 0.2, 0.1, 1.0, SOFT_ORE, 3)

    def stop(_):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rockfrag.deposit_bed(**SMALL, progress=stop)
