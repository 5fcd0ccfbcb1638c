"""The built-in losses of diffipc.losses: gradients equal central finite differences on random
trajectories (pure numpy, no simulator), values equal their definitions, bad input raises
ValueError naming the argument."""

import numpy as np
import pytest

from diffipc import losses


def central_differences(f, x, h=1e-6):
    grad = np.zeros_like(x)
    for idx in np.ndindex(x.shape):
        xp, xm = x.copy(), x.copy()
        xp[idx] += h
        xm[idx] -= h
        grad[idx] = (f(xp) - f(xm)) / (2 * h)
    return grad


def check_gradient(loss, x, rtol=1e-6):
    value, grad = loss(x)
    assert grad.shape == x.shape
    fd = central_differences(lambda y: loss(y)[0], x)
    scale = np.abs(fd).max()
    assert scale > 0
    assert np.abs(grad - fd).max() <= rtol * scale, (grad, fd)
    return value, grad


@pytest.mark.parametrize("frame", [-1, 0, 1])
def test_final_position_mse_gradient(frame):
    rng = np.random.default_rng(1)
    x = rng.normal(size=(3, 5, 3))
    target = rng.normal(size=(5, 3))
    value, grad = check_gradient(lambda y: losses.final_position_mse(y, target, frame=frame), x)
    assert value == pytest.approx(np.mean((x[frame] - target) ** 2))
    others = [k for k in range(3) if k != frame % 3]
    assert not grad[others].any()


@pytest.mark.parametrize("weighted", [False, True])
def test_centroid_distance_gradient(weighted):
    rng = np.random.default_rng(2)
    x = rng.normal(size=(4, 6, 3))
    target = rng.normal(size=3)
    masses = rng.uniform(0.5, 2.0, size=6) if weighted else None
    value, _ = check_gradient(lambda y: losses.centroid_distance(y, target, frame=-2, masses=masses), x)
    w = np.ones(6) if masses is None else masses
    c = (w[:, None] * x[-2]).sum(0) / w.sum()
    assert value == pytest.approx(0.5 * np.sum((c - target) ** 2))


@pytest.mark.parametrize("subset", [False, True])
def test_chamfer_distance_gradient(subset):
    # Random points in general position: no ties among nearest neighbours, and the
    # perturbation h = 1e-6 is far below the gap to the second-nearest point.
    rng = np.random.default_rng(3)
    x = rng.normal(size=(2, 8, 3))
    target = rng.normal(size=(5, 3))
    vertices = np.array([0, 2, 3, 5, 7]) if subset else None
    value, grad = check_gradient(lambda y: losses.chamfer_distance(y, target, vertices=vertices), x)
    p = x[-1] if vertices is None else x[-1][vertices]
    d2 = ((p[:, None, :] - target[None, :, :]) ** 2).sum(-1)
    assert value == pytest.approx(d2.min(1).mean() + d2.min(0).mean())
    if subset:
        assert not grad[-1][[1, 4, 6]].any()
    assert not grad[0].any()


def test_losses_accept_a_rollout_like_object_and_a_dict():
    x = np.random.default_rng(4).normal(size=(2, 3, 3))

    class FakeRollout:
        positions = x

    target = np.zeros((3, 3))
    expected = losses.final_position_mse(x, target)[0]
    assert losses.final_position_mse(FakeRollout(), target)[0] == expected
    assert losses.final_position_mse({"positions": x}, target)[0] == expected


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda x: losses.final_position_mse(x, np.zeros((2, 3))), "target"),
        (lambda x: losses.final_position_mse(x[0], np.zeros((3, 3))), "positions"),
        (lambda x: losses.final_position_mse(x, np.zeros((3, 3)), frame=5), "frame"),
        (lambda x: losses.centroid_distance(x, [0.0, 0.0]), "target"),
        (lambda x: losses.centroid_distance(x, [0.0, 0.0, 0.0], masses=[1.0, -1.0, 1.0]), "masses"),
        (lambda x: losses.chamfer_distance(x, np.zeros((0, 3))), "target"),
        (lambda x: losses.chamfer_distance(x, np.zeros((2, 3)), vertices=[0, 7]), "vertices"),
        (lambda x: losses.chamfer_distance(np.full_like(x, np.nan), np.zeros((2, 3))), "positions"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, name):
    x = np.zeros((2, 3, 3))
    with pytest.raises(ValueError, match=name):
        call(x)
