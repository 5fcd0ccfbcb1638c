"""Distances, barriers and their derivatives from Python, checked against IPC Toolkit.

Run: .venv/bin/python python/examples/distances_and_barriers.py
"""

import numpy as np

import diffipc
from diffipc.verify import check_gradient, check_hessian

try:
    import ipctk
except ImportError:  # the comparison column is optional
    ipctk = None

rng = np.random.default_rng(0)
dhat = 1e-3

# A point just above a triangle: squared distance, type, and the barrier of it.
p, t0, t1, t2 = np.array([0.2, 0.3, 0.02]), np.zeros(3), np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
d = diffipc.point_triangle_distance(p, t0, t1, t2)
print(f"point-triangle: d = {d:.3e} (squared), type {diffipc.point_triangle_distance_type(p, t0, t1, t2).name}")
barrier = diffipc.ClampedLogBarrier()
print(f"clamped log barrier b(d, dhat={dhat}) = {barrier(d, dhat):.6e}")


# The barrier of the distance as a function of the 12 stencil coordinates, with the chain rule.
def energy(x):
    return barrier(diffipc.point_triangle_distance(*x.reshape(4, 3)), dhat)


def energy_gradient(x):
    d = diffipc.point_triangle_distance(*x.reshape(4, 3))
    return barrier.first_derivative(d, dhat) * diffipc.point_triangle_distance_gradient(*x.reshape(4, 3))


def energy_hessian(x):
    d = diffipc.point_triangle_distance(*x.reshape(4, 3))
    g = diffipc.point_triangle_distance_gradient(*x.reshape(4, 3))
    H = diffipc.point_triangle_distance_hessian(*x.reshape(4, 3))
    return barrier.second_derivative(d, dhat) * np.outer(g, g) + barrier.first_derivative(d, dhat) * H


x = np.concatenate([p - np.array([0, 0, 0.0195]), t0, t1, t2])  # 5e-4 above: inside dhat
print("gradient check:", check_gradient(energy, energy_gradient, x))
print("Hessian check: ", check_hessian(energy_gradient, energy_hessian, x))
H_psd = diffipc.project_to_psd(energy_hessian(x), diffipc.PSDProjectionMethod.CLAMP)
print(f"smallest eigenvalue before/after PSD projection: {np.linalg.eigvalsh(energy_hessian(x)).min():.3e} / "
      f"{np.linalg.eigvalsh(H_psd).min():.3e}")

# The same numbers as IPC Toolkit on random edge pairs.
if ipctk is not None:
    worst = 0.0
    for _ in range(1000):
        ea0, ea1, eb0, eb1 = rng.uniform(-1, 1, (4, 3))
        ours = diffipc.edge_edge_distance_hessian(ea0, ea1, eb0, eb1)
        theirs = ipctk.edge_edge_distance_hessian(ea0, ea1, eb0, eb1)
        worst = max(worst, np.abs(ours - theirs).max() / max(np.abs(theirs).max(), 1e-300))
    print(f"edge-edge Hessian vs ipctk {ipctk.__name__}: worst relative difference {worst:.1e} over 1000 pairs")
