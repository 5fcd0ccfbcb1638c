import numpy as np
import pytest

from diffipc.verify import check_gradient, check_hessian


def rosenbrock(x):
    return (1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2


def rosenbrock_gradient(x):
    return np.array([-2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] ** 2), 200 * (x[1] - x[0] ** 2)])


def rosenbrock_hessian(x):
    return np.array([[2 - 400 * x[1] + 1200 * x[0] ** 2, -400 * x[0]], [-400 * x[0], 200.0]])


def test_correct_derivatives_pass():
    x = np.array([0.3, -0.7])
    assert check_gradient(rosenbrock, rosenbrock_gradient, x)
    assert check_hessian(rosenbrock_gradient, rosenbrock_hessian, x)


def test_a_wrong_gradient_is_caught():
    x = np.array([0.3, -0.7])
    check = check_gradient(rosenbrock, lambda x: 1.01 * rosenbrock_gradient(x), x)
    assert not check and check.error > 1e-3


def test_a_wrong_hessian_is_caught():
    x = np.array([0.3, -0.7])
    assert not check_hessian(rosenbrock_gradient, lambda x: rosenbrock_hessian(x) + np.eye(2), x)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="x"):
        check_gradient(rosenbrock, rosenbrock_gradient, [np.nan, 1.0])
    with pytest.raises(ValueError, match="grad"):
        check_gradient(rosenbrock, lambda x: np.zeros(3), [0.0, 1.0])
