"""Drees' steady inflow in the harmonic balance (``aero.inflow_distribution``, issue #17).

Oracles:

* the coefficients against :func:`bearingless.rotor.drees_inflow_gradients`, which
  evaluates Drees' formula through the wake skew angle (another form), to round-off,
  from hover (mu = 1e-6) to an upward flow (lambda < 0);
* their complex-step derivative in lambda against the closed form
  ``dk_x/dlambda = (4/3)(-mu/(r (r + |lambda|)) - 1.8 mu lambda/r) sign``, r the hypotenuse;
* the Jacobian's inflow column, which carries the distribution's dependence on lambda_i,
  against a complex step of lambda_i through the blade loads alone (the flexbeam loads
  depend on the pose only), to 1e-12 of its largest entry.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.config import load_config
from bearingless.hub_fixed import RotorModel, blade_loads, flight_hub, solve_periodic_equilibrium
from bearingless.hub_fixed.periodic import (
    _LAM,
    _N,
    _drees_coefficients,
    _drees_gradients,
    _jacobian,
    _problem,
    _residual,
    differentiation_matrix,
)
from bearingless.rotor import ROTATION, drees_inflow_gradients

H = 1e-30
POINTS = [(0.2, 0.0118), (1e-6, 0.05), (0.3, -0.02), (0.1, 0.04), (0.45, 0.003)]


@pytest.mark.parametrize(("mu", "lam"), POINTS)
def test_coefficients_are_drees(mu: float, lam: float) -> None:
    kx, ky = _drees_coefficients(mu, lam)
    expected = drees_inflow_gradients(mu, lam)
    assert_allclose([float(kx), ky], expected, rtol=4e-15, atol=1e-20)


@pytest.mark.parametrize(("mu", "lam"), POINTS)
def test_complex_step_derivative_is_the_closed_form(mu: float, lam: float) -> None:
    d = _drees_coefficients(mu, lam + 1j * H)[0].imag / H
    r = math.hypot(mu, lam)
    sign = 1.0 if lam >= 0.0 else -1.0
    expected = 4.0 / 3.0 * (-mu * sign / (r * (r + abs(lam))) - 1.8 * mu * lam / r)
    assert abs(d - expected) <= 1e-13 * max(abs(expected), 1e-12)


@pytest.mark.parametrize("preset", ["case-II", "nominal"])
def test_inflow_column_carries_the_distribution(preset: str) -> None:
    cfg = load_config(preset, ["flight.advance_ratio=0.25", 'aero.inflow_distribution="drees"'])
    rotor = RotorModel.from_config(cfg)
    eq = solve_periodic_equilibrium(rotor)
    assert eq.drees is not None
    p = _problem(rotor)
    psi = eq.azimuths
    D = differentiation_matrix(psi.size)
    x = np.concatenate([eq.q.ravel(), [eq.collective_input, *eq.cyclic, eq.induced_inflow_ratio]])
    it = _residual(p, x, psi, D, eq.flexbeam)
    J = _jacobian(p, x, psi, D, it)
    n6 = _N * psi.size
    # the oracle: lambda_i complex in the uniform part and in Drees' gradient
    Omega = rotor.blade.rotor_speed
    lam = eq.induced_inflow_ratio + 1j * H
    kx, ky = _drees_coefficients(eq.advance_ratio, eq.inflow_ratio + 1j * H)
    q = eq.q
    qd, qdd = (Omega * D) @ q, (Omega**2 * (D @ D)) @ q

    def rows(gradient: np.ndarray) -> np.ndarray:
        """Return the 6 N blade rows T^T dL_b/dlambda_i of the complex step for a gradient."""
        loads = blade_loads(
            rotor,
            q,
            qd,
            qdd,
            eq.control_inputs(psi),
            lam,
            flight_hub(rotor, eq.advance_ratio, eq.shaft_angle, psi),
            gradient,
            control_rates=eq.control_rates(psi, Omega),
        )
        L = np.concatenate([loads.force, loads.moment], axis=1).imag / H
        T = np.tile(np.eye(_N), (psi.size, 1, 1))
        T[:, ROTATION, ROTATION] = loads.pose.H.real
        return np.einsum("kji,kj->ki", T, L).ravel()

    expected = rows(_drees_gradients(lam, kx, ky, psi))
    column = J[:n6, n6 + _LAM]
    assert_allclose(column, expected, rtol=0.0, atol=1e-12 * np.abs(expected).max())
    # and the distribution's share of it is not negligible: the gradient held at the orbit
    share = expected - rows(_drees_gradients(eq.induced_inflow_ratio, *eq.drees, psi))
    assert np.abs(share).max() > 1e-3 * np.abs(expected).max()
