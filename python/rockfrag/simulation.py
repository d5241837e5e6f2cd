"""``rockfrag.Simulation``: the DEM engine (rigid convex polyhedra, planar walls) from Python.

A thin layer over the Rust ``Simulation``: numpy arrays in and out, the GIL released while the
engine steps. Units are SI. Example::

    import rockfrag
    sim = rockfrag.Simulation()                       # gravity (0, 0, -9.81), automatic dt
    ore = rockfrag.Material.ore()
    sim.add_box(2.0, 2.0, 2.0, rockfrag.Material.steel())
    cube = [[x, y, z] for x in (-.1, .1) for y in (-.1, .1) for z in (-.1, .1)]
    sim.add_body(cube, ore, position=(0, 0, 0.5))
    sim.run(0.5)
    print(sim.positions, sim.energy()["total"])
    sim.write_vtk("out/frame.vtu")
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Callable

import numpy as np

from rockfrag import _core
from rockfrag.bed import Bed
from rockfrag.material import Material
from rockfrag.vtk import write_lines, write_polyhedra, write_pvd

#: Steps per call into the engine while ``run`` reports progress.
_PROGRESS_CHUNKS = 100


class Simulation:
    """A DEM simulation: bodies (convex polyhedra), walls (planes), gravity and a time step.

    Parameters
    ----------
    gravity : 3 floats
        Gravitational acceleration, m/s².
    dt : float, optional
        A fixed time step, s; refused (ValueError) above the stability bound of the contacts.
        ``None``: automatic from the stiffest contact and the smallest mass.
    time_step_safety : float, optional
        Safety factor c of the automatic step dt = c·sqrt(m_min / K_max) (only without ``dt``).
    contact_energy : str
        How two polyhedra's overlap and force are formed (``rockfrag_core::contact::ContactEnergy``):
        ``"depth"`` (default), ``"smooth"``, ``"volume"`` or ``"manifold"`` (docs/scenarios.md,
        ``solver.contact_energy``); another name is a ValueError naming the allowed ones.
    """

    def __init__(self, gravity=(0.0, 0.0, -9.81), dt: float | None = None, *,
                 time_step_safety: float | None = None, contact_energy: str = "depth"):
        self._sim = _core.Simulation(tuple(float(g) for g in gravity), dt, time_step_safety, contact_energy)

    # -- building -----------------------------------------------------------------------
    def add_body(self, shape, material: Material, position, orientation=(1.0, 0.0, 0.0, 0.0),
                 velocity=(0.0, 0.0, 0.0), angular_velocity=(0.0, 0.0, 0.0), fixed: bool = False,
                 breakable: bool = False) -> int:
        """Add a rigid body and return its id.

        ``shape`` is a :class:`rockfrag.geometry.ConvexPolyhedron` or an (n, 3) array of points
        (their convex hull is used), in any frame: the centroid is put at ``position``
        (m) and the body rotated by ``orientation`` (unit quaternion w, x, y, z). ``velocity``
        (m/s) and ``angular_velocity`` (rad/s) are in the world frame.
        """
        if not isinstance(shape, _core.ConvexPolyhedron):
            shape = np.ascontiguousarray(shape, dtype=np.float64)
        return self._sim.add_body(shape, material, tuple(position), tuple(orientation),
                                  tuple(velocity), tuple(angular_velocity), bool(fixed), bool(breakable))

    def add_plane(self, point, normal, material: Material) -> int:
        """Add a rigid wall: the plane through ``point`` whose ``normal`` points into the domain."""
        return self._sim.add_plane(tuple(point), tuple(normal), material)

    def add_box(self, length: float, width: float, height: float, material: Material) -> None:
        """Add a box of five walls: the floor z = 0 and sides at x = ±length/2, y = ±width/2."""
        self._sim.add_box(float(length), float(width), float(height), material)

    def add_bed(self, bed: Bed, material: Material | None = None, *, walls: bool = True,
                wall_height: float | None = None, breakable: bool = False, asleep: bool = False) -> np.ndarray:
        """Add the rocks of a settled bed at rest (and, with ``walls``, its box); return their ids.

        ``material`` defaults to the bed's own; the box gets the bed's wall material and is
        ``wall_height`` high (default twice the bed height). A periodic bed (``Bed.periodic``) gets,
        with ``walls``, its floor and periodic lateral boundaries of its periods instead of the box
        (:meth:`set_periodic`). A bed with its contact history
        (``Bed.contacts``, from :func:`rockfrag.bed.rest_bed`) gets it back
        (``rockfrag_core`` ``World::restore_contact_history``: the contacts' tangential springs),
        so it starts in balance where it stopped; without it every contact starts with no
        tangential spring and a rock is out of balance by the friction that held it. With
        ``asleep`` the rocks start asleep with the forces of their contacts (``World::start_asleep``):
        they cost nothing until an awake body faster than 1 cm/s touches one or the forces on one
        change by half its weight.
        """
        material = material if material is not None else bed.material
        first_wall = self._sim.wall_count
        if walls and bed.periodic:
            self.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), bed.wall_material)
            self.set_periodic((bed.length, bed.width))
        elif walls:
            self.add_box(bed.length, bed.width, wall_height or 2.0 * bed.height, bed.wall_material)
        ids = [self._sim.add_body(np.ascontiguousarray(v, dtype=np.float64), material, tuple(p), tuple(q),
                                  (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), False, bool(breakable))
               for v, p, q in zip(bed.vertices, bed.positions, bed.orientations)]
        if bed.contacts is not None:
            pairs, springs = bed.contacts["pairs"], bed.contacts["springs"]
            keep = np.ones(len(pairs), dtype=bool) if walls else pairs[:, 1] >= 0
            self._sim.restore_contact_history(ids, first_wall, np.ascontiguousarray(pairs[keep], dtype=np.int64),
                                              np.ascontiguousarray(springs[keep], dtype=np.float64))
        if asleep:
            self._sim.start_asleep(ids)
        return np.asarray(ids, dtype=np.uint64)

    def set_periodic(self, lengths: tuple[float, float] | None) -> None:
        """Periodic lateral boundaries of periods ``lengths`` = (L_x, L_y), m (0: that axis not
        periodic), or None: a pair of bodies meets through the image of the second nearest to
        the first (``rockfrag_core::dynamics::periodic``). Every period must exceed twice the
        largest pair reach (the next step says so otherwise)."""
        self._sim.set_periodic(None if lengths is None else [float(lengths[0]), float(lengths[1])])

    @property
    def periodic(self) -> tuple[float, float] | None:
        """The periods (L_x, L_y) of the periodic lateral boundaries, or None."""
        p = self._sim.periodic
        return None if p is None else (float(p[0]), float(p[1]))

    # -- running ------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Take ``n`` time steps."""
        if n < 0:
            raise ValueError(f"n = {n} is not allowed: must be >= 0")
        self._sim.step(int(n))

    def run(self, duration: float, progress: Callable[[float], None] | None = None) -> int:
        """Advance by ``duration`` seconds and return the number of steps taken.

        The steps left are counted again from the current ``dt`` after every call into the
        engine, so an automatic step that shrinks (small fragments after a breakage) still
        covers ``duration``. ``progress(fraction)`` is called about 100 times along the way
        (Ctrl-C works between calls into the engine).
        """
        if not duration >= 0.0:
            raise ValueError(f"duration = {duration} is not allowed: must be >= 0 s")
        start, end = self.time, self.time + duration
        chunk = max(1, math.ceil(duration / self.dt / _PROGRESS_CHUNKS)) if progress is not None else None
        done = 0
        while True:
            left = math.ceil((end - self.time) / self.dt - 1e-6)
            if left <= 0:
                break
            n = left if chunk is None else min(chunk, left)
            self._sim.step(n)
            done += n
            if progress is not None:
                progress(min(1.0, (self.time - start) / duration))
        return done

    # -- state --------------------------------------------------------------------------
    @property
    def sleep(self) -> bool:
        """Whether bodies slower than 1 mm/s for 20 ms are put to sleep (not integrated until
        a faster body touches them; their kinetic energy is booked as numerical dissipation).
        On by default; set to False to integrate every body at every step."""
        return self._sim.sleep

    @sleep.setter
    def sleep(self, enabled: bool) -> None:
        self._sim.sleep = bool(enabled)

    @property
    def sleep_settings(self) -> dict:
        """The sleep settings: ``enabled``, ``speed`` (m/s) and ``duration`` (s) below which a
        body sleeps, ``wake_speed`` (m/s) of a neighbour that wakes it by touch,
        ``unbalanced_wake`` (fraction of its weight) and ``wake_by`` ("force" or "impulse"):
        how its forces are judged off balance (``rockfrag_core::dynamics::sleep``)."""
        return self._sim.sleep_settings()

    def configure_sleep(self, *, speed: float | None = None, duration: float | None = None,
                        wake_speed: float | None = None, wake_by: str | None = None) -> None:
        """Change the sleep settings given (see ``sleep_settings``); ValueError names a bad one."""
        self._sim.configure_sleep(speed, duration, wake_speed, wake_by)

    def touching(self, ids) -> bool:
        """Whether any of the bodies ``ids`` touches a body or a wall now (cheaper than
        ``contacts()`` on a large bed)."""
        return bool(self._sim.touching([int(i) for i in ids]))

    @property
    def numerical_damping(self) -> float:
        """Temporary mass-proportional damping rate c (1/s), for deposition only: v and L decay
        as exp(-c t); the energy removed is booked as ``dissipated_numerical``. 0 by default."""
        return self._sim.numerical_damping

    @numerical_damping.setter
    def numerical_damping(self, c: float) -> None:
        self._sim.numerical_damping = float(c)

    @property
    def contact_damping(self) -> float:
        """Temporary viscous contact damping ratio ζ in [0, 1], for deposition only: a force
        -η v_rel at each contact, η = 2 ζ sqrt(m* K), that never pulls; a linear spring with it
        rebounds with the restitution of a spring-dashpot. Booked as ``dissipated_numerical``.
        0 by default."""
        return self._sim.contact_damping

    @contact_damping.setter
    def contact_damping(self, zeta: float) -> None:
        self._sim.contact_damping = float(zeta)

    def replace_material(self, old: Material, new: Material) -> None:
        """Give every body and wall of material ``old`` the material ``new`` while the
        simulation runs (e.g. a stiffness ramp): the particle stiffnesses, the time step and the
        forces follow, and the change of stored spring energy is booked as ``restructured``."""
        self._sim.replace_material(old, new)

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._sim.time

    @property
    def dt(self) -> float:
        """Time step, s."""
        return self._sim.dt

    @property
    def body_ids(self) -> np.ndarray:
        """Body ids (uint64), in the order of the state arrays."""
        return self._sim.body_ids

    @property
    def positions(self) -> np.ndarray:
        """Centroids (N, 3), m."""
        return self._sim.positions

    @property
    def orientations(self) -> np.ndarray:
        """Body-to-world unit quaternions (N, 4) as (w, x, y, z)."""
        return self._sim.orientations

    @property
    def velocities(self) -> np.ndarray:
        """Centroid velocities (N, 3), m/s."""
        return self._sim.velocities

    @property
    def angular_velocities(self) -> np.ndarray:
        """Angular velocities (N, 3) in the world frame, rad/s."""
        return self._sim.angular_velocities

    @property
    def masses(self) -> np.ndarray:
        """Masses (N,), kg."""
        return self._sim.masses

    @property
    def sizes(self) -> np.ndarray:
        """Sizes (N,), volume-equivalent diameters, m."""
        return self._sim.sizes

    @property
    def asleep(self) -> np.ndarray:
        """Whether each body is asleep (N,) bool (see ``sleep``)."""
        return self._sim.asleep

    def energy(self) -> dict:
        """Energy balance, J: kinetic_translational, kinetic_rotational, potential, elastic,
        dissipated_normal, dissipated_friction, dissipated_numerical (damping, bodies put to
        sleep), restructured (spring energy changed by breakage: removed parents' contacts minus
        the contacts fragments are born into) and their sum ``total`` (constant in time)."""
        return self._sim.energy()

    def contacts(self) -> dict:
        """Current contacts as numpy arrays: ``pairs`` (M, 2) body ids (second -1 for a wall),
        ``walls`` (wall index or -1), ``points`` and ``normals`` (M, 3), ``overlaps`` (m),
        ``normal_forces`` (N), ``tangential_forces`` and ``forces`` (M, 3, N, on the first body),
        ``loading_work`` (J)."""
        return self._sim.contacts()

    def timings(self) -> dict:
        """Wall-clock seconds spent so far in each phase of the step."""
        return self._sim.timings()

    # -- breakage -----------------------------------------------------------------------
    def enable_breakage(self, seed: int = 0, energy_partition: str = "compliance",
                        min_fragment_fraction: float = 0.05, fines: str = "absorb",
                        probe: bool = False, inherit_damage: float = 0.0,
                        check_invariants: bool = False, t10_energy: str = "event_peak",
                        newborn_loading: str = "adopt", generators: str = "shells",
                        weights: str = "targets", strength_scale: float = 1.0) -> None:
        """Switch the breakage model on (spec §4) for bodies added with ``breakable=True``.

        ``seed`` seeds the strength and fragment streams; ``energy_partition`` is
        ``"compliance"`` (a contact's loading work shared by compliance) or ``"full"`` (all of it
        to each body); fragments smaller than ``min_fragment_fraction`` × the block's size are
        not made (``fines = "absorb"``: merged into neighbours, ``"book"``: volume recorded in
        the event, ``"fragments"``: cut into fragments at the minimum size); ``t10_energy``
        (``"crossing"`` or ``"event_peak"``), ``newborn_loading`` (``"adopt"`` or ``"charge"``),
        ``generators`` (``"shells"`` or ``"uniform"``) and ``weights`` (``"targets"`` or
        ``"equal"``) are the modelling choices of docs/fragmentation.md; ``strength_scale`` s < 1
        samples the original bodies' breakage conditionally (strengths U·s: see
        ``rockfrag_core::breakage::BreakageSettings::strength_scale``); ``probe`` records E_cum and P but never breaks; fragments start with
        ``inherit_damage`` × the parent's E_cum. With ``check_invariants`` every breakage is
        checked to conserve mass, volume, linear and angular momentum to 1e-12 relative
        (``rockfrag_core::breakage::invariants``); a miss makes the step raise ValueError naming
        the quantity. A bad value raises ValueError naming it."""
        self._sim.enable_breakage(int(seed), energy_partition, float(min_fragment_fraction), fines,
                                  bool(probe), float(inherit_damage), bool(check_invariants),
                                  t10_energy, newborn_loading, generators, weights,
                                  float(strength_scale))

    def breakage_events(self) -> list[dict]:
        """One dict per breakage: time, parent_id, parent_size, e_cum, t10, contact_point,
        fragment_ids, fragment_sizes, fines_volume."""
        return self._sim.breakage_events()

    def breakage_state(self) -> dict:
        """Per body in ``body_ids`` order: ``e_cum`` (J/kg), ``probability`` P(E_cum),
        ``strength`` U and ``generation`` (NaN / -1 for bodies the model does not follow)."""
        return self._sim.breakage_state()

    def e_cum_history(self) -> tuple[np.ndarray, np.ndarray]:
        """(times s, E_cum J/kg) of the tracked body (then its largest fragment)."""
        return self._sim.e_cum_history()

    def track_breakage(self, body_id: int) -> None:
        """Record E_cum(t) of ``body_id`` (see :meth:`e_cum_history`)."""
        self._sim.track_breakage(int(body_id))

    # -- output -------------------------------------------------------------------------
    def write_vtk(self, path: str | os.PathLike, cell_data: dict | None = None) -> list[Path]:
        """Write the bodies to ``path`` (.vtu) and the contacts (lines from body centre to
        contact point, or contact point for walls, with the force magnitude) next to it as
        ``<stem>_contacts.vtu``; return both paths.

        Cell data per body: ``id``, ``velocity``, ``angular_velocity``, ``size`` (m), and with
        breakage on ``generation`` (-1 for bodies the model does not follow) and ``e_cum``
        (J/kg, NaN likewise); ``cell_data`` adds more arrays, one value per body in
        ``body_ids`` order (e.g. the runner's ``source_block``, ``from_block``)."""
        return _write_frame(self, Path(path), cell_data)

    def vtk_series(self, directory: str | os.PathLike, name: str = "run") -> "VtkSeries":
        """A ParaView time series in ``directory``: call ``.write()`` at each output time."""
        return VtkSeries(self, directory, name)


def _write_frame(sim: Simulation, path: Path, extra: dict | None = None) -> list[Path]:
    vertices, faces = sim._sim.world_shapes()
    cells = {"id": sim.body_ids.astype(np.int64), "velocity": sim.velocities,
             "angular_velocity": sim.angular_velocities, "size": sim.sizes}
    try:
        state = sim.breakage_state()
        cells.update(generation=state["generation"].astype(np.int64), e_cum=state["e_cum"])
    except ValueError:   # breakage not enabled
        pass
    bodies = write_polyhedra(path, zip(vertices, faces), cell_data={**cells, **(extra or {})})
    c = sim.contacts()
    index = {int(i): k for k, i in enumerate(sim.body_ids)}
    centres = sim.positions
    a = centres[[index[int(i)] for i in c["pairs"][:, 0]]] if len(c["pairs"]) else np.zeros((0, 3))
    b = np.array([centres[index[int(j)]] if j >= 0 else p for j, p in zip(c["pairs"][:, 1], c["points"])])
    lines = write_lines(path.with_name(path.stem + "_contacts.vtu"), a, b.reshape(-1, 3), cell_data={
        "force": np.linalg.norm(c["forces"], axis=1) if len(c["forces"]) else np.zeros(0),
        "normal_force": c["normal_forces"], "body_a": c["pairs"][:, 0], "body_b": c["pairs"][:, 1]})
    return [bodies, lines]


class VtkSeries:
    """Frames of a simulation for ParaView: ``NAME_#####.vtu`` (bodies) and
    ``NAME_#####_contacts.vtu`` (contact lines) plus the collections ``NAME.pvd`` and
    ``NAME_contacts.pvd``, rewritten at every frame so they are always complete."""

    def __init__(self, sim: Simulation, directory, name: str = "run"):
        self._sim = sim
        self.directory = Path(directory)
        self.name = name
        self._frames: list[tuple[float, Path, Path]] = []

    def write(self, cell_data: dict | None = None) -> list[Path]:
        """Write the current state as the next frame (with ``cell_data`` as in
        :meth:`Simulation.write_vtk`) and update both ``.pvd`` files; return the two ``.pvd``
        paths."""
        k = len(self._frames)
        bodies, contacts = self._sim.write_vtk(self.directory / f"{self.name}_{k:05d}.vtu", cell_data)
        self._frames.append((self._sim.time, bodies, contacts))
        return [write_pvd(self.directory / f"{self.name}.pvd", [(t, b) for t, b, _ in self._frames]),
                write_pvd(self.directory / f"{self.name}_contacts.pvd", [(t, c) for t, _, c in self._frames])]


__all__ = ["Simulation", "VtkSeries"]
