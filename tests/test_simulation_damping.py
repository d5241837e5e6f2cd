"""Simulation.numerical_damping, .contact_damping and .replace_material (deposition tools)."""
import math

import numpy as np
import pytest

import rockfrag

CUBE = np.array([[x, y, z] for x in (-0.1, 0.1) for y in (-0.1, 0.1) for z in (-0.1, 0.1)])


def _elastic(stiffness_scale=0.01):
    return rockfrag.Material.ore().replace(restitution=1.0, friction=0.0, stiffness_scale=stiffness_scale)


def _spring_dashpot_restitution(zeta):
    """ε of a linear spring-dashpot that never pulls (Schwager & Pöschel 2007): exp(-β t_end)."""
    root = math.sqrt(1 - zeta * zeta)
    return math.exp(-(zeta / root) * (math.pi - math.atan(2 * zeta * root / (1 - 2 * zeta * zeta))))


def test_contact_damping_rebound_matches_the_spring_dashpot_restitution():
    material = _elastic()
    sim = rockfrag.Simulation(gravity=(0, 0, 0), time_step_safety=0.02)
    sim.add_body(CUBE, material, (-0.1001, 0, 0), velocity=(0.5, 0, 0))
    sim.add_body(CUBE, material, (0.1001, 0, 0), velocity=(-0.5, 0, 0))
    sim.contact_damping = 0.2
    assert sim.contact_damping == 0.2
    touched = False
    for _ in range(200_000):
        sim.step(1)
        touching = len(sim.contacts()["overlaps"]) > 0
        touched |= touching
        if touched and not touching:
            break
    ratio = sim.velocities[1, 0] - sim.velocities[0, 0]
    assert ratio == pytest.approx(_spring_dashpot_restitution(0.2), rel=1e-2)


def test_replace_material_stiffens_in_place_and_keeps_the_energy_total():
    soft, stiff = _elastic(1e-3), _elastic(1e-2)
    sim = rockfrag.Simulation()
    sim.add_box(2.0, 2.0, 2.0, soft)
    sim.add_body(CUBE, soft, (0, 0, 0.1))
    sim.numerical_damping = 200.0
    sim.run(0.2)
    dt, total = sim.dt, sim.energy()["total"]
    sim.replace_material(soft, stiff)
    assert sim.dt == pytest.approx(dt / math.sqrt(10), rel=1e-9)
    assert sim.energy()["total"] == pytest.approx(total, rel=1e-12)
    with pytest.raises(ValueError, match="not used"):
        sim.replace_material(rockfrag.Material.steel(), stiff)


@pytest.mark.parametrize("name, value, allowed", [("numerical_damping", -1.5, ">= 0"),
                                                   ("contact_damping", 2.5, r"\[0, 1\]")])
def test_bad_damping_values_are_named(name, value, allowed):
    sim = rockfrag.Simulation()
    with pytest.raises(ValueError, match=f"{name} = {value}.*{allowed}"):
        setattr(sim, name, value)
