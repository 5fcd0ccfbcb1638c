"""diffipc: Incremental Potential Contact with derivatives checked by automatic differentiation.

The names follow IPC Toolkit's Python module, so ``import diffipc as ipctk`` runs its
tutorial. Every distance is a *squared* distance; derivatives are with respect to the
row-flattened stencil (x0, y0, z0, x1, ...).
"""

from ._core import *  # noqa: F401,F403
from ._core import __version__  # noqa: F401
from . import verify  # noqa: F401
from ._distance import edge_edge_mollifier, point_plane_distance, point_plane_distance_gradient, point_plane_distance_hessian  # noqa: F401,E402
