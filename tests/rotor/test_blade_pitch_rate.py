"""A time-varying control input: the blade pitch rate of case I (bearingless.rotor.kernel).

In forward flight the control input varies once per revolution (cyclic pitch). In case I
it is the blade built-in pitch theta_b, so the blade turns about its span axis relative
to the flexbeam tip at theta_b' (``docs/theory.md`` 16.2); in cases II-IV the input moves
massless elements only and its rate does nothing.

Oracles, both by differentiation of what the loads are evaluated at (complex step in
time, exact to round-off):

* the blade's angular velocity relative to the hub is ``axial(C' C^T)`` of its pose
  ``C(t)`` along a trajectory ``q(t), c(t)``;
* its angular acceleration is the time derivative of that angular velocity.

And the compiled kernel against the numpy reference (1e-13 of the largest entry, as in
``test_blade_kernel.py``).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_blade_kernel import _assert_same

from bearingless.config import load_config
from bearingless.hub_fixed import RotorModel, blade_loads, blade_loads_reference
from blade_states import N, random_inputs

H = 1e-30  # complex step in time [s]


def _trajectory(rng: np.random.Generator) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Return random states, and the control input with its two time derivatives."""
    args = random_inputs(rng, "hover", derivative=False)
    c = args["control_input"]
    rates = (rng.normal(size=N) * 0.5, rng.normal(size=N) * 20.0)  # [rad/s, rad/s^2]
    return args, np.array([c, *rates])


def _at(args: dict[str, np.ndarray], c: np.ndarray, t: complex) -> dict[str, object]:
    """Return the state at time ``t`` (second-order Taylor: exact derivatives at 0)."""
    q, qd, qdd = args["q"], args["qd"], args["qdd"]
    return {
        "q": q + qd * t + 0.5 * qdd * t * t,
        "qd": qd + qdd * t,
        "qdd": qdd + 0j * t,
        "control_input": c[0] + c[1] * t + 0.5 * c[2] * t * t,
        "inflow_ratio": args["inflow_ratio"],
        "control_rates": (c[1] + c[2] * t, c[2] + 0j * t),
    }


def _axial(W: np.ndarray) -> np.ndarray:
    return np.stack([W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]], axis=-1)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_case_I_blade_turns_at_the_pitch_rate(seed: int) -> None:
    rotor = RotorModel.from_config(load_config("nominal"))
    assert rotor.control.system.input_is_blade_pitch
    args, c = _trajectory(np.random.default_rng(seed))
    now = blade_loads(rotor, **_at(args, c, 0.0))
    step = blade_loads(rotor, **_at(args, c, 1j * H))
    C = now.pose.C_hub_blade
    C_dot = step.pose.C_hub_blade.imag / H
    omega = _axial(C_dot @ np.swapaxes(C, 1, 2))
    scale = float(np.max(np.abs(omega)))
    assert_allclose(now.pose.omega_rel, omega, rtol=0.0, atol=1e-13 * scale)
    alpha = step.pose.omega_rel.imag / H
    scale = float(np.max(np.abs(alpha)))
    assert_allclose(now.pose.alpha_rel, alpha, rtol=0.0, atol=1e-12 * scale)
    # and the rate changes the loads (it is not ignored)
    still = blade_loads(rotor, **{**_at(args, c, 0.0), "control_rates": None})
    assert np.max(np.abs(still.moment - now.moment)) > 1e-3 * np.max(np.abs(now.moment))


@pytest.mark.parametrize("preset", ["nominal", "case-II", "case-III-T", "case-IV-L"])
@pytest.mark.parametrize("derivative", [False, True], ids=["value", "complex-step"])
def test_kernel_equals_numpy_with_control_rates(preset: str, derivative: bool) -> None:
    rotor = RotorModel.from_config(load_config(preset))
    rng = np.random.default_rng([7, derivative])
    args = random_inputs(rng, "per-row", derivative)
    args["control_rates"] = (rng.normal(size=N) * 0.5, rng.normal(size=N) * 20.0)
    if derivative:
        args["control_rates"] = tuple(
            r + 1j * 1e-30 * rng.normal(size=N) for r in args["control_rates"]
        )
    _assert_same(blade_loads(rotor, **args), blade_loads_reference(rotor, **args), preset)


@pytest.mark.parametrize("preset", ["case-II", "case-III-T", "case-IV-L"])
def test_the_rate_of_an_element_input_moves_nothing(preset: str) -> None:
    rotor = RotorModel.from_config(load_config(preset))
    args = random_inputs(np.random.default_rng(5), "per-row", False)
    moving = blade_loads(rotor, **args, control_rates=(np.full(N, 0.7), np.full(N, 30.0)))
    still = blade_loads(rotor, **args)
    assert_allclose(moving.force, still.force, rtol=0.0, atol=0.0)
    assert_allclose(moving.moment, still.moment, rtol=0.0, atol=0.0)
