r"""Geometrically exact flexbeam: large-deflection equilibrium and exact tip stiffness.

The flexbeam of [H79] ("Flexbeam Structural Loads", "Flexbeam Equilibrium Deflections",
"Flexbeam Perturbation Deflection", Eqs. (1)-(5)) is a massless, straight, untwisted,
extensible and unshearable beam of length ``l``, clamped at its root and loaded at its
tip only. The derivation is in ``docs/theory.md`` ("Flexbeam").

Frames and sign conventions
---------------------------
* Hub (rotating) frame ``n1`` radial, ``n2`` toward the leading edge, ``n3`` up.
* Root frame ``C_hub_root = rotation_from_angles(prelag, precone, pitch)``
  (:func:`bearingless.frames.rotation_from_angles`: ``zeta_f`` about ``n3``, then
  ``beta_f`` flap up, then ``theta_f`` about the beam axis).
* Section frame: ``e1`` along the beam, ``e2`` chordwise toward the leading edge, ``e3``
  flapwise; ``C_hub_section(s)`` maps section components to hub components.
* Loads ``F, M`` [N, N m]: the force and moment the blade exerts on the flexbeam tip,
  hub components, ``M`` about the tip point. Internal moment at ``s`` (about ``r(s)``):
  ``m(s) = M + (r_tip - r(s)) x F = M_R - r(s) x F``, ``M_R = M + r_tip x F``.
* Tip pose: ``u = r_tip - l C_hub_root e1`` [m] and the elastic rotation
  ``C = C_hub_tip C_hub_root^T`` [-], hub components.
* Tip stiffness ``K = d(F, M)/d(u, phi)`` (6, 6), ``phi`` the hub-frame rotation
  increment of the tip, ``dC = [dphi]x C``.

Numerics
--------
Shooting from the clamped root: given ``(F, M_R)`` the state ``(r, C, m)`` is an
initial-value problem, integrated by a fixed-step explicit Runge-Kutta scheme (the
order-8 weights of DOP853, 32 steps by default: discretization error below 1e-12 for
the test cases) that carries the exact sensitivities of the discrete map. Dead loads:
Newton on ``M_R`` (3 unknowns); a pose: Newton on ``(F, M_R)`` (6 unknowns). Under a
large tension (``l sqrt(|F|/EI) > 2.5``) single shooting loses Newton's basin to the
growing modes ``exp(k s)``, so the beam is cut into segments whose start states join
the unknowns (multiple shooting; the discrete solution is the same). The tangent
follows from the Jacobian by the implicit function theorem, exact for the discrete
equations. A pose solve from a neighbouring solution starts from the Newton step off
it (:mod:`bearingless.flexbeam.warm_start`); loads that depend on the tip pose are solved
for in :mod:`bearingless.flexbeam.pose`. The data:
:mod:`bearingless.flexbeam.properties`, :mod:`bearingless.flexbeam.grid` and
:mod:`bearingless.flexbeam.solution`; the shooting state and its Newton solvers:
:mod:`bearingless.flexbeam.shooting`, on the compiled integration and
multiple-shooting equations of :mod:`bearingless.flexbeam.kernel`; the paper's own
scheme is :mod:`bearingless.flexbeam.paper_scheme`. Timings: ``docs/performance.md``.
"""

from __future__ import annotations

import functools
import logging
from dataclasses import replace
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ConvergenceError
from ..frames import cross, vector_from_rotation
from . import kernel
from .arguments import check_guess, fmt, rotation_matrix, vec3
from .grid import Grid, grid
from .properties import FlexbeamProperties
from .shooting import CONVERGED, NO_POSE, Shooting, continuation, segment_nodes
from .solution import FlexbeamSolution, tip_stiffness
from .warm_start import compiled_from_neighbour, from_neighbour, rotated

__all__ = [
    "perturbation_scales",
    "solve_tip_loads",
    "solve_tip_pose",
    "tip_stiffness_perturbation",
]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: Largest pose (|u|/l or |phi| [rad]) that solve_tip_pose attempts from its linear
#: predictor without a guess; larger ones walk on the loads from the unloaded beam.
_DIRECT_POSE = 0.2
#: Largest pose change per step of that walk [l, rad].
_POSE_STEP = 0.2


def solve_tip_loads(
    props: FlexbeamProperties,
    force: ArrayLike,
    moment: ArrayLike,
    *,
    guess: FlexbeamSolution | None = None,
    steps: int = 32,
    tol: float = 1e-10,
    max_iter: int = 50,
) -> FlexbeamSolution:
    r"""Return the flexbeam equilibrium and its exact tip stiffness under dead tip loads.

    Parameters
    ----------
    props
        Flexbeam geometry and stiffnesses.
    force
        ``F``, force of the blade on the flexbeam tip, hub components [N].
    moment
        ``M``, moment of the blade on the tip about the tip, hub components [N m].
    guess
        A previous solution to start from (warm start): its shape, with the new loads
        transferred along it ([H79] step 3).
    steps
        Uniform integration steps along the flexbeam (table stations add nodes) [-].
    tol
        Tolerance on the largest nondimensional residual (moments times
        ``l / min(EI, GJ)``, positions over ``l``, rotations in rad) [-].
    max_iter
        Newton iterations per solve [-]; if the direct solve fails, a load
        continuation from ``guess`` (or from zero) is tried with the same limit per
        increment.

    Returns
    -------
    FlexbeamSolution
        The equilibrium, with its exact ``stiffness`` (:func:`tip_stiffness`).

    Raises
    ------
    ConvergenceError
        Naming the loads, the iteration count and the residual.

    Notes
    -----
    Shooting from the clamped root on the unknown root moment ([H79] "Flexbeam
    Equilibrium Deflections"; the paper shoots on the tip deflections instead,
    :mod:`bearingless.flexbeam.paper_scheme`),

    .. math:: R(M_R) = M_R - r_{tip}(F, M_R) \times F - M = 0,

    in multiple-shooting form when tension makes it stiff (a segment per
    :data:`~bearingless.flexbeam.shooting.KL_PER_SEGMENT` of :math:`l\sqrt{|F|/EI}`),
    solved by Newton with the exact Jacobian of the discrete integration.

    Examples
    --------
    >>> fb = FlexbeamProperties.uniform(1.0, 1e12, 1.0, 1.0, 1.0)
    >>> sol = solve_tip_loads(fb, [0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    >>> round(float(sol.tip_displacement[2]), 5)  # Bisshopp & Drucker (1945), PL^2/EI = 1
    0.30172
    """
    check_guess(guess)
    g = grid(props, steps)
    F = vec3("force", force, "N")
    M = vec3("moment", moment, "N m")

    def where() -> str:  # for messages only
        return f"F = {fmt(F)} N, M = {fmt(M)} N m"

    sh = Shooting(g, segment_nodes(g, float(np.linalg.norm(F))))
    sh.start(F, M, guess)
    iters, res, status, K = sh.newton(kernel.LOADS, M, *NO_POSE, tol, max_iter)
    if status != CONVERGED:
        logger.info("flexbeam: Newton failed at %s (residual %.1e); continuing", where(), res)
        ok, more, res, lam, K = _load_continuation(sh, F, M, guess, tol, max_iter)
        iters += more
        if not ok:
            raise ConvergenceError(
                f"flexbeam equilibrium did not converge in {iters} iterations at {where()} "
                f"(residual {res:.1e} > {tol:.1e}; max_iter = {max_iter} per Newton solve, "
                f"load continuation reached {lam:.3g} of the load)"
            )
    if logger.isEnabledFor(logging.DEBUG):
        logger.debug("flexbeam: %s: %d iterations, residual %.1e", where(), iters, res)
    return sh.solution(M, K, iters, res, steps, where)


def _load_continuation(
    sh: Shooting,
    F: Array,
    M: Array,
    guess: FlexbeamSolution | None,
    tol: float,
    max_iter: int,
) -> tuple[bool, int, float, float, Array]:
    """Follow the dead loads from the guess's (or zero) to ``(F, M)``, as :func:`continuation`.

    Each increment starts from the last accepted shape with the load increment
    transferred along it. Leaves the last accepted state in ``sh``; returns ``(ok,
    iterations, residual, fraction reached, K)``, ``K`` the stiffness of the last
    increment (at the full load if ``ok``).
    """
    g = sh.g
    F0 = guess.tip_force if guess is not None else np.zeros(3)
    M0 = guess.tip_moment if guess is not None else np.zeros(3)
    kept = Shooting(g, sh.sn)
    kept.start(F0, M0, guess)
    kept_tip = guess.positions[-1] if guess is not None else g.tip0
    K = np.full((6, 6), np.nan)

    def attempt(done: float, lam: float) -> tuple[int, float, int]:
        nonlocal K
        dF, dM = (lam - done) * (F - F0), (lam - done) * (M - M0)
        sh.copy_from(kept)
        sh.F += dF  # predictor: the load increment transferred along the last shape
        sh.Ms += dM + cross(kept_tip - sh.Rs, dF)
        it, rs, stt, K = sh.newton(kernel.LOADS, M0 + lam * (M - M0), *NO_POSE, tol, max_iter)
        return it, rs, stt

    def accept(lam: float) -> None:
        nonlocal kept_tip
        kept.copy_from(sh)
        kept_tip = sh.tip_state[0:3].copy()

    ok, iters, res, lam = continuation(attempt, accept, 20 * max_iter)
    return ok, iters, res, lam, K


@functools.lru_cache(maxsize=64)
def _zero_load_stiffness(props: FlexbeamProperties, steps: int) -> Array:
    """Return the tip stiffness of the unloaded flexbeam (the linear predictor)."""
    K = solve_tip_loads(props, np.zeros(3), np.zeros(3), steps=steps).stiffness
    assert K is not None
    K.setflags(write=False)
    return K


def solve_tip_pose(
    props: FlexbeamProperties,
    displacement: ArrayLike,
    rotation: ArrayLike,
    *,
    guess: FlexbeamSolution | None = None,
    steps: int = 32,
    tol: float = 1e-10,
    max_iter: int = 50,
) -> FlexbeamSolution:
    r"""Return the tip loads that hold the flexbeam tip at a pose (displacement control).

    Parameters
    ----------
    props
        Flexbeam geometry and stiffnesses.
    displacement
        ``u``, tip displacement from the undeformed tip, hub components [m].
    rotation
        ``C``, elastic rotation of the tip, ``C_hub_tip C_hub_root^T`` (3, 3) [-].
    guess
        A previous solution at a neighbouring pose (warm start).
    steps, tol, max_iter
        As :func:`solve_tip_loads`; the tip residual is ``|r_tip - r^*| / l`` and the
        rotation error in rad.

    Returns
    -------
    FlexbeamSolution
        The equilibrium; ``tip_force`` and ``tip_moment`` are the loads sought.

    Raises
    ------
    ConvergenceError
        Naming the pose, the iteration count and the residual.

    Notes
    -----
    Newton on :math:`(F, M_R)` (plus the interior shooting nodes) for the six residuals
    :math:`((r_{tip} - r^*)/l,\ \log(C_{hub,tip} C^{*T}))`: the paper's six tip
    deflections of [H79] Eq. (3), in rotation-vector form. Displacement control is not
    unique: a pose can be held by several bent shapes, and ``C`` does not say how many
    turns the beam took to reach it. With ``guess`` Newton starts from that shape (the
    branch it is on): for a single shooting segment from the Newton step off it,
    :math:`(F, M) = (F_g, M_g) + K_g\,(u - u_g,\ \log(C C_g^T))`, then chord steps with
    its Jacobian that integrate the state alone, and the sensitivities only for the
    converged state's ``K`` (one such integration for a pose change of one outer
    Newton step); without one, a small pose (``|u|/l, |phi| <= 0.2``) starts from the
    linear predictor, a larger one is reached by a walk on the tip loads from the
    unloaded beam, each step a dead-load equilibrium, which selects the branch connected
    to it (docs/theory.md).
    """
    if (  # the blade equilibrium's call: one compiled solve, else the general path
        type(guess) is FlexbeamSolution
        and guess.stiffness is not None
        and not guess.stiffness.flags.writeable  # an unpickled guess: other compiled types
        and type(displacement) is np.ndarray
        and type(rotation) is np.ndarray
        and displacement.shape == (3,)
        and rotation.shape == (3, 3)
        and displacement.dtype == rotation.dtype == np.float64
        and isinstance(tol, float)
        and type(max_iter) is int
    ):
        sol = compiled_from_neighbour(
            grid(props, steps), guess, displacement.copy(), rotation.copy(), float(tol),
            max_iter, steps,
        )  # fmt: skip
        if sol is not None:
            return sol
    check_guess(guess)
    g = grid(props, steps)
    u = vec3("displacement", displacement, "m")
    C = rotation_matrix("rotation", rotation)
    if guess is not None and not (guess.rotations[0] == g.C0).all():
        guess = rotated(guess, g.C0 @ guess.rotations[0].T)  # other built-in angles
    pose = _PoseSolve(props, g, u, C, steps, tol, max_iter)
    if guess is not None:
        sol = _from_guess(pose, guess)
    elif max(float(np.max(np.abs(u))) / g.length, _max_angle(C)) <= _DIRECT_POSE:
        sol = pose.newton(*_pose_predictor(props, steps, u, C), None)
    else:  # beyond the linear predictor: walk from the unloaded beam at once
        return _walk_on_tip_loads(pose, None)
    if sol is not None:
        return sol
    logger.info("flexbeam: Newton failed at %s; walking on the tip loads", pose.where())
    return _walk_on_tip_loads(pose, guess)


class _PoseSolve:
    """One :func:`solve_tip_pose` call: the pose sought, the settings, the iterations spent.

    ``u`` [m] and ``C`` [-] are the tip pose sought, ``r_t`` [m] and ``C_t`` [-] the
    tip position relative to the root and the tip rotation ``C_hub_tip`` it means;
    ``iterations`` counts the Newton iterations of every solve that contributes.
    """

    def __init__(
        self,
        props: FlexbeamProperties,
        g: Grid,
        u: Array,
        C: Array,
        steps: int,
        tol: float,
        max_iter: int,
    ) -> None:
        self.props, self.g, self.u, self.C = props, g, u, C
        self.steps, self.tol, self.max_iter = steps, tol, max_iter
        self.r_t, self.C_t = g.tip0 + u, C @ g.C0
        self.iterations = 0

    def where(self) -> str:
        """Return the pose, for messages."""
        return f"tip pose u = {fmt(self.u)} m, phi = {fmt(vector_from_rotation(self.C))} rad"

    def converged(
        self, sh: Shooting, found: tuple[int, float, int, Array]
    ) -> FlexbeamSolution | None:
        """Count a pose Newton's iterations; return its solution, or None unless converged."""
        more, res, status, K = found
        self.iterations += more
        if status != CONVERGED:
            return None
        return sh.solution(
            sh.tip_state[12:15].copy(), K, self.iterations, res, self.steps, self.where
        )

    def newton(self, F: Array, M: Array, start: FlexbeamSolution | None) -> FlexbeamSolution | None:
        """Solve the pose by Newton from the loads ``(F, M)`` on the shape of ``start``, or None."""
        sh = Shooting(self.g, segment_nodes(self.g, float(np.linalg.norm(F))))
        sh.start(F, M, start)
        found = sh.newton(kernel.POSE, M, self.r_t, self.C_t, self.tol, self.max_iter)
        return self.converged(sh, found)

    def mismatch(self, s: FlexbeamSolution, full: bool) -> tuple[Array, float]:
        """Return the pose error ``(u - u_s, log(C C_s^T))`` of ``s`` and its largest part.

        Positions over ``l``; with ``full`` False the axial position is left out.
        """
        e1 = self.g.C0[:, 0]
        e = np.r_[self.u - s.tip_displacement, vector_from_rotation(self.C @ s.tip_rotation.T)]
        d = e[0:3] if full else e[0:3] - (e[0:3] @ e1) * e1
        return e, float(max(np.max(np.abs(d)) / self.g.length, np.max(np.abs(e[3:6]))))


def _max_angle(C: Array) -> float:
    """Return the largest component of the rotation vector of ``C`` [rad]."""
    return float(np.max(np.abs(vector_from_rotation(C))))


def _from_guess(pose: _PoseSolve, guess: FlexbeamSolution) -> FlexbeamSolution | None:
    """Solve the pose from a guess on its branch, or None.

    From the Newton step off it if it carries its stiffness
    (:func:`bearingless.flexbeam.warm_start.from_neighbour`), else, or if that fails,
    Newton from its loads and shape.
    """
    if guess.stiffness is not None:
        sol = from_neighbour(
            pose.g, guess, pose.u, pose.C, pose.r_t, pose.C_t, pose.tol, pose.max_iter,
            pose.converged,
        )  # fmt: skip
        if sol is not None:
            return sol
    return pose.newton(guess.tip_force, guess.tip_moment, guess)


def _pose_predictor(
    props: FlexbeamProperties, steps: int, u: Array, C: Array
) -> tuple[Array, Array]:
    r"""Return tip loads [N, N m] predicted for a pose by the unloaded stiffness.

    The linear stiffness would read the geometric shortening of a bent beam as an
    axial compression (enormous for a nearly inextensible beam), so the shortening of
    the cubic that matches the tip's transverse displacement and slope,
    :math:`\tfrac12\int_0^l w'^2 ds`, is added back to the axial displacement first.
    """
    C0, length = props.C_hub_root, float(props.length)
    tangent = C @ C0[:, 0]
    shortening = 0.0
    for axis in (1, 2):  # the two bending planes of the root frame
        w, slope = float(u @ C0[:, axis]), float(tangent @ C0[:, axis])
        a = (3.0 * w - slope * length) / length**2
        b = (slope * length - 2.0 * w) / length**3
        shortening += 0.5 * (
            4.0 * a * a * length**3 / 3.0 + 3.0 * a * b * length**4 + 1.8 * b * b * length**5
        )
    FM = (
        _zero_load_stiffness(props, steps)
        @ np.r_[u + shortening * C0[:, 0], vector_from_rotation(C)]
    )
    return FM[0:3], FM[3:6]


def _walk_on_tip_loads(pose: _PoseSolve, start: FlexbeamSolution | None) -> FlexbeamSolution:
    """Reach the pose by a walk on the tip loads from ``start`` (default the unloaded beam).

    Every iterate is a dead-load equilibrium and each step, ``K (target - pose)``, is
    limited to a pose change of :data:`_POSE_STEP`, so the walk stays on the branch
    connected to the start (displacement control is not unique). First the axial force
    is held and the axial position left free: along the beam the tip moves by the
    geometric shortening of the bending, which the stiffness of a straighter state
    reads as axial strain (a force of order EA for a nearly inextensible beam). Then
    the pose Newton finishes from the last equilibrium; if it fails, the walk goes on
    with all six components (docs/theory.md §4.2, "Newton, continuation, cold poses").
    """
    walk = start
    if walk is None:
        walk = solve_tip_loads(pose.props, np.zeros(3), np.zeros(3), steps=pose.steps, tol=pose.tol)
    _, e2, e3 = pose.g.C0.T
    Q = np.zeros((6, 5))  # load directions of the first walk: no axial force
    Q[0:3, 0], Q[0:3, 1], Q[3:6, 2:5] = e2, e3, np.eye(3)
    for full in (False, True):
        walk, sol = _walk(pose, walk, full, Q)
        if sol is not None:
            return sol
    _, res = pose.mismatch(walk, True)
    if res <= pose.tol:
        return replace(walk, iterations=pose.iterations, residual=res)
    raise ConvergenceError(
        f"flexbeam equilibrium did not converge in {pose.iterations} iterations at "
        f"{pose.where()} (residual {res:.1e} > {pose.tol:.1e}; max_iter = {pose.max_iter} "
        "per Newton solve, also walking on the tip loads)"
    )


def _walk(
    pose: _PoseSolve, walk: FlexbeamSolution, full: bool, Q: Array
) -> tuple[FlexbeamSolution, FlexbeamSolution | None]:
    """Walk toward the pose, all six components if ``full``, else with no axial force.

    Stops when the pose error (transverse only unless ``full``) is within the
    tolerance (``full``) or a walk step (else), or no step reduces it; then, or when a
    ``full`` walk comes within a step, the pose Newton from the last equilibrium.
    Returns the last equilibrium and the pose's solution (None if not found).
    """
    e, res = pose.mismatch(walk, full)
    for _ in range(4 * pose.max_iter):
        if res <= (pose.tol if full else _POSE_STEP):
            break
        d = _load_step(walk, e, min(1.0, _POSE_STEP / res), full, Q)
        trial = _descend(pose, walk, d, res, full)
        if trial is None:
            break
        walk, e, res = trial
        if full and res <= _POSE_STEP:
            sol = pose.newton(walk.tip_force, walk.tip_moment, walk)
            if sol is not None:
                return walk, sol
    if not full:
        sol = pose.newton(walk.tip_force, walk.tip_moment, walk)
        if sol is not None:
            return walk, sol
    return walk, None


def _load_step(s: FlexbeamSolution, e: Array, scale: float, full: bool, Q: Array) -> Array:
    """Return the load change ``K (scale e)`` [N, N m] for the pose error ``e``.

    With ``full`` False the loads change along the directions ``Q`` only, by the
    flexibility restricted to them.
    """
    if full:
        return tip_stiffness(s) @ (e * scale)
    flex = np.linalg.inv(tip_stiffness(s))
    return Q @ np.linalg.solve(Q.T @ flex @ Q, Q.T @ (e * scale))


def _descend(
    pose: _PoseSolve, walk: FlexbeamSolution, d: Array, res: float, full: bool
) -> tuple[FlexbeamSolution, Array, float] | None:
    """Return the equilibrium under the loads of ``walk`` plus ``d`` that reduces the pose error.

    ``d`` is halved (at most 10 times) while the dead-load solve fails or the pose error
    is not below ``res``; returns ``(equilibrium, pose error, its largest part)`` or
    None.
    """
    for _ in range(11):
        try:
            trial = solve_tip_loads(
                pose.props, walk.tip_force + d[0:3], walk.tip_moment + d[3:6], guess=walk,
                steps=pose.steps, tol=pose.tol, max_iter=pose.max_iter,
            )  # fmt: skip
        except ConvergenceError:
            d *= 0.5
            continue
        pose.iterations += trial.iterations
        e_new, res_new = pose.mismatch(trial, full)
        if res_new < res:
            return trial, e_new, res_new
        d *= 0.5
    return None


class _TipLoadSolver(Protocol):
    def __call__(
        self,
        props: FlexbeamProperties,
        force: ArrayLike,
        moment: ArrayLike,
        *,
        guess: FlexbeamSolution | None = ...,
    ) -> FlexbeamSolution: ...


def perturbation_scales(props: FlexbeamProperties) -> tuple[float, float]:
    """Return the load units of the ``epsilon`` of :func:`tip_stiffness_perturbation`.

    Parameters
    ----------
    props
        Flexbeam geometry and stiffnesses.

    Returns
    -------
    tuple of float
        ``min(EI, GJ) / l^2`` [N] and ``min(EI, GJ) / l`` [N m] (with ``EA l^2`` among
        the stiffnesses compared, and the minimum over the spanwise table).
    """
    g = grid(props, 1)
    return 1.0 / (g.cm * g.length), 1.0 / g.cm


def tip_stiffness_perturbation(
    props: FlexbeamProperties,
    solution: FlexbeamSolution,
    epsilon: float,
    *,
    solve: _TipLoadSolver | None = None,
) -> Array:
    r"""Return the tip stiffness by the numerical perturbation of [H79] Eq. (5).

    Parameters
    ----------
    props
        Flexbeam of ``solution``.
    solution
        The equilibrium to perturb about.
    epsilon
        Relative load perturbation [-]: each force component is perturbed by
        ``epsilon min(EI, GJ) / l^2`` [N], each moment component by
        ``epsilon min(EI, GJ) / l`` [N m] (:func:`perturbation_scales`).
    solve
        The tip-load solver to re-solve with, warm-started from ``solution`` (default
        :func:`solve_tip_loads` with ``solution.steps``; the paper's scheme passes
        :func:`bearingless.flexbeam.paper_scheme.solve_tip_loads_paper`).

    Returns
    -------
    ndarray, shape (6, 6)
        ``[F]^-1``, a one-sided difference estimate of :func:`tip_stiffness`.

    Notes
    -----
    [H79] Eqs. (4)-(5): column ``j`` of the flexibility ``[F]`` is the change of the six
    tip deflections ``(u, phi)`` (``phi = log(C_j C^T)``) under the ``j``-th perturbed
    load, divided by the perturbation. Its error is ``O(epsilon)`` (truncation,
    geometric nonlinearity) plus ``O(delta / epsilon)`` with ``delta`` the relative
    error of the re-solved deflections, so the best ``epsilon`` is near
    ``sqrt(delta)``, as the paper says; a perturbation whose first residual is already
    below the solver's tolerance is not resolved at all.
    """
    eps = float(epsilon)
    if not (np.isfinite(eps) and eps > 0.0):
        raise ValueError(f"epsilon = {epsilon!r}: must be a finite number > 0")
    if solve is None:
        solve = functools.partial(solve_tip_loads, steps=solution.steps or 32)
    force_unit, moment_unit = perturbation_scales(props)
    flex = np.empty((6, 6))
    for j in range(6):
        dF, dM = np.zeros(3), np.zeros(3)
        if j < 3:
            dF[j] = delta = eps * force_unit
        else:
            dM[j - 3] = delta = eps * moment_unit
        # [H79] Eq. (5): perturb the j-th load by epsilon and recompute the deflections
        pert = solve(props, solution.tip_force + dF, solution.tip_moment + dM, guess=solution)
        flex[0:3, j] = (pert.tip_displacement - solution.tip_displacement) / delta
        flex[3:6, j] = vector_from_rotation(pert.tip_rotation @ solution.tip_rotation.T) / delta
    return np.asarray(np.linalg.inv(flex), dtype=float)
