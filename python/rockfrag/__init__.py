"""rockfrag: DEM simulation of rock blocks breaking on impact with a rock bed.

Sub-packages: ``rockfrag.geometry`` (convex polyhedra, rock shapes, tessellation),
``rockfrag.model`` (the engineering probability model), and more as they land.
"""
from rockfrag._core import __version__
from rockfrag.config import load_scenario
from rockfrag.bed import Bed, deposit_bed, rest_bed
from rockfrag.material import Material
from rockfrag.results import load_sweep
from rockfrag.runner import RunResult, run
from rockfrag.simulation import Simulation, VtkSeries
from rockfrag.sweeper import sweep

__all__ = ["__version__", "Bed", "Material", "RunResult", "Simulation", "VtkSeries", "deposit_bed",
           "load_scenario", "load_sweep", "rest_bed", "run", "sweep"]
