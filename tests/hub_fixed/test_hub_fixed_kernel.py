"""Compiled assembly of the hub-fixed equations against its numpy form (hub_fixed.kernel).

Oracle: the numpy assembly that :func:`bearingless.hub_fixed.kernel.equilibrium_rows` and
:func:`~bearingless.hub_fixed.kernel.linear_matrices` replace, written out here as the
package had it: the blade loads of :func:`bearingless.rotor.blade_loads` (the compiled
rows through their general wrapper), :func:`bearingless.rotor.rotor_thrust`,
:func:`bearingless.rotor.momentum_inflow_residual`, ``pitch_075`` and whole-array products
with ``np.linalg.solve``. The kernels sum in another order (loops, no BLAS), so the two
agree to round-off; the state is moved off the equilibrium so that every term of the
Jacobian (also the change of ``H^T`` acting on the unbalance) is exercised.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.config import load_config, replace_key
from bearingless.flexbeam import solve_tip_pose, tip_stiffness
from bearingless.frames import rotation_from_angles
from bearingless.hub_fixed import (
    BLADE,
    CONTROL,
    INFLOW,
    TARGET_ROW,
    UNKNOWNS,
    RotorModel,
    Target,
    blade_loads,
    linearize_hub_fixed,
    solve_equilibrium,
)
from bearingless.hub_fixed.equilibrium import pitch_075
from bearingless.hub_fixed.kernel import equilibrium_rows, linear_matrices, load_derivatives
from bearingless.rotor import (
    ROTATION,
    STEP_DIRECTIONS,
    TRANSLATION,
    StepBatch,
    momentum_inflow_residual,
    rotor_thrust,
    step_directions,
)

H = 1e-30
N = len(UNKNOWNS)
# Round-off of O(10-100) operations on numbers of one scale (the loads of a row, the
# entries of a matrix), with margin: 1e-13 of the largest entry of each row or matrix.
RTOL = 1e-13

# (preset, overrides, target): inflow solved with a pitch target (case I and II), a
# thrust target (inflow set by momentum theory: no inflow unknown), a fixed inflow ratio,
# vacuum; the lag damper on and built-in angles so that every term is there.
CASES = {
    "case-I, pitch, inflow solved": ("nominal", [], "pitch"),
    "case-II, pitch, lag damper": ("case-II", ["lag_damper.stiffness=5e4"], "pitch"),
    "case-III-T, thrust": ("case-III-T", [], "thrust"),
    "case-IV-L, fixed inflow": ("case-IV-L", ["aero.inflow=0.04", "blade.precone=0.03"], "pitch"),
    "case-II, vacuum": ("case-II", ["aero.air_density=0.0"], "pitch"),
}


def _case(name: str) -> tuple[RotorModel, Target]:
    preset, overrides, kind = CASES[name]
    cfg = load_config(preset)
    for item in overrides:
        key, value = item.split("=")
        cfg = replace_key(cfg, key, float(value))
    target = Target.pitch(cfg.analysis.pitch) if kind == "pitch" else Target.thrust(1.5e4)
    return RotorModel.from_config(cfg), target


def _reference_rows(
    rotor: RotorModel, target: Target, x: Any, fb: Any, K_tip: Any, n: int, scale: Any
) -> dict[str, Any]:
    """Return the residual, Jacobian and solves by numpy (the form before the kernel)."""
    xc = x + 1j * H * np.eye(N)
    zero = np.zeros((N, 6), dtype=complex)
    loads = blade_loads(rotor, xc[:, BLADE], zero, zero, xc[:, CONTROL], xc[:, INFLOW])
    pose = loads.pose
    T = np.eye(6)
    T[ROTATION, ROTATION] = pose.H[0].real
    L = np.concatenate((loads.force, loads.moment), axis=1)
    unbalance = L[0].real - np.concatenate((fb.tip_force, fb.tip_moment))
    R, J = np.empty(n), np.empty((n, N))
    R[BLADE] = T.T @ unbalance
    dL = L.imag.T / H
    D = dL.copy()
    D[:, BLADE] -= K_tip @ T
    J[BLADE] = T.T @ D
    J[ROTATION, ROTATION] += (unbalance[ROTATION] @ pose.H.imag[ROTATION]).T / H
    thrust = rotor_thrust(rotor.blade, loads.aero_force)
    trimmed = pitch_075(pose) if target.kind == "pitch" else thrust
    R[TARGET_ROW] = trimmed[0].real - target.value
    J[TARGET_ROW] = trimmed.imag / H
    if n > INFLOW:
        r_in = momentum_inflow_residual(rotor.blade, xc[:, INFLOW], thrust)
        R[INFLOW], J[INFLOW] = r_in[0].real, r_in.imag / H
    rhs = np.zeros((n, 3))
    rhs[:, 0] = -R
    rhs[TARGET_ROW, 1] = 1.0
    rhs[:, 2] = -J[:, INFLOW]
    return {
        "R": R,
        "J": J,
        "dL": dL,
        "solutions": np.linalg.solve(J[:, :n], rhs),
        "values": np.array([thrust[0].real, pitch_075(pose)[0].real]),
        "scaled": float(np.max(np.abs(R / scale))),
    }


def _kernel_rows(
    rotor: RotorModel, target: Target, x: Any, fb: Any, K_tip: Any, n: int, scale: Any
) -> dict[str, Any]:
    batch = StepBatch.allocate(rotor.kernel, step_directions(UNKNOWNS), H)
    batch.evaluate(x)
    model = rotor.blade
    factor = 0.0
    if n > INFLOW:
        area = np.pi * model.radius**2
        factor = 1.0 / (model.air_density * area * (model.rotor_speed * model.radius) ** 2)
    out = {
        "R": np.empty(n),
        "J": np.empty((n, N)),
        "dL": np.empty((6, N)),
        "solutions": np.empty((n, 3)),
        "values": np.empty(2),
    }
    scaled, singular = equilibrium_rows(
        batch.vectors,
        batch.matrices,
        float(x[INFLOW]),
        fb.tip_force,
        fb.tip_moment,
        np.ascontiguousarray(K_tip),
        target.kind == "pitch",
        float(target.value),
        float(model.blades),
        factor,
        scale,
        H,
        out["R"],
        out["J"],
        out["dL"],
        out["solutions"],
        out["values"],
    )
    assert not singular
    out["scaled"] = scaled
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_equilibrium_rows_equal_numpy(name: str) -> None:
    rotor, target = _case(name)
    eq = solve_equilibrium(rotor, target)
    rng = np.random.default_rng(len(name))
    x = np.concatenate([eq.q, [eq.control_input, eq.inflow_ratio]])
    # off the equilibrium: 1e-3 m, 1e-2 rad, so that the unbalance is of the loads' order
    x[TRANSLATION] += 1e-3 * rng.standard_normal(3)
    x[ROTATION] += 1e-2 * rng.standard_normal(3)
    x[CONTROL] += 1e-2
    C_el = rotation_from_angles(*x[ROTATION].tolist())
    fb = solve_tip_pose(rotor.flexbeam, x[TRANSLATION], C_el, guess=eq.flexbeam)
    K_tip = tip_stiffness(fb)
    n = N if rotor.inflow_is_solved and target.kind == "pitch" else INFLOW
    scale = np.linspace(1.0, 2.0, n)
    got = _kernel_rows(rotor, target, x, fb, K_tip, n, scale)
    ref = _reference_rows(rotor, target, x, fb, K_tip, n, scale)
    assert_allclose(got["values"], ref["values"], rtol=RTOL, atol=0.0, err_msg=name)
    for key in ("R", "J", "dL"):
        row_scale = np.maximum(np.max(np.abs(ref[key]), axis=-1, keepdims=True), 1e-300)
        assert_allclose(
            got[key] / row_scale, ref[key] / row_scale, rtol=0.0, atol=RTOL, err_msg=name
        )
    # the same linear solves by another elimination: round-off times the condition of J
    cond = np.linalg.cond(ref["J"][:, :n] / np.max(np.abs(ref["J"][:, :n]), axis=1)[:, None])
    for j in range(3):
        col = ref["solutions"][:, j]
        atol = 1e-15 * cond * np.max(np.abs(col))
        assert_allclose(got["solutions"][:, j], col, rtol=0.0, atol=atol, err_msg=f"{name}: {j}")
    assert got["scaled"] == pytest.approx(ref["scaled"], rel=RTOL)


def test_equilibrium_rows_report_a_singular_jacobian() -> None:
    rotor, target = _case("case-I, pitch, inflow solved")
    eq = solve_equilibrium(rotor, target)
    batch = StepBatch.allocate(rotor.kernel, step_directions(UNKNOWNS), H)
    x = np.concatenate([eq.q, [eq.control_input, eq.inflow_ratio]])
    batch.evaluate(x)
    batch.vectors[:] = 0.0  # no loads, no flexbeam: every row but the target's is zero
    zero3 = np.zeros(3)
    J = np.empty((N, N))
    _, singular = equilibrium_rows(
        batch.vectors, batch.matrices, 0.0, zero3, zero3, np.zeros((6, 6)), True, 0.1, 4.0,
        1.0, np.ones(N), H, np.empty(N), J, np.empty((6, N)), np.empty((N, 3)), np.empty(2),
    )  # fmt: skip
    assert singular


def _reference_linearization(rotor: RotorModel, eq: Any) -> tuple[Any, Any, Any]:
    """M, C, K by numpy from the 18-row batch of blade_loads (the package's form before)."""
    n = 6
    steps = (1j * H * np.eye(3 * n)).reshape(3 * n, 3, n).transpose(1, 0, 2)
    loads = blade_loads(
        rotor, eq.q + steps[0], steps[1], steps[2], eq.control_input, eq.inflow_ratio
    )
    L = np.concatenate([loads.force, loads.moment], axis=1).imag / H
    dL_dq, dL_dqd, dL_dqdd = L[:n].T, L[n : 2 * n].T, L[2 * n :].T
    T = np.eye(n)
    T[ROTATION, ROTATION] = loads.pose.H[n].real
    return -T.T @ dL_dqdd, -T.T @ dL_dqd, T.T @ (eq.tip_stiffness @ T - dL_dq)


@pytest.mark.parametrize("name", list(CASES))
def test_linear_matrices_equal_numpy(name: str) -> None:
    rotor, target = _case(name)
    eq = solve_equilibrium(rotor, target)
    system = linearize_hub_fixed(rotor, eq)
    for got, ref, what in zip(
        (system.M, system.C, system.K), _reference_linearization(rotor, eq), "MCK", strict=True
    ):
        atol = RTOL * np.max(np.abs(ref))
        assert_allclose(got, ref, rtol=0.0, atol=atol, err_msg=f"{name}: {what}")


@pytest.mark.parametrize("name", list(CASES))
def test_carried_load_derivatives_are_the_batch_rows_of_q(name: str) -> None:
    # the equilibrium's last Newton batch and a fresh batch of q at its state: the same
    # compiled rows of the same inputs, so the same numbers bit for bit
    rotor, target = _case(name)
    eq = solve_equilibrium(rotor, target)
    carried = eq.load_derivatives
    assert carried is not None
    state = np.concatenate([eq.q, [eq.control_input, eq.inflow_ratio]])
    assert carried.state.tolist() == state.tolist()
    batch = StepBatch.allocate(rotor.kernel, step_directions(STEP_DIRECTIONS[:6]), H)
    batch.evaluate(state)
    fresh = np.empty((6, 6))
    load_derivatives(batch.vectors, 0, H, fresh)
    assert np.array_equal(carried.wrt_state[:, BLADE], fresh)
    # the linearization with them and without: identical
    with_carried = linearize_hub_fixed(rotor, eq)
    without = linearize_hub_fixed(rotor, dataclasses.replace(eq, load_derivatives=None))
    for what in "MCK":
        assert np.array_equal(getattr(with_carried, what), getattr(without, what)), what


def test_stale_load_derivatives_are_not_used() -> None:
    # a replaced q (or another model's key) leaves the carried derivatives behind: the
    # linearization is that of the new state, as if there were none
    rotor, target = _case("case-II, pitch, lag damper")
    eq = solve_equilibrium(rotor, target)
    moved = dataclasses.replace(eq, q=eq.q + 1e-3)
    fresh = linearize_hub_fixed(rotor, dataclasses.replace(moved, load_derivatives=None))
    for other in (moved, dataclasses.replace(moved, key=b"")):
        system = linearize_hub_fixed(rotor, other)
        for what in "MCK":
            assert np.array_equal(getattr(system, what), getattr(fresh, what)), what
    assert not np.array_equal(fresh.K, linearize_hub_fixed(rotor, eq).K)


def test_linear_matrices_use_the_rate_row_for_T() -> None:
    # rate_row selects the batch row whose H (real part) is T's: the 18-row layout (q
    # first) and the 12-row one give the same matrices for the same dL/dq
    rotor, target = _case("case-I, pitch, inflow solved")
    eq = solve_equilibrium(rotor, target)
    state = np.concatenate([eq.q, [eq.control_input, eq.inflow_ratio]])
    out = []
    for names, rate_row in ((STEP_DIRECTIONS[6:18], 0), (STEP_DIRECTIONS[:18], 6)):
        batch = StepBatch.allocate(rotor.kernel, step_directions(names), H)
        batch.evaluate(state)
        M, C, K = np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 6))
        K_tip = eq.tip_stiffness
        linear_matrices(
            batch.vectors, batch.matrices, rate_row, np.zeros((6, 6)), K_tip, H, M, C, K
        )
        out.append((M, C, K))
    for a, b in zip(*out, strict=True):
        assert np.array_equal(a, b)
