"""``solver.contact_energy``: the polyhedra's contact energy chosen in a scenario file, for the
bed's deposition and the impact, in the bed cache's key only when not the default, grouped
apart in sweeps and varied by a convergence study."""
import json
from pathlib import Path

import numpy as np
import pytest

import rockfrag
from rockfrag.bed import bed_cache_key
from rockfrag.config import ConfigError, Scenario
from rockfrag.config.scenario import read_toml
from rockfrag.convergence import study_from_dict
from rockfrag.runner import deposit, resolved_inputs
from rockfrag.sweeper import _bed_key

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The tiny impact with the default contact energy and with "volume" (shorter: 0.05 s)."""
    cache = tmp_path_factory.mktemp("beds")
    base = rockfrag.load_scenario(DATA / "run_tiny.toml").replace({"solver.max_time": 0.05})
    volume = base.replace({"solver.contact_energy": "volume"})
    return {name: (s, rockfrag.run(s, progress=False, cache_dir=cache), deposit(s, cache))
            for name, s in (("depth", base), ("volume", volume))}


def test_a_bad_contact_energy_names_the_key_the_value_and_the_allowed_ones(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[solver]\ncontact_energy = "volumes"\n')
    with pytest.raises(ConfigError) as err:
        rockfrag.load_scenario(path)
    assert 'solver.contact_energy = "volumes": must be one of "depth", "smooth", "volume", "manifold"' in str(err.value)
    with pytest.raises(ValueError, match=r'solver.contact_energy: contact energy "Volume" is not allowed: '
                                         r'must be one of "depth", "smooth", "volume", "manifold"'):
        rockfrag.Simulation(contact_energy="Volume")


def test_the_default_bed_keeps_its_cache_key_and_inputs(runs):
    depth, volume = runs["depth"], runs["volume"]
    # the default's bed inputs (and so its cache key) are those of a bed deposited before the key
    assert "contact_energy" not in depth[2].inputs
    assert volume[2].inputs == {**depth[2].inputs, "contact_energy": "volume"}
    assert bed_cache_key(volume[2].inputs) != bed_cache_key(depth[2].inputs)
    # result.json records the key only when it is given
    assert "contact_energy" not in depth[1].result["inputs"]["solver"]
    assert volume[1].result["inputs"]["solver"]["contact_energy"] == "volume"
    assert resolved_inputs(depth[0])["solver"].keys() == depth[1].result["inputs"]["solver"].keys()


def test_a_volume_run_deposits_and_impacts_otherwise(runs):
    (_, a, bed_a), (_, b, bed_b) = runs["depth"], runs["volume"]
    # the same rocks (seed; each rock's reach from its centroid), settled by another contact law:
    # other resting places
    reach = [sorted(np.linalg.norm(v, axis=1).max() for v in bed.vertices) for bed in (bed_a, bed_b)]
    assert np.allclose(reach[0], reach[1], rtol=1e-12, atol=0)
    assert np.abs(bed_a.positions - bed_b.positions).max() > 1e-6
    # the same sampling (the time is summed step by step: equal to round-off, not bit for bit)
    assert a.timeseries["time"].iloc[1] == pytest.approx(b.timeseries["time"].iloc[1], rel=1e-12)
    ka, kb = (r.timeseries["kinetic"].to_numpy() for r in (a, b))
    n = min(len(ka), len(kb))                  # the runs may end at different times
    assert not np.allclose(ka[:n], kb[:n])
    assert a.outcome["e_cum_final"] != b.outcome["e_cum_final"]


def test_sweeps_group_beds_by_contact_energy_and_a_study_varies_it():
    base = Scenario({})
    assert _bed_key(base) != _bed_key(base.replace({"solver.contact_energy": "volume"}))
    assert _bed_key(base) == _bed_key(base.replace({"solver.max_time": 0.1}))
    data = read_toml(DATA / "converge_tiny.toml")
    data["converge"] = {"vary": [{"key": "solver.contact_energy", "values": ["depth", "volume"]}]}
    study = study_from_dict(json.loads(json.dumps(data)))
    (v,) = study.varied
    assert v.values == ("depth", "volume") and v.reference == "volume" and v.unit == ""
    runs = study.sweep_spec(v, "beds").runs()
    assert {r.scenario["solver.contact_energy"] for r in runs} == {"depth", "volume"}
    data["converge"] = {"vary": [{"key": "solver.contact_energy", "values": ["depth", "volumes"], "unit": "d"}]}
    with pytest.raises(ConfigError) as err:
        study_from_dict(data)
    text = str(err.value)
    assert "converge.vary[0].unit = 'd': solver.contact_energy is a choice of names" in text
    assert ("converge.vary[0].values = ['depth', 'volumes']: must be a list of at least two distinct values "
            'of solver.contact_energy, one of "depth", "smooth", "volume", "manifold"') in text


def test_rockfrag_converge_compares_contact_energies(tmp_path, capsys):
    from rockfrag.cli import main
    study = tmp_path / "energies.toml"
    text = (DATA / "converge_tiny.toml").read_text().split("[[converge.vary]]")[0]
    study.write_text(text.replace("repeats = 3", "repeats = 2").replace('modes = ["probe", "break"]', 'modes = ["probe"]')
                     + '[[converge.vary]]\nkey = "solver.contact_energy"\nvalues = ["depth", "volume"]\n')
    assert main(["converge", str(study), "--out", str(tmp_path / "out"), "--workers", "1", "--quiet"]) == 0
    import pandas as pd
    values = pd.read_csv(tmp_path / "out" / "analysis" / "values.csv")
    assert list(values["value"]) == ["depth", "volume"] and list(values["is_reference"]) == [False, True]
    assert (values["repeats"] == 2).all() and values.loc[0, "diff_n"] == 2
    verdicts = pd.read_csv(tmp_path / "out" / "analysis" / "verdicts.csv")
    assert verdicts["verdict"].iloc[0].startswith(("converged from depth on", "not shown converged"))
    assert (tmp_path / "out" / "analysis" / "figures" / "solver_contact_energy.png").read_bytes()[:4] == b"\x89PNG"
