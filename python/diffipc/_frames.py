"""Helpers of ``Simulator.rollout``: the optional tqdm progress bar and the frame files (the
boundary surface of every state, binary PLY or OBJ by the file's suffix, written by
:func:`diffipc.mesh.write_surface`)."""

import os
import sys

import numpy as np

from .mesh import write_surface

#: The number of steps from which a rollout shows a progress bar by default (on a terminal).
PROGRESS_MIN_STEPS = 100


def progress_bar(num_steps, progress):
    """A tqdm bar over ``num_steps`` steps, or None: when ``progress`` is False, when tqdm is
    not installed, or when ``progress`` is None and the rollout is short or stderr is not a
    terminal."""
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        progress = num_steps >= PROGRESS_MIN_STEPS and bool(isatty and isatty())
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=num_steps, unit="step", desc="diffipc rollout")


class FrameWriter:
    """Writes state ``t`` of a rollout to ``pattern.format(t)``: the boundary vertices of
    ``mesh`` (a TetrahedralMesh) at the state's positions and its outward surface triangles.
    Missing directories are created."""

    def __init__(self, pattern, mesh):
        try:
            pattern.format(0)
        except (IndexError, KeyError, ValueError) as error:
            raise ValueError(f"frames: expected a format string with one field such as "
                             f"'out/frame_{{:04d}}.ply', got {pattern!r} ({error})") from None
        if pattern.format(0) == pattern.format(1):
            raise ValueError(f"frames: {pattern!r} names every frame the same; add a field such as {{:04d}}")
        suffix = os.path.splitext(pattern.format(0))[1].lower()
        if suffix not in (".ply", ".obj"):
            raise ValueError(f"frames: expected a path ending in .ply or .obj, got {pattern!r}")
        self.pattern = pattern
        self.boundary_vertices = np.asarray(mesh.boundary_vertices)
        self.faces = np.asarray(mesh.surface_faces)

    def __call__(self, t, positions):
        path = self.pattern.format(t)
        directory = os.path.dirname(path)
        if directory:
            os.makedirs(directory, exist_ok=True)
        write_surface(path, np.asarray(positions)[self.boundary_vertices], self.faces)

