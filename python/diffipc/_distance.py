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
