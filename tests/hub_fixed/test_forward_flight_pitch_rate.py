"""The harmonic balance's cyclic columns with the blade's pitch rate (case I, issue #17).

In case I the cyclic input is the blade pitch, which turns at the input's rate
(``docs/theory.md`` 16.2); the residual then depends on theta_1c and theta_1s through
the input, its rate and its acceleration, and the Jacobian's cyclic columns carry all
three (two more complex-step rows per azimuth).

Oracle: the same columns by a complex step of theta_1c (theta_1s) through the blade loads
alone, the input and both its rates evaluated at the complex cyclic
(:meth:`PeriodicEquilibrium.control_rates`); the flexbeam loads depend on the pose
only, so they drop out. Agreement to 1e-12 of the column's largest entry (round-off:
both are exact derivatives, summed in another order).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.config import load_config
from bearingless.hub_fixed import RotorModel, blade_loads, flight_hub, solve_periodic_equilibrium
from bearingless.hub_fixed.equilibrium import pitch_075
from bearingless.hub_fixed.periodic import (
    _N,
    _T1C,
    _T1S,
    _jacobian,
    _problem,
    _residual,
    differentiation_matrix,
)
from bearingless.rotor import ROTATION

H = 1e-30


def _columns_by_complex_step(rotor, eq, which: int) -> tuple[np.ndarray, float]:
    """Return the 6 N blade rows and the mean-pitch row of d R / d theta_1c (0) or _1s (1)."""
    Omega = rotor.blade.rotor_speed
    psi = eq.azimuths
    D = differentiation_matrix(psi.size)
    q = eq.q
    qd, qdd = (Omega * D) @ q, (Omega**2 * (D @ D)) @ q
    cyclic = [complex(c) for c in eq.cyclic]
    cyclic[which] += 1j * H
    eq_c = dataclasses.replace(eq, cyclic=tuple(cyclic))  # type: ignore[arg-type]
    c = eq_c.control_inputs(psi)
    rates = eq_c.control_rates(psi, Omega)
    hub = flight_hub(rotor, eq.advance_ratio, eq.shaft_angle, psi)
    loads = blade_loads(rotor, q, qd, qdd, c, eq.induced_inflow_ratio, hub, control_rates=rates)
    L = np.concatenate([loads.force, loads.moment], axis=1).imag / H  # (N, 6)
    T = np.tile(np.eye(_N), (psi.size, 1, 1))
    T[:, ROTATION, ROTATION] = loads.pose.H.real
    rows = np.einsum("kji,kj->ki", T, L).ravel()
    pitch = float(np.mean(pitch_075(loads.pose).imag / H))
    return rows, pitch


@pytest.mark.parametrize("mu", [0.2, 0.35])
def test_cyclic_columns_carry_the_pitch_rate(mu: float) -> None:
    cfg = load_config("nominal", [f"flight.advance_ratio={mu}"])
    rotor = RotorModel.from_config(cfg)
    assert rotor.control.system.input_is_blade_pitch
    eq = solve_periodic_equilibrium(rotor)
    p = _problem(rotor)
    psi = eq.azimuths
    D = differentiation_matrix(psi.size)
    x = np.concatenate(
        [
            eq.q.ravel(),
            [eq.collective_input, *eq.cyclic, eq.induced_inflow_ratio],
        ]
    )
    it = _residual(p, x, psi, D, eq.flexbeam)
    J = _jacobian(p, x, psi, D, it)
    n6 = _N * psi.size
    for which, column in ((0, _T1C), (1, _T1S)):
        rows, pitch = _columns_by_complex_step(rotor, eq, which)
        expected = J[:n6, n6 + column]
        assert_allclose(rows, expected, rtol=0.0, atol=1e-12 * np.abs(expected).max())
        # the mean pitch: zero in the cyclic (a cosine's mean), on the scale of d/d c_0
        assert abs(pitch - J[n6, n6 + column]) <= 1e-12 * abs(J[n6, n6])
        # the rate terms are not negligible here: without them the column differs
        no_rate = expected - it.d_cyclic_rates[which].ravel()
        assert np.abs(no_rate - expected).max() > 1e-6 * np.abs(expected).max()
