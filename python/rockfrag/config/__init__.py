"""Scenario and sweep files: the one schema (:mod:`.schema`), validation, loading, sweep grids.

``load_scenario(path) -> Scenario``; ``load_sweep_file(path) -> SweepSpec`` whose ``runs()`` are
the runs of the sweep; a bad file raises :class:`ConfigError` (a ValueError) with one message
per problem. The keys, defaults and units are listed in docs/scenarios.md.
"""
from rockfrag.config.grid import RunSpec, SweepSpec, load_sweep_file
from rockfrag.config.scenario import Scenario, load_scenario
from rockfrag.config.schema import KEYS, SECTIONS, Key
from rockfrag.config.seeds import derive_seed
from rockfrag.config.validate import ConfigError

__all__ = ["ConfigError", "Key", "KEYS", "RunSpec", "SECTIONS", "Scenario", "SweepSpec",
           "derive_seed", "load_scenario", "load_sweep_file"]
