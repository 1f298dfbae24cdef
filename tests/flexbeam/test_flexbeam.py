"""Tests of bearingless.flexbeam.solve: oracles, convergence orders, tangent checks, errors.

Unless a test says otherwise the beam is nondimensional: l = 1 m, EI = 1 N m^2, so a
force of 1 N is P l^2/EI = 1 and lengths are fractions of l.
"""

from __future__ import annotations

import doctest
import functools
import json
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import oracles
from bearingless import config
from bearingless.errors import ConfigError, ConvergenceError
from bearingless.flexbeam import (
    FlexbeamProperties,
    FlexbeamSection,
    FlexbeamSolution,
    kernel,
    shooting,
    solve_pose_dependent,
    solve_tip_loads,
    solve_tip_loads_paper,
    solve_tip_pose,
    tip_stiffness,
    tip_stiffness_perturbation,
)
from bearingless.flexbeam import solve as flexbeam
from bearingless.flexbeam.grid import grid
from bearingless.flexbeam.properties import stiffness_table
from bearingless.frames import (
    angles_from_rotation,
    angular_velocity_matrix,
    cross,
    rot1,
    rot2,
    rot3,
    rotation_from_angles,
    rotation_from_vector,
    skew,
    vector_from_rotation,
)

#: EA/(EI/l^2) = 1e12: the axial strain of these loads is ~1e-12, far below every
#: tolerance, so the extensible model stands for the inextensible elastica.
INEXTENSIBLE = 1e12

#: The genuinely three-dimensional case: unequal EI_flap, EI_lag, GJ, noticeable
#: extension, all three built-in angles, force and moment in all directions; the tip
#: rotates by 0.55 rad.
PROPS_3D = FlexbeamProperties.uniform(1.0, 1e3, 1.0, 3.0, 0.5, precone=0.05, prelag=0.02, pitch=0.1)
F_3D = np.array([2.0, 0.6, -1.0])
M_3D = np.array([0.4, -0.8, 1.1])


def unit_beam(**kw: float) -> FlexbeamProperties:
    args = dict(length=1.0, EA=INEXTENSIBLE, EI_flap=1.0, EI_lag=1.0, GJ=1.0)
    args.update(kw)
    return FlexbeamProperties.uniform(**args)  # type: ignore[arg-type]


def block_rotation(C: np.ndarray) -> np.ndarray:
    R = np.zeros((6, 6))
    R[0:3, 0:3] = R[3:6, 3:6] = C
    return R


def scaled_error(K: np.ndarray, K_ref: np.ndarray) -> float:
    """Largest |K - K_ref|_ij / sqrt(|K_ref,ii K_ref,jj|): unit-free, per entry."""
    d = np.sqrt(np.abs(np.diag(K_ref)))
    return float(np.max(np.abs(K - K_ref) / np.outer(d, d)))


def log_slope(x: np.ndarray, y: np.ndarray) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


# --------------------------------------------------------------------------- elastica


@pytest.mark.parametrize("load", [1.0, 2.0], ids=["PL2/EI=1", "PL2/EI=2"])
def test_elastica_transverse_dead_load(load: float) -> None:
    sol = solve_tip_loads(unit_beam(), [0.0, 0.0, load], [0.0, 0.0, 0.0])
    deflection, shortening = sol.tip_displacement[2], -sol.tip_displacement[0]
    table_deflection, table_shortening = oracles.BISSHOPP_DRUCKER_1945[load]
    # Bisshopp & Drucker (1945), Table I, print 5 decimals -> half a unit in the last place
    assert abs(deflection - table_deflection) <= 5e-6, "Bisshopp & Drucker 1945, deflection"
    assert abs(shortening - table_shortening) <= 5e-6, "Bisshopp & Drucker 1945, shortening"
    # the real oracle: the elliptic-integral solution, evaluated to ~1e-15; 1e-8 is the
    # discretization target of the default 32 RK8 steps (measured ~1e-15 here)
    exact_deflection, exact_shortening, alpha = oracles.elastica_tip_load(load)
    assert_allclose(deflection, exact_deflection, rtol=1e-8, err_msg="elliptic elastica")
    assert_allclose(shortening, exact_shortening, rtol=1e-8, err_msg="elliptic elastica")
    # tip slope alpha: a flap-up rotation, i.e. about -n2
    phi = vector_from_rotation(sol.tip_rotation)
    assert_allclose(phi, [0.0, -alpha, 0.0], atol=1e-8, err_msg="elliptic elastica, slope")


# --------------------------------------------------------------------------- end couple


@pytest.mark.parametrize("b", [0.5, 2.0, np.pi], ids=["b=0.5", "b=2", "b=pi"])
@pytest.mark.parametrize("plane", ["flap", "lag"])
def test_end_couple_bends_a_circular_arc(b: float, plane: str) -> None:
    # unequal stiffnesses: only the one of the bending plane may matter
    props = unit_beam(EI_flap=2.0, EI_lag=5.0, GJ=0.7)
    if plane == "flap":  # flap up = a moment about -n2, tip toward +n3
        moment, axis, C_exact = [0.0, -b * 2.0, 0.0], 2, rot2(-b)
    else:  # lead = a moment about +n3, tip toward +n2
        moment, axis, C_exact = [0.0, 0.0, b * 5.0], 1, rot3(b)
    sol = solve_tip_loads(props, [0.0, 0.0, 0.0], moment)
    x, z = oracles.circular_arc_tip(b)
    tip = np.zeros(3)
    tip[0], tip[axis] = x, z
    # closed form (circular arc); no force so no stretch: discretization error only,
    # measured <= 1e-14 with 32 RK8 steps; 1e-10 leaves room for round-off at b = pi
    assert_allclose(sol.positions[-1], tip, atol=1e-10, err_msg="circular arc, tip")
    assert_allclose(sol.tip_rotation, C_exact, atol=1e-10, err_msg="circular arc, rotation")


@pytest.mark.parametrize("twist", [0.3, 3.0, 10.0], ids=["0.3rad", "3rad", "10rad"])
def test_pure_torsion_twists_linearly_for_any_magnitude(twist: float) -> None:
    props = unit_beam(GJ=0.5, EI_flap=2.0, EI_lag=3.0)
    sol = solve_tip_loads(props, [0.0, 0.0, 0.0], [twist * 0.5, 0.0, 0.0])
    # twist M l / GJ along the whole span, beyond pi too (rotation matrices, no angle
    # wrapping); round-off only
    for s, C in zip(sol.stations, sol.rotations, strict=True):
        assert_allclose(C, rot1(twist * s), atol=1e-12, err_msg=f"torsion at s = {s}")
    assert_allclose(sol.tip_displacement, 0.0, atol=1e-14)


def test_dead_end_couple_on_isotropic_rod_is_a_helix() -> None:
    # a 3-D closed form: EI_flap = EI_lag = GJ and a general dead couple -> circular helix
    props = unit_beam(EI_flap=1.5, EI_lag=1.5, GJ=1.5, precone=0.1, prelag=-0.2, pitch=0.3)
    moment = np.array([1.2, -2.0, 0.9])
    sol = solve_tip_loads(props, [0.0, 0.0, 0.0], moment)
    r_tip, C_tip = oracles.helix_under_end_couple(props.C_hub_root, moment, 1.5, 1.0)
    # Kirchhoff helix via the matrix exponential: round-off plus ~1e-14 discretization
    assert_allclose(sol.positions[-1], r_tip, atol=1e-11, err_msg="Kirchhoff helix")
    assert_allclose(sol.rotations[-1], C_tip, atol=1e-11, err_msg="Kirchhoff helix")


# --------------------------------------------------------------------------- tension


@pytest.mark.parametrize("tension", [0.0, 0.01, 1.0, 10.0, 100.0], ids=lambda t: f"Tl2/EI={t}")
def test_tension_tip_flexibilities(tension: float) -> None:
    props = unit_beam(EI_flap=1.0, EI_lag=2.5)
    sol = solve_tip_loads(props, [tension, 0.0, 0.0], [0.0, 0.0, 0.0])
    flex = np.linalg.inv(tip_stiffness(sol))  # d(u, phi)/d(F, M) at the tensioned state
    for EI, w, rot, sign in ((1.0, 2, 4, -1.0), (2.5, 1, 5, 1.0)):  # flap, lag planes
        f_ww, f_wm, f_mm = oracles.tensioned_cantilever_flexibilities(tension, EI, 1.0)
        # beam-column oracle (Timoshenko & Gere 1961), 1e-6 relative as required; the
        # error is the RK8 discretization of the exp(+-k s) boundary layer at kl = 10
        # (measured 2e-9) plus the axial strain T/EA = 1e-10
        assert_allclose(flex[w, w], f_ww, rtol=1e-6, err_msg=f"w/Q, EI = {EI}")
        assert_allclose(sign * flex[w, rot], f_wm, rtol=1e-6, err_msg=f"w/M0, EI = {EI}")
        assert_allclose(sign * flex[rot, w], f_wm, rtol=1e-6, err_msg=f"theta/Q, EI = {EI}")
        assert_allclose(flex[rot, rot], f_mm, rtol=1e-6, err_msg=f"theta/M0, EI = {EI}")
    # axial: l / EA exactly (straight beam)
    assert_allclose(flex[0, 0], 1.0 / INEXTENSIBLE, rtol=1e-9)


# --------------------------------------------------------------------------- built-in angles


@pytest.mark.parametrize(
    "angles",
    [(0.0, 0.0, 0.4), (0.0, 0.15, 0.0), (0.08, 0.15, 0.0), (-0.1, 0.2, 0.35)],
    ids=["pitch", "precone", "precone+prelag", "all"],
)
def test_built_in_angles_rotate_the_straight_beam(angles: tuple[float, float, float]) -> None:
    prelag, precone, pitch = angles
    straight = FlexbeamProperties.uniform(1.0, 1e3, 1.0, 3.0, 0.5)
    rotated = FlexbeamProperties.uniform(
        1.0, 1e3, 1.0, 3.0, 0.5, precone=precone, prelag=prelag, pitch=pitch
    )
    C0 = rotation_from_angles(prelag, precone, pitch)
    R = block_rotation(C0)
    for F, M in ((np.zeros(3), np.zeros(3)), (F_3D, M_3D)):
        a = solve_tip_loads(straight, F, M)
        b = solve_tip_loads(rotated, C0 @ F, C0 @ M)
        K_a, K_b = tip_stiffness(a), tip_stiffness(b)
        # the equations are frame-covariant and RK is linear: equal up to round-off
        scale = np.max(np.abs(K_a))
        assert_allclose(K_b, R @ K_a @ R.T, atol=1e-12 * scale, err_msg="K' = R K R^T")
        assert_allclose(b.tip_displacement, C0 @ a.tip_displacement, atol=1e-13)
        assert_allclose(b.tip_rotation, C0 @ a.tip_rotation @ C0.T, atol=1e-13)


# --------------------------------------------------------------------------- 3-D case


def test_three_dimensional_case_two_methods_agree() -> None:
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    assert np.linalg.norm(vector_from_rotation(sol.tip_rotation)) > 0.5  # large rotation
    # independent method: the [H79] scheme (angles along the beam, DOP853 at rtol 1e-12,
    # Levenberg-Marquardt); required agreement 1e-7 (measured 1e-14)
    paper = solve_tip_loads_paper(PROPS_3D, F_3D, M_3D, rtol=1e-12)
    assert_allclose(paper.tip_displacement, sol.tip_displacement, atol=1e-7, err_msg="[H79]")
    assert_allclose(paper.tip_rotation, sol.tip_rotation, atol=1e-7, err_msg="[H79]")
    assert_allclose(paper.root_moment, sol.root_moment, atol=1e-7, err_msg="[H79]")


def test_tangent_matches_central_difference_with_second_order_error() -> None:
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    flex = np.linalg.inv(tip_stiffness(sol))
    steps = np.array([4e-2, 2e-2, 1e-2, 5e-3])
    errors = []
    for h in steps:
        fd = np.empty((6, 6))
        for j in range(6):
            d = np.zeros(6)
            d[j] = h
            plus = solve_tip_loads(PROPS_3D, F_3D + d[0:3], M_3D + d[3:6], guess=sol)
            minus = solve_tip_loads(PROPS_3D, F_3D - d[0:3], M_3D - d[3:6], guess=sol)
            fd[0:3, j] = (plus.tip_displacement - minus.tip_displacement) / (2 * h)
            fd[3:6, j] = vector_from_rotation(plus.tip_rotation @ minus.tip_rotation.T) / (2 * h)
        errors.append(np.max(np.abs(fd - flex)))
    # a central difference of the *discrete* solution has error C h^2 (no O(h^0) part:
    # the tangent is exact for the discrete equations); slope 2 within 0.1
    assert abs(log_slope(steps, np.array(errors)) - 2.0) < 0.1, errors
    assert errors[-1] < 1e-4


# --------------------------------------------------------------------------- symmetry


def test_tangent_is_symmetric_at_zero_load() -> None:
    K = tip_stiffness(solve_tip_loads(PROPS_3D, np.zeros(3), np.zeros(3)))
    # Maxwell-Betti reciprocity; round-off
    assert_allclose(K, K.T, atol=1e-12 * np.max(np.abs(K)))


def test_tangent_with_dead_force_only_is_symmetric() -> None:
    K = tip_stiffness(solve_tip_loads(PROPS_3D, F_3D, np.zeros(3)))
    # a dead force is conservative (potential -F . r_tip): symmetric to round-off
    assert_allclose(K, K.T, atol=1e-11 * np.max(np.abs(K)))


def test_tangent_with_dead_moment_is_not_symmetric() -> None:
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    K = tip_stiffness(sol)
    antisym = np.zeros((6, 6))
    antisym[3:6, 3:6] = -skew(sol.tip_moment)
    # docs/theory.md: the increments phi do not commute (d_a phi_b - d_b phi_a =
    # phi_a x phi_b), so K - K^T = -[M]x in the rotation block, exactly
    assert np.max(np.abs(K - K.T)) > 0.5
    assert_allclose(K - K.T, antisym, atol=1e-10)


def test_stiffness_in_the_paper_angles_is_symmetric() -> None:
    # [H79] Eq. (5) states F_ij symmetric: true in its coordinates (u, v, w, zeta, beta,
    # theta) with the conjugate generalized forces (F, H^T M), where the flexbeam
    # stiffness is the Hessian of its strain energy
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    K = tip_stiffness(sol)
    q = np.array(angles_from_rotation(sol.tip_rotation))
    H = angular_velocity_matrix(*q)
    T = block_rotation(np.eye(3))
    T[3:6, 3:6] = H
    # d(H^T M)/dq at fixed M, by complex step (frames accepts complex angles)
    dHtM = np.empty((3, 3))
    for j in range(3):
        dq = np.zeros(3, dtype=complex)
        dq[j] = 1e-30j
        dHtM[:, j] = (angular_velocity_matrix(*(q + dq)).T @ sol.tip_moment).imag / 1e-30
    K_q = T.T @ K @ T
    K_q[3:6, 3:6] += dHtM
    assert_allclose(K_q, K_q.T, atol=1e-10 * np.max(np.abs(K_q)))


# --------------------------------------------------------------------------- [H79] Eq. (5)


def test_eq5_perturbation_error_versus_epsilon() -> None:
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-13)
    K = tip_stiffness(sol)
    resolve = functools.partial(solve_tip_loads, tol=1e-13)  # converged to round-off
    eps = 10.0 ** -np.arange(2.0, 12.5, 0.5)
    err = np.array(
        [scaled_error(tip_stiffness_perturbation(PROPS_3D, sol, e, solve=resolve), K) for e in eps]
    )
    big, small = eps >= 1e-5, (eps <= 1e-8) & (eps >= 1e-11)
    # truncation of a one-sided difference: error ~ a eps (slope 1 within 0.05)
    assert abs(log_slope(eps[big], err[big]) - 1.0) < 0.05, err
    # round-off of the re-solved deflections: error ~ b / eps (slope -1 within 0.35;
    # round-off is noisy)
    assert abs(log_slope(eps[small], err[small]) + 1.0) < 0.35, err
    a = np.exp(np.mean(np.log(err[big] / eps[big])))
    b = np.exp(np.mean(np.log(err[small] * eps[small])))
    # b is the relative error of the re-solved deflections, delta ~ 5e-13 here; the
    # best epsilon is sqrt(b / a) ~ sqrt(delta), as [H79] says (within a factor 10)
    eps_opt = np.sqrt(b / a)
    assert 1e-15 < b < 1e-11, b
    assert abs(np.log10(eps[np.argmin(err)] / eps_opt)) < 1.0, (eps[np.argmin(err)], eps_opt)
    assert err.min() < 1e-5


def test_eq5_perturbation_below_the_solver_tolerance_is_not_resolved() -> None:
    # a perturbation whose residual is below tol is not re-solved at all: epsilon must
    # also stay well above the Newton tolerance (the practical limit with tol = 1e-8)
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    K = tip_stiffness(sol)
    loose = functools.partial(solve_tip_loads, tol=1e-8)
    assert scaled_error(tip_stiffness_perturbation(PROPS_3D, sol, 1e-4, solve=loose), K) < 1e-3
    assert scaled_error(tip_stiffness_perturbation(PROPS_3D, sol, 1e-9, solve=loose), K) > 0.1


# --------------------------------------------------------------------------- failures


def test_max_iter_one_raises_convergence_error_naming_load_iterations_residual() -> None:
    with pytest.raises(
        ConvergenceError,
        match=r"did not converge in \d+ iterations at F = \(0, 0, 2\) N, "
        r"M = \(0, 0, 0\) N m \(residual \S+ > 1\.0e-10",
    ):
        solve_tip_loads(unit_beam(), [0.0, 0.0, 2.0], [0.0, 0.0, 0.0], max_iter=1)


def test_pose_max_iter_one_raises_convergence_error() -> None:
    sol = solve_tip_loads(unit_beam(), [0.0, 0.0, 2.0], [0.0, 0.0, 0.0])
    with pytest.raises(ConvergenceError, match=r"iterations at tip pose u = \(.*\) m, phi"):
        solve_tip_pose(unit_beam(), sol.tip_displacement, sol.tip_rotation, max_iter=1)


def test_compression_beyond_ea_raises_convergence_error() -> None:
    # no physical equilibrium: the stretch 1 + N/EA would be negative
    props = unit_beam(EA=100.0)
    with pytest.raises(ConvergenceError, match=r"at F = \(-200, 0, 0\) N.*1 \+ N/EA = -1 <= 0"):
        solve_tip_loads(props, [-200.0, 0.0, 0.0], [0.0, 0.0, 0.0])


@pytest.mark.parametrize("ratio", [2.0, 10.0])
def test_compression_beyond_buckling_converges_to_the_unstable_straight_branch(
    ratio: float,
) -> None:
    # Euler: P_cr = pi^2 EI / (4 l^2). Beyond it the nearly straight state with a small
    # lateral load is still an equilibrium (unstable) and Newton from the undeformed
    # beam finds it: not a convergence failure. Its tangent is indefinite, and the tip
    # moves against the lateral load.
    p_cr = np.pi**2 / 4.0
    sol = solve_tip_loads(unit_beam(EA=1e6), [-ratio * p_cr, 0.0, 1e-2 * p_cr], np.zeros(3))
    K = tip_stiffness(sol)
    assert np.min(np.linalg.eigvalsh(0.5 * (K + K.T))) < 0.0
    assert sol.tip_displacement[2] < 0.0


# --------------------------------------------------------------------------- poses


def test_solve_tip_pose_inverts_solve_tip_loads() -> None:
    loads = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    pose = solve_tip_pose(PROPS_3D, loads.tip_displacement, loads.tip_rotation)
    # both converged to 1e-10 on a problem of condition ~1e2: 1e-8
    assert_allclose(pose.tip_force, F_3D, atol=1e-8)
    assert_allclose(pose.tip_moment, M_3D, atol=1e-8)
    assert_allclose(tip_stiffness(pose), tip_stiffness(loads), rtol=1e-7, atol=1e-7)


def test_solve_tip_pose_warm_start_from_a_neighbouring_pose() -> None:
    base = solve_tip_pose(PROPS_3D, [0.05, 0.1, 0.2], rotation_from_vector([0.1, -0.3, 0.2]))
    cold = solve_tip_pose(PROPS_3D, [0.051, 0.1, 0.2], rotation_from_vector([0.1, -0.3, 0.21]))
    warm = solve_tip_pose(
        PROPS_3D, [0.051, 0.1, 0.2], rotation_from_vector([0.1, -0.3, 0.21]), guess=base
    )
    assert warm.iterations < cold.iterations
    assert warm.iterations <= 3
    assert_allclose(warm.tip_force, cold.tip_force, atol=1e-8)


def scaled_pose(base: FlexbeamSolution, rel: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the pose of ``base`` with displacement and rotation vector times 1 + rel."""
    phi = vector_from_rotation(base.tip_rotation)
    return base.tip_displacement * (1.0 + rel), rotation_from_vector(phi * (1.0 + rel))


def count_integrations(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Count the integrations from here on: [with sensitivities, of the state only]."""
    count = [0, 0]
    integrate, warm = kernel.integrate_segments, kernel.warm_pose

    def counted(*args: object) -> None:
        count[0 if args[9] or args[10] else 1] += 1  # moment_dirs, force_dirs
        integrate(*args)  # type: ignore[arg-type]

    def counted_warm(*args: object) -> tuple[int, int, float, float, int, int]:
        found = warm(*args)  # type: ignore[arg-type]
        count[0] += found[4]  # the compiled warm solve counts its own integrations
        count[1] += found[5]
        return found

    monkeypatch.setattr(kernel, "integrate_segments", counted)
    monkeypatch.setattr(kernel, "warm_pose", counted_warm)
    return count


@pytest.mark.parametrize("rel", [1e-1, 1e-3, 1e-5, 1e-7])
@pytest.mark.parametrize("tol", [1e-10, 1e-14])
def test_warm_pose_from_the_stiffness_equals_newton_from_the_neighbour(
    rel: float, tol: float
) -> None:
    # the predictor and chord steps (from the neighbour's exact K) against the plain
    # Newton from the neighbour's loads (the same neighbour without K): both meet the pose
    # to tol (l, rad) on a problem whose loads are EA l = 1e3 times the positions, so
    # they agree to 1e3 tol in F and, with the condition ~1e2 of K, 1e5 tol in K
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=tol)
    u, C = scaled_pose(base, rel)
    warm = solve_tip_pose(PROPS_3D, u, C, guess=base, tol=tol)
    newton = solve_tip_pose(PROPS_3D, u, C, guess=replace(base, stiffness=None), tol=tol)
    atol = max(1e3 * tol, 1e-12)
    assert warm.residual <= tol
    assert_allclose(warm.tip_force, newton.tip_force, atol=atol)
    assert_allclose(warm.tip_moment, newton.tip_moment, atol=atol)
    assert scaled_error(tip_stiffness(warm), tip_stiffness(newton)) < max(1e5 * tol, 1e-10)
    # and K is the exact tangent of the state returned, as from a dead-load solve there
    dead = solve_tip_loads(PROPS_3D, warm.tip_force, warm.tip_moment, tol=1e-14)
    assert scaled_error(tip_stiffness(warm), tip_stiffness(dead)) < max(1e5 * tol, 1e-10)


@pytest.mark.parametrize(
    ("rel", "with_k", "state_only"),
    [(1e-3, 1, 4), (1e-5, 1, 1), (1e-7, 1, 1)],
    ids=["rel=1e-3", "rel=1e-5", "rel=1e-7"],
)
def test_warm_pose_integrates_with_sensitivities_once(
    rel: float, with_k: int, state_only: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the blade equilibrium's call: a neighbour converged to round-off, a pose change of
    # one outer Newton step. Newton from the neighbour's loads integrates the
    # sensitivities 2-3 times; from the predictor, chord steps integrate the state alone
    # (measured: 4, 1, 1 of them here) and the converged state once with them, for K.
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-14)
    u, C = scaled_pose(base, rel)
    count = count_integrations(monkeypatch)
    sol = solve_tip_pose(PROPS_3D, u, C, guess=base, tol=1e-14)
    assert sol.residual <= 1e-14
    assert count[0] == with_k
    assert count[1] <= state_only


def test_neighbour_start_is_second_order_and_its_jacobian_exact() -> None:
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-14)
    assert base.stiffness is not None
    g = grid(PROPS_3D, 32)
    errors, steps = [], np.array([1e-2, 5e-3, 2.5e-3])
    for rel in steps:
        u, C = scaled_pose(base, rel)
        loads, jac_inv = np.empty(6), np.empty((6, 6))
        kernel.neighbour_start(
            base.stiffness, base.tip_force, base.tip_moment, base.positions[-1],
            base.tip_rotation, u - base.tip_displacement, C, g.length, g.cm, loads, jac_inv,
        )  # fmt: skip
        exact = solve_tip_pose(PROPS_3D, u, C, guess=base, tol=1e-14)
        errors.append(np.max(np.abs(loads - np.r_[exact.tip_force, exact.tip_moment])))
    # (F, M) + K (du, dphi) is the tangent: its error is O(rel^2) (slope 2 within 0.2)
    assert abs(log_slope(steps, np.array(errors)) - 2.0) < 0.2, errors
    # and jac_inv is the inverse of the exact scaled Jacobian of the pose system at the
    # neighbour (target: its own tip), from K by exact algebra: round-off times ~1e2
    sh = shooting.Shooting(g, shooting.segment_nodes(g, 1.0))
    sh.start(base.tip_force, base.tip_moment, base)
    tip = base.positions[-1]
    _, J = sh.evaluate(kernel.POSE, np.zeros(3), tip, base.rotations[-1], True, True)
    assert_allclose(jac_inv @ J, np.eye(6), atol=1e-11)


def test_tip_residual_is_the_tip_rows_of_the_pose_system() -> None:
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    g = grid(PROPS_3D, 32)
    sh = shooting.Shooting(g, shooting.segment_nodes(g, 1.0))
    sh.start(base.tip_force, base.tip_moment, base)
    r_t = base.positions[-1] + [1e-3, -2e-3, 3e-3]
    C_t = rotation_from_vector([0.01, 0.02, -0.01]) @ base.rotations[-1]
    R, _ = sh.evaluate(kernel.POSE, np.zeros(3), r_t, C_t, True, True)
    out = np.empty(6)
    res = kernel.tip_residual(sh.yend[-1], r_t, C_t, g.length, out)
    # the same arithmetic on the same end state: equal to the last bit
    assert np.array_equal(out, R)
    assert res == np.max(np.abs(R))


def test_warm_pose_from_another_flexbeam_is_only_a_start() -> None:
    # a sweep over a stiffness hands over the neighbouring flexbeam's solution: its K is
    # then not this beam's, the chord steps converge more slowly, the result is the same
    stiffer = FlexbeamProperties.uniform(
        1.0, 1e3, 1.1, 3.0, 0.55, precone=0.05, prelag=0.02, pitch=0.1
    )
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-14)
    u, C = scaled_pose(base, 1e-3)
    warm = solve_tip_pose(stiffer, u, C, guess=base, tol=1e-14)
    cold = solve_tip_pose(stiffer, u, C, tol=1e-14)
    assert_allclose(warm.tip_force, cold.tip_force, atol=1e-11)
    assert_allclose(warm.tip_moment, cold.tip_moment, atol=1e-11)


def test_warm_pose_from_other_built_in_angles_is_the_turned_neighbour(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A massless beam turned with its root: the turned solution is the solution.

    Oracle: the cold solve of the beam with other built-in angles at the turned pose
    ``(R u, R C R^T)``, ``R = C_hub_root' C_hub_root^T``, gives the turned loads ``R F,
    R M`` and stiffness ``diag(R, R) K diag(R, R)^T`` (both solves to 1e-14 on loads of
    EA l = 1e3 times the positions: 1e-11). From the unturned neighbour the warm solve
    then starts at the solution: no Newton iteration, one integration with the
    sensitivities (for K) and at most one of the state.
    """
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D, tol=1e-14)
    turned = replace(PROPS_3D, precone=0.07, prelag=-0.01, pitch=0.15)
    R = turned.C_hub_root @ PROPS_3D.C_hub_root.T
    assert np.max(np.abs(R - np.eye(3))) > 0.03
    u, C = R @ base.tip_displacement, R @ base.tip_rotation @ R.T
    cold = solve_tip_pose(turned, u, C, tol=1e-14)
    assert_allclose(cold.tip_force, R @ base.tip_force, atol=1e-11)
    assert_allclose(cold.tip_moment, R @ base.tip_moment, atol=1e-11)
    T = np.kron(np.eye(2), R)
    K = T @ tip_stiffness(base) @ T.T
    assert scaled_error(tip_stiffness(cold), K) < 1e-9
    count = count_integrations(monkeypatch)
    warm = solve_tip_pose(turned, u, C, guess=base, tol=1e-14)
    assert count[0] == 1
    assert count[1] <= 1
    assert_allclose(warm.tip_force, cold.tip_force, atol=1e-11)
    assert_allclose(warm.tip_moment, cold.tip_moment, atol=1e-11)


def test_warm_pose_in_tension_is_newton_from_the_neighbour(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # k l = 4.5: two shooting segments, where the neighbour's interior node does not fit
    # the predicted loads; the solve is Newton from the neighbour's loads, as without K
    base = solve_tip_loads(PROPS_3D, F_TENSION, M_TENSION, tol=1e-14)
    u, C = scaled_pose(base, 1e-5)
    count = count_integrations(monkeypatch)
    warm = solve_tip_pose(PROPS_3D, u, C, guess=base, tol=1e-14)
    assert count[1] == 0
    newton = solve_tip_pose(PROPS_3D, u, C, guess=replace(base, stiffness=None), tol=1e-14)
    assert np.array_equal(warm.tip_force, newton.tip_force)
    assert warm.iterations == newton.iterations


def test_pose_solution_arrays_are_frozen_copies() -> None:
    # warm solves from guesses with their stiffness: the compiled path (kernel.warm_pose),
    # whose fields are views of its output buffers
    base = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    first = solve_tip_pose(PROPS_3D, *scaled_pose(base, 1e-3), guess=base)
    second = solve_tip_pose(PROPS_3D, *scaled_pose(base, 2e-3), guess=first)
    names = ("tip_force", "tip_moment", "tip_rotation", "positions", "rotations")
    names += ("internal_moments", "stiffness")
    for sol in (first, second):
        for name in names:
            a = getattr(sol, name)
            with pytest.raises(ValueError, match="read-only"):
                a.flat[0] = 0.0
            assert a.base is None or not a.base.flags.writeable
    assert not np.shares_memory(first.positions, second.positions)
    assert_allclose(first.positions[-1] - first.positions[0], first.tip_displacement
                    + PROPS_3D.undeformed_tip, atol=1e-15)  # fmt: skip


@pytest.mark.parametrize("b", [1.0, 2.0, 3.0], ids=["b=1", "b=2", "b=3"])
def test_cold_pose_of_a_nearly_inextensible_beam(b: float) -> None:
    # the tip pose of a circular arc (EA l^2/EI = 1e12): a linear predictor reads the
    # arc's geometric shortening as axial strain (~1e10 N) and Newton from it diverges
    # or finds another branch; the walk on the loads from the unloaded beam must return
    # the end couple M = EI b / l about -n2 and no force (closed form)
    props = unit_beam(EI_flap=1.0, EI_lag=4.0, GJ=1.0)
    x, z = oracles.circular_arc_tip(b)
    sol = solve_tip_pose(props, [x - 1.0, 0.0, z], rot2(-b))
    assert_allclose(sol.tip_moment, [0.0, -b, 0.0], atol=1e-8)
    assert_allclose(sol.tip_force, 0.0, atol=1e-8)


def test_cold_pose_of_the_elastica() -> None:
    props = unit_beam()
    loads = solve_tip_loads(props, [0.0, 0.0, 2.0], [0.0, 0.0, 0.0])
    sol = solve_tip_pose(props, loads.tip_displacement, loads.tip_rotation)
    # the Bisshopp & Drucker state is recovered: P l^2/EI = 2, no moment
    assert_allclose(sol.tip_force, [0.0, 0.0, 2.0], atol=1e-8)
    assert_allclose(sol.tip_moment, 0.0, atol=1e-8)


def test_follower_moment_pose_dependent_closed_form() -> None:
    # a couple fixed in the tip section: M = C_hub_tip M_body. On an isotropic rod the
    # curvature C^T M is then M_body / B everywhere: C_hub_tip = C0 exp(l [M_body/B]x)
    props = unit_beam(EI_flap=2.0, EI_lag=2.0, GJ=2.0, precone=0.1, pitch=0.2)
    C0 = props.C_hub_root
    M_body = np.array([0.8, -1.5, 1.1])

    def loads(u: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        M = C @ C0 @ M_body
        J = np.zeros((6, 6))
        J[3:6, 3:6] = -skew(M)  # dM = [dphi]x M
        return np.zeros(3), M, J

    sol = solve_pose_dependent(props, loads)
    C_exact = C0 @ rotation_from_vector(M_body / 2.0)
    # closed form; discretization ~1e-14, tolerance 1e-10 on the residual
    assert_allclose(sol.rotations[-1], C_exact, atol=1e-10, err_msg="follower couple")
    r_tip, _ = oracles.helix_under_end_couple(C0, C_exact @ M_body, 2.0, 1.0)
    assert_allclose(sol.positions[-1], r_tip, atol=1e-10, err_msg="follower couple")


def test_linear_spring_pose_dependent_consistency() -> None:
    # tip restrained by linear springs: F = F0 - k_u u, M = M0 - k_phi log(C)
    k_u, k_phi = 3.0, 0.7

    def loads(u: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        J = -np.diag([k_u] * 3 + [k_phi] * 3)  # exact for u, approximate for phi
        return F_3D - k_u * u, M_3D - k_phi * vector_from_rotation(C), J

    sol = solve_pose_dependent(PROPS_3D, loads)
    F, M, _ = loads(sol.tip_displacement, sol.tip_rotation)
    # residual tolerance 1e-10 in units of min(EI, GJ) = 0.5
    assert_allclose(sol.tip_force, F, atol=1e-9)
    assert_allclose(sol.tip_moment, M, atol=1e-9)
    dead = solve_tip_loads(PROPS_3D, sol.tip_force, sol.tip_moment)
    assert_allclose(dead.tip_displacement, sol.tip_displacement, atol=1e-9)
    assert_allclose(dead.tip_rotation, sol.tip_rotation, atol=1e-9)
    held = solve_tip_pose(PROPS_3D, sol.tip_displacement, sol.tip_rotation, guess=sol)
    assert_allclose(held.tip_force, sol.tip_force, atol=1e-8)
    assert_allclose(held.tip_moment, sol.tip_moment, atol=1e-8)


# --------------------------------------------------------------------------- discretization


def test_discretization_converges_at_order_eight() -> None:
    # the whole BVP: tip displacement of the 3-D case vs a 512-step reference
    ref = solve_tip_loads(PROPS_3D, F_3D, M_3D, steps=512)
    steps = np.array([2, 3, 4, 6])
    err = np.array(
        [
            np.max(np.abs(solve_tip_loads(PROPS_3D, F_3D, M_3D, steps=n).tip_displacement
                          - ref.tip_displacement))
            for n in steps
        ]
    )  # fmt: skip
    # RK8 (DOP853 weights): slope -8 within 1 (pre-asymptotic at 2 steps)
    assert abs(log_slope(steps, err) + 8.0) < 1.0, err
    # the default 32 steps meet the 1e-8 relative target with a wide margin
    default = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    assert np.max(np.abs(default.tip_displacement - ref.tip_displacement)) < 1e-12


@pytest.mark.parametrize(("name", "order"), [("RK4", 4), ("RK6", 6), ("RK8", 8)])
def test_integrator_order_of_each_tableau(name: str, order: int) -> None:
    A, b, c = getattr(kernel, name)
    props = PROPS_3D
    y0 = np.r_[np.zeros(3), props.C_hub_root.ravel(), M_3D + np.cross(props.undeformed_tip, F_3D)]
    P = np.zeros((3, 9))
    P[:, 6:9] = np.eye(3)  # sensitivities to the three moment and three force components

    def tip(n: int) -> np.ndarray:
        g = grid(props, n)
        y, Y, ys = y0.copy(), np.zeros((9, 15)), np.empty((n + 1, 15))
        Y[3:6, 12:15] = np.eye(3)
        kernel.integrate(g.nodes, g.seg, g.st, g.tab, A, b, c, 0, n, y, F_3D, Y, P, ys)
        return np.r_[y, Y.ravel()]  # the state and its sensitivities

    ref = tip(400)
    steps = np.array([4, 6, 8, 12]) if order < 8 else np.array([2, 3, 4, 6])
    err = np.array([np.max(np.abs(tip(n) - ref)) for n in steps])
    # observed order of the state and of its exact sensitivities, within 0.7
    assert abs(-log_slope(steps, err) - order) < 0.7, err


def test_shooting_integration_with_the_grid_table_equals_the_direct_one() -> None:
    """A shooting state's integration, compliances from the grid's table, is kernel.integrate's.

    The table (``kernel.stage_compliances``, kept in ``Grid.stages``) holds the numbers
    that the interpolation at each stage computes: the states and sensitivities agree
    bit for bit, and the table is made once per grid and tableau.
    """
    from bearingless.flexbeam.shooting import TABLEAU, Shooting, segment_nodes

    props, (A, b, c) = PROPS_3D, TABLEAU
    g = grid(props, 32)
    sh = Shooting(g, segment_nodes(g, 0.0))
    sh.start(F_3D, M_3D, None)
    sh.integrate(True, True)
    n = g.nodes.size - 1
    y = np.r_[np.zeros(3), props.C_hub_root.ravel(), sh.Ms[0]]
    Y, P, ys = np.zeros((6, 15)), np.zeros((3, 6)), np.empty((n + 1, 15))
    Y[0:3, 12:15] = np.eye(3)  # the root moment, then the force, as integrate_segments
    P[:, 3:6] = np.eye(3)
    kernel.integrate(g.nodes, g.seg, g.st, g.tab, A, b, c, 0, n, y, F_3D, Y, P, ys)
    assert np.array_equal(sh.yend[0], y)
    assert np.array_equal(sh.Yend[0, 3:9], Y)
    assert np.array_equal(sh.ys, ys)
    assert c.tobytes() in g.stages
    assert Shooting(g, sh.sn)._segments[1] is sh._segments[1]  # made once per grid


# --------------------------------------------------------------------------- sections


def test_uniform_table_matches_uniform_beam() -> None:
    sec = dict(axial_stiffness=1e3, flap_stiffness=1.0, lag_stiffness=3.0, torsion_stiffness=0.5)
    table = FlexbeamProperties(
        length=1.0,
        **sec,
        precone=0.05,
        prelag=0.02,
        pitch=0.1,
        sections=(FlexbeamSection(station=0.0, **sec), FlexbeamSection(station=1.0, **sec)),
    )  # type: ignore[arg-type]
    a, b = solve_tip_loads(table, F_3D, M_3D), solve_tip_loads(PROPS_3D, F_3D, M_3D)
    assert_allclose(a.tip_displacement, b.tip_displacement, atol=1e-14)


def test_tapered_beam_end_couple() -> None:
    # EI linear from 2 to 0.5 between stations 0.2 and 0.9 m, constant outside
    def sec(s: float, ei: float) -> FlexbeamSection:
        return FlexbeamSection(
            station=s, axial_stiffness=1e9, flap_stiffness=ei, lag_stiffness=5.0,
            torsion_stiffness=1.0,
        )  # fmt: skip

    props = FlexbeamProperties(
        length=1.0, axial_stiffness=1e9, flap_stiffness=1.0, lag_stiffness=5.0,
        torsion_stiffness=1.0, sections=(sec(0.2, 2.0), sec(0.9, 0.5)),
    )  # fmt: skip
    M = 1.3
    sol = solve_tip_loads(props, [0.0, 0.0, 0.0], [0.0, -M, 0.0])
    assert {0.2, 0.9} <= set(np.round(sol.stations, 12))  # stations are nodes
    exact = 0.2 * M / 2.0 + oracles.tapered_end_couple_rotation(M, 2.0, 0.5, 0.7) + 0.1 * M / 0.5
    # closed form; the grid breaks at the stations so RK8 keeps its order: 1e-11
    assert_allclose(-vector_from_rotation(sol.tip_rotation)[1], exact, rtol=1e-11)


# --------------------------------------------------------------------------- API


def test_from_config_reads_duck_typed_attributes() -> None:
    section = SimpleNamespace(
        station=0.0, axial_stiffness=2e8, flap_stiffness=2e4, lag_stiffness=4e5,
        torsion_stiffness=1.5e3,
    )  # fmt: skip
    cfg = SimpleNamespace(
        flexbeam=SimpleNamespace(
            length=0.5, axial_stiffness=2e8, flap_stiffness=2e4, lag_stiffness=4e5,
            torsion_stiffness=1.5e3, precone=0.05, prelag=0.0, pitch=0.1,
            sections=(section, SimpleNamespace(**{**vars(section), "station": 0.5})),
        )
    )  # fmt: skip
    props = FlexbeamProperties.from_config(cfg)
    assert props.length == 0.5
    assert props.precone == 0.05
    assert len(props.sections) == 2
    assert props.sections[1].station == 0.5


def test_sections_are_the_configuration_stations() -> None:
    # one FlexbeamSection: a configuration's stations are the flexbeam's, field for field
    assert FlexbeamSection is config.FlexbeamSection
    sections = [
        dict(station=s, axial_stiffness=2e8, flap_stiffness=e, lag_stiffness=4e5,
             torsion_stiffness=1.5e3)
        for s, e in ((0.0, 3e4), (0.25, 2e4), (0.5, 1e4))
    ]  # fmt: skip
    cfg = config.config_from_dict({"flexbeam": {"sections": sections}})
    props = FlexbeamProperties.from_config(cfg)
    assert props.sections == cfg.flexbeam.sections
    # the paper's scheme and the grid of the exact solver interpolate the same table
    st_a, tab = stiffness_table(props)
    g = grid(props, 4)
    assert np.array_equal(g.st, st_a)
    assert np.array_equal(g.tab, tab)
    assert np.array_equal(tab[:, 2], [3e4, 2e4, 1e4])  # EI_flap, the third column


def test_cross_of_two_vectors_equals_the_batch_path_to_the_bit() -> None:
    # Shooting.start transfers the loads with frames.cross of two 3-vectors (Python
    # floats) and, with interior nodes, of a batch (numpy): the same products and
    # differences, so equal to the last bit, signed zeros and overflow included
    rng = np.random.default_rng(7)
    a = rng.normal(size=(200, 3)) * 10.0 ** rng.integers(-200, 200, size=(200, 1))
    b = rng.normal(size=(200, 3)) * 10.0 ** rng.integers(-200, 200, size=(200, 1))
    a[0], b[0] = [0.0, -0.0, 1.0], [-0.0, 2.0, 0.0]
    with np.errstate(over="ignore", invalid="ignore"):
        batch = cross(a, b)
    for i in range(a.shape[0]):
        one = cross(a[i], b[i])
        assert np.array_equal(one, batch[i], equal_nan=True), (a[i], b[i])
        assert np.array_equal(np.signbit(one), np.signbit(batch[i])), (a[i], b[i])


def test_bad_properties_name_the_key() -> None:
    with pytest.raises(ConfigError, match=r"flexbeam\.length = -0\.5 m"):
        FlexbeamProperties.uniform(-0.5, 1.0, 1.0, 1.0, 1.0)
    with pytest.raises(ConfigError, match=r"flexbeam\.sections\[1\]\.station"):
        FlexbeamProperties(
            length=1.0, axial_stiffness=1.0, flap_stiffness=1.0, lag_stiffness=1.0,
            torsion_stiffness=1.0,
            sections=(
                FlexbeamSection(station=0.5, axial_stiffness=1.0, flap_stiffness=1.0,
                                lag_stiffness=1.0, torsion_stiffness=1.0),
                FlexbeamSection(station=0.4, axial_stiffness=1.0, flap_stiffness=1.0,
                                lag_stiffness=1.0, torsion_stiffness=1.0),
            ),
        )  # fmt: skip
    with pytest.raises(ValueError, match=r"force = .* N: expected 3 finite"):
        solve_tip_loads(unit_beam(), [1.0, np.nan, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"steps = 0"):
        solve_tip_loads(unit_beam(), [1.0, 0.0, 0.0], [0.0, 0.0, 0.0], steps=0)


def test_solution_is_frozen_with_readonly_arrays_and_json_dict() -> None:
    sol = solve_tip_loads(PROPS_3D, F_3D, M_3D)
    assert isinstance(sol, FlexbeamSolution)
    with pytest.raises(ValueError, match="read-only"):
        sol.tip_displacement[0] = 1.0
    with pytest.raises(AttributeError):
        sol.iterations = 3  # type: ignore[misc]
    data = json.loads(json.dumps(sol.to_dict()))
    assert data["positions"][-1] == pytest.approx(sol.positions[-1].tolist())
    # conventions: root loads are the hub's on the beam, in equilibrium with the tip loads
    assert_allclose(sol.root_force, -F_3D)
    assert_allclose(
        sol.root_moment + sol.tip_moment + np.cross(sol.positions[-1], sol.tip_force), 0.0,
        atol=1e-12,
    )  # fmt: skip
    assert_allclose(sol.rotations[-1], sol.tip_rotation @ PROPS_3D.C_hub_root, atol=1e-15)
    # the integrator keeps C orthogonal to its O(h^8) discretization error
    C = sol.rotations[-1]
    assert_allclose(C.T @ C, np.eye(3), atol=1e-13)


def test_paper_solution_has_no_exact_tangent() -> None:
    paper = solve_tip_loads_paper(unit_beam(), [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], rtol=1e-10)
    with pytest.raises(ValueError, match="tip_stiffness_perturbation"):
        tip_stiffness(paper)


def test_docstring_examples_run() -> None:
    assert doctest.testmod(flexbeam, raise_on_error=True).attempted >= 1


# --------------------------------------------------------------------------- multiple shooting

#: tension-dominated: k l = sqrt(20) = 4.5 -> two segments by default
F_TENSION = np.array([20.0, 1.0, 2.0])
M_TENSION = np.array([0.1, -0.3, 0.2])


@pytest.mark.parametrize("kl_per_segment", [0.5, 1e9], ids=["10 segments", "1 segment"])
def test_multiple_shooting_gives_the_same_discrete_solution(
    kl_per_segment: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    default = solve_tip_loads(PROPS_3D, F_TENSION, M_TENSION)
    monkeypatch.setattr(shooting, "KL_PER_SEGMENT", kl_per_segment)
    other = solve_tip_loads(PROPS_3D, F_TENSION, M_TENSION)
    # the same RK8 steps on the same grid, joined by continuity to tol = 1e-10: equal to
    # the tolerance, and the exact tangents to the tolerance times the condition (~1e2)
    assert_allclose(other.tip_displacement, default.tip_displacement, atol=1e-10)
    assert_allclose(other.tip_rotation, default.tip_rotation, atol=1e-10)
    K, K_ref = tip_stiffness(other), tip_stiffness(default)
    assert scaled_error(K, K_ref) < 1e-8


def test_tangent_with_many_segments_matches_central_difference() -> None:
    props = unit_beam(EA=1e3, EI_lag=3.0, GJ=0.5)
    F, M = np.array([100.0, 5.0, 10.0]), np.array([0.2, -0.5, 0.4])  # k l = 10: 5 segments
    sol = solve_tip_loads(props, F, M)
    flex = np.linalg.inv(tip_stiffness(sol))
    errors = []
    for h in (1e-2, 5e-3):
        fd = np.empty((6, 6))
        for j in range(6):
            d = np.zeros(6)
            d[j] = h
            plus = solve_tip_loads(props, F + d[0:3], M + d[3:6], guess=sol)
            minus = solve_tip_loads(props, F - d[0:3], M - d[3:6], guess=sol)
            fd[0:3, j] = (plus.tip_displacement - minus.tip_displacement) / (2 * h)
            fd[3:6, j] = vector_from_rotation(plus.tip_rotation @ minus.tip_rotation.T) / (2 * h)
        errors.append(np.max(np.abs(fd - flex)) / np.max(np.abs(flex)))
    # O(h^2): halving h divides the error by 4 (3.5 to 4.5 allowed)
    assert 3.5 < errors[0] / errors[1] < 4.5, errors
    assert errors[1] < 1e-6


def test_pose_dependent_spring_under_high_tension() -> None:
    # a pre-tensioned spring-restrained tip: k l = 10, multiple shooting throughout
    props = unit_beam(EA=1e3, EI_lag=3.0, GJ=0.5)
    k_u = 50.0

    def loads(u: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        J = np.zeros((6, 6))
        J[0:3, 0:3] = -k_u * np.eye(3)
        return np.array([100.0, 5.0, 10.0]) - k_u * u, np.array([0.2, -0.5, 0.4]), J

    sol = solve_pose_dependent(props, loads)
    F, M, _ = loads(sol.tip_displacement, sol.tip_rotation)
    assert_allclose(sol.tip_force, F, atol=1e-8)
    assert_allclose(sol.tip_moment, M, atol=1e-9)
    dead = solve_tip_loads(props, sol.tip_force, sol.tip_moment)
    assert_allclose(dead.tip_displacement, sol.tip_displacement, atol=1e-9)
    assert scaled_error(tip_stiffness(sol), tip_stiffness(dead)) < 1e-7


# --------------------------------------------------------------------------- properties

_force = st.floats(-1.5, 1.5, allow_nan=False)
#: |M1| l / GJ <= 1.2 rad: a pose fixes C, not the number of turns taken to reach it, so
#: a cold pose solve needs rotations well below pi to have a unique natural branch
_moment = st.floats(-0.6, 0.6, allow_nan=False)


@settings(max_examples=25)
@given(
    st.tuples(_force, _force, _force, _moment, _moment, _moment),
    st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-0.5, 0.5)),
)
def test_random_loads_round_trip_and_tangent_structure(
    loads: tuple[float, ...], angles: tuple[float, float, float]
) -> None:
    props = FlexbeamProperties.uniform(1.0, 1e3, 1.0, 3.0, 0.5, *angles)
    F, M = np.array(loads[0:3]), np.array(loads[3:6])
    sol = solve_tip_loads(props, F, M)
    K = tip_stiffness(sol)
    # K - K^T = -[M]x in the rotation block (docs/theory.md), to round-off
    antisym = np.zeros((6, 6))
    antisym[3:6, 3:6] = -skew(M)
    assert_allclose(K - K.T, antisym, atol=1e-9)
    # displacement control, from a cold start, inverts load control: the pose is met to
    # tol = 1e-10 (in l and rad), so the loads to 1e-10 times the stiffness (EA/l = 1e3)
    pose = solve_tip_pose(props, sol.tip_displacement, sol.tip_rotation)
    atol = 1e-9 * np.max(np.abs(K))
    assert_allclose(pose.tip_force, F, atol=atol)
    assert_allclose(pose.tip_moment, M, atol=atol)
