"""diffipc: Incremental Potential Contact with derivatives checked by automatic differentiation.

The names follow IPC Toolkit's Python module, so ``import diffipc as ipctk`` runs its
tutorial. Every distance is a *squared* distance; derivatives are with respect to the
row-flattened stencil (x0, y0, z0, x1, ...).
"""

from ._core import *  # noqa: F401,F403
from ._core import __version__  # noqa: F401
from . import verify  # noqa: F401
from . import collision, material, mesh  # noqa: F401,E402
from . import losses, optim  # noqa: F401,E402
from ._distance import edge_edge_mollifier, point_plane_distance, point_plane_distance_gradient, point_plane_distance_hessian  # noqa: F401,E402


class _BroadPhase:
    """IPC Toolkit 1.6's broad-phase objects, as names for a :class:`BroadPhaseMethod`."""

    broad_phase_method: "BroadPhaseMethod"

    def __repr__(self):
        return f"{type(self).__name__}()"


def _broad_phase_class(name, method):
    return type(name, (_BroadPhase,), {"broad_phase_method": method, "__doc__": f"Broad phase {method.name}."})


BruteForce = _broad_phase_class("BruteForce", BroadPhaseMethod.BRUTE_FORCE)  # noqa: F405
HashGrid = _broad_phase_class("HashGrid", BroadPhaseMethod.HASH_GRID)  # noqa: F405
SpatialHash = _broad_phase_class("SpatialHash", BroadPhaseMethod.SPATIAL_HASH)  # noqa: F405
BVH = LBVH = _broad_phase_class("BVH", BroadPhaseMethod.BVH)  # noqa: F405
SweepAndPrune = _broad_phase_class("SweepAndPrune", BroadPhaseMethod.SWEEP_AND_PRUNE)  # noqa: F405
SweepAndTiniestQueue = _broad_phase_class("SweepAndTiniestQueue", BroadPhaseMethod.SWEEP_AND_TINIEST_QUEUE)  # noqa: F405
