"""The breakage model through ``rockfrag.Simulation``: enable_breakage, per-body E_cum/P,
breakage events, E_cum(t), probe mode."""
import itertools

import numpy as np
import pytest

import rockfrag
from rockfrag import breakage

A = 0.02  # cube edge (m)
V = 13.4  # impact speed (m/s)


def _cube_drop(seed, probe):
    ore = rockfrag.Material.ore().replace(stiffness_scale=0.01)
    sim = rockfrag.Simulation(gravity=(0.0, 0.0, 0.0))
    sim.sleep = False
    sim.add_plane((0, 0, 0), (0, 0, 1), ore)
    corners = np.array(list(itertools.product([-A / 2, A / 2], repeat=3)))
    block = sim.add_body(corners, ore, (0.0, 0.0, A / 2 + 1e-4), velocity=(0.0, 0.0, -V), breakable=True)
    sim.enable_breakage(seed=seed, energy_partition="full", min_fragment_fraction=0.3, probe=probe)
    mass = sim.masses[0]
    sim.run(6e-4)
    return sim, block, mass


def test_probe_records_the_formula_energy_and_never_breaks():
    sim, block, _ = _cube_drop(seed=1, probe=True)
    d = A * (6 / np.pi) ** (1 / 3)
    state = sim.breakage_state()
    e_cum = state["e_cum"][0]
    assert e_cum == pytest.approx(0.5 * V**2 - breakage.minimum_energy(d), rel=0.02)
    assert state["probability"][0] == pytest.approx(breakage.breakage_probability(e_cum, d), rel=1e-12)
    assert sim.breakage_events() == []
    t, e = sim.e_cum_history()
    assert np.all(np.diff(e) >= 0) and e[-1] == pytest.approx(e_cum)


def test_a_weak_block_breaks_with_conserved_mass_and_an_event():
    # Same trajectory until breakage: a seed whose strength is below the probe's P breaks.
    seed = next(s for s in range(200) if (lambda st: st["strength"][0] < st["probability"][0])(
        _cube_drop(s, True)[0].breakage_state()))
    sim, block, mass = _cube_drop(seed, probe=False)
    events = sim.breakage_events()
    assert events and events[0]["parent_id"] == block
    ids = set(sim.body_ids.tolist())
    assert set(events[0]["fragment_ids"]) <= ids or len(events) > 1
    assert sim.masses.sum() == pytest.approx(mass, rel=1e-12)
    assert 0 < events[0]["t10"] <= 0.67
    with pytest.raises(ValueError, match="fines"):
        sim.enable_breakage(fines="lose")
    for name, bad in (("t10_energy", "peak"), ("newborn_loading", "free"), ("generators", "grid"),
                      ("weights", "random")):
        with pytest.raises(ValueError, match=f"{name} = \"{bad}\" is not allowed: must be one of"):
            sim.enable_breakage(**{name: bad})
