"""Python-side overloads of the distance functions (IPC Toolkit's signatures)."""

from . import _core


def _plane_overload(from_triangle, from_normal, name):
    def f(p, *plane):
        if len(plane) == 3:
            return from_triangle(p, *plane)
        if len(plane) == 2:
            return from_normal(p, *plane)
        raise TypeError(f"{name}(p, t0, t1, t2) or {name}(p, origin, normal): got {1 + len(plane)} arguments")

    f.__name__ = name
    f.__doc__ = (f"{from_triangle.__doc__}\n\nWith (p, origin, normal): {from_normal.__doc__} "
                 "The derivatives of that form are with respect to p only.")
    return f


point_plane_distance = _plane_overload(
    _core.point_plane_distance, _core.point_plane_distance_from_normal, "point_plane_distance")
point_plane_distance_gradient = _plane_overload(
    _core.point_plane_distance_gradient, _core.point_plane_distance_from_normal_gradient,
    "point_plane_distance_gradient")
point_plane_distance_hessian = _plane_overload(
    _core.point_plane_distance_hessian, _core.point_plane_distance_from_normal_hessian,
    "point_plane_distance_hessian")


def edge_edge_mollifier(*args):
    """Edge-edge mollifier, as IPC Toolkit overloads it.

    ``edge_edge_mollifier(x, eps_x)``: the scalar mollifier of the squared cross-product
    norm ``x``, ``m = (2 - x/eps_x)(x/eps_x)`` below ``eps_x`` and 1 beyond.
    ``edge_edge_mollifier(ea0, ea1, eb0, eb1, eps_x)``: the same at
    ``x = |(ea1 - ea0) x (eb1 - eb0)|^2``.
    """
    if len(args) == 2:
        return _core.mollifier(*args)
    if len(args) == 5:
        return _core.edge_edge_mollifier(*args)
    raise TypeError(f"edge_edge_mollifier(x, eps_x) or edge_edge_mollifier(ea0, ea1, eb0, eb1, eps_x): got {len(args)} arguments")
