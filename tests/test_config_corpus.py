"""A corpus of malformed scenario and sweep files: each is rejected with one message naming the key."""
import pytest

from rockfrag.config import ConfigError, SweepSpec, load_scenario, load_sweep_file

# (case, file text, kind, what the one message must contain: key and value as written)
CORPUS = [
    ("negative block size", "[block]\nsize = -1.0", "run", ["block.size", "-1.0", "> 0"]),
    ("zero block size", "[block]\nsize = 0.0", "run", ["block.size", "0.0", "> 0"]),
    ("block size as string", '[block]\nsize = "big"', "run", ["block.size", '"big"', "a number"]),
    ("negative drop height", "[drop]\nheight = -0.5", "run", ["drop.height", "-0.5", ">= 0"]),
    ("nan drop height", "[drop]\nheight = nan", "run", ["drop.height", "nan"]),
    ("infinite drop height", "[drop]\nheight = inf", "run", ["drop.height", "inf"]),
    ("restitution zero", "[material]\nrestitution = 0.0", "run", ["material.restitution", "0.0", "(0, 1]"]),
    ("restitution above one", "[material]\nrestitution = 1.5", "run", ["material.restitution", "1.5", "(0, 1]"]),
    ("negative friction", "[material]\nfriction = -0.1", "run", ["material.friction", "-0.1", ">= 0"]),
    ("poisson ratio 0.5", "[material]\npoisson_ratio = 0.5", "run", ["material.poisson_ratio", "0.5"]),
    ("steel cannot break", '[material]\npreset = "steel"', "run", ["material.preset", '"steel"', "breakage.enabled"]),
    ("unknown preset", '[material]\npreset = "granite"', "run", ["material.preset", '"granite"', '"ore"']),
    ("negative density", "[material]\ndensity = -2930.0", "run", ["material.density", "-2930.0"]),
    ("negative bed particle size", "[bed]\nparticle_size = -0.2", "run", ["bed.particle_size", "-0.2"]),
    ("bed count not integer", "[bed]\ncount = 12.5", "run", ["bed.count", "12.5", "an integer"]),
    ("bed count zero", "[bed]\ncount = 0", "run", ["bed.count", "0"]),
    ("bed count as bool", "[bed]\ncount = true", "run", ["bed.count", "true", "an integer"]),
    ("box shorter than block", "[block]\nsize = 2.0\n[bed]\nlength = 1.0\nwidth = 4.0", "run",
     ["bed.length", "1.0", "block.size"]),
    ("box narrower than block", "[block]\nsize = 2.0\n[bed]\nlength = 4.0\nwidth = 1.5", "run",
     ["bed.width", "1.5", "block.size"]),
    ("count and layer height", "[bed]\ncount = 100\nlayer_height = 0.5", "run", ["bed.layer_height", "bed.count"]),
    ("elongation zero", "[block]\nelongation = 0.0", "run", ["block.elongation", "0.0", "(0, 1]"]),
    ("flatness above one", "[bed]\nflatness = 1.2", "run", ["bed.flatness", "1.2"]),
    ("fractal dimension 3.5", "[block]\nfractal_dimension = 3.5", "run", ["block.fractal_dimension", "3.5", "[2, 3]"]),
    ("max degree float", "[block]\nmax_degree = 15.0", "run", ["block.max_degree", "15.0", "an integer"]),
    ("unknown key with suggestion", "[block]\nsise = 1.0", "run", ["block.sise", "unknown key", '"size"']),
    ("unknown section", "[blok]\nsize = 1.0", "run", ["[blok]", "unknown section", '"block"']),
    ("section as a value", "drop = 10.0", "run", ["drop", "10.0", "table"]),
    ("enabled as string", '[breakage]\nenabled = "yes"', "run", ["breakage.enabled", '"yes"', "true or false"]),
    ("unknown energy partition", '[breakage]\nenergy_partition = "half"', "run",
     ["breakage.energy_partition", '"half"', '"compliance"']),
    ("unknown t10 energy", '[breakage]\nt10_energy = "peak"', "run",
     ["breakage.t10_energy", '"peak"', '"crossing"', '"event_peak"']),
    ("unknown fines policy", '[breakage]\nfines = "lose"', "run",
     ["breakage.fines", '"lose"', '"absorb"', '"book"', '"fragments"']),
    ("unknown newborn loading", '[breakage]\nnewborn_loading = "free"', "run",
     ["breakage.newborn_loading", '"free"', '"adopt"', '"charge"']),
    ("inherited damage above one", "[breakage]\ninherit_damage = 1.5", "run",
     ["breakage.inherit_damage", "1.5", "[0, 1]"]),
    ("unknown generator layout", '[breakage]\ngenerators = "grid"', "run",
     ["breakage.generators", '"grid"', '"shells"', '"uniform"']),
    ("unknown cell weights", '[breakage]\nweights = "random"', "run",
     ["breakage.weights", '"random"', '"targets"', '"equal"']),
    ("strength scale zero", "[breakage]\nstrength_scale = 0.0", "run",
     ["breakage.strength_scale", "0.0", "(0, 1]"]),
    ("min fragment fraction one", "[breakage]\nmin_fragment_fraction = 1.0", "run",
     ["breakage.min_fragment_fraction", "1.0", "(0, 1)"]),
    ("unknown fines policy", '[breakage]\nfines = "drop"', "run", ["breakage.fines", '"drop"', '"absorb"']),
    ("negative after_break", "[breakage]\nafter_break = -1.0", "run", ["breakage.after_break", "-1.0"]),
    ("negative dt", "[solver]\ndt = -1e-6", "run", ["solver.dt", "-1e-06", "> 0"]),
    ("stiffness scale above one", "[solver]\nstiffness_scale = 2.0", "run", ["solver.stiffness_scale", "2.0", "(0, 1]"]),
    ("zero max time", "[solver]\nmax_time = 0.0", "run", ["solver.max_time", "0.0", "> 0"]),
    ("negative threads", "[solver]\nthreads = -2", "run", ["solver.threads", "-2", "[0, 1024]"]),
    ("dt above sample interval", "[solver]\ndt = 0.01\n[output]\nsample_interval = 0.001", "run",
     ["solver.dt", "0.01", "output.sample_interval"]),
    ("sample interval above max time", "[solver]\nmax_time = 0.01\n[output]\nsample_interval = 0.1", "run",
     ["output.sample_interval", "0.1", "solver.max_time"]),
    ("negative vtk interval", "[output]\nvtk_interval = -0.1", "run", ["output.vtk_interval", "-0.1", ">= 0"]),
    ("negative seed", "[run]\nseed = -3", "run", ["run.seed", "-3", "an integer in [0,"]),
    ("list in a scenario", "[drop]\nheight = [1.0, 2.0]", "run", ["drop.height", "[1.0, 2.0]", "sweep files"]),
    ("sweep section in a scenario", "[sweep]\nrepeats = 3", "run", ["[sweep]", "sweep file"]),
    ("sweep list with a bad value", "[block]\nsize = [1.0, -2.0]", "sweep", ["block.size[1]", "-2.0", "> 0"]),
    ("empty sweep list", "[drop]\nheight = []", "sweep", ["drop.height", "[]"]),
    ("repeated sweep values", "[drop]\nheight = [1.0, 1.0]", "sweep", ["drop.height", "repeated"]),
    ("zero repeats", "[sweep]\nrepeats = 0", "sweep", ["sweep.repeats", "0", "[1, 100000]"]),
    ("run seed in a sweep", "[run]\nseed = 4", "sweep", ["run.seed", "4", "[sweep] seed"]),
    ("unsweepable key swept", "[solver]\nthreads = [1, 2]", "sweep", ["solver.threads", "[1, 2]", "cannot be swept"]),
    ("grid point with box smaller than block", "[block]\nsize = [0.5, 3.0]\n[bed]\nlength = 2.0\nwidth = 4.0",
     "sweep", ["bed.length", "2.0", "grid point 1", "block.size = 3.0"]),
    ("unknown sweep key", "[sweep]\nrepeat = 3", "sweep", ["sweep.repeat", "unknown key", '"repeats"']),
    ("block size and volume", "[block]\nsize = 1.0\nvolume = 1.4", "run", ["block.volume", "1.4", "block.size"]),
    ("blocks as a table", "[blocks]\nsize = 1.0", "run", ["blocks", "array of tables", "[[blocks]]"]),
    ("offset of one number", "[[blocks]]\noffset = [1.0]", "run", ["blocks[0].offset", "[1.0]", "a list of 2 numbers"]),
    ("negative block volume", "[[blocks]]\n[[blocks]]\nvolume = -1.0", "run", ["blocks[1].volume", "-1.0", "> 0"]),
    ("unknown key of a block", "[[blocks]]\nhieght = 2.0", "run", ["blocks[0].hieght", "unknown key", '"height"']),
    ("size and volume of a block", "[[blocks]]\nsize = 1.0\nvolume = 0.5", "run",
     ["blocks[0].volume", "0.5", "blocks[0].size"]),
    ("block outside the box", "[bed]\nlength = 2.0\n[[blocks]]\noffset = [1.5, 0.0]\nsize = 0.5", "run",
     ["bed.length", "2.0", "blocks[0]", "[1.5, 0.0]"]),
    ("release after max time", "[solver]\nmax_time = 0.1\n[[blocks]]\nrelease_time = 0.2", "run",
     ["blocks[0].release_time", "0.2", "solver.max_time"]),
    ("unknown ground", '[ground]\ntype = "sand"', "run", ["ground.type", '"sand"', '"plane"']),
    ("slope too steep", "[ground]\ninclination = 85.0", "run", ["ground.inclination", "85.0", "[0, 80]"]),
]


@pytest.mark.parametrize("case,text,kind,expected", CORPUS, ids=[c[0] for c in CORPUS])
def test_malformed_file_is_rejected_with_one_message_naming_the_key(tmp_path, case, text, kind, expected):
    path = tmp_path / "case.toml"
    path.write_text(text + "\n")
    load = load_scenario if kind == "run" else load_sweep_file
    with pytest.raises(ConfigError) as info:
        load(path)
    problems = info.value.problems
    assert len(problems) == 1, problems
    for fragment in expected:
        assert fragment in problems[0], (fragment, problems[0])
    assert str(path) in str(info.value)


def test_corpus_is_large_enough():
    assert len(CORPUS) >= 30


def test_every_problem_of_a_file_is_reported_at_once(tmp_path):
    path = tmp_path / "many.toml"
    path.write_text("[block]\nsize = -1.0\nshape = 2\n[drop]\nheight = -3.0\n[material]\nrestitution = 2.0\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    named = [p.split(" ")[0] for p in info.value.problems]
    assert named == ["block.size", "block.shape", "drop.height", "material.restitution"]


def test_malformed_toml_and_missing_file_are_one_message(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[block\nsize = 1\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    assert len(info.value.problems) == 1 and "not valid TOML" in info.value.problems[0]
    with pytest.raises(ConfigError, match="no such file"):
        load_scenario(tmp_path / "absent.toml")


def test_config_error_is_a_value_error():
    with pytest.raises(ValueError):
        SweepSpec.from_dict({"drop": {"height": -1.0}})
