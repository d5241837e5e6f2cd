"""One impact run (spec §1): ``rockfrag.run(scenario, out=None, seed=None) -> RunResult``.

Deposits (or loads from the bed cache) the bed, or lays a rigid plane (``ground.type``),
places the block centred above it with its lowest point ``drop.clearance·D`` above the highest
bed point and the velocity sqrt(2 g h) downwards, simulates in steps of
``output.sample_interval`` until the outcome is decided, and writes the files of
docs/results.md. With ``[[blocks]]`` every block is placed so (:mod:`rockfrag.blocks`), those
with a later ``release_time`` enter then, and each block's fragments are followed by its
:class:`rockfrag.blocks.Lineage`. End conditions, checked at every sample (``end_reason``):

- ``broke``: ``breakage.after_break`` seconds after the first breakage of the block (of
  several blocks: after the last block's first breakage, once every block has broken);
- ``at_rest``: after the first contact every tracked body (the block, or its fragments of at
  least ``solver.tracked_fraction·D``) is slower than ``solver.rest_speed``;
- ``rebounded``: after the first contact no tracked body touches anything and each has a
  specific kinetic energy ½|v|² below its minimum specific energy E_min(size): no later
  landing can add to its cumulative energy, the outcome is decided;
- ``decided`` (with ``solver.decided_window`` W > 0): after the first contact no tracked
  body's E_cum has grown for W seconds and each has ½|v|² below its E_min(size). E_cum grows
  only with loading work above E_min (spec §4), which a tracked body's own kinetic energy can
  no longer supply; what the still-moving bed could add is what W is for (docs/results.md).
- ``max_time``: ``solver.max_time`` reached.

Several blocks are decided only once all are released; "tracked" takes each fragment's own
block size D.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd

from rockfrag import breakage as _breakage
from rockfrag._core import __version__
from rockfrag.bed import Bed, deposit_bed, rest_bed
from rockfrag.blocks import Lineage, block_pose, block_shape, block_velocity, ground_normal, highest_under
from rockfrag.config import Scenario, derive_seed
from rockfrag.config.scenario import nest
from rockfrag.config.schema import BY_NAME, SHAPE_NAMES
from rockfrag.material import Material
from rockfrag.results import (CONTACT_COLUMNS, FRAGMENT_COLUMNS, SCHEMA_VERSION, TIMESERIES_COLUMNS,
                              check_writable, write_json, write_parquet)
from rockfrag.simulation import Simulation

_MATERIAL_KEYS = ("density", "young_modulus", "poisson_ratio", "friction", "restitution")


@dataclass
class RunResult:
    """What a run produced: ``result`` is result.json, ``fragments`` and ``timeseries`` the tables."""

    result: dict
    fragments: pd.DataFrame
    timeseries: pd.DataFrame
    path: Path | None = None

    @property
    def outcome(self) -> dict:
        return self.result["outcome"]

    @property
    def broke(self) -> bool:
        """Whether the block broke."""
        return bool(self.outcome["broke"])

    @property
    def t_imp(self) -> float | None:
        """Time of the block's first contact, s (None if it never touched)."""
        return self.outcome["t_imp"]

    @property
    def t_frac(self) -> float | None:
        """Time of the block's first breakage, s (None if it did not break)."""
        return self.outcome["t_frac"]

    @property
    def p_run(self) -> float:
        """The run's breakage probability P(E_cum) at the end."""
        return self.outcome["p_run"]

    @property
    def end_reason(self) -> str:
        return self.outcome["end_reason"]

    @property
    def seed(self) -> int:
        return int(self.result["seed"])


# -- building the run ------------------------------------------------------------------------
def rock_material(scenario: Scenario) -> Material:
    """The rock material: the preset with the given constants and the solver's stiffness scale."""
    preset = Material.ore() if scenario["material.preset"] == "ore" else Material.steel()
    changes = {k: scenario[f"material.{k}"] for k in _MATERIAL_KEYS if scenario[f"material.{k}"] is not None}
    return preset.replace(stiffness_scale=scenario["solver.stiffness_scale"], **changes)


def wall_material(scenario: Scenario) -> Material:
    """The box walls: steel with the solver's stiffness scale."""
    return Material.steel().replace(stiffness_scale=scenario["solver.stiffness_scale"])


def breakage_params(scenario: Scenario) -> _breakage.BreakageParams | None:
    """The breakage constants of the material preset (the ore's; steel has none)."""
    return _breakage.BreakageParams.ore() if scenario["material.preset"] == "ore" else None


def rock_params(scenario: Scenario, section: str) -> dict:
    """The shape parameters of the ``bed`` or ``block`` rocks."""
    return {k: scenario[f"{section}.{k}"] for k in SHAPE_NAMES}


def bed_seed(scenario: Scenario) -> int:
    """``bed.seed``, or derived from the run seed when not given."""
    given = scenario["bed.seed"]
    return int(given) if given is not None else derive_seed("bed", scenario.seed)


def default_cache_dir() -> Path:
    """$ROCKFRAG_CACHE, or ~/.cache/rockfrag/beds."""
    return Path(os.environ.get("ROCKFRAG_CACHE") or Path.home() / ".cache" / "rockfrag" / "beds")


def deposit(scenario: Scenario, cache_dir: str | os.PathLike | None = None, progress=None) -> Bed | None:
    """The scenario's settled bed, deposited or loaded from ``cache_dir`` (default: bed.cache_dir
    or :func:`default_cache_dir`), with its contact history (:func:`rockfrag.bed.rest_bed`) if
    bed.contact_history (default: bed.start_asleep); None on a plane ground."""
    if scenario["ground.type"] == "plane":
        return None
    cache = cache_dir or scenario["bed.cache_dir"] or default_cache_dir()
    bed = deposit_bed(scenario["bed.count"], scenario["bed.particle_size"], scenario["bed.length"],
                      scenario["bed.width"], rock_material(scenario), bed_seed(scenario),
                      wall_material=wall_material(scenario), gravity=scenario["drop.gravity"],
                      rock_params=rock_params(scenario, "bed"), cache_dir=cache, progress=progress,
                      tile=scenario["bed.tile"], contact_energy=scenario["solver.contact_energy"],
                      periodic=scenario["bed.periodic"])
    history = scenario["bed.contact_history"]
    if history if history is not None else scenario["bed.start_asleep"]:
        return rest_bed(bed, cache, progress)
    return bed


def resolved_inputs(scenario: Scenario) -> dict:
    """Every key of the scenario with its value, material and breakage constants filled in;
    with ``[[blocks]]`` also ``blocks``, every block resolved. Keys recorded only when given
    (``Key.recorded_when_given``) are left out unless a key of that kind in their section is
    given."""
    given = scenario.given
    used = {BY_NAME[k].section for k in given if k in BY_NAME and BY_NAME[k].recorded_when_given}
    values = {k: v for k, v in scenario.values.items()
              if not BY_NAME[k].recorded_when_given or BY_NAME[k].section in used}
    material = rock_material(scenario)
    for k in _MATERIAL_KEYS:
        values[f"material.{k}"] = getattr(material, k)
    params = breakage_params(scenario)
    constants = None if params is None else {
        "selection": params.selection, "reference_size": params.reference_size,
        "min_energy_ref": params.min_energy_ref, "max_t10": params.max_t10, "tn": params.tn}
    values["bed.seed"] = bed_seed(scenario)
    if scenario.several_blocks:
        values["blocks"] = scenario.blocks
    inputs = nest(values)
    inputs["breakage"]["constants"] = constants
    return inputs


def _add_ground(sim: Simulation, scenario: Scenario, bed: Bed | None, rock: Material) -> None:
    """The bed in its box (walls 3·D_max above the bed), or the rigid plane of rock."""
    if bed is None:
        sim.add_plane((0.0, 0.0, 0.0), tuple(ground_normal(scenario)), rock)
        return
    size = max(b["size"] for b in scenario.blocks)
    sim.add_bed(bed, rock, wall_height=bed.height + 3.0 * size, breakable=scenario["breakage.bed_breakable"],
                asleep=scenario["bed.start_asleep"])


def _release(sim: Simulation, scenario: Scenario, block: dict, rock: Material,
             base: Callable[[float], float | None]) -> int:
    """Add ``block`` to the simulation, its lowest point above ``base(r)`` (a height for the
    block's bounding radius r, or None) and the ground; return its id."""
    local, rotation = block_shape(scenario, block)
    _check_fits(scenario, block, rotation.apply(local))
    radius = float(np.linalg.norm(local, axis=1).max())
    orientation, position = block_pose(scenario, block, local, rotation, base(radius))
    return int(sim.add_body(local, rock, position, orientation, velocity=block_velocity(scenario, block),
                            angular_velocity=tuple(block["angular_velocity"]), breakable=True))


def _check_fits(scenario: Scenario, block: dict, turned: np.ndarray) -> None:
    """ConfigError unless the block at its drawn orientation (vertices ``turned`` about its
    centroid) and offset clears the box walls of a bed: an elongated or flat block can be
    several times its size long (a wall overlapped at t = 0 pushes it out with energy from
    nowhere: found by bench/campaign.py, docs/reliability.md)."""
    if ground_normal(scenario) is not None:
        return
    from rockfrag.config import ConfigError
    half = np.array([scenario["bed.length"], scenario["bed.width"]]) / 2
    reach = np.abs(turned[:, :2] + np.asarray(block["offset"], dtype=float)).max(axis=0)
    if (reach < half).all():
        return
    name = f"block {block['index']}" if scenario.several_blocks else "the block"
    raise ConfigError([f"{name} (size {block['size']:g} m, elongation {block['elongation']:g}, flatness "
                       f"{block['flatness']:g}, roughness {block['roughness']:g}) reaches {reach[0]:.4g} m along x and "
                       f"{reach[1]:.4g} m along y from the box centre at its drawn orientation: it does not fit in the box "
                       f"(bed.length = {scenario['bed.length']:.4g} m, bed.width = {scenario['bed.width']:.4g} m); "
                       "give a larger bed.length and bed.width, or a rounder block"], scenario.source)


# -- running ----------------------------------------------------------------------------------
def run(scenario: Scenario, out: str | os.PathLike | None = None, seed: int | None = None, *,
        progress: bool = True, cache_dir: str | os.PathLike | None = None) -> RunResult:
    """Run one impact and, with ``out``, write its files there (docs/results.md).

    Parameters
    ----------
    scenario : Scenario
        From :func:`rockfrag.load_scenario`.
    out : path, optional
        Run directory; created if needed. Every file is written to a temporary name and renamed.
    seed : int, optional
        Replaces ``run.seed``.
    progress : bool
        Show progress bars (bed deposition, simulated time).
    cache_dir : path, optional
        Bed cache folder (default: ``bed.cache_dir``, $ROCKFRAG_CACHE or ~/.cache/rockfrag/beds).
    """
    if seed is not None:
        scenario = scenario.replace({"run.seed": int(seed)})
    _engine_threads(scenario["solver.threads"])
    if out is not None:
        check_writable(out)        # before the bed and the simulation, not after them
    start = time.perf_counter()
    bed = deposit(scenario, cache_dir, _deposit_bar() if progress else None)
    sim = Simulation(gravity=(0.0, 0.0, -scenario["drop.gravity"]), dt=scenario["solver.dt"],
                     time_step_safety=None if scenario["solver.dt"] is not None else scenario["solver.time_step_safety"],
                     contact_energy=scenario["solver.contact_energy"])
    sim.configure_sleep(speed=scenario["solver.sleep_speed"], duration=scenario["solver.sleep_duration"],
                        wake_speed=scenario["solver.wake_speed"], wake_by=scenario["solver.sleep_wake"])
    rock = rock_material(scenario)
    _add_ground(sim, scenario, bed, rock)
    base = bed.height if bed is not None else None
    first = [b for b in scenario.blocks if b["release_time"] == 0.0]
    ids = {b["index"]: _release(sim, scenario, b, rock, lambda radius: base) for b in first}
    v_imp = math.sqrt(2.0 * scenario["drop.gravity"] * scenario["drop.height"])
    _enable_breakage(sim, scenario, ids[min(ids)] if ids else None)
    directory = Path(out) if out is not None else None
    if directory is not None:
        directory.mkdir(parents=True, exist_ok=True)
    later = [b for b in scenario.blocks if b["release_time"] > 0.0]
    observer = _Observer(sim, scenario, ids, directory,
                         _Releases(sim, scenario, later, rock, ground_base=base))
    failure = None
    try:
        observer.simulate(progress)
    except ValueError as err:  # the engine refused a step (e.g. a fixed dt above the bound of small fragments)
        failure = f"the engine stopped at t = {sim.time:.6g} s: {err}"
        if scenario["solver.dt"] is not None:
            failure += f" (solver.dt = {scenario['solver.dt']} s; leave it unset for the automatic step)"
    result = observer.result(resolved_inputs(scenario), v_imp, time.perf_counter() - start)
    fragments, timeseries = observer.fragments(), observer.timeseries()
    if failure is not None:
        result.update(status="failed", error=failure)
    if directory is not None:
        write_parquet(directory / "fragments.parquet", fragments)
        write_parquet(directory / "timeseries.parquet", timeseries)
        write_json(directory / "result.json", result)
    if failure is not None:
        raise RunError(failure + (f" (what was recorded is in {directory})" if directory is not None else ""))
    return RunResult(result, fragments, timeseries, directory)


class RunError(RuntimeError):
    """A run the engine could not finish; its files (``status = "failed"``) hold what was recorded."""


def _enable_breakage(sim: Simulation, scenario: Scenario, block_id: int | None) -> None:
    """The breakage model of spec §4 with the scenario's settings, following the (first) block's E_cum.

    With ``breakage.enabled = false`` the model runs in probe mode (E_cum and P recorded, nothing
    breaks), so every run reports its E_cum and P_run."""
    sim.enable_breakage(seed=derive_seed("breakage", scenario.seed),
                        energy_partition=scenario["breakage.energy_partition"],
                        min_fragment_fraction=scenario["breakage.min_fragment_fraction"],
                        fines=scenario["breakage.fines"],
                        probe=scenario["breakage.probe"] or not scenario["breakage.enabled"],
                        inherit_damage=scenario["breakage.inherit_damage"],
                        check_invariants=scenario["breakage.check_invariants"],
                        t10_energy=scenario["breakage.t10_energy"],
                        newborn_loading=scenario["breakage.newborn_loading"],
                        generators=scenario["breakage.generators"], weights=scenario["breakage.weights"],
                        strength_scale=scenario["breakage.strength_scale"])
    if block_id is not None:
        sim.track_breakage(block_id)


def _engine_threads(threads: int) -> None:
    """Ask for ``threads`` engine threads (0: all cores) unless RAYON_NUM_THREADS is set; the
    engine's thread pool reads it when first used, so this counts in a fresh process only
    (``rockfrag run``; sweep workers use 1)."""
    if threads > 0:
        os.environ.setdefault("RAYON_NUM_THREADS", str(threads))


def _deposit_bar():
    """A progress callback for the bed deposition (tqdm, one line per stage)."""
    from tqdm import tqdm

    bar = tqdm(desc="bed", unit=" checks", leave=False)

    def report(state: dict) -> None:
        bar.set_postfix(stage=state.get("stage"), kinetic=f"{state.get('kinetic_ratio', 0):.1e}",
                        drift=f"{state.get('drift_speed', 0):.1e} m/s", refresh=False)
        bar.update(1)
    return report


class _Releases:
    """The blocks that enter later (``release_time`` > 0), in time order; each is placed above
    the highest body under it and the ground (:func:`rockfrag.blocks.highest_under`)."""

    def __init__(self, sim: Simulation, scenario: Scenario, blocks: list[dict], rock: Material,
                 ground_base: float | None):
        self.sim, self.scenario, self.rock, self.ground_base = sim, scenario, rock, ground_base
        self.pending = sorted(blocks, key=lambda b: (b["release_time"], b["index"]))
        self.energy_added = 0.0   # J: the total energy the released blocks brought

    def next_time(self) -> float | None:
        return self.pending[0]["release_time"] if self.pending else None

    def due(self) -> dict[int, int]:
        """Add the blocks whose time has come; block index -> body id."""
        added = {}
        while self.pending and self.sim.time >= self.pending[0]["release_time"] - 0.5 * self.sim.dt:
            block = self.pending.pop(0)
            before = self.sim.energy()["total"]

            def base(radius: float, block=block) -> float | None:
                tops = [h for h in (self.ground_base, highest_under(self.sim, block, radius)) if h is not None]
                return max(tops) if tops else None
            added[block["index"]] = _release(self.sim, self.scenario, block, self.rock, base)
            self.energy_added += self.sim.energy()["total"] - before
        return added


class _Observer:
    """Steps the simulation sample by sample, records the timeseries, snapshots and events,
    and decides when the outcome is known. ``ids`` maps each block released at t = 0 to its
    body id; ``releases`` brings in the others."""

    def __init__(self, sim: Simulation, scenario: Scenario, ids: dict[int, int], directory: Path | None,
                 releases: _Releases):
        self.sim, self.scenario, self.directory, self.releases = sim, scenario, directory, releases
        self.blocks = {b["index"]: b for b in scenario.blocks}
        self.params = breakage_params(scenario)
        self.rows: list[dict] = []
        self.t_imp: float | None = None
        self.t_imps: dict[int, float | None] = {}
        self.series: dict[int, list[float]] = {}   # E_cum of each block's largest body per sample
        self.grew: dict[int, float] = {}   # per block: the last sample time its E_cum grew
        self.end_reason = "max_time"
        self.energy_initial = sim.energy()
        self.lineage = Lineage()
        self.block_scale = 0.0   # Σ m g D of the released blocks (the drift's energy scale)
        self._add_blocks(ids)
        self.vtk = None
        if directory is not None and scenario["output.vtk_interval"] > 0:
            self.vtk = sim.vtk_series(directory / "vtk", "run")
        self.next_vtk = 0.0
        self.next_contacts = 0.0
        self.contact_files = 0
        self.events: list[dict] = []
        self.tracked_id = ids[min(ids)] if ids else None   # the block whose E_cum(t) is recorded
        self.strength: float | None = None

    def _add_blocks(self, ids: dict[int, int]) -> None:
        for k, body in sorted(ids.items()):
            self.lineage.add(k, body)
            self.t_imps[k] = None
            self.series[k] = []
            mass = float(self.sim.masses[self._index([body])][0])
            self.block_scale += mass * self.scenario["drop.gravity"] * self.blocks[k]["size"]

    def _index(self, ids) -> np.ndarray:
        order = {int(b): i for i, b in enumerate(self.sim.body_ids)}
        return np.array([order[int(b)] for b in ids], dtype=np.int64)

    def block_family(self) -> list[int]:
        """Ids of the bodies that came from the blocks (each block itself while unbroken): every
        new breakage event of a family member replaces it by its fragments."""
        self.events = self.sim.breakage_events()
        self.lineage.update(self.events)
        return self.lineage.bodies()

    def simulate(self, progress: bool) -> None:
        s = self.scenario
        interval, max_time = s["output.sample_interval"], s["solver.max_time"]
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=max_time, desc="impact", unit="s", bar_format="{l_bar}{bar}| "
                       "{n:.4f}/{total:.4f} s simulated [{elapsed}<{remaining}]")
        self._sample()
        next_sample = interval
        try:
            while self.sim.time < max_time - 0.5 * self.sim.dt:
                self._add_blocks(self.releases.due())
                if any(t is None for t in self.t_imps.values()):
                    # one step at a time until every block touches: t_imp to within one step
                    self.sim.step(1)
                    if self.strength is None and self.sim.time <= 1.5 * self.sim.dt:  # after the first step
                        self.strength = self._block_strength()
                    self._note_touches()
                    if self.sim.time < next_sample - 0.5 * self.sim.dt:
                        continue
                else:
                    target = min(next_sample, max_time)
                    release = self.releases.next_time()
                    if release is not None and release < target - 0.5 * self.sim.dt:
                        self.sim.run(release - self.sim.time)
                        continue
                    self.sim.run(target - self.sim.time)
                next_sample += interval
                done = self._sample()
                if bar is not None:
                    bar.update(self.sim.time - bar.n)
                if done:
                    break
        finally:
            if bar is not None:
                bar.close()

    def _note_touches(self) -> None:
        """The first-contact time of each block that touches something now for the first time
        (``Simulation.touching``: a step's check, not the contact list of the whole bed)."""
        self.block_family()
        for k, t in self.t_imps.items():
            if t is None and self.sim.touching(self.lineage.families[k]):
                self.t_imps[k] = self.sim.time
        touched = [t for t in self.t_imps.values() if t is not None]
        self.t_imp = min(touched) if touched else None

    def _block_strength(self) -> float | None:
        """The block's strength U, drawn by the breakage model at its first update (before the
        block can touch anything); None for a material without breakage constants."""
        if self.tracked_id is None:
            return None
        u = self.sim.breakage_state()["strength"][self._index([self.tracked_id])][0]
        return float(u) if np.isfinite(u) else None

    def probe_outcome(self) -> tuple[bool, float | None]:
        """(would_break, t_would_break) of a probe run: whether the block's strength U is below
        P(E_cum) at the end, and the first time P(E_cum(t)) > U.

        E_cum only grows and a breaking run is the probe run up to its breakage, so the run with
        the same seed and breakage on breaks exactly when this says, at that time (docs/results.md)."""
        if self.strength is None or self.tracked_id is None:
            return False, None
        times, e_cum = self.sim.e_cum_history()
        p = _breakage.breakage_probability(np.asarray(e_cum, float), self.blocks[min(self.blocks)]["size"], self.params)
        above = np.flatnonzero(np.asarray(p) > self.strength)
        return (True, float(np.asarray(times)[above[0]])) if above.size else (False, None)

    def _touching(self, contacts: dict, family: list[int]) -> np.ndarray:
        """Per contact: whether it touches a body of the block."""
        pairs = contacts["pairs"]
        return np.isin(pairs, family).any(axis=1) if len(pairs) else np.zeros(0, bool)

    def _sample(self) -> bool:
        """Record one timeseries row and the snapshots due; True when the outcome is decided."""
        sim, s = self.sim, self.scenario
        contacts = sim.contacts()
        family = self.block_family()
        touching = self._touching(contacts, family)
        energy = sim.energy()
        e_cum, p = self._block_state()
        self.rows.append({"time": sim.time, "block_e_cum": e_cum, "block_p": p,
                          "kinetic": energy["kinetic_translational"] + energy["kinetic_rotational"],
                          "potential": energy["potential"], "elastic": energy["elastic"],
                          "dissipated_normal": energy["dissipated_normal"],
                          "dissipated_friction": energy["dissipated_friction"],
                          "dissipated_numerical": energy["dissipated_numerical"],
                          "restructured": energy["restructured"], "total": energy["total"],
                          "contacts": int(len(contacts["pairs"])), "awake": int(np.count_nonzero(~sim.asleep))})
        if self.vtk is not None and sim.time >= self.next_vtk - 0.5 * sim.dt:
            ids = sim.body_ids
            source = self.lineage.blocks_of(ids)
            self.vtk.write(cell_data={"source_block": source, "from_block": source >= 0})
            self.next_vtk += s["output.vtk_interval"]
        if self.directory is not None and s["output.contacts_interval"] > 0 \
                and sim.time >= self.next_contacts - 0.5 * sim.dt:
            self._write_contacts(contacts)
            self.next_contacts += s["output.contacts_interval"]
        return self._decided(family, touching, contacts)

    def _block_state(self) -> tuple[float, float]:
        """(E_cum, P) of the block (its largest fragment) of highest P; each block's E_cum is
        kept in ``series``."""
        best = (0.0, -1.0)
        for k, family in self.lineage.families.items():
            e_cum, size = self.block_e_cum(family)
            if not self.series[k] or e_cum > self.series[k][-1]:
                self.grew[k] = self.sim.time
            self.series[k].append(e_cum)
            p = self._probability(e_cum, size)
            if p > best[1]:
                best = (e_cum, p)
        return best

    def _probability(self, e_cum: float, size: float) -> float:
        """P(E_cum) of a body of ``size`` (0 for a material without breakage constants)."""
        if self.params is None:
            return 0.0
        return float(_breakage.breakage_probability(e_cum, size, self.params))

    def _decided(self, family, touching, contacts) -> bool:
        if self.t_imp is None or self.releases.pending:
            return False
        s = self.scenario
        breaks = self.lineage.first_break
        if len(breaks) == len(self.blocks) and \
                self.sim.time >= max(breaks.values()) + s["breakage.after_break"] - 0.5 * self.sim.dt:
            self.end_reason = "broke"
            return True
        index = self._index(family)
        sizes = self.sim.sizes[index]
        own = np.array([self.blocks[k]["size"] for k in self.lineage.blocks_of(family)])
        tracked = sizes >= s["solver.tracked_fraction"] * own
        if not tracked.any():
            return False
        v = self.sim.velocities[index][tracked]
        speed = np.linalg.norm(v, axis=1)
        if speed.max() < s["solver.rest_speed"]:
            self.end_reason = "at_rest"
            return True
        tracked_ids = np.asarray(family)[tracked]
        in_contact = len(contacts["pairs"]) and np.isin(contacts["pairs"], tracked_ids).any()
        # without breakage constants (steel) any rebound ends the run
        e_min = _breakage.minimum_energy(sizes[tracked], self.params) if self.params else np.inf
        slow = (0.5 * speed**2 < e_min).all()
        if not in_contact and (v[:, 2] > 0).all() and slow:
            self.end_reason = "rebounded"
            return True
        window = s["solver.decided_window"]
        if window > 0 and slow and self.sim.time - self.t_imp >= window - 0.5 * self.sim.dt and \
                all(self.sim.time - t >= window - 0.5 * self.sim.dt for t in self.grew.values()):
            self.end_reason = "decided"
            return True
        return False

    def block_e_cum(self, family: list[int]) -> tuple[float, float]:
        """(E_cum J/kg, size m) of the block, or after breakage of its largest fragment."""
        index = self._index(family)
        largest = index[np.argmax(self.sim.sizes[index])]
        e_cum = self.sim.breakage_state()["e_cum"][largest]
        return (float(e_cum) if np.isfinite(e_cum) else 0.0), float(self.sim.sizes[largest])

    def _write_contacts(self, contacts: dict) -> None:
        pairs = np.asarray(contacts["pairs"], dtype=np.int64).reshape(-1, 2)
        points = np.asarray(contacts["points"], dtype=float).reshape(-1, 3)
        positions = self.sim.positions
        order = {int(b): i for i, b in enumerate(self.sim.body_ids)}
        a = positions[[order[int(i)] for i in pairs[:, 0]]] if len(pairs) else np.zeros((0, 3))
        b = np.array([positions[order[int(j)]] if j >= 0 else p for j, p in zip(pairs[:, 1], points)]).reshape(-1, 3)
        tangential = np.linalg.norm(np.asarray(contacts["tangential_forces"], dtype=float).reshape(-1, 3), axis=1)
        frame = pd.DataFrame({"time": np.full(len(pairs), self.sim.time), "body_a": pairs[:, 0],
                              "body_b": pairs[:, 1], "xa": a[:, 0], "ya": a[:, 1], "za": a[:, 2],
                              "xb": b[:, 0], "yb": b[:, 1], "zb": b[:, 2], "px": points[:, 0],
                              "py": points[:, 1], "pz": points[:, 2],
                              "normal_force": np.asarray(contacts["normal_forces"], dtype=float),
                              "tangential_force": tangential}, columns=CONTACT_COLUMNS)
        write_parquet(self.directory / f"contacts_{self.contact_files}.parquet", frame)
        self.contact_files += 1

    def fragments(self) -> pd.DataFrame:
        """fragments.parquet: every body from the blocks; with ``[[blocks]]`` also ``block``."""
        family = self.block_family()
        index = self._index(family)
        p, v = self.sim.positions[index], self.sim.velocities[index]
        mass = self.sim.masses[index]
        rho = rock_material(self.scenario).density
        generation = np.maximum(self.sim.breakage_state()["generation"][index], 0)
        columns = {"body_id": np.asarray(family, dtype=np.int64), "generation": generation.astype(np.int64),
                   "parent_id": np.array([self.lineage.parents.get(b, -1) for b in family], dtype=np.int64),
                   "volume": mass / rho, "size": self.sim.sizes[index], "mass": mass,
                   "x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "vx": v[:, 0], "vy": v[:, 1], "vz": v[:, 2]}
        names = list(FRAGMENT_COLUMNS)
        if self.scenario.several_blocks:
            columns["block"] = self.lineage.blocks_of(family)
            names.append("block")
        return pd.DataFrame(columns, columns=names)

    def timeseries(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows, columns=TIMESERIES_COLUMNS)

    def _block_outcome(self, k: int) -> dict:
        """The outcome fields of block ``k`` (result.json ``outcome.blocks``)."""
        block, events, series = self.blocks[k], self.lineage.events.get(k, []), self.series.get(k, [])
        broke = bool(events)
        e_block = events[0]["e_cum"] if broke else (series[-1] if series else 0.0)
        density = rock_material(self.scenario).density
        return {"block": k, "size": block["size"], "volume": block["volume"],
                "release_time": block["release_time"], "drop_height": block["height"],
                "impact_velocity": -block_velocity(self.scenario, block)[2], "broke": broke,
                "t_imp": self.t_imps.get(k), "t_frac": events[0]["time"] if broke else None,
                "e_cum_final": series[-1] if series else 0.0, "e_cum_peak": max(series, default=0.0),
                "p_run": self._probability(e_block, block["size"]),
                "n_fragments": len(self.lineage.families.get(k, [])),
                "fines_mass": density * sum(e["fines_volume"] for e in events)}

    def result(self, inputs: dict, v_imp: float, wall_s: float) -> dict:
        s = self.scenario
        final = self.sim.energy()
        e_cum = [r["block_e_cum"] for r in self.rows]
        kinetic0 = self.energy_initial["kinetic_translational"] + self.energy_initial["kinetic_rotational"]
        scale = max(kinetic0, self.block_scale)
        family = self.block_family()
        history = np.asarray(self.sim.e_cum_history()[1], float)
        outcome = {"broke": None, "t_imp": self.t_imp, "t_frac": None,
                   # the true peak: every step of the tracked block (the first), not the samples
                   "e_cum_final": e_cum[-1], "e_cum_peak": float(max(e_cum + list(history))), "p_run": None,
                   "n_fragments": len(family), "fines_mass": None, "end_reason": self.end_reason,
                   "block_size": s["block.size"], "bed_particle_size": s["bed.particle_size"],
                   "drop_height": s["drop.height"], "impact_velocity": v_imp,
                   "size_measure": "volume_equivalent_diameter"}
        blocks = [self._block_outcome(k) for k in sorted(self.blocks)]
        breaks = [b["t_frac"] for b in blocks if b["broke"]]
        outcome.update(broke=bool(breaks), t_frac=min(breaks) if breaks else None,
                       p_run=max(b["p_run"] for b in blocks),
                       fines_mass=sum(b["fines_mass"] for b in blocks) if len(blocks) > 1 else blocks[0]["fines_mass"])
        probe = bool(s["breakage.probe"] or not s["breakage.enabled"])
        first = blocks[0]
        would_break, t_would_break = self.probe_outcome() if probe else (first["broke"], first["t_frac"])
        outcome.update(probe=probe, strength=self.strength, would_break=would_break, t_would_break=t_would_break)
        if s.several_blocks:
            largest = max(blocks, key=lambda b: (b["size"], -b["block"]))
            outcome.update(block_size=largest["size"], drop_height=largest["drop_height"],
                           impact_velocity=largest["impact_velocity"], blocks=blocks)
        total_initial = self.energy_initial["total"] + self.releases.energy_added
        energy = {"kinetic": final["kinetic_translational"] + final["kinetic_rotational"],
                  "potential": final["potential"], "elastic": final["elastic"],
                  "dissipated_normal": final["dissipated_normal"],
                  "dissipated_friction": final["dissipated_friction"],
                  "dissipated_numerical": final["dissipated_numerical"], "restructured": final["restructured"],
                  "total_initial": total_initial, "total_final": final["total"],
                  "relative_drift": (final["total"] - total_initial) / scale}
        return {"schema_version": SCHEMA_VERSION, "rockfrag_version": __version__, "seed": s.seed,
                "inputs": inputs, "outcome": outcome, "energy": energy, "breakage_events": self.events,
                "wall_s": wall_s, "status": "complete"}


__all__ = ["RunError", "RunResult", "run", "deposit", "rock_material", "wall_material", "breakage_params",
           "resolved_inputs", "default_cache_dir"]
