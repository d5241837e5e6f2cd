"""Sweep files: the scenario schema where any key may be a list, expanded into runs.

A sweep file is a scenario file plus a ``[sweep]`` section (``seed``, ``repeats``); every
sweepable key may hold a list of values. The grid is the Cartesian product of the lists, in
schema order of the keys, the last key varying fastest; point ``i`` is its ``i``-th element.
Each point is run ``repeats`` times. Run ``(point, repeat)`` has ``run_id`` ``p<point>-r<repeat>``
(zero padded), run seed ``derive_seed("run", sweep_seed, point_key, repeat)`` and, unless
``bed.seed`` is given, bed seed ``derive_seed("bed", sweep_seed, repeat)`` (see
:mod:`rockfrag.config.seeds`). A sweep with ``common`` keys (``SweepSpec.common``, set by
``rockfrag converge``) leaves them out of the point key: the runs of one repeat then share their
seed, so block shape, orientation and strengths, over every value of those keys (common random
numbers).
"""
from __future__ import annotations

import itertools
import json
import os
from dataclasses import dataclass
from pathlib import Path

from rockfrag.config.scenario import Scenario, nest, read_toml
from rockfrag.config.schema import BY_NAME, KEYS
from rockfrag.config.seeds import derive_seed
from rockfrag.config.validate import ConfigError, check_combination, check_tables, show


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: its id, grid point, repeat, seed, swept values and scenario."""

    run_id: str
    point: int
    repeat: int
    seed: int
    swept: dict
    scenario: Scenario


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: the single-valued keys, the swept keys with their values, seed, repeats."""

    fixed: dict
    swept: dict
    seed: int
    repeats: int
    document: dict
    source: str | None = None
    common: tuple[str, ...] = ()

    @classmethod
    def from_dict(cls, data: dict, source: str | None = None) -> "SweepSpec":
        """Validate a parsed sweep file; ConfigError listing every problem (all grid points)."""
        values, problems = check_tables(data, sweep=True)
        if problems:
            raise ConfigError(problems, source)
        seed = values.pop("sweep.seed", BY_NAME["sweep.seed"].default)
        repeats = values.pop("sweep.repeats", BY_NAME["sweep.repeats"].default)
        order = [k.dotted for k in KEYS]
        swept = {k: values[k] for k in order  # a vector key's list is its one value, not a grid
                 if isinstance(values.get(k), list) and BY_NAME[k].length is None}
        fixed = {k: v for k, v in values.items() if k not in swept}
        spec = cls(fixed, swept, seed, repeats, data, source)
        problems = [p for i, point in enumerate(spec.points())
                    for p in check_combination({**fixed, **point}, f" (grid point {i}: {_describe(point)})")]
        if problems:
            raise ConfigError(problems, source)
        return spec

    def points(self) -> list[dict]:
        """The grid points, each a dict of the swept keys' values."""
        names = list(self.swept)
        return [dict(zip(names, combo)) for combo in itertools.product(*self.swept.values())]

    def runs(self) -> list[RunSpec]:
        """Every run of the sweep, point by point, repeat by repeat."""
        points = self.points()
        width_p, width_r = max(4, len(str(len(points) - 1))), max(3, len(str(self.repeats - 1)))
        runs = []
        for i, point in enumerate(points):
            key = json.dumps({k: v for k, v in point.items() if k not in self.common}, sort_keys=True)
            for r in range(self.repeats):
                seed = derive_seed("run", self.seed, key, r)
                given = {**self.fixed, **point, "run.seed": seed}
                if "bed.seed" not in given:
                    given["bed.seed"] = derive_seed("bed", self.seed, r)
                scenario = Scenario(given, self.source)
                runs.append(RunSpec(f"p{i:0{width_p}d}-r{r:0{width_r}d}", i, r, seed, point, scenario))
        return runs

    def describe(self) -> dict:
        """What ``sweep.json`` holds: the file as given, the sweep seed and the expanded grid."""
        described = {"sweep_file": self.document, "seed": self.seed, "repeats": self.repeats,
                     "swept_keys": list(self.swept), "fixed": nest(self.fixed),
                     "points": self.points()}
        if self.common:
            described["common_seeds"] = list(self.common)
        return described


def _describe(point: dict) -> str:
    return ", ".join(f"{k} = {show(v)}" for k, v in point.items()) or "no swept keys"


def load_sweep_file(path: str | os.PathLike) -> SweepSpec:
    """Read and validate the sweep file at ``path`` (ConfigError: one message per problem)."""
    return SweepSpec.from_dict(read_toml(path), str(Path(path)))


__all__ = ["RunSpec", "SweepSpec", "load_sweep_file"]
