"""The one scenario schema: every key of a scenario file, its type, default, unit and range.

A scenario file (TOML) has the sections below; a key is named after the quantity it holds
(``[block] size``, ``[bed] particle_size``, ``[drop] height``) and its value is in SI units.
``None`` as a default means "derived", and the ``doc`` of the key says from what. The
validation (:mod:`rockfrag.config.validate`), the sweep expansion
(:mod:`rockfrag.config.grid`) and the documentation table (``docs/scenarios.md``, checked by a
test against :func:`rockfrag.config.docs.markdown_table`) all read this table and nothing else.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    """An interval of allowed numbers; ``None`` bounds are open-ended."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def contains(self, x: float) -> bool:
        """Whether ``x`` (finite) lies in the interval."""
        if not math.isfinite(x):
            return False
        if self.low is not None and (x < self.low or (self.low_open and x == self.low)):
            return False
        if self.high is not None and (x > self.high or (self.high_open and x == self.high)):
            return False
        return True

    def text(self) -> str:
        """The interval as a reader sees it, e.g. ``> 0`` or ``in (0, 1]``."""
        lo = None if self.low is None else _number(self.low)
        hi = None if self.high is None else _number(self.high)
        if lo is not None and hi is not None:
            return f"in {'(' if self.low_open else '['}{lo}, {hi}{')' if self.high_open else ']'}"
        if lo is not None:
            return f"{'>' if self.low_open else '>='} {lo}"
        if hi is not None:
            return f"{'<' if self.high_open else '<='} {hi}"
        return "any finite number"


def _number(x: float) -> str:
    return str(x) if isinstance(x, int) else f"{x:g}"


POSITIVE = Range(0.0, None, low_open=True)
NON_NEGATIVE = Range(0.0, None)
UNIT_OPEN_CLOSED = Range(0.0, 1.0, low_open=True)


@dataclass(frozen=True)
class Key:
    """One scenario key: ``section.name``, its type, default, unit, meaning and allowed values.

    ``kind`` is one of ``float``, ``int``, ``bool``, ``str``. ``range`` bounds numbers,
    ``choices`` lists the allowed strings. ``nullable`` keys may be omitted to get the derived
    default described in ``doc`` (TOML has no null: leaving the key out is the only way).
    ``length`` makes the value a list of that many numbers (a vector, e.g. an offset).
    ``recorded_when_given`` keys (added with several blocks and the ground) enter result.json's
    ``inputs`` only when their section is given in the file, so that files of scenarios that do
    not use them stay what they were.
    """

    section: str
    name: str
    kind: type
    default: object
    unit: str
    doc: str
    range: Range | None = None
    choices: tuple[str, ...] | None = None
    nullable: bool = False
    sweepable: bool = True
    length: int | None = None
    recorded_when_given: bool = False

    @property
    def dotted(self) -> str:
        """``section.name``, the key's name in messages, sweeps and ``runs.parquet``."""
        return f"{self.section}.{self.name}"

    def allowed(self) -> str:
        """What values are allowed, for error messages and the docs."""
        kind = {float: "a number", int: "an integer", bool: "true or false", str: "a string"}[self.kind]
        if self.length is not None:
            items = "integers" if self.kind is int else "numbers"
            return f"a list of {self.length} {items}" + (f", each {self.range.text()}" if self.range else "")
        if self.choices is not None:
            return "one of " + ", ".join(f'"{c}"' for c in self.choices)
        if self.range is not None:
            return f"{kind} {self.range.text()}"
        return kind


def _shape_keys(section: str, what: str) -> list[Key]:
    """The rock-shape parameters of spec §2 (``rockfrag_core::geometry::RockParams``) of ``what``."""
    return [
        Key(section, "fractal_dimension", float, 2.3, "-",
            f"fractal dimension D_f of the {what} surfaces (spectral decay |c_n| ∝ n^-(4 - D_f))",
            Range(2.0, 3.0)),
        Key(section, "roughness", float, 0.1, "-", f"RMS relative deviation of the {what} radius "
            "from harmonic degrees 2..N", Range(0.0, 0.5)),
        Key(section, "elongation", float, 0.8, "-", f"intermediate/long axis ratio b/a of the {what}",
            UNIT_OPEN_CLOSED),
        Key(section, "flatness", float, 0.8, "-", f"short/intermediate axis ratio c/b of the {what}",
            UNIT_OPEN_CLOSED),
        Key(section, "max_degree", int, 15, "-", f"highest spherical-harmonic degree N of the {what}",
            Range(2, 40)),
        Key(section, "max_vertices", int, 60, "-", f"most hull vertices of the {what} after "
            "simplification", Range(8, 1000)),
    ]


#: The names of the shape keys (``[bed]``, ``[block]``, ``[[blocks]]``).
SHAPE_NAMES: tuple[str, ...] = tuple(k.name for k in _shape_keys("block", "block"))

#: Sections in file order, with what each holds (the docs' headings).
SECTIONS: dict[str, str] = {
    "run": "the run itself",
    "material": "the rock material (bed and block); walls are steel",
    "bed": "the container and the bed of rocks of size d",
    "block": "the falling block of size D (with `[[blocks]]`: the defaults of every block)",
    "blocks": "several blocks, one `[[blocks]]` table each (not sweepable); without it the run has "
              "the one block of `[block]`",
    "ground": "what the blocks fall onto: the bed of rocks, or a rigid plane (optionally inclined)",
    "drop": "the drop",
    "breakage": "the breakage model (spec §4); its constants (S, d_ref, E_min,ref, A, t_n) are the "
                "material preset's",
    "solver": "time step, stiffness, end conditions",
    "output": "what a run records besides result.json, fragments.parquet and timeseries.parquet",
    "sweep": "only in sweep files: the sweep seed and the repeats per grid point",
}

#: Every key of a scenario or sweep file, in documentation order.
KEYS: tuple[Key, ...] = (
    Key("run", "seed", int, 0, "-", "run seed: every random stream of the run derives from it "
        "(overridden by `--seed`; in a sweep derived from the sweep seed, see docs/scenarios.md)",
        Range(0, 2**64 - 1), sweepable=False),
    Key("material", "preset", str, "ore", "-", "named material whose constants are the defaults below",
        choices=("ore", "steel")),
    Key("material", "density", float, None, "kg/m³", "density ρ (default: the preset's, ore 2930)",
        POSITIVE, nullable=True),
    Key("material", "young_modulus", float, None, "Pa", "Young's modulus E (default: the preset's, ore 52e9)",
        POSITIVE, nullable=True),
    Key("material", "poisson_ratio", float, None, "-", "Poisson's ratio ν (default: the preset's, ore 0.25)",
        Range(-1.0, 0.5, low_open=True, high_open=True), nullable=True),
    Key("material", "friction", float, None, "-", "Coulomb friction coefficient μ (default: the "
        "preset's, ore 0.59)", NON_NEGATIVE, nullable=True),
    Key("material", "restitution", float, None, "-", "normal coefficient of restitution ε (default: "
        "the preset's, ore 0.38)", UNIT_OPEN_CLOSED, nullable=True),
    Key("bed", "particle_size", float, 0.2, "m", "bed rock size d (volume-equivalent diameter)", POSITIVE),
    Key("bed", "length", float, None, "m", "box length along x (default: max(bed.span[0]·bed.particle_size, "
        "bed.span[1]·block.size), with bed.tile_cell rounded up to an odd number of cells)", POSITIVE,
        nullable=True),
    Key("bed", "width", float, None, "m", "box width along y (default: as bed.length)", POSITIVE,
        nullable=True),
    Key("bed", "span", float, [10.0, 3.0], "d, D", "[a, b]: the derived box side max(a·d, b·D) "
        "(d = bed.particle_size, D = the largest block's size, plus the blocks' spread); a box of "
        "bed.span[0]·d is shared by every block size below bed.span[0]·d/bed.span[1]", POSITIVE, length=2, sweepable=False, recorded_when_given=True),
    Key("bed", "count", int, None, "-", "number of bed rocks N (default: from bed.layer_height)",
        Range(1, 10**7), nullable=True),
    Key("bed", "layer_height", float, None, "m", "bed thickness that sets N = ceil(0.6·L·W·H / (π d³/6)) "
        "(packing fraction 0.6 assumed; default 3·bed.particle_size; not with bed.count)", POSITIVE,
        nullable=True),
    Key("bed", "tile", int, None, "-", "[nx, ny]: make the bed by mirror tiling: deposit a cell "
        "bed.length/nx × bed.width/ny with ceil(bed.count/(nx·ny)) rocks, repeat it nx × ny times by "
        "mirror images across its side walls, relax and hold the whole (docs/scenarios.md, \"Beds of the study's size\"; default: one "
        "deposition of the whole bed)", Range(1, 1000), nullable=True, sweepable=False, length=2,
        recorded_when_given=True),
    Key("bed", "tile_cell", float, None, "m", "mirror tiling by cell size: bed.tile = the odd "
        "numbers nearest to bed.length/tile_cell and bed.width/tile_cell ([1, 1]: one deposition; "
        "a side derived from bed.span is first rounded up to an odd number of cells), "
        "so that the cell itself lies under the block; the cell of an n x n bed is then the bed of one cell with the same "
        "seed, so beds of several sizes share their rocks (default: no tiling by size; not with "
        "bed.tile)", POSITIVE,
        nullable=True, recorded_when_given=True),
    Key("bed", "periodic", bool, False, "-", "periodic lateral boundaries of periods bed.length × "
        "bed.width instead of the box's side walls, in the deposition and the impact (a cell of an unbounded "
        "bed: no wall effects); with bed.tile or bed.tile_cell the periodic cell is tiled by translation, "
        "exactly, with its contact history (docs/scenarios.md, \"Periodic beds\")",
        recorded_when_given=True),
    Key("bed", "start_asleep", bool, False, "-", "the bed rocks start asleep with the forces of their "
        "contacts: not integrated until an awake body faster than solver.wake_speed touches one or it is "
        "pushed off balance (solver.sleep_wake) (false: they start awake)",
        recorded_when_given=True),
    Key("bed", "contact_history", bool, None, "-", "relax the deposited bed once more with its contacts' "
        "tangential springs kept (rockfrag.bed.rest_bed, cached beside the bed) and load it with them, so "
        "that it starts in balance where it stopped (false: positions only, each rock out of balance by "
        "the friction that held it, ringing at ~1 cm/s once awake; default: as bed.start_asleep)",
        nullable=True, recorded_when_given=True),
    *_shape_keys("bed", "bed rocks"),
    Key("bed", "seed", int, None, "-", "bed seed (default: derived from the run seed; in a sweep from "
        "the sweep seed and the repeat, so all grid points of a repeat share a bed)",
        Range(0, 2**64 - 1), nullable=True),
    Key("bed", "cache_dir", str, None, "-", "folder of settled beds, reused by their inputs (default: "
        "$ROCKFRAG_CACHE or ~/.cache/rockfrag/beds; in a sweep SWEEP_DIR/beds)", nullable=True,
        sweepable=False),
    Key("block", "size", float, 1.0, "m", "block size D (volume-equivalent diameter)", POSITIVE),
    Key("block", "volume", float, None, "m³", "block volume V instead of block.size: D = (6V/π)^(1/3) "
        "(default: from block.size; not with block.size)", POSITIVE, nullable=True,
        recorded_when_given=True),
    *_shape_keys("block", "block"),
    Key("ground", "type", str, "bed", "-", "\"bed\": the bed of rocks of [bed] in its box; \"plane\": a "
        "rigid plane of the rock material through the origin, no box (the [bed] keys are unused)",
        choices=("bed", "plane"), recorded_when_given=True),
    Key("ground", "inclination", float, 0.0, "°", "dip of the plane (ground.type = \"plane\"): it "
        "descends towards +x, normal (sin θ, 0, cos θ)", Range(0.0, 80.0), recorded_when_given=True),
    Key("drop", "height", float, 10.0, "m", "drop height h (air gap): impact velocity sqrt(2 g h)",
        NON_NEGATIVE),
    Key("drop", "clearance", float, 0.01, "-", "gap between the block's lowest and the bed's highest "
        "point at t = 0, as a fraction of block.size", Range(0.0, 1.0, low_open=True)),
    Key("drop", "gravity", float, 9.81, "m/s²", "gravitational acceleration g", POSITIVE),
    Key("breakage", "enabled", bool, True, "-", "whether the block (and its fragments) can break"),
    Key("breakage", "energy_partition", str, "compliance", "-", "how a contact's loading work is "
        "shared: in proportion to compliance, or in full to each body", choices=("compliance", "full")),
    Key("breakage", "min_fragment_fraction", float, 0.05, "-", "smallest simulated fragment, as a "
        "fraction of the parent size", Range(0.0, 1.0, low_open=True, high_open=True)),
    Key("breakage", "fines", str, "absorb", "-", "material finer than the smallest fragment: "
        "\"absorb\" shares it out to the fragments, \"book\" reports it as fines mass (fragments "
        "shrunk), \"fragments\" cuts it into fragments at the minimum size (docs/fragmentation.md)",
        choices=("absorb", "book", "fragments")),
    Key("breakage", "t10_energy", str, "event_peak", "-", "energy that sets t10 and the progeny: E_cum "
        "at the instant P(E_cum) first exceeds U (\"crossing\"), or at the peak of the stressing event "
        "that broke the body, the body breaking when it starts to unload (\"event_peak\")",
        choices=("crossing", "event_peak")),
    Key("breakage", "newborn_loading", str, "adopt", "-", "how fragments enter the overlaps they are "
        "born into: adopted without loading work (\"adopt\"), or charged with its loading work ½ K δ² "
        "as E_cum (\"charge\")", choices=("adopt", "charge")),
    Key("breakage", "inherit_damage", float, 0.0, "-", "share of the parent's E_cum a fragment starts "
        "with (0: fresh)", Range(0.0, 1.0)),
    Key("breakage", "strength_scale", float, 1.0, "-", "conditional sampling of the blocks' breakage: "
        "strengths U·s instead of U, so a block whose largest P over the run is P_j <= s breaks with "
        "probability P_j/s and the broken blocks sample the broken population s/mean(P) times "
        "faster (1: off; P is then not the fraction broken; docs/fragmentation.md)",
        Range(0.0, 1.0, low_open=True)),
    Key("breakage", "generators", str, "shells", "-", "Laguerre generators of the fragments: in volume "
        "shells around the contact point, smallest fragments nearest (\"shells\"), or uniform in the "
        "parent (\"uniform\")", choices=("shells", "uniform")),
    Key("breakage", "weights", str, "targets", "-", "Laguerre weights: the targets' r² iterated to the "
        "target volumes (\"targets\"), or all zero, a Voronoi tessellation (\"equal\")",
        choices=("targets", "equal")),
    Key("breakage", "probe", bool, False, "-", "probe mode: record E_cum and P but never break"),
    Key("breakage", "bed_breakable", bool, False, "-", "whether bed rocks can break too"),
    Key("breakage", "check_invariants", bool, False, "-", "check at every breakage that mass, volume, "
        "linear and angular momentum are conserved to 1e-12 relative; a miss stops the run with an error "
        "naming the quantity (docs/reliability.md)"),
    Key("breakage", "after_break", float, 0.02, "s", "simulated time kept after the first breakage "
        "(fragments may break again)", NON_NEGATIVE),
    Key("solver", "dt", float, None, "s", "time step (default: automatic, "
        "c·sqrt(m_min/K_max))", POSITIVE, nullable=True),
    Key("solver", "time_step_safety", float, 0.2, "-", "c of the automatic time step",
        Range(0.0, 1.0, low_open=True)),
    Key("solver", "stiffness_scale", float, 1.0, "-", "contact stiffness softening f_s (K = f_s E L)",
        UNIT_OPEN_CLOSED),
    Key("solver", "contact_energy", str, "depth", "-", "how two rocks' overlap and force are formed "
        "(rockfrag_core::contact::ContactEnergy): \"depth\", the penetration depth pushed at the clipped "
        "points' weighted centre (not conservative: resting rocks can creep); \"smooth\", the smooth "
        "maximum of the clipped depths; \"volume\", the thickness of the rocks' intersection pushed as "
        "the exact gradient of its energy, with a twisting friction (conservative, but its rocking is "
        "barely damped; its narrow phase costs 5 to 9 times depth's, bench/RESULTS.md); \"manifold\", "
        "each clipped point below the reference face with its own Walton–Braun history and an area "
        "weight (a face pressed flat is one spring; a landing edge of a rocking rock is a loading). "
        "The bed is deposited with it too (it enters the bed cache's key when not \"depth\")",
        choices=("depth", "smooth", "volume", "manifold"), recorded_when_given=True),
    Key("solver", "max_time", float, 0.5, "s", "simulated time after which the run stops "
        "(end_reason max_time)", POSITIVE),
    Key("solver", "rest_speed", float, 0.05, "m/s", "the block and its large fragments are at rest "
        "when all are slower than this", POSITIVE),
    Key("solver", "decided_window", float, 0.0, "s", "end the run (end_reason decided) once, after "
        "the first contact, no tracked body's E_cum has grown for this long and each has ½|v|² below "
        "its E_min (0: off)", NON_NEGATIVE),
    Key("solver", "tracked_fraction", float, 0.2, "-", "fragments at least this fraction of "
        "block.size count for the end conditions", UNIT_OPEN_CLOSED),
    Key("solver", "sleep_speed", float, 1e-3, "m/s", "a body slower than this (translation, and angular "
        "speed times its bounding radius) for solver.sleep_duration is put to sleep: not integrated, "
        "its contacts with other sleepers frozen (rockfrag_core::dynamics::sleep)", POSITIVE,
        recorded_when_given=True),
    Key("solver", "sleep_duration", float, 0.02, "s", "how long a body must stay below solver.sleep_speed "
        "before it sleeps", POSITIVE, recorded_when_given=True),
    Key("solver", "wake_speed", float, 1e-2, "m/s", "an awake body faster than this wakes the sleepers it "
        "touches", POSITIVE, recorded_when_given=True),
    Key("solver", "sleep_wake", str, "force", "-", "how a sleeper is judged pushed off balance: \"force\", "
        "its contact force or torque now differs from its balance by half its weight (or weight times "
        "radius); \"impulse\", the impulse of that difference since it fell asleep would move it "
        "faster than solver.wake_speed (an impact's elastic wave through a stiff bed then wakes only "
        "the rocks it moves: docs/scenarios.md, \"Sleeping beds\")",
        choices=("force", "impulse"), recorded_when_given=True),
    Key("solver", "threads", int, 0, "-", "engine threads of a run (0: all cores; every sweep worker "
        "uses 1; RAYON_NUM_THREADS, when set, wins)",
        Range(0, 1024), sweepable=False),
    Key("output", "sample_interval", float, 2e-4, "s", "simulated time between timeseries rows "
        "(and end-condition checks)", POSITIVE),
    Key("output", "vtk_interval", float, 0.0, "s", "simulated time between VTK frames in vtk/ "
        "(0: no VTK)", NON_NEGATIVE),
    Key("output", "contacts_interval", float, 0.0, "s", "simulated time between contact (force "
        "chain) snapshots contacts_<k>.parquet (0: none)", NON_NEGATIVE),
    Key("sweep", "seed", int, 0, "-", "sweep seed: run seeds derive from it (sweep files only)",
        Range(0, 2**64 - 1), sweepable=False),
    Key("sweep", "repeats", int, 1, "-", "runs per grid point, each with its own seed (sweep files only)",
        Range(1, 100000), sweepable=False),
)

#: ``section.name`` -> Key.
BY_NAME: dict[str, Key] = {k.dotted: k for k in KEYS}

#: The keys of one ``[[blocks]]`` table. A key left out takes the value of ``[block]`` (size or
#: volume, shape), ``[drop]`` (height) or the default below.
BLOCK_KEYS: tuple[Key, ...] = (
    Key("blocks", "size", float, None, "m", "block size D (default: block.size or block.volume; not "
        "with volume)", POSITIVE, nullable=True),
    Key("blocks", "volume", float, None, "m³", "block volume V: D = (6V/π)^(1/3) (default: from "
        "size; not with size)", POSITIVE, nullable=True),
    *(Key("blocks", k.name, k.kind, None, k.unit, k.doc + f" (default: block.{k.name})", k.range,
          nullable=True) for k in _shape_keys("block", "block")),
    Key("blocks", "offset", float, None, "m", "[x, y] of the block's centre (default: the blocks "
        "in a row along x, centred on 0, 1.5·D_max apart)", length=2, nullable=True),
    Key("blocks", "height", float, None, "m", "drop height h: the block starts moving down at "
        "sqrt(2 g h) (default: drop.height)", NON_NEGATIVE, nullable=True),
    Key("blocks", "horizontal_velocity", float, None, "m/s", "[vx, vy] added to the fall (default "
        "[0, 0])", length=2, nullable=True),
    Key("blocks", "angular_velocity", float, None, "rad/s", "[ωx, ωy, ωz] spin at release "
        "(default [0, 0, 0])", length=3, nullable=True),
    Key("blocks", "release_time", float, None, "s", "simulated time at which the block enters, its "
        "lowest point drop.clearance·D above the highest body or ground under it (default 0: all "
        "blocks together; later times release them one after another)", NON_NEGATIVE,
        nullable=True),
)

#: Most ``[[blocks]]`` tables in one file.
MAX_BLOCKS = 64


def keys_of(section: str) -> list[Key]:
    """The keys of one section, in schema order."""
    return [k for k in KEYS if k.section == section]

