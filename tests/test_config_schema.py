"""The scenario schema: defaults, derived values, the docs table, sweep grids and seeds."""
import hashlib
import math
from pathlib import Path

import pytest

from rockfrag.config import KEYS, ConfigError, Scenario, SweepSpec, derive_seed, load_scenario, load_sweep_file
from rockfrag.config.docs import BEGIN, END, markdown_table

ROOT = Path(__file__).resolve().parents[1]


def test_docs_table_is_the_schema():
    text = (ROOT / "docs" / "scenarios.md").read_text()
    table = text[text.index(BEGIN):text.index(END) + len(END)]
    assert table == markdown_table(), "regenerate with `python -m rockfrag.config.docs`"


def test_every_key_has_a_unit_a_doc_and_a_valid_default():
    from rockfrag.config.validate import check_value
    for key in KEYS:
        assert key.unit and key.doc, key.dotted
        if key.default is not None:
            assert check_value(key, key.default) is None, key.dotted
        else:
            assert key.nullable and "default" in key.doc, key.dotted


def test_empty_file_gives_every_default(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("")
    s = load_scenario(path)
    assert s["block.size"] == 1.0 and s["drop.height"] == 10.0 and s["bed.particle_size"] == 0.2
    assert s["material.preset"] == "ore" and s["solver.stiffness_scale"] == 1.0
    assert set(s.values) == {k.dotted for k in KEYS if k.section != "sweep"}


def test_derived_box_and_rock_count():
    s = Scenario.from_dict({"block": {"size": 1.0}, "bed": {"particle_size": 0.2}})
    assert s["bed.length"] == pytest.approx(3.0) and s["bed.width"] == pytest.approx(3.0)
    assert s["bed.layer_height"] == pytest.approx(0.6)
    # N = ceil(0.6 L W H / (pi d^3 / 6)) = ceil(0.6 * 9 * 0.6 / 0.0041888) = 774
    assert s["bed.count"] == math.ceil(0.6 * 3.0 * 3.0 * 0.6 / (math.pi * 0.2**3 / 6))
    assert s["bed.count"] == 774
    given = Scenario.from_dict({"bed": {"count": 50, "length": 2.0}})
    assert given["bed.count"] == 50 and given["bed.width"] == 2.0 and given["bed.layer_height"] is None


def test_replace_validates_again():
    s = Scenario.from_dict({"bed": {"count": 50}})
    assert s.replace({"drop.height": 2.0})["drop.height"] == 2.0
    with pytest.raises(ConfigError, match="drop.height = -2.0"):
        s.replace({"drop.height": -2.0})


def test_derive_seed_is_sha256_as_documented():
    digest = hashlib.sha256("run\x1f7\x1fkey\x1f3".encode()).digest()
    assert derive_seed("run", 7, "key", 3) == int.from_bytes(digest[:8], "little") >> 1
    assert 0 <= derive_seed("x") < 2**63
    assert derive_seed("bed", 1, 0) != derive_seed("bed", 1, 1)


SWEEP = {"sweep": {"seed": 5, "repeats": 3}, "block": {"size": [0.2, 0.4]},
         "drop": {"height": [1.0, 2.0, 5.0]}, "bed": {"count": 20}}


def test_sweep_grid_order_ids_and_seeds():
    spec = SweepSpec.from_dict(SWEEP)
    runs = spec.runs()
    assert len(runs) == 2 * 3 * 3
    assert [r.run_id for r in runs[:4]] == ["p0000-r000", "p0000-r001", "p0000-r002", "p0001-r000"]
    assert runs[3].swept == {"block.size": 0.2, "drop.height": 2.0}    # last key fastest
    assert runs[-1].swept == {"block.size": 0.4, "drop.height": 5.0}
    assert len({r.seed for r in runs}) == len(runs)
    for r in runs:
        assert r.scenario.seed == r.seed and r.scenario["bed.count"] == 20
        assert r.scenario["block.size"] == r.swept["block.size"]
    # bed seeds: one per repeat, shared by all grid points
    by_repeat = {}
    for r in runs:
        by_repeat.setdefault(r.repeat, set()).add(r.scenario["bed.seed"])
    assert all(len(s) == 1 for s in by_repeat.values()) and len(set.union(*by_repeat.values())) == 3
    # same file -> same runs; a longer grid keeps the seeds of the old points
    assert [r.seed for r in SweepSpec.from_dict(SWEEP).runs()] == [r.seed for r in runs]
    longer = SweepSpec.from_dict({**SWEEP, "drop": {"height": [1.0, 2.0, 5.0, 10.0]}}).runs()
    old = {(tuple(r.swept.values()), r.repeat): r.seed for r in runs}
    for r in longer:
        if (tuple(r.swept.values()), r.repeat) in old:
            assert old[(tuple(r.swept.values()), r.repeat)] == r.seed


def test_fixed_bed_seed_is_kept_and_other_sweep_seed_changes_runs():
    fixed = SweepSpec.from_dict({**SWEEP, "bed": {"count": 20, "seed": 9}}).runs()
    assert {r.scenario["bed.seed"] for r in fixed} == {9}
    other = SweepSpec.from_dict({**SWEEP, "sweep": {"seed": 6, "repeats": 3}}).runs()
    assert not {r.seed for r in other} & {r.seed for r in SweepSpec.from_dict(SWEEP).runs()}


@pytest.mark.parametrize("path", sorted((ROOT / "scenarios").rglob("*.toml")),
                         ids=lambda p: str(p.relative_to(ROOT / "scenarios")))
def test_shipped_files_are_valid(path):
    import tomllib
    document = tomllib.loads(path.read_text())
    if "converge" in document:
        from rockfrag.convergence import load_study
        study = load_study(path)
        assert all(study.sweep_spec(v, "beds").runs() for v in study.varied)
    elif "sweep" in document:
        assert load_sweep_file(path).runs()
    else:
        assert load_scenario(path).seed >= 0


def test_paper_grid_is_the_study():
    spec = load_sweep_file(ROOT / "scenarios" / "paper.toml")
    assert spec.swept == {"block.size": [0.1, 0.2, 0.4, 1.0, 2.0], "drop.height": [1.0, 2.0, 5.0, 10.0, 20.0, 25.0]}
    assert spec.repeats == 20 and spec.fixed["bed.particle_size"] == 0.2
    assert spec.fixed.get("material.preset", "ore") == "ore"
    assert len(spec.runs()) == 600
    # one 2.4 m (12 d) bed per repeat for every D <= 1 m; D = 2 m falls on 3 x 3 mirror tiles of it
    beds = {run.swept["block.size"]: (run.scenario["bed.length"], run.scenario["bed.tile"], run.scenario["bed.count"])
            for run in spec.runs() if run.repeat == 0}
    assert all(beds[size][:2] == (pytest.approx(2.4), None) for size in (0.1, 0.2, 0.4, 1.0))
    assert beds[2.0][:2] == (pytest.approx(7.2), [3, 3]) and -(-beds[2.0][2] // 9) == beds[1.0][2]


def test_rock_shape_defaults_are_the_geometry_defaults():
    from rockfrag.geometry import ROCK_DEFAULTS
    for section in ("bed", "block"):
        for key in (k for k in KEYS if k.section == section and k.name in ROCK_DEFAULTS):
            assert key.default == ROCK_DEFAULTS[key.name], key.dotted
