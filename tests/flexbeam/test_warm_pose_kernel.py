"""The compiled warm pose solve (kernel.warm_pose) against the Python path it replaces.

Oracle: :func:`bearingless.flexbeam.warm_start.from_neighbour`, the same algorithm on
:class:`bearingless.flexbeam.shooting.Shooting` (numpy, LAPACK and BLAS for the 6x6
solves and products), reached by disabling the compiled path. Both take the same steps;
they differ in the rounding of the 6x6 solves and products only.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.errors import ConvergenceError
from bearingless.flexbeam import (
    FlexbeamProperties,
    FlexbeamSolution,
    kernel,
    solve_tip_loads,
    solve_tip_pose,
    tip_stiffness,
)
from bearingless.flexbeam import solve as flexbeam
from bearingless.frames import rotation_from_vector, vector_from_rotation

PROPS_3D = FlexbeamProperties.uniform(1.0, 1e3, 1.0, 3.0, 0.5, precone=0.05, prelag=0.02, pitch=0.1)
F_3D = np.array([2.0, 0.6, -1.0])
M_3D = np.array([0.4, -0.8, 1.1])
#: The nominal flexbeam under a blade's centrifugal force and flap and lag moments
#: (bench/bench_flexbeam.py's typical case), at the blade equilibrium's tolerance.
PROPS_NOMINAL = FlexbeamProperties.uniform(0.5, 2e8, 2e4, 4e5, 1.5e3)
F_NOMINAL = np.array([30.0 * 2.5 * 44.4**2, 0.0, 0.0])
M_NOMINAL = np.array([0.0, -1e3, 1e3])
TOL_NOMINAL = 0.1 * 1e-10 * F_NOMINAL[0] / 2e8


def scaled_pose(base: FlexbeamSolution, rel: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the pose of ``base`` with displacement and rotation vector times 1 + rel."""
    phi = vector_from_rotation(base.tip_rotation)
    return base.tip_displacement * (1.0 + rel), rotation_from_vector(phi * (1.0 + rel))


def python_path(
    monkeypatch: pytest.MonkeyPatch, props: FlexbeamProperties, *args: object, **kwargs: object
) -> FlexbeamSolution:
    """Return ``solve_tip_pose`` by the Python path (the compiled one disabled)."""
    with monkeypatch.context() as m:
        m.setattr(flexbeam, "compiled_from_neighbour", lambda *a: None)
        return solve_tip_pose(props, *args, **kwargs)  # type: ignore[arg-type]


def compiled_status(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Record the status of every kernel.warm_pose call from here on."""
    seen: list[int] = []
    warm = kernel.warm_pose

    def recorded(*args: object) -> tuple[int, int, float, float, int, int]:
        found = warm(*args)  # type: ignore[arg-type]
        seen.append(found[0])
        return found

    monkeypatch.setattr(kernel, "warm_pose", recorded)
    return seen


CASES = {
    "3-D": (PROPS_3D, F_3D, M_3D, 1e-14),
    "3-D tol 1e-10": (PROPS_3D, F_3D, M_3D, 1e-10),
    "nominal": (PROPS_NOMINAL, F_NOMINAL, M_NOMINAL, TOL_NOMINAL),
}


@pytest.mark.parametrize("rel", [1e-1, 1e-3, 1e-5, 1e-7, 0.0])
@pytest.mark.parametrize("case", list(CASES))
def test_compiled_warm_pose_equals_the_python_path(
    case: str, rel: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the same iterates rounded differently in the 6x6 solves: the loads agree to the
    # round-off of an iterate (1e-16 relative) times the condition of the shooting
    # Jacobian (about 1e2 for the 3-D case, 1e4 for the nominal beam, EA l^2 / EI =
    # 2.5e3): 1e-11 relative; the shape and K to 1e-12 (K per entry scaled by
    # sqrt(K_ii K_jj), as the flexbeam tests)
    props, F, M, tol = CASES[case]
    base = solve_tip_loads(props, F, M, tol=tol)
    u, C = scaled_pose(base, rel)
    status = compiled_status(monkeypatch)
    fast = solve_tip_pose(props, u, C, guess=base, tol=tol)
    assert status == [kernel.CONVERGED]
    ref = python_path(monkeypatch, props, u, C, guess=base, tol=tol)
    assert fast.iterations == ref.iterations
    assert fast.residual <= tol
    assert ref.residual <= tol
    scale = np.max(np.abs(np.r_[ref.tip_force, ref.tip_moment / props.length]))
    assert_allclose(fast.tip_force, ref.tip_force, rtol=0, atol=1e-11 * scale)
    assert_allclose(fast.tip_moment, ref.tip_moment, rtol=0, atol=1e-11 * scale * props.length)
    assert_allclose(fast.root_moment, ref.root_moment, rtol=0, atol=1e-11 * scale * props.length)
    assert_allclose(fast.root_force, -fast.tip_force, rtol=0, atol=0)
    assert_allclose(fast.positions, ref.positions, rtol=0, atol=1e-12 * props.length)
    assert_allclose(fast.rotations, ref.rotations, rtol=0, atol=1e-12)
    assert_allclose(fast.tip_displacement, ref.tip_displacement, rtol=0, atol=1e-12 * props.length)
    assert_allclose(fast.tip_rotation, ref.tip_rotation, rtol=0, atol=1e-12)
    m_scale = np.max(np.abs(ref.internal_moments))
    assert_allclose(fast.internal_moments, ref.internal_moments, rtol=0, atol=1e-11 * m_scale)
    K, K_ref = tip_stiffness(fast), tip_stiffness(ref)
    d = np.sqrt(np.abs(np.diag(K_ref)))
    assert np.max(np.abs(K - K_ref) / np.outer(d, d)) < 1e-12
    assert np.array_equal(fast.stations, ref.stations)
    assert fast.steps == ref.steps


def test_compiled_warm_pose_leaves_the_arguments_alone() -> None:
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    u, C = scaled_pose(base, 1e-3)
    u0, C0 = u.copy(), C.copy()
    sol = solve_tip_pose(PROPS_3D, u, C, guess=base)
    assert np.array_equal(u, u0)
    assert np.array_equal(C, C0)
    assert not np.shares_memory(sol.tip_displacement, u)


@pytest.mark.parametrize(
    ("displacement", "rotation", "match"),
    [
        (np.array([np.nan, 0.0, 0.0]), np.eye(3), r"displacement = .* m: expected 3 finite"),
        (np.zeros(3), 1.01 * np.eye(3), r"(?s)rotation = .*: expected a \(3, 3\) rotation"),
    ],
    ids=["nan displacement", "not a rotation"],
)
def test_compiled_warm_pose_bad_arguments_raise_the_messages(
    displacement: np.ndarray, rotation: np.ndarray, match: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the kernel declines (NOT_WARM) and the general path raises its message
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    status = compiled_status(monkeypatch)
    with pytest.raises(ValueError, match=match):
        solve_tip_pose(PROPS_3D, displacement, rotation, guess=base)
    assert status == [kernel.NOT_WARM]


def test_compiled_warm_pose_declines_other_built_in_angles_and_tension(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # a guess of other built-in angles is turned by the general path; several shooting
    # segments (k l = 4.5 here) are Newton from the guess: the kernel declines both
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-14)
    turned = FlexbeamProperties.uniform(
        1.0, 1e3, 1.0, 3.0, 0.5, precone=0.07, prelag=-0.01, pitch=0.15
    )
    status = compiled_status(monkeypatch)
    solve_tip_pose(turned, *scaled_pose(base, 1e-5), guess=base, tol=1e-14)
    tense = solve_tip_loads(PROPS_3D, [20.0, 0.0, 0.0], [0.0, 0.1, 0.0], tol=1e-14)
    solve_tip_pose(PROPS_3D, *scaled_pose(tense, 1e-5), guess=tense, tol=1e-14)
    assert status == [kernel.NOT_WARM, kernel.NOT_WARM]


def test_compiled_warm_pose_failed_chord_falls_back_to_newton(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # max_iter = 1 stops the chord of a large pose change (MAX_ITER); the general path
    # then runs the Python chord and Newton from the guess, which raise as before
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-14)
    u, C = scaled_pose(base, 1e-1)
    status = compiled_status(monkeypatch)
    with pytest.raises(ConvergenceError, match="did not converge") as info:
        solve_tip_pose(PROPS_3D, u, C, guess=base, tol=1e-14, max_iter=1)
    with pytest.raises(ConvergenceError, match="did not converge") as ref:
        python_path(monkeypatch, PROPS_3D, u, C, guess=base, tol=1e-14, max_iter=1)
    assert status == [kernel.MAX_ITER]
    assert str(info.value) == str(ref.value)
