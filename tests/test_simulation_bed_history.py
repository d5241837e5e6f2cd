"""rockfrag.bed.rest_bed: a bed kept with its contacts' tangential springs restarts in balance
where it stopped (loaded awake it stays still, loaded asleep nothing wakes), round-trips through
its file and is cached beside the bed; bed.contact_history is validated."""
import dataclasses

import numpy as np
import pytest

import rockfrag
from rockfrag.bed import rest_bed
from rockfrag.config import ConfigError, load_scenario

SOFT_ORE = rockfrag.Material.ore().replace(stiffness_scale=0.01)
#: The small bed of tests/test_simulation_bed.py.
SMALL = dict(count=24, particle_size=0.2, length=1.0, width=1.0, material=SOFT_ORE, seed=3)


@pytest.fixture(scope="module")
def beds(tmp_path_factory):
    cache = tmp_path_factory.mktemp("beds")
    bed = rockfrag.deposit_bed(**SMALL, cache_dir=cache)
    return bed, rest_bed(bed, cache), cache


def test_the_rested_bed_keeps_its_contacts_and_is_cached_beside_the_bed(beds):
    bed, rested, cache = beds
    assert bed.contacts is None and rested.contacts is not None
    pairs, springs = rested.contacts["pairs"], rested.contacts["springs"]
    assert pairs.shape[1] == 2 and springs.shape == (len(pairs), 3) and len(pairs) > bed.count
    assert (pairs[:, 0] >= 0).all() and (pairs[:, 1] >= -5).all() and (pairs < bed.count).all()
    assert (pairs[:, 1] < 0).any(), "the floor's contacts are kept"
    assert np.linalg.norm(springs, axis=1).max() > 0.0
    assert [s["stage"] for s in rested.stages] == [s["stage"] for s in bed.stages] + ["rest"]
    assert rested.stages[-1]["part"] == "rest" and rested.inputs == {**bed.inputs, "rest": True}
    # The rest lets each rock slip what its fresh contacts allow: less than the hold's limit.
    assert np.abs(rested.positions - bed.positions).max() < rockfrag.bed.DEPOSIT_DEFAULTS["hold_displacement"] * 0.2
    assert len(list(cache.glob("bed-*.npz"))) == 2
    calls = []
    again = rest_bed(bed, cache, progress=calls.append)
    assert calls == [] and np.array_equal(again.contacts["springs"], springs)
    assert rest_bed(rested) is rested


def test_save_load_round_trip_keeps_the_contacts(beds, tmp_path):
    rested = beds[1]
    back = rockfrag.Bed.load(rested.save(tmp_path / "bed.npz"))
    assert np.array_equal(back.contacts["pairs"], rested.contacts["pairs"])
    assert np.array_equal(back.contacts["springs"], rested.contacts["springs"])
    bad = dataclasses.replace(rested, contacts={"pairs": rested.contacts["pairs"] + 1000,
                                                "springs": rested.contacts["springs"]})
    with pytest.raises(rockfrag.bed.BedFileError, match="do not fit together"):
        rockfrag.Bed.load(bad.save(tmp_path / "bad.npz"))


def _stepped(bed, asleep=False, duration=0.05):
    sim = rockfrag.Simulation()
    ids = sim.add_bed(bed, asleep=asleep)
    if not asleep:
        sim.sleep = False
    start = sim.positions.copy()
    sim.run(duration)
    speed = np.linalg.norm(sim.velocities, axis=1) + np.linalg.norm(sim.angular_velocities, axis=1) * 0.1
    return sim, ids, np.abs(sim.positions - start).max(), speed.max()


def test_loaded_with_its_history_the_bed_starts_in_balance(beds):
    rested = beds[1]
    _, _, moved, speed = _stepped(rested)
    _, _, moved_fresh, speed_fresh = _stepped(dataclasses.replace(rested, contacts=None))
    print(f"0.05 s undamped: with its history moved {moved:.3e} m, fastest {speed:.3e} m/s; "
          f"positions only {moved_fresh:.3e} m, {speed_fresh:.3e} m/s")
    # Below the sleeping's wake speed (1 cm/s) with it; several times faster without.
    assert speed < 0.01 and speed_fresh > 3 * speed and moved < 0.2 * moved_fresh


def test_loaded_asleep_with_its_history_nothing_wakes_without_a_disturbance(beds):
    sim, ids, moved, _ = _stepped(beds[1], asleep=True)
    assert sim.asleep.all() and moved == 0.0


def test_bed_contact_history_must_be_true_or_false(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[bed]\ncontact_history = 3\n')
    with pytest.raises(ConfigError, match="bed.contact_history"):
        load_scenario(path)
