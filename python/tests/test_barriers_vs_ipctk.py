"""Barrier functions and PSD projection, equal to IPC Toolkit 1.6.1's."""

import numpy as np
import pytest

import diffipc

ipctk = pytest.importorskip("ipctk")

BARRIERS = ["ClampedLogBarrier", "NormalizedClampedLogBarrier", "ClampedLogSqBarrier", "CubicBarrier", "TwoStageBarrier"]


def rel_close(a, b, rtol=1e-10, floor=1e-300):
    return abs(a - b) <= rtol * max(abs(b), floor)


def samples(rng, n=3000):
    dhat = 10.0 ** rng.uniform(-6, 0, n)
    # d across (0, 2 dhat): near 0, near dhat and beyond. Closer to dhat than 1e-5 ipctk's
    # ln(d / dhat) loses digits (diffipc takes it through ln_1p); tests/barrier.rs checks
    # diffipc there against exact arithmetic.
    frac = np.concatenate([10.0 ** rng.uniform(-12, 0, n // 3), 1 - 10.0 ** rng.uniform(-5, -1, n // 3),
                           rng.uniform(0, 2, n - 2 * (n // 3))])
    return list(zip(frac * dhat, dhat))


@pytest.mark.parametrize("name", BARRIERS)
def test_barrier_and_derivatives_equal_ipctk(rng, name):
    ours, theirs = getattr(diffipc, name)(), getattr(ipctk, name)()
    for d, dhat in samples(rng):
        assert rel_close(ours(d, dhat), theirs(d, dhat)), (name, d, dhat)
        assert rel_close(ours.first_derivative(d, dhat), theirs.first_derivative(d, dhat)), (name, d, dhat)
        assert rel_close(ours.second_derivative(d, dhat), theirs.second_derivative(d, dhat)), (name, d, dhat)
    for dhat in [1e-6, 1e-3, 1.0]:
        assert rel_close(ours.units(dhat), theirs.units(dhat)), (name, dhat)


def test_free_barrier_functions_equal_ipctk(rng):
    for d, dhat in samples(rng):
        assert rel_close(diffipc.barrier(d, dhat), ipctk.barrier(d, dhat))
        assert rel_close(diffipc.barrier_first_derivative(d, dhat), ipctk.barrier_first_derivative(d, dhat))
        assert rel_close(diffipc.barrier_second_derivative(d, dhat), ipctk.barrier_second_derivative(d, dhat))


@pytest.mark.parametrize("name", BARRIERS)
def test_barrier_rejects_bad_dhat(name):
    b = getattr(diffipc, name)()
    for dhat in [0.0, -1.0, np.nan, np.inf]:
        with pytest.raises(ValueError, match="dhat"):
            b(0.5, dhat)
    with pytest.raises(ValueError, match="d"):
        b(np.nan, 1.0)


@pytest.mark.parametrize("n", [1, 3, 6, 12, 24])
def test_project_to_psd_and_pd_equal_ipctk(rng, n):
    for _ in range(200):
        a = rng.normal(size=(n, n))
        a = a + a.T
        for method in ["NONE", "CLAMP", "ABS"]:
            ours = diffipc.project_to_psd(a, getattr(diffipc.PSDProjectionMethod, method))
            theirs = ipctk.project_to_psd(a, getattr(ipctk.PSDProjectionMethod, method))
            assert np.max(np.abs(ours - theirs)) <= 1e-10 * max(np.max(np.abs(theirs)), 1.0), method
        ours = diffipc.project_to_pd(a, 1e-8)
        theirs = ipctk.project_to_pd(a, 1e-8)
        assert np.max(np.abs(ours - theirs)) <= 1e-10 * max(np.max(np.abs(theirs)), 1.0)


def test_project_to_psd_rejects_bad_matrices():
    with pytest.raises(ValueError, match="square"):
        diffipc.project_to_psd(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="finite"):
        diffipc.project_to_psd(np.array([[np.nan, 0.0], [0.0, 1.0]]))
