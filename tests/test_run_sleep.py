"""The run's sleep keys (solver.sleep_speed, sleep_duration, wake_speed, sleep_wake) reach the engine."""
import rockfrag


def _plane_drop(**solver):
    return rockfrag.config.Scenario.from_dict({
        "ground": {"type": "plane"}, "block": {"size": 0.3, "max_vertices": 12},
        "drop": {"height": 0.5}, "breakage": {"enabled": False},
        "solver": {"stiffness_scale": 0.01, "max_time": 0.02, **solver}, "output": {"sample_interval": 0.005}})


def test_the_sleep_keys_are_the_engines_settings():
    # A sleep speed above the block's (3.1 m/s at the plane) with a short duration (0.2 ms; the block touches after ~1 ms) stops it where
    # it falls: it sleeps in the air and never touches; by default it lands.
    landed = rockfrag.run(_plane_drop(), progress=False)
    stopped_scenario = _plane_drop(sleep_speed=10.0, sleep_duration=2e-4, wake_speed=20.0, sleep_wake="impulse")
    stopped = rockfrag.run(stopped_scenario, progress=False)
    assert landed.t_imp is not None and stopped.t_imp is None
    assert stopped.timeseries["awake"].iloc[-1] == 0 and landed.timeseries["awake"].iloc[-1] == 1
    inputs = rockfrag.runner.resolved_inputs(stopped_scenario)["solver"]
    assert (inputs["sleep_speed"], inputs["sleep_duration"], inputs["wake_speed"], inputs["sleep_wake"]) == (10.0, 2e-4, 20.0, "impulse")
    assert "sleep_wake" not in rockfrag.runner.resolved_inputs(_plane_drop())["solver"]   # recorded when given
