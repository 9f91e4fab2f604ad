"""kinerr: large kinematic error propagation in planar serial arms on the motion group SE(2).

How joint errors accumulate at the end effector, as the full probability density on SE(2),
computed as a product of motion-group Fourier matrices (Wang & Chirikjian, "Large kinematic error
propagation in revolute manipulators") and checked against Monte Carlo and brute force.

    import kinerr
    arm = kinerr.paper_chain(sigma2=0.1)
    plan = kinerr.SE2SpectrumPlan(10, kinerr.RadialQuadrature.paper_uniform(0.2, 300))
    grid = kinerr.make_polar_grid(0.008, 0.016, 200, 360)
    density = kinerr.SE2PolarSynthesis(plan, grid).execute(plan.position_row(arm))
    density.values  # numpy array (200, 360), p(r_j, phi_l) w.r.t. dx dy

Formulas and conventions: docs/conventions.md; configuration files: docs/config.md.
Errors are raised as kinerr.InvalidInput / kinerr.ConfigError (ValueError), kinerr.ResourceLimit
(ValueError and MemoryError) and kinerr.OutputError (OSError), all kinerr.Error, with the
messages the `kinerr` command-line tool prints.


Configurations as typed keyword-argument objects (every key of docs/config.md): kinerr.config;
query answers, report and notebook views of results: kinerr.results (attached to RunResult);
matplotlib pictures: kinerr.plotting (imports matplotlib when used). Spatial arms:
kinerr.config.SpatialRun, executed by kinerr.config.execute into a kinerr.spatial.SpatialResult;
sweeps: kinerr.sweep(run) into a kinerr.sweeps.SweepResult.
"""

from . import _core
from ._core import *  # noqa: F401,F403  (every public name of the compiled module; see _core.pyi)
from . import config, results, spatial, sweeps
from .sweeps import sweep
from .allocate import allocate  # noqa: E402  (kinerr.allocate(AllocateConfig): docs/allocation.md)

results.install()

__version__: str = _core.__version__

__all__ = sorted(name for name in dir(_core) if not name.startswith("_"))
