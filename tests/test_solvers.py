"""The Model Exchange master's CVODE (`dualarm.cosim.solvers`) on an ODE with a known solution: with its exact Jacobian handed over, with CVODE's finite differences, and with a Jacobian that fails.

Independent truth: x' = A x for a damped oscillator pair, whose solution is expm(A t) x0 (the
eigen-decomposition of A, computed by numpy), and the root of an indicator that crosses zero at
a time known in closed form.
"""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from dualarm.cosim import solvers

# Two damped oscillators, coupled: eigenvalues -0.1 +- 2i and -0.3 +- 5i (about).
A = np.array([[0.0, 1.0, 0.0, 0.0],
              [-4.0, -0.2, 0.5, 0.0],
              [0.0, 0.0, 0.0, 1.0],
              [0.3, 0.0, -25.0, -0.6]])
X0 = np.array([1.0, 0.0, -0.5, 0.2])


def as_array(p, n):
    return np.ctypeslib.as_array(ctypes.cast(p, ctypes.POINTER(ctypes.c_double)), (n,))


def linear_ode(jacobian=None, indicator=None):
    n = len(X0)

    def derivatives(_t, x, dx):
        as_array(dx, n)[:] = A @ as_array(x, n)

    def indicators(t, x, z):
        if indicator is not None:
            as_array(z, 1)[0] = indicator(t, as_array(x, n))

    return solvers.Ode(n, 0 if indicator is None else 1, derivatives, indicators, np.ones(n), jacobian)


def exact(t):
    w, v = np.linalg.eig(A)
    return np.real(v @ np.diag(np.exp(w * t)) @ np.linalg.solve(v, X0))


def integrate(ode, jacobian, t_end=2.0):
    cvode = solvers.Cvode(ode, 0.0, X0.copy(), rtol=1e-10, jacobian=jacobian)
    try:
        t, root = cvode.advance(t_end)
        cvode.reset(t)  # adds the counts of the stretch to the totals
        return t, root, cvode.x.copy(), cvode
    finally:
        cvode.close()


def test_the_exact_jacobian_is_called_and_gives_the_solution():
    calls = []

    def jacobian(_t, x, J):
        calls.append(1)
        J[:, :] = A

    _, _, x, cvode = integrate(linear_ode(jacobian), "exact")
    np.testing.assert_allclose(x, exact(2.0), rtol=0, atol=1e-6)  # rtol 1e-10, global error
    assert cvode.jacobians == len(calls) > 0


def test_finite_differences_give_the_same_solution_without_the_jacobian():
    def jacobian(*_):
        raise AssertionError("jacobian='fd' must not call the model's Jacobian")

    _, _, x_fd, cvode = integrate(linear_ode(jacobian), "fd")
    np.testing.assert_allclose(x_fd, exact(2.0), rtol=0, atol=1e-6)
    assert cvode.jacobians > 0  # CVODE's own difference quotients


def test_a_wrong_jacobian_shows_in_the_work_not_in_the_solution():
    # The Newton iteration only converges slower with a poor Jacobian: the error test still
    # holds the solution to the tolerance. The truth of the exact one is its lower cost.
    def wrong(_t, _x, J):
        J[:, :] = 0.0

    def right(_t, _x, J):
        J[:, :] = A

    *_, x_wrong, poor = integrate(linear_ode(wrong), "exact")
    *_, x_right, good = integrate(linear_ode(right), "exact")
    np.testing.assert_allclose(x_wrong, exact(2.0), rtol=0, atol=1e-6)
    assert good.evaluations < poor.evaluations


def test_a_failing_jacobian_stops_the_integration_with_its_reason():
    def failing(*_):
        raise ValueError("directional derivative refused")

    with pytest.raises(RuntimeError, match="directional derivative refused"):
        integrate(linear_ode(failing), "exact")


def test_an_exact_jacobian_is_refused_where_the_model_has_none():
    with pytest.raises(ValueError, match="no Jacobian"):
        solvers.Cvode(linear_ode(None), 0.0, X0.copy(), jacobian="exact")
    with pytest.raises(ValueError, match="jacobian = 'newton'"):
        solvers.Cvode(linear_ode(None), 0.0, X0.copy(), jacobian="newton")


def test_a_root_is_located_with_the_exact_jacobian():
    # The first oscillator's angle x1 crosses 0 first at the time found on a fine grid of the
    # exact solution (refined by bisection).
    lo, hi = 0.0, 2.0
    grid = np.linspace(lo, hi, 20001)
    first = next(i for i, t in enumerate(grid) if exact(t)[0] <= 0)
    lo, hi = grid[first - 1], grid[first]
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if exact(mid)[0] > 0 else (lo, mid)
    t, root, _, _ = integrate(linear_ode(lambda _t, _x, J: J.__setitem__(slice(None), A), lambda _t, x: x[0]),
                              "exact")
    assert root
    assert abs(t - lo) < 1e-7
