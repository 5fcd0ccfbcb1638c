"""diffipc.optim.minimize: L-BFGS-B and Adam on Rosenbrock and a quadratic, bounds, the
callback, the history, and bad input raising ValueError naming the argument."""

import numpy as np
import pytest

from diffipc.optim import minimize


def rosenbrock(x):
    value = np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2)
    grad = np.zeros_like(x)
    grad[:-1] = -400.0 * x[:-1] * (x[1:] - x[:-1] ** 2) - 2.0 * (1.0 - x[:-1])
    grad[1:] += 200.0 * (x[1:] - x[:-1] ** 2)
    return value, grad


CENTRE = np.array([1.0, -2.0, 3.0])
SCALES = np.array([1.0, 4.0, 0.5])


def quadratic(x):
    d = x - CENTRE
    return 0.5 * float(np.sum(SCALES * d * d)), SCALES * d


def test_lbfgsb_solves_rosenbrock():
    result = minimize(rosenbrock, [-1.2, 1.0, 0.5], max_iterations=500, progress=False)
    assert result.success, result.message
    assert np.allclose(result.x, 1.0, atol=1e-4)
    assert result.fun < 1e-8
    assert result.method == "L-BFGS-B"
    h = result.history
    assert len(h.loss) == len(h.grad_norm) == result.nfev
    assert len(h.iteration_loss) == result.nit + 1
    assert h.iteration_loss[-1] <= h.iteration_loss[0]
    assert h.grad_norm[0] == pytest.approx(np.linalg.norm(rosenbrock(np.array([-1.2, 1.0, 0.5]))[1]))


def test_adam_solves_a_quadratic():
    result = minimize(quadratic, np.zeros(3), method="adam", learning_rate=0.1, max_iterations=2000, tol=1e-6,
                      progress=False)
    assert result.success, result.message
    assert np.allclose(result.x, CENTRE, atol=1e-5)
    assert result.nit < 2000
    assert len(result.history.iteration_loss) == result.nit + 1 == result.nfev


def test_adam_on_rosenbrock_gets_close():
    result = minimize(rosenbrock, [-1.0, 1.0], method="ADAM", learning_rate=0.02, max_iterations=3000,
                      progress=False)
    assert not result.success  # no tol: it ran out of iterations
    assert np.allclose(result.x, 1.0, atol=0.05)


@pytest.mark.parametrize("method", ["L-BFGS-B", "adam"])
def test_bounds_hold_the_solution_at_the_active_bound(method):
    bounds = [(None, 0.5), (-1.0, 1.0), (0.0, None)]  # x0 and x1 bounded away from the centre
    seen = []
    result = minimize(quadratic, [0.0, 0.0, 10.0], method=method, bounds=bounds, learning_rate=0.05,
                      max_iterations=3000, tol=1e-8, progress=False,
                      callback=lambda x, f, g: seen.append(x) and None)
    assert np.allclose(result.x, [0.5, -1.0, 3.0], atol=1e-4), result
    lower = np.array([-np.inf, -1.0, 0.0])
    upper = np.array([0.5, 1.0, np.inf])
    assert all(np.all(x >= lower) and np.all(x <= upper) for x in seen)


@pytest.mark.parametrize("method", ["L-BFGS-B", "adam"])
def test_bounds_that_fix_every_variable_give_the_clipped_start(method):
    result = minimize(quadratic, [5.0, -5.0, 0.0], method=method, bounds=[(1.0, 1.0), (-2.0, -2.0), (0.5, 0.5)],
                      max_iterations=5, progress=False)
    assert np.array_equal(result.x, [1.0, -2.0, 0.5])
    assert result.fun == quadratic(result.x)[0] and result.nfev >= 1
    assert result.nit >= 0


def test_start_outside_the_bounds_is_clipped():
    points = []

    def recorded(x):
        points.append(x)
        return quadratic(x)

    result = minimize(recorded, [5.0, -5.0, 1.0], bounds=[(0, 2)] * 3, progress=False)
    assert np.array_equal(points[0], [2.0, 0.0, 1.0])
    assert np.allclose(result.x, [1.0, 0.0, 2.0], atol=1e-6)


@pytest.mark.parametrize("method", ["L-BFGS-B", "adam"])
def test_callback_sees_every_iteration_and_can_stop(method):
    calls = []

    def callback(x, fun, grad):
        calls.append((x, fun, grad))
        return len(calls) == 3

    result = minimize(rosenbrock, [-1.2, 1.0], method=method, callback=callback, max_iterations=100, progress=False)
    assert len(calls) == 3
    assert not result.success and "callback" in result.message
    assert result.nit == 2
    x, fun, grad = calls[-1]
    assert fun == pytest.approx(rosenbrock(x)[0]) and np.allclose(grad, rosenbrock(x)[1])


def test_progress_bar_runs(capsys):
    result = minimize(quadratic, np.zeros(3), progress=True, max_iterations=5)
    assert result.nit <= 5
    assert "diffipc" in capsys.readouterr().err


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"fun_and_grad": 3.0}, "fun_and_grad"),
        ({"x0": [[1.0, 2.0]]}, "x0"),
        ({"x0": [np.nan, 1.0, 2.0]}, "x0"),
        ({"x0": []}, "x0"),
        ({"method": "newton"}, "method"),
        ({"bounds": [(0, 1)]}, "bounds"),
        ({"bounds": [(1, 0), (0, 1), (0, 1)]}, "bounds"),
        ({"bounds": [(0, 1), "ab", (0, 1)]}, "bounds"),
        ({"max_iterations": 0}, "max_iterations"),
        ({"tol": -1.0}, "tol"),
        ({"learning_rate": 0.0}, "learning_rate"),
        ({"callback": 5}, "callback"),
        ({"fun_and_grad": lambda x: (0.0, np.zeros(2))}, "fun_and_grad"),
        ({"fun_and_grad": lambda x: (np.nan, np.zeros(3))}, "fun_and_grad"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(kwargs, name):
    args = {"fun_and_grad": quadratic, "x0": np.zeros(3), "progress": False, **kwargs}
    with pytest.raises(ValueError, match=name):
        minimize(**args)
