"""What the example scripts of examples/ and the Python tests of tests/python
share to drive the project's FMUs with fmpy:

* :class:`FmuInstance` (``instance``): one FMU instance, opened (unpacked,
  instantiated, initialized with start values by name), its variables read
  and written by name, stepped, terminated and freed; :func:`quiet_callbacks`;
* ``model``: what the FMUs state about themselves, the source of truth for
  the examples and the tests: the items of the enumerations (``cycle``,
  ``strategy``, ``mode``) from the model descriptions, and each built-in
  cycle's end time and length from DriveCycle.fmu;
* ``master``: the fmpy co-simulation master of a controller and its plant
  (:func:`run_system`) and the λ* bisection (:func:`lambda_star`);
* ``baseline``: a plant alone with baseline setpoints (:func:`run_plant`);
* ``project``: the repository's paths, the release binaries, the CSV writer;
* ``ssp`` (imported on its own): the systems (.ssp) in fmu-master,
  simulate_ssp, libcosim and ecos.

The examples import it as ``powernet_fmu`` (their folder is on ``sys.path``
when they run); the tests' ``conftest.py`` puts examples/ on the path.
"""

from .baseline import PLANT_SETPOINTS, PLANTS, Policy, apply_setpoints, baseline_setpoints, run_plant
from .instance import FmuInstance, Value, enumeration, quiet_callbacks, text_of
from .master import MEASUREMENTS, SETPOINTS, VEHICLES, lambda_star, run_system
from .model import NOT_BUILT_IN, Cycle, builtin_cycles, drive_cycle, kinds
from .project import FMU_DIR, ROOT, check_choice, release_binary, write_csv

__all__ = [
    "FMU_DIR", "MEASUREMENTS", "NOT_BUILT_IN", "PLANTS", "PLANT_SETPOINTS", "ROOT", "SETPOINTS", "VEHICLES",
    "Cycle", "FmuInstance", "Policy", "Value", "apply_setpoints", "baseline_setpoints", "builtin_cycles",
    "check_choice", "drive_cycle", "enumeration", "kinds", "lambda_star", "quiet_callbacks",
    "release_binary", "run_plant", "run_system", "text_of", "write_csv",
]
