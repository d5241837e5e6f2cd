"""rockfrag.Simulation from Python: closed-form checks through the bindings."""
import math

import numpy as np
import pytest

import rockfrag

CUBE = np.array([[x, y, z] for x in (-0.1, 0.1) for y in (-0.1, 0.1) for z in (-0.1, 0.1)])


def frictionless_ore(**changes):
    return rockfrag.Material.ore().replace(friction=0.0, stiffness_scale=0.01, **changes)


def _multiply(p, q):
    """Hamilton product of quaternions (w, x, y, z)."""
    pw, pv, qw, qv = p[0], np.asarray(p[1:]), q[0], np.asarray(q[1:])
    return np.concatenate([[pw * qw - pv @ qv], pw * qv + qw * pv + np.cross(pv, qv)])


def test_free_fall_follows_the_parabola_and_conserves_energy():
    sim = rockfrag.Simulation(gravity=(0.0, 0.0, -9.81), dt=1e-4)
    i = sim.add_body(CUBE + 5.0, frictionless_ore(), position=(0.0, 0.0, 10.0), velocity=(1.0, 0.0, 2.0),
                     angular_velocity=(0.0, 0.0, 3.0))
    assert sim.body_ids.tolist() == [i]
    e0 = sim.energy()["total"]
    q0 = sim.orientations[0]  # body (principal) frame to world: not the input frame
    steps = sim.run(0.5)
    assert steps == 5000 and sim.time == pytest.approx(0.5, rel=1e-12)
    t = sim.time
    np.testing.assert_allclose(sim.positions[0], [t, 0.0, 10.0 + 2.0 * t - 0.5 * 9.81 * t * t], rtol=0, atol=1e-9)
    np.testing.assert_allclose(sim.velocities[0], [1.0, 0.0, 2.0 - 9.81 * t], rtol=0, atol=1e-9)
    np.testing.assert_allclose(sim.angular_velocities[0], [0.0, 0.0, 3.0], atol=1e-9)
    # A spin of 3 rad/s about z for t turns the body by (cos 1.5t, 0, 0, sin 1.5t).
    turn = _multiply(sim.orientations[0], q0 * [1, -1, -1, -1])
    np.testing.assert_allclose(turn * np.sign(turn[0]), [math.cos(1.5 * t), 0, 0, math.sin(1.5 * t)], atol=1e-9)
    assert sim.energy()["total"] == pytest.approx(e0, rel=1e-9)
    assert sim.masses[0] == pytest.approx(2930.0 * 0.008)
    assert sim.sizes[0] == pytest.approx((6 * 0.008 / math.pi) ** (1 / 3))


@pytest.mark.parametrize("restitution", [0.38, 0.9])
def test_a_cube_dropped_flat_rebounds_with_the_restitution(restitution):
    sim = rockfrag.Simulation()
    ore = frictionless_ore(restitution=restitution)
    steel = rockfrag.Material.steel().replace(friction=0.0, restitution=restitution, stiffness_scale=0.01)
    sim.add_box(2.0, 2.0, 2.0, steel)
    sim.add_body(CUBE, ore, position=(0.0, 0.0, 0.1 + 1e-4), velocity=(0.0, 0.0, -2.0))
    v_in = math.sqrt(2.0**2 + 2 * 9.81 * 1e-4)
    touched = False
    for _ in range(20000):
        sim.step(1)
        n = len(sim.contacts()["overlaps"])
        touched = touched or n > 0
        if touched and n == 0:
            break
    assert touched and len(sim.contacts()["overlaps"]) == 0
    assert sim.velocities[0, 2] / v_in == pytest.approx(restitution, rel=0.02)
    assert np.linalg.norm(sim.angular_velocities[0]) < 0.5


def test_a_resting_cube_carries_its_weight_through_the_floor_contacts():
    sim = rockfrag.Simulation()
    sim.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), rockfrag.Material.steel().replace(stiffness_scale=0.01))
    i = sim.add_body(CUBE, frictionless_ore(), position=(0.0, 0.0, 0.1))
    weight = sim.masses[0] * 9.81
    sim.run(0.05)
    # Time-averaged over the oscillation on the unloading branch, the floor carries m g.
    total, n = 0.0, 0
    for _ in range(4000):
        sim.step(1)
        c = sim.contacts()
        total += c["forces"][:, 2].sum() if c["pairs"][0, 0] == i else -c["forces"][:, 2].sum()
        n += 1
    c = sim.contacts()
    assert c["pairs"].shape[1] == 2 and np.all(c["pairs"][:, 1] == -1) and np.all(c["walls"] == 0)
    np.testing.assert_allclose(np.linalg.norm(c["normals"], axis=1), 1.0, rtol=1e-12)
    assert np.all(c["normal_forces"] >= 0) and np.all(c["overlaps"] >= 0)
    assert total / n == pytest.approx(weight, rel=0.01)     # on the cube (body a), upwards


@pytest.mark.parametrize("sleep", [True, False])
def test_a_body_at_rest_falls_asleep_and_a_moving_one_does_not(sleep):
    sim = rockfrag.Simulation(gravity=(0.0, 0.0, 0.0), dt=1e-4)
    sim.sleep = sleep
    sim.add_body(CUBE, frictionless_ore(), position=(0.0, 0.0, 0.0))
    sim.add_body(CUBE, frictionless_ore(), position=(5.0, 0.0, 0.0), velocity=(1.0, 0.0, 0.0))
    assert sim.asleep.dtype == bool and sim.asleep.tolist() == [False, False]
    sim.run(0.05)  # the engine's rule: below 1 mm/s for 20 ms
    assert sim.asleep.tolist() == [sleep, False]


def test_the_sleep_settings_are_set_by_name_and_a_bad_one_is_named():
    sim = rockfrag.Simulation(gravity=(0.0, 0.0, 0.0), dt=1e-4)
    assert sim.sleep_settings == {"enabled": True, "speed": 1e-3, "duration": 0.02, "wake_speed": 1e-2,
                                  "unbalanced_wake": 0.5, "wake_by": "force"}
    sim.configure_sleep(duration=0.005, wake_by="impulse")
    assert sim.sleep_settings["duration"] == 0.005 and sim.sleep_settings["wake_by"] == "impulse"
    sim.add_body(CUBE, frictionless_ore(), position=(0.0, 0.0, 0.0))
    sim.run(0.01)  # asleep after 5 ms below 1 mm/s, not 20
    assert sim.asleep.tolist() == [True]
    with pytest.raises(ValueError, match="wake_by"):
        sim.configure_sleep(wake_by="touch")
    with pytest.raises(ValueError, match="speed = -1"):
        sim.configure_sleep(speed=-1.0)


def test_touching_says_whether_a_body_touches_without_the_contact_list():
    sim = rockfrag.Simulation(gravity=(0.0, 0.0, 0.0), dt=1e-4)
    sim.sleep = False
    a = sim.add_body(CUBE, frictionless_ore(), position=(0.0, 0.0, 0.0))
    b = sim.add_body(CUBE, frictionless_ore(), position=(0.25, 0.0, 0.0), velocity=(-1.0, 0.0, 0.0))
    c = sim.add_body(CUBE, frictionless_ore(), position=(5.0, 0.0, 0.0))
    sim.step(1)
    assert not sim.touching([a, b, c])
    sim.run(0.04)   # b closes the 5 cm gap in 50 ms at 1 m/s: not yet
    assert not sim.touching([a])
    while not len(sim.contacts()["pairs"]):
        sim.step(1)
    assert sim.touching([a]) and sim.touching([b, c]) and not sim.touching([c])


def test_bad_inputs_raise_value_errors_that_name_them():
    sim = rockfrag.Simulation()
    ore = rockfrag.Material.ore()
    with pytest.raises(ValueError, match="shape"):
        sim.add_body(np.zeros((4, 2)), ore, position=(0, 0, 0))
    with pytest.raises(ValueError):
        sim.add_body(np.zeros((4, 3)), ore, position=(0, 0, 0))  # degenerate hull
    with pytest.raises(ValueError, match="orientation"):
        sim.add_body(CUBE, ore, position=(0, 0, 0), orientation=(0, 0, 0, 0))
    with pytest.raises(ValueError, match="duration"):
        sim.run(-1.0)
    with pytest.raises(ValueError, match="dt"):
        rockfrag.Simulation(dt=-1.0)
    stiff = rockfrag.Simulation(dt=1e-2)
    with pytest.raises(ValueError, match="dt"):
        stiff.add_body(CUBE, ore, position=(0, 0, 1))
        stiff.step(1)


def test_vtk_frames_hold_the_bodies_and_the_contact_forces(tmp_path):
    from rockfrag.vtk import read_vtu

    sim = rockfrag.Simulation()
    steel = rockfrag.Material.steel().replace(stiffness_scale=0.01)
    sim.add_box(2.0, 2.0, 2.0, steel)
    a = sim.add_body(CUBE, frictionless_ore(), position=(0.0, 0.0, 0.1))
    b = sim.add_body(CUBE, frictionless_ore(), position=(0.5, 0.0, 0.5), velocity=(0.0, 0.0, -1.0))
    sim.run(0.01)
    series = sim.vtk_series(tmp_path / "vtk")
    series.write()
    sim.run(0.01)
    bodies_pvd, contacts_pvd = series.write()
    assert bodies_pvd.read_text().count("<DataSet") == 2 and contacts_pvd.read_text().count("<DataSet") == 2
    frame = read_vtu(tmp_path / "vtk" / "run_00001.vtu")
    assert frame["cell_data"]["id"].tolist() == [a, b]
    np.testing.assert_allclose(frame["cell_data"]["velocity"], sim.velocities)
    assert len(frame["points"]) == 16
    lines = read_vtu(tmp_path / "vtk" / "run_00001_contacts.vtu")
    c = sim.contacts()
    assert len(c["overlaps"]) >= 1 and len(lines["cell_data"]["force"]) == len(c["overlaps"])
    np.testing.assert_allclose(lines["cell_data"]["force"], np.linalg.norm(c["forces"], axis=1))
    np.testing.assert_allclose(lines["points"][0], sim.positions[0])  # line from body a's centre
    np.testing.assert_allclose(lines["points"][1], c["points"][0])  # to the floor contact point
