"""The blocks of a run: their shapes and starting poses, the ground under them, and the lineage
that says which block every body came from.

A run has the one block of ``[block]`` or the blocks of ``[[blocks]]``
(:attr:`rockfrag.config.Scenario.blocks`). Each block is a random rock of its size and shape
keys, turned by a uniformly random rotation, its centre above its ``offset`` and its lowest
point ``drop.clearance·D`` above what lies under it, moving down at sqrt(2 g h) plus its
``horizontal_velocity`` and spinning at its ``angular_velocity``:

- at t = 0 on a bed: above the bed's highest point (``Bed.height``), as for the one block;
- on a plane (``ground.type = "plane"``, normal n = (sin θ, 0, cos θ) through the origin): its
  lowest point, measured along n, ``clearance·D`` from the plane;
- released later (``release_time`` > 0): above the highest vertex of every body whose bounding
  sphere reaches over the block's footprint (its bounding circle), and above the ground.

Streams: the one block of ``[block]`` takes ``derive_seed("block", seed)`` (shape) and
``derive_seed("block-orientation", seed)`` (rotation); block k of ``[[blocks]]`` takes
``derive_seed("block", seed, k)`` and ``derive_seed("block-orientation", seed, k)``.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from rockfrag.config import Scenario, derive_seed
from rockfrag.config.schema import SHAPE_NAMES
from rockfrag.geometry import random_rock


def ground_normal(scenario: Scenario) -> np.ndarray | None:
    """The unit normal (sin θ, 0, cos θ) of a plane ground, None on a bed."""
    if scenario["ground.type"] != "plane":
        return None
    theta = math.radians(scenario["ground.inclination"])
    return np.array([math.sin(theta), 0.0, math.cos(theta)])


def block_shape(scenario: Scenario, block: dict) -> tuple[np.ndarray, Rotation]:
    """The block's vertices about its centroid (body frame) and its rotation."""
    parts = () if not scenario.several_blocks else (block["index"],)
    shape = random_rock(block["size"], derive_seed("block", scenario.seed, *parts),
                        **{k: block[k] for k in SHAPE_NAMES})
    rotation = Rotation.random(random_state=np.random.default_rng(
        derive_seed("block-orientation", scenario.seed, *parts)))
    return np.asarray(shape.vertices) - np.asarray(shape.centroid), rotation


def block_pose(scenario: Scenario, block: dict, local: np.ndarray, rotation: Rotation,
               base: float | None) -> tuple[tuple, tuple]:
    """Orientation (w, x, y, z) and centroid of a block: lowest point ``clearance·D`` above
    ``base`` (a height, m) and, on a plane ground, above the plane along its normal."""
    turned = rotation.apply(local)
    gap = scenario["drop.clearance"] * block["size"]
    x, y = block["offset"]
    z = -math.inf if base is None else base + gap - turned[:, 2].min()
    normal = ground_normal(scenario)
    if normal is not None:  # n·(v + c) = gap for the lowest vertex along n, c = (x, y, z)
        along = turned @ normal + normal[0] * x + normal[1] * y
        z = max(z, (gap - along.min()) / normal[2])
    qx, qy, qz, qw = rotation.as_quat()
    return (qw, qx, qy, qz), (x, y, z)


def highest_under(sim, block: dict, radius: float) -> float | None:
    """The highest vertex of the bodies whose bounding spheres reach over the circle of
    ``radius`` about the block's offset (None when there is none)."""
    vertices, _ = sim._sim.world_shapes()
    centre = np.asarray(block["offset"], dtype=float)
    top = None
    for v, p in zip(vertices, sim.positions):
        reach = np.linalg.norm(v - p, axis=1).max()
        if np.linalg.norm(p[:2] - centre) <= radius + reach:
            top = max(top if top is not None else -math.inf, float(v[:, 2].max()))
    return top


def block_velocity(scenario: Scenario, block: dict) -> tuple[float, float, float]:
    """(vx, vy, −sqrt(2 g h)) of a block at its release."""
    vx, vy = block["horizontal_velocity"]
    return (vx, vy, -math.sqrt(2.0 * scenario["drop.gravity"] * block["height"]))


class Lineage:
    """Which block each body came from, kept up to date from the breakage events.

    ``families[k]`` lists the bodies of block k (the block itself while unbroken): every event
    whose parent belongs to a family replaces the parent there by its fragments, in order.
    ``parents`` maps a fragment to its parent, ``events[k]`` holds block k's events and
    ``first_break[k]`` the time of its first breakage.
    """

    def __init__(self):
        self.families: dict[int, list[int]] = {}
        self.source: dict[int, int] = {}
        self.parents: dict[int, int] = {}
        self.events: dict[int, list[dict]] = {}
        self.first_break: dict[int, float] = {}
        self.seen = 0

    def add(self, block: int, body_id: int) -> None:
        """Start the family of ``block`` with its body."""
        self.families[block] = [int(body_id)]
        self.source[int(body_id)] = block
        self.events[block] = []

    def update(self, events: list[dict]) -> None:
        """Apply the events after the ones already seen (``events``: all events of the run)."""
        for event in events[self.seen:]:
            parent = int(event["parent_id"])
            block = self.source.get(parent)
            if block is None:   # a bed rock that broke
                continue
            family = self.families[block]
            family.remove(parent)
            children = [int(i) for i in event["fragment_ids"]]
            family.extend(children)
            self.parents.update({c: parent for c in children if c != parent})
            self.source.update({c: block for c in children})
            self.events[block].append(event)
            self.first_break.setdefault(block, float(event["time"]))
        self.seen = len(events)

    def bodies(self) -> list[int]:
        """Every body that came from a block, block by block."""
        return [b for k in sorted(self.families) for b in self.families[k]]

    def blocks_of(self, ids) -> np.ndarray:
        """The source block of each body id (-1 for bodies from no block: bed rocks)."""
        return np.array([self.source.get(int(i), -1) for i in ids], dtype=np.int64)


__all__ = ["Lineage", "block_shape", "block_pose", "block_velocity", "highest_under", "ground_normal"]
