"""Helpers of ``Simulator.rollout``: the optional tqdm progress bar and the frame files (the
boundary surface of every state, ASCII PLY or OBJ by the file's suffix).

The writer here is private and small; ``diffipc.mesh.write_surface`` (once it exists) is the
public one."""

import os
import sys

import numpy as np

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


def write_surface(path, vertices, faces):
    """Writes the triangle mesh (``vertices`` (N, 3), ``faces`` (F, 3) indices) to ``path`` as
    ASCII PLY (``.ply``) or OBJ (``.obj``); other suffixes raise ValueError."""
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    suffix = os.path.splitext(str(path))[1].lower()
    if suffix not in (".ply", ".obj"):
        raise ValueError(f"frames: expected a path ending in .ply or .obj, got {str(path)!r}")
    vertex_lines = "\n".join(" ".join(repr(float(c)) for c in v) for v in vertices)
    if suffix == ".ply":
        face_lines = "\n".join("3 " + " ".join(str(i) for i in f) for f in faces)
        header = (
            "ply\nformat ascii 1.0\ncomment written by diffipc\n"
            f"element vertex {len(vertices)}\nproperty double x\nproperty double y\nproperty double z\n"
            f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
        )
        text = header + vertex_lines + "\n" + face_lines + "\n"
    else:
        # OBJ indices start at 1.
        text = ("".join(f"v {line}\n" for line in vertex_lines.split("\n")) if len(vertices) else "") + "".join(
            "f " + " ".join(str(i + 1) for i in f) + "\n" for f in faces
        )
    with open(path, "w") as file:
        file.write(text)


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
