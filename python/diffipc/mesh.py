"""Tetrahedral meshes, with torch-diffsim's names (``diffsim.mesh``).

``TetrahedralMesh(vertices, tetrahedra)`` holds validated rest geometry: rest shape matrices
``Dm`` (:math:`D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]`) and their inverses ``Dm_inv``, rest
volumes :math:`V = \\det D_m / 6 > 0`, lumped masses, deformation gradients
:math:`F = D_s D_m^{-1}`, and the outward boundary surface as a :class:`diffipc.CollisionMesh`.
Generators: ``create_cube``, ``create_box``, ``create_beam``, and :func:`from_surface` (the
voxelized inside of a closed triangle surface); files: Gmsh ``.msh`` (ASCII 2.2 and 4.1)
natively, anything meshio reads through :func:`read` / ``from_file`` / ``from_meshio``; triangle
surfaces out through :func:`write_surface` (PLY or OBJ).
"""

import os

from . import _core
from ._core import TetrahedralMesh

__all__ = ["TetrahedralMesh", "read", "from_meshio", "read_msh", "from_surface", "write_surface"]


def from_surface(vertices, faces, resolution):
    """The voxelized inside of the closed triangle surface ``vertices`` (V, 3), outward
    ``faces`` (F, 3): ``resolution`` cubic cells along the bounding box's longest side, the
    cells whose centres the surface winds around (generalized winding number > 1/2) kept,
    6 tetrahedra each (see :meth:`TetrahedralMesh.from_surface`)."""
    return TetrahedralMesh.from_surface(vertices, faces, resolution)


def write_surface(path, vertices, faces, binary=True):
    """Writes the triangle surface ``vertices`` (V, 3), ``faces`` (F, 3) to ``path``: PLY
    (binary little-endian, ASCII with ``binary=False``) for a ``.ply`` suffix, OBJ for
    ``.obj``; :func:`diffipc.read_mesh` reads it back exactly. ValueError on malformed arrays or
    another suffix, OSError when the file cannot be written."""
    _core.write_surface(os.fspath(path), vertices, faces, binary)


def read(filename):
    """The tetrahedral mesh in ``filename``: ``.msh`` by diffipc's reader, any other format
    meshio reads (VTK, VTU, MEDIT, XDMF, ...) through meshio; its ``tetra`` cells are used."""
    return TetrahedralMesh.from_file(filename)


def from_meshio(mesh):
    """A :class:`TetrahedralMesh` from a ``meshio.Mesh`` (its points and ``tetra`` cells)."""
    return TetrahedralMesh.from_meshio(mesh)


def read_msh(path):
    """A :class:`TetrahedralMesh` from a Gmsh ``.msh`` file (ASCII 2.2 or 4.1)."""
    return TetrahedralMesh.from_msh(path)
