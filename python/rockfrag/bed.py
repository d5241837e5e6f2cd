"""Rock beds (spec §1.2): deposit N rocks under gravity until at rest, save, load and reuse.

``deposit_bed(count, particle_size, length, width, material, seed)`` runs the Rust deposition
(``rockfrag_core::scenario::deposit_bed``: a BCC lattice spanning the box poured in waves,
soft springs and a larger step while only bed rocks exist, temporary numerical damping switched
off before the bed is returned, an elastic ramp of the stiffness to the material's own, an
undamped hold test). With ``cache_dir`` the settled bed
is kept in ``cache_dir/bed-<key>.npz``, the key being a hash of every input, and reused.
"""
from __future__ import annotations

import hashlib
import io
import json
import math
import os
import warnings
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from rockfrag import _core
from rockfrag._files import write_atomic
from rockfrag.geometry import ROCK_DEFAULTS
from rockfrag.material import Material, material_from_dict

#: Version of the bed file layout; bumped when a field changes meaning.
BED_FORMAT_VERSION = 1
#: What reading a damaged .npz raises: a cut zip (BadZipFile, EOFError), a bad CRC or a short
#: member (BadZipFile, ValueError), unreadable JSON (ValueError), a missing member (KeyError).
_READ_ERRORS = (zipfile.BadZipFile, EOFError, ValueError, KeyError, OSError)


class BedFileError(ValueError):
    """A bed file that cannot be read back: cut short, changed, or not a bed file; names the file."""


#: Default deposition settings (``rockfrag_core::scenario::DepositSettings``), from the core.
DEPOSIT_DEFAULTS: dict = dict(_core.deposit_defaults())


@dataclass(frozen=True)
class Bed:
    """A settled bed in the box [-length/2, length/2] x [-width/2, width/2] on the floor z = 0.

    Attributes
    ----------
    vertices : list of (n_i, 3) arrays
        Each rock's vertices in its body frame (centroid at the origin), m.
    positions : (N, 3) array
        Rock centroids, m.
    orientations : (N, 4) array
        Body-to-world unit quaternions (w, x, y, z).
    height : float
        Top of the highest rock above the floor, m.
    packing_fraction : float
        Rock volume / box volume below one particle size under the top (see the Rust
        ``Bed::packing_fraction``).
    inputs : dict
        Everything the bed was made from (count, sizes, materials, shape parameters, deposition
        settings, seed): the cache key is a hash of it.
    stages : list of dict
        What each deposition stage did (f_s, dt, steps, simulated and wall time, rest measures,
        damping energy).
    contacts : dict or None
        The contact history of a bed made by :func:`rest_bed`: ``pairs`` (M, 2) int64, the rock
        indices of each touching contact (a wall of the box as -1 - its index: floor, -x, +x, -y,
        +y), and ``springs`` (M, 3), each contact's tangential spring force on its first rock, N.
        ``Simulation.add_bed`` puts it back, so the bed restarts in balance where it stopped.
        None: positions only (every contact then starts without a tangential spring).
    """

    vertices: list
    positions: np.ndarray
    orientations: np.ndarray
    height: float
    packing_fraction: float
    inputs: dict
    stages: list = field(default_factory=list)
    contacts: dict | None = None

    @property
    def count(self) -> int:
        """Number of rocks."""
        return len(self.vertices)

    @property
    def length(self) -> float:
        """Box length along x, m."""
        return float(self.inputs["length"])

    @property
    def width(self) -> float:
        """Box width along y, m."""
        return float(self.inputs["width"])

    @property
    def periodic(self) -> bool:
        """Whether the bed is a cell of periodic lateral boundaries (periods length x width, no
        side walls: ``rockfrag_core::dynamics::periodic``) instead of a box."""
        return bool(self.inputs.get("periodic", False))

    @property
    def particle_size(self) -> float:
        """Rock size d (volume-equivalent diameter), m."""
        return float(self.inputs["particle_size"])

    @property
    def material(self) -> Material:
        """The rocks' material (its stiffness scale is the settled one)."""
        return material_from_dict(self.inputs["material"])

    @property
    def wall_material(self) -> Material:
        """The walls' material."""
        return material_from_dict(self.inputs["wall_material"])

    def _arrays(self) -> dict:
        return {"vertex_counts": np.array([len(v) for v in self.vertices], dtype=np.int64),
                "vertices": np.concatenate(self.vertices).astype(np.float64),
                "positions": np.asarray(self.positions, dtype=np.float64),
                "orientations": np.asarray(self.orientations, dtype=np.float64),
                **({} if self.contacts is None else
                   {"contact_pairs": np.asarray(self.contacts["pairs"], dtype=np.int64).reshape(-1, 2),
                    "contact_springs": np.asarray(self.contacts["springs"], dtype=np.float64).reshape(-1, 3)})}

    def save(self, path: str | os.PathLike) -> Path:
        """Write the bed to ``path`` (.npz), through a temporary file renamed when complete.

        The metadata holds a SHA-256 of the arrays, so :meth:`load` tells a changed file."""
        arrays = self._arrays()
        meta = {"format_version": BED_FORMAT_VERSION, "height": self.height,
                "packing_fraction": self.packing_fraction, "inputs": self.inputs, "stages": self.stages,
                "checksum": _checksum(arrays)}
        buffer = io.BytesIO()
        np.savez(buffer, **arrays, meta=np.array(json.dumps(meta)))
        return write_atomic(path, buffer.getvalue())

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Bed":
        """Read a bed written by :meth:`save`.

        Raises :class:`BedFileError` (a ValueError) naming ``path`` when the file is cut short,
        changed since it was written (checksum), or not a bed file of this format;
        FileNotFoundError when it does not exist."""
        try:
            with np.load(path, allow_pickle=False) as f:
                meta = json.loads(str(f["meta"]))
                arrays = {k: f[k] for k in ("vertex_counts", "vertices", "positions", "orientations",
                                            *_CONTACT_ARRAYS) if k in f.files or k not in _CONTACT_ARRAYS}
        except FileNotFoundError:
            raise
        except _READ_ERRORS as err:
            raise BedFileError(f"{path}: not a readable rockfrag bed file ({type(err).__name__}: {err}); "
                               "it may have been cut short (a full disk, an interrupted copy)") from None
        if meta.get("format_version") != BED_FORMAT_VERSION:
            raise BedFileError(f"{path}: bed format_version = {meta.get('format_version')!r}, "
                               f"this rockfrag reads {BED_FORMAT_VERSION}")
        if "checksum" in meta and meta["checksum"] != _checksum(arrays):
            raise BedFileError(f"{path}: the bed's arrays do not match the checksum written with them: "
                               "the file was changed or damaged after it was written")
        counts, flat = arrays["vertex_counts"], arrays["vertices"]
        n = len(counts)
        shapes_ok = (arrays["positions"].shape == (n, 3) and arrays["orientations"].shape == (n, 4)
                     and flat.ndim == 2 and flat.shape[1] == 3 and int(counts.sum()) == len(flat)
                     and (counts >= 4).all())
        contacts = None
        if "contact_pairs" in arrays:
            pairs, springs = arrays["contact_pairs"], arrays.get("contact_springs", np.zeros((0, 3)))
            shapes_ok = (shapes_ok and pairs.ndim == 2 and pairs.shape[1] == 2 and springs.shape == (len(pairs), 3)
                         and bool(((pairs[:, 0] >= 0) & (pairs[:, 0] < n)).all())
                         and bool(((pairs[:, 1] >= -_BOX_WALLS) & (pairs[:, 1] < n)).all()))
            contacts = {"pairs": pairs, "springs": springs}
        if not shapes_ok or not all(np.isfinite(a).all() for a in arrays.values()):
            raise BedFileError(f"{path}: the bed's arrays do not fit together ({n} rocks, "
                               f"{len(flat)} vertices, positions {arrays['positions'].shape}) or are not finite")
        vertices = np.split(flat, np.cumsum(counts)[:-1])
        return cls(vertices=vertices, positions=arrays["positions"], orientations=arrays["orientations"],
                   height=float(meta["height"]), packing_fraction=float(meta["packing_fraction"]),
                   inputs=meta["inputs"], stages=meta["stages"], contacts=contacts)


#: Walls of a bed's box (floor, -x, +x, -y, +y), which its contact history may name.
_BOX_WALLS = 5
#: The optional arrays of a bed file with its contact history (``Bed.contacts``).
_CONTACT_ARRAYS = ("contact_pairs", "contact_springs")


def _checksum(arrays: dict) -> str:
    """SHA-256 of the bed arrays (names, dtypes, shapes and bytes), in name order."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _resolved(what: str, defaults: dict, given: dict | None) -> dict:
    """``defaults`` updated by ``given`` (every key filled, so the cache key sees defaults)."""
    unknown = sorted(set(given or {}) - set(defaults))
    if unknown:
        raise ValueError(f"{what}: {', '.join(unknown)} is not a setting: allowed keys are "
                         f"{', '.join(defaults)}")
    return {**defaults, **(given or {})}


def bed_cache_key(inputs: dict) -> str:
    """Hash of the bed inputs (format version included): the bed file name in a cache."""
    text = json.dumps({"format_version": BED_FORMAT_VERSION, **inputs}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def deposit_bed(count: int, particle_size: float, length: float, width: float,
                material: Material | None = None, seed: int = 0, *,
                wall_material: Material | None = None, gravity: float = 9.81,
                rock_params: dict | None = None, settings: dict | None = None,
                cache_dir: str | os.PathLike | None = None,
                progress: Callable[[dict], None] | None = None,
                tile: tuple[int, int] | None = None, contact_energy: str = "depth",
                periodic: bool = False) -> Bed:
    """Deposit ``count`` rocks of size ``particle_size`` (m) in a ``length`` x ``width`` box.

    Parameters
    ----------
    count : int
        Number of rocks N.
    particle_size : float
        Rock size d, the volume-equivalent diameter, m.
    length, width : float
        Box size along x and y, m (the floor is z = 0, centred on x = y = 0).
    material : Material, optional
        Rock material, default ``Material.ore()``. Its ``stiffness_scale`` is the one the bed is
        settled at (use the one of the impact that follows).
    seed : int
        Seed of the rock shapes, orientations and start positions.
    wall_material : Material, optional
        Box walls, default ``Material.steel()`` with the rock's stiffness scale.
    gravity : float
        g, m/s², along -z.
    rock_params : dict, optional
        Rock shape parameters (spec §2; the keys of ``rockfrag_core::geometry::RockParams``).
    settings : dict, optional
        Deposition settings (keys of ``DepositSettings``: soft_stiffness_scale, wave_layers,
        wave_settle_time, freeze_depth, stiffen_time, damping, contact_damping, stiffen_damping, time_step_safety,
        kinetic_tolerance, max_speed, rest_window, clearance, hold_time, hold_displacement, check_every,
        max_stage_time).
    cache_dir : path, optional
        Keep the settled bed in ``cache_dir/bed-<key>.npz`` and reuse it when it exists.
    progress : callable, optional
        Called with a dict (stage, stiffness_scale, time, steps, kinetic_ratio, max_speed, drift_speed,
        rocks, asleep, fixed)
        every ``check_every`` steps; raising in it aborts the deposition.
    tile : (nx, ny), optional
        Make the bed by tiling a cell; with ``periodic``, by translation (:func:`_translated_bed`:
        exact, no relax), else by mirror tiling (``rockfrag_core::scenario::tile_bed``): deposit a cell of
        ``length/nx`` x ``width/ny`` with ``ceil(count / (nx·ny))`` rocks (cached on its own, as
        any bed of those inputs), repeat it nx x ny times by mirror images across its side walls,
        then relax and hold the whole bed with ``settings``. The bed has ``nx·ny`` times the cell's
        rocks; its ``stages`` are the cell's (``"part": "cell"``) then the tiled bed's
        (``"part": "tiled"``). None (default): one deposition of the whole bed.
    contact_energy : str
        The polyhedra's contact energy the bed settles with (``solver.contact_energy``:
        ``"depth"``, the default, ``"smooth"``, ``"volume"`` or ``"manifold"``; use the one of the impact that
        follows). It enters the inputs, and so the cache key, only when not ``"depth"``: the
        beds deposited before it could be chosen keep their keys.
    periodic : bool
        Periodic lateral boundaries of periods ``length`` x ``width`` instead of the box's side
        walls (``rockfrag_core::dynamics::periodic``): the bed is a cell of an unbounded bed, with
        its centroids in the box's place. In the inputs (and the cache key) only when true.

    Returns
    -------
    Bed
    """
    if tile is not None:
        tiled = _translated_bed if periodic else _tiled_bed
        return tiled(count, particle_size, length, width, material, seed, wall_material=wall_material,
                     gravity=gravity, rock_params=rock_params, settings=settings, cache_dir=cache_dir,
                     progress=progress, tile=tile, contact_energy=contact_energy)
    material = material if material is not None else Material.ore()
    if wall_material is None:
        wall_material = Material.steel().replace(stiffness_scale=material.stiffness_scale)
    inputs = {"count": int(count), "particle_size": float(particle_size), "length": float(length),
              "width": float(width), "material": material.as_dict(),
              "wall_material": wall_material.as_dict(), "gravity": float(gravity),
              "rock_params": _resolved("rock_params", ROCK_DEFAULTS, rock_params),
              "settings": _resolved("settings", DEPOSIT_DEFAULTS, settings), "seed": int(seed)}
    if contact_energy != "depth":
        inputs["contact_energy"] = str(contact_energy)
    if periodic:
        inputs["periodic"] = True
    return _cached(inputs, cache_dir, lambda: _core.deposit_bed(
        int(count), float(particle_size), float(length), float(width), material, wall_material, float(gravity),
        int(seed), inputs["rock_params"], inputs["settings"], progress, contact_energy, bool(periodic)))


def _cached(inputs: dict, cache_dir, make: Callable[[], dict], stages: Callable[[list], list] = list) -> Bed:
    """The bed of ``inputs`` from ``cache_dir`` if kept there, else made by ``make()`` (the dict of
    ``_core.deposit_bed``, its stages passed through ``stages``) and kept."""
    path = Path(cache_dir) / f"bed-{bed_cache_key(inputs)}.npz" if cache_dir is not None else None
    if path is not None and path.exists():
        try:
            bed = Bed.load(path)
        except BedFileError as err:
            warnings.warn(f"bed cache: {err}; depositing the bed again (the file will be replaced)",
                          stacklevel=3)
        else:
            if bed.inputs == json.loads(json.dumps(inputs)):
                return bed
    raw = make()
    bed = Bed(vertices=raw["vertices"], positions=raw["positions"], orientations=raw["orientations"],
              height=raw["height"], packing_fraction=raw["packing_fraction"], inputs=inputs,
              stages=stages(raw["stages"]),
              contacts={"pairs": raw["contact_pairs"], "springs": raw["contact_springs"]} if "contact_pairs" in raw else None)
    if not raw["held"]:
        moved = max(s["displacement"] for s in raw["stages"] if s["stage"] == "hold") / float(inputs["particle_size"])
        warnings.warn(f"bed deposition: the settled bed did not hold still undamped (a rock moved {moved:.3g} d "
                      f"in deposit.hold_time = {inputs['settings']['hold_time']} s, more than "
                      f"deposit.hold_displacement = {inputs['settings']['hold_displacement']} d); it is used as "
                      "it is", stacklevel=3)
    if path is not None:
        try:
            bed.save(path)
        except OSError as err:     # a full or read-only cache costs a deposition next time, not this run
            warnings.warn(f"bed cache: could not write {path} ({err}); the bed is used without being kept",
                          stacklevel=3)
    return bed


def _tiled_bed(count: int, particle_size: float, length: float, width: float, material: Material | None,
               seed: int, *, wall_material, gravity, rock_params, settings, cache_dir, progress,
               tile: tuple[int, int], contact_energy: str) -> Bed:
    """:func:`deposit_bed` with ``tile``: the cell deposited (or loaded), mirrored, relaxed, held."""
    nx, ny = _tile_counts(tile)
    cell = deposit_bed(math.ceil(count / (nx * ny)), particle_size, length / nx, width / ny, material, seed,
                       wall_material=wall_material, gravity=gravity, rock_params=rock_params,
                       settings=settings, cache_dir=cache_dir, progress=progress, contact_energy=contact_energy)
    inputs = {**cell.inputs, "count": int(count), "length": float(length), "width": float(width),
              "tile": [nx, ny]}

    def make() -> dict:
        return _core.tile_bed(cell.inputs, cell.material, cell.wall_material,
                              [np.ascontiguousarray(v, dtype=np.float64) for v in cell.vertices],
                              np.ascontiguousarray(cell.positions, dtype=np.float64),
                              np.ascontiguousarray(cell.orientations, dtype=np.float64), [nx, ny], progress)

    def stages(tiled: list) -> list:
        return [{**s, "part": "cell"} for s in cell.stages] + [{**s, "part": "tiled"} for s in tiled]
    return _cached(inputs, cache_dir, make, stages)


def _translated_bed(count: int, particle_size: float, length: float, width: float, material: Material | None,
                    seed: int, *, wall_material, gravity, rock_params, settings, cache_dir, progress,
                    tile: tuple[int, int], contact_energy: str) -> Bed:
    """:func:`deposit_bed` with ``tile`` and ``periodic``: the periodic cell of ``length/nx`` x
    ``width/ny`` deposited (or loaded) and rested with its contact history (:func:`rest_bed`), then
    repeated nx x ny times by translation, its contacts with it. Every rock of the tiled bed has
    the neighbours, overlaps and tangential springs of its original in the cell (a contact across
    the cell's boundary joins the copies in neighbouring tiles, and across the tiled bed's own
    boundary, which is periodic with periods length x width), so it starts in the cell's balance
    without a relax or a hold of its own (tested in tests/test_bed_periodic.py). Tile (i, j) is
    moved by ((i - (nx - 1)/2) L, (j - (ny - 1)/2) W); its rocks are the cell's, in order, at
    index (i ny + j) N + k. The stages are the cell's (``"part": "cell"`` and ``"rest"``)."""
    nx, ny = _tile_counts(tile)
    cell = deposit_bed(math.ceil(count / (nx * ny)), particle_size, length / nx, width / ny, material, seed,
                       wall_material=wall_material, gravity=gravity, rock_params=rock_params,
                       settings=settings, cache_dir=cache_dir, progress=progress, contact_energy=contact_energy,
                       periodic=True)
    cell = rest_bed(cell, cache_dir, progress)
    inputs = {**cell.inputs, "count": int(count), "length": float(length), "width": float(width),
              "tile": [nx, ny], "rest": True}
    n, cl, cw = cell.count, cell.length, cell.width
    offsets = np.array([((i - 0.5 * (nx - 1)) * cl, (j - 0.5 * (ny - 1)) * cw, 0.0)
                        for i in range(nx) for j in range(ny)])
    pairs, springs = cell.contacts["pairs"], cell.contacts["springs"]
    rocks = pairs[:, 1] >= 0
    # The tile of b's image nearest to a, relative to a's: a contact across the cell's boundary.
    p = np.asarray(cell.positions)
    b = np.where(rocks, pairs[:, 1], 0)
    step = np.rint((p[pairs[:, 0], :2] - p[b, :2]) / (cl, cw)).astype(np.int64)

    def make() -> dict:
        tiled_pairs = []
        for i in range(nx):
            for j in range(ny):
                t = i * ny + j
                tb = ((i + step[:, 0]) % nx) * ny + (j + step[:, 1]) % ny
                tiled_pairs.append(np.column_stack([t * n + pairs[:, 0], np.where(rocks, tb * n + pairs[:, 1], pairs[:, 1])]))
        return {"vertices": [np.asarray(v) for _ in range(nx * ny) for v in cell.vertices],
                "positions": (p[None, :, :] + offsets[:, None, :]).reshape(-1, 3),
                "orientations": np.tile(np.asarray(cell.orientations), (nx * ny, 1)),
                "height": cell.height, "packing_fraction": cell.packing_fraction, "stages": [], "held": True,
                "contact_pairs": np.concatenate(tiled_pairs), "contact_springs": np.tile(springs, (nx * ny, 1))}

    def stages(_: list) -> list:
        return [{**s, "part": s.get("part", "cell")} for s in cell.stages]
    return _cached(inputs, cache_dir, make, stages)


def rest_bed(bed: Bed, cache_dir: str | os.PathLike | None = None,
             progress: Callable[[dict], None] | None = None) -> Bed:
    """``bed`` with its contact history: rebuilt in a fresh world and relaxed by the deposition's
    damping and sleeping until at rest (``rockfrag_core::scenario::rest_bed``), so that every
    contact grows the tangential spring that holds its rocks in balance; the rocks move by what
    their fresh contacts let them slip (at most 0.93 mm on a 1651-rock cell). A bed loaded without it (positions only) is out of
    balance by the friction that held each rock, and an awake rock rings on its fresh contacts
    at ~1 cm/s, which wakes a bed loaded asleep from end to end (docs/scenarios.md, "Beds of the
    study's size"). A bed that has its history is returned as it is. With ``cache_dir`` the
    result is kept there beside the bed (its inputs are the bed's with ``"rest": True``). Its
    ``stages`` are the bed's and then the rest (``"part": "rest"``).
    """
    if bed.contacts is not None:
        return bed
    inputs = {**bed.inputs, "rest": True}

    def make() -> dict:
        return _core.rest_bed(bed.inputs, bed.material, bed.wall_material,
                              [np.ascontiguousarray(v, dtype=np.float64) for v in bed.vertices],
                              np.ascontiguousarray(bed.positions, dtype=np.float64),
                              np.ascontiguousarray(bed.orientations, dtype=np.float64), progress)

    def stages(rest: list) -> list:
        return list(bed.stages) + [{**s, "part": "rest"} for s in rest]
    return _cached(inputs, cache_dir, make, stages)


def _tile_counts(tile) -> tuple[int, int]:
    """``tile`` as (nx, ny), each a whole number >= 1; ValueError naming ``bed.tile`` otherwise."""
    ok = (isinstance(tile, (list, tuple)) and len(tile) == 2
          and all(isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n >= 1 for n in tile))
    if not ok:
        raise ValueError(f"bed.tile = {tile!r} is not allowed: must be [nx, ny], two whole numbers >= 1")
    return int(tile[0]), int(tile[1])


__all__ = ["Bed", "BedFileError", "deposit_bed", "rest_bed", "bed_cache_key", "BED_FORMAT_VERSION", "DEPOSIT_DEFAULTS"]
