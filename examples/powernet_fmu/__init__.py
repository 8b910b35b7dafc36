"""What the example scripts of examples/ and the Python tests of tests/python
share to drive the project's FMUs with fmpy:

* :class:`FmuInstance` (``instance``): one FMU instance, opened (unpacked,
  instantiated, initialized with start values by name), its variables read
  and written by name, stepped, terminated and freed; :func:`quiet_callbacks`;
* ``master``: the fmpy co-simulation master of a controller and its plant
  (:func:`run_system`), the λ* bisection (:func:`lambda_star`), the
  vehicle classes, strategies and cycles;
* ``baseline``: a plant alone with baseline setpoints (:func:`run_plant`);
* ``project``: the repository's paths, the release binaries, the CSV writer;
* ``ssp`` (imported on its own): the systems (.ssp) in fmu-master,
  simulate_ssp, libcosim and ecos.

The examples import it as ``powernet_fmu`` (their folder is on ``sys.path``
when they run); the tests' ``conftest.py`` puts examples/ on the path.
"""

from .baseline import PLANT_SETPOINTS, PLANTS, Policy, apply_setpoints, baseline_setpoints, run_plant
from .instance import FmuInstance, Value, quiet_callbacks, text_of
from .master import CYCLES, MEASUREMENTS, SETPOINTS, STRATEGIES, T_END, VEHICLES, lambda_star, run_system
from .project import FMU_DIR, ROOT, release_binary, write_csv

__all__ = [
    "CYCLES", "FMU_DIR", "MEASUREMENTS", "PLANTS", "PLANT_SETPOINTS", "ROOT", "SETPOINTS", "STRATEGIES", "T_END",
    "VEHICLES", "FmuInstance", "Policy", "Value", "apply_setpoints", "baseline_setpoints", "lambda_star",
    "quiet_callbacks", "release_binary", "run_plant", "run_system", "text_of", "write_csv",
]
