r"""Steady equilibrium (trim) of the blade on its flexbeam in hover.

[H79] "Flexbeam Equilibrium Deflections": the steady loads on the blade depend on the
deflections, and the flexbeam's structural loads are not expressible in closed form. We
solve the coupled nonlinear problem by Newton's method on

.. math:: x = (u, v, w, \zeta, \beta, \theta,\; c,\; \lambda),

the flexbeam tip pose, the control input ``c`` and the inflow ratio, with the residual

.. math:: R = \begin{pmatrix} F_b(x) - F_{fb}(u, C_{el}) \\
                 H^T\,(M_b(x) - M_{fb}(u, C_{el})) \\
                 \theta_{0.75}(x) - \theta_{target} \ \ \text{or}\ \ T(x) - T_{target} \\
                 \lambda|\lambda| - C_T(x)/2 \end{pmatrix},

where :math:`(F_b, M_b)` are the steady blade loads (inertia, gravity, aerodynamics,
control system, lag damper) on the blade and :math:`(F_{fb}, M_{fb})` the loads the
blade exerts on the flexbeam to hold its tip at the pose, from the exact flexbeam
solution (:func:`bearingless.flexbeam.solve.solve_tip_pose`). The first six rows are the
generalized forces of the virtual work :math:`\delta W = \delta r_P\cdot F +
\delta\phi\cdot M` with :math:`\delta\phi = H\,\delta(\zeta,\beta,\theta)`. The Jacobian is
exact: complex-step derivatives of the blade loads, the exact flexbeam tangent
stiffness, and the derivative of :math:`H^T` acting on the moment unbalance.

Continuation: differentiating :math:`R(x(v), v) = 0` with respect to the target value
:math:`v` gives the exact tangent :math:`dx/dv = J^{-1} e_c`, :math:`e_c` the unit vector
of the target row, from the converged Jacobian: one more solve with it.
A neighbouring point of the same model starts Newton from the predictor
:math:`x_0 = x_g + (dx/dv)(v - v_g)` (plus the response to the inflow change when the
thrust sets the inflow), so its first residual is of second order in the step. When
the guess was itself predicted from a neighbour, the change of the exact tangent
between the two, :math:`\kappa = (t - t_g)/(v - v_g)`, adds the second-order term
:math:`\tfrac12\kappa (v - v_g)^2`: in a sweep the first residual is then of third order
and a warm point needs 2 Newton iterations instead of 3 (``tests/hub_fixed/test_hub_fixed.py``).

A sweep of a key that changes the model itself (the rotor speed, a built-in angle, a
stiffness: another :attr:`RotorModel.key`) has no such tangent. There the start is
extrapolated along the sweep line from the previous two or three equilibria
(:func:`extrapolate`): Lagrange's polynomial through them, evaluated at the new point's
distance along the line, is exact for a state quadratic in that distance, so the first
residual is again of third order in the step (``tests/hub_fixed/test_equilibrium_predictor.py``).

The blade pitch :math:`\theta_{0.75}` is defined exactly as the pitch (third) angle of the
[H79] sequence of the blade frame in hub axes, :math:`C_{hub,blade} = R_3 R_2 R_1(\theta_{0.75})`
(the twist is zero at 0.75 R); for small elastic angles it is the paper's
:math:`\theta_f + \theta_b + \theta`.

The unknowns are laid out in this one place (:data:`UNKNOWNS`; the slices and indices
:data:`BLADE`, :data:`CONTROL`, :data:`INFLOW`); the residual rows pair with them: the
generalized forces with ``q``, the target (:data:`TARGET_ROW`) with ``c``, the momentum
balance with ``lambda``. The target is a :class:`~bearingless.hub_fixed.target.Target`.

The rotor model (:class:`RotorModel`) and the blade loads (:func:`blade_loads`,
:func:`blade_loads_reference`) are implemented in :mod:`bearingless.rotor.model`
and re-exported here.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ConvergenceError
from ..flexbeam import FlexbeamSolution, solve_tip_pose, tip_stiffness
from ..frames import rotation_from_angles
from ..rotor import (
    BLADE_DOFS,
    ROTATION,
    TRANSLATION,
    BladeLoads,
    BladePose,
    RotorModel,
    blade_loads,
    blade_loads_reference,
    momentum_inflow_residual,
    rotor_thrust,
)
from .target import Target

__all__ = [
    "BLADE",
    "CONTROL",
    "INFLOW",
    "TARGET_ROW",
    "UNKNOWNS",
    "BladeLoads",
    "Equilibrium",
    "RotorModel",
    "blade_loads",
    "blade_loads_reference",
    "extrapolate",
    "solve_equilibrium",
]

Array = NDArray[Any]
logger = logging.getLogger(__name__)

#: Names of the unknowns ``x = (q, c, lambda)`` of the equilibrium, in order: the blade
#: coordinates (:data:`~bearingless.rotor.BLADE_DOFS`), the control input and the inflow
#: ratio. ``Equilibrium.tangent``, ``inflow_tangent`` and ``curvature`` are laid out so.
UNKNOWNS: tuple[str, ...] = (*BLADE_DOFS, "control_input", "inflow_ratio")
#: ``x[BLADE]`` is ``q = (u, v, w, zeta, beta, theta)`` [m, rad]; its rows of the residual
#: are the generalized forces. Within it, ``TRANSLATION`` and ``ROTATION`` of
#: :mod:`bearingless.rotor` pick the tip translations and angles.
BLADE = slice(0, len(BLADE_DOFS))
#: ``x[CONTROL]`` is the control input ``c`` [rad or m].
CONTROL = len(BLADE_DOFS)
#: ``x[INFLOW]`` is the inflow ratio ``lambda`` [-], the last unknown; its row of the
#: residual is the momentum balance.
INFLOW = CONTROL + 1
#: The residual row of the target, solved for the control input that sets it.
TARGET_ROW = CONTROL
_N_UNKNOWNS = len(UNKNOWNS)

_COMPLEX_STEP = 1e-30
#: Complex-step perturbations of the unknowns x = (q, c, lambda), one batch row each: the
#: real part of any row is the value at x.
_STEPS = 1j * _COMPLEX_STEP * np.eye(_N_UNKNOWNS)
_ZERO_RATES = np.zeros((_N_UNKNOWNS, len(BLADE_DOFS)), dtype=complex)


def pitch_075(pose: BladePose) -> Array:
    """Return the blade pitch at 0.75 R, the third angle of ``C_hub_blade`` [rad], shape (n,)."""
    C = pose.C_hub_blade
    return np.arctan(C[:, 2, 1] / C[:, 2, 2])


@dataclass(frozen=True, slots=True)
class Equilibrium:
    """Converged steady state of the blade in hover ([H79] "Flexbeam Equilibrium Deflections")."""

    q: Array  #: (u, v, w, zeta, beta, theta) [m, rad]
    control_input: float  #: theta_c [rad] (II), h_c [m] (III, IV), theta_b [rad] (I)
    inflow_ratio: float  #: lambda [-]
    thrust: float  #: rotor thrust of b blades [N]
    pitch_075: float  #: theta_0.75 [rad]
    flexbeam: FlexbeamSolution  #: flexbeam solution at the tip pose
    tip_stiffness: Array  #: exact 6x6 flexbeam tip stiffness d(F, M)/d(u, phi)
    iterations: int  #: Newton iterations [-]
    residual: float  #: final scaled residual [-]
    target: Target  #: what it is trimmed to: ``Target.pitch(theta_0.75)`` or ``Target.thrust(T)``
    #: d x / d(target value) of ``x = (q, c, lambda)`` at fixed inflow unless it is solved
    #: for, from the converged Jacobian (the predictor of a continuation)
    tangent: Array
    #: d x / d lambda when lambda is set rather than solved for (thrust trim by momentum
    #: theory), else zero
    inflow_tangent: Array
    key: bytes  #: :attr:`RotorModel.key` of the model it was solved for
    dofs: tuple[str, ...] = field(default=BLADE_DOFS)  #: names of the entries of ``q``
    #: d2 x / d(target value)^2, the change of ``tangent`` from the guess it was
    #: predicted from (zero without one): the second-order term of the next predictor
    curvature: Array = field(default_factory=lambda: np.zeros(_N_UNKNOWNS))
    #: the section angle of attack at each lift station of the converged pose [rad]
    #: (:func:`bearingless.rotor.section_angles_of_attack`, hub fixed, the uniform
    #: ``inflow_ratio``), from the blade loads of the last iterate; read by
    #: :func:`bearingless.hub_fixed.blade_loading`
    angles_of_attack: Array = field(default_factory=lambda: np.zeros(0))

    @property
    def tip_rotation(self) -> Array:
        """Elastic tip rotation ``C_el`` in hub components [-]."""
        return rotation_from_angles(*self.q[ROTATION])

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON-ready summary used by ``bearingless analyze --json``.

        Returns
        -------
        dict
            Tip displacement and rotation, tip angles, pitch, thrust, inflow, control
            input and convergence data (``docs/cli.md``).
        """
        return {
            "tip_displacement": self.q[TRANSLATION].tolist(),
            "tip_rotation": self.tip_rotation.tolist(),
            "tip_angles": dict(zip(BLADE_DOFS[ROTATION], self.q[ROTATION].tolist(), strict=True)),
            "pitch_075": self.pitch_075,
            "thrust": self.thrust,
            "inflow_ratio": self.inflow_ratio,
            "control_input": self.control_input,
            "iterations": self.iterations,
            "residual": self.residual,
        }


def _initial_guess(rotor: RotorModel, target: Target) -> Array:
    """Return a starting point: undeformed tip, rigid-pitch control, BEMT inflow."""
    cfg, model = rotor.cfg, rotor.blade
    theta = target.value if target.kind == "pitch" else 0.1
    c = rotor.control.system.initial_input(theta, cfg.flexbeam.pitch, cfg.blade.pitch)
    sigma_a = model.blades * model.chord * model.lift_slope / (np.pi * model.radius)
    lam = 0.0  # no lift (aero.lift_slope = 0): no inflow, the limit of the formula
    if sigma_a > 0.0:
        lam = sigma_a / 16.0 * (np.sqrt(1.0 + 64.0 * max(theta, 0.0) / (3.0 * sigma_a)) - 1.0)
    return np.concatenate([np.zeros(len(BLADE_DOFS)), [c, lam]])


def solve_equilibrium(
    rotor: RotorModel,
    target: Target | None = None,
    *,
    guess: Equilibrium | None = None,
) -> Equilibrium:
    """Return the steady equilibrium of the blade in hover.

    Parameters
    ----------
    rotor
        The rotor model.
    target
        ``Target.pitch(theta_0.75 [rad])`` or ``Target.thrust(T [N])``; default the
        configuration's ``analysis.pitch``.
    guess
        A neighbouring equilibrium to start from (continuation in a sweep). Solved for
        the same model (:attr:`RotorModel.key`) and target kind, its tangent predicts
        the solution at the new target value to first (with its ``curvature``:
        second) order; otherwise Newton starts at the guess itself (which may be a
        predicted state, from :func:`extrapolate`).

    Returns
    -------
    Equilibrium
        The converged state.

    Raises
    ------
    ConvergenceError
        When Newton's method does not converge within ``solver.max_iterations``; the
        message names the operating point and the residual.

    Notes
    -----
    The steps of the module docstring, in order: the equations (which unknowns, the
    inflow set by a thrust target, the scale of each residual row), the start (the
    initial guess, or the guess moved along its branch by the predictor), Newton's
    method on the residual and its exact Jacobian, and the tangents and curvature of
    the branch from the converged Jacobian.
    """
    target = Target.pitch(rotor.cfg.analysis.pitch) if target is None else target
    equations = _equations(rotor, target)
    neighbour = _on_branch(rotor, target, guess)
    x, flexbeam_start = _starting_point(equations, guess, neighbour)
    x, last, iterations, residual = _newton(equations, x, flexbeam_start)
    tangent, inflow_tangent = _tangents(equations, last.J)
    return Equilibrium(
        q=x[BLADE].copy(),
        control_input=float(x[CONTROL]),
        inflow_ratio=float(x[INFLOW]),
        thrust=float(_value(last.thrust)),
        pitch_075=float(_value(pitch_075(last.pose))),
        flexbeam=last.flexbeam,
        tip_stiffness=last.tip_stiffness,
        iterations=iterations,
        residual=residual,
        target=target,
        tangent=tangent,
        inflow_tangent=inflow_tangent,
        key=rotor.key,
        curvature=_curvature(tangent, neighbour, target),
        angles_of_attack=_value(last.angle_of_attack).copy(),
    )


@dataclass(frozen=True, slots=True)
class _Equations:
    """The equations of one equilibrium solve: their unknowns and scales."""

    rotor: RotorModel  #: the rotor model
    target: Target  #: what the blade is trimmed to
    solve_inflow: bool  #: whether lambda is an unknown (its row the momentum balance)
    inflow_ratio: float  #: lambda when it is not an unknown [-]
    scale: Array  #: load scale of each residual row, shape (n,)
    tol_flexbeam: float  #: tolerance of the flexbeam solve [-]

    @property
    def n(self) -> int:
        """Number of unknowns: ``x[:n]``, the inflow ratio the last unless it is set."""
        return _N_UNKNOWNS if self.solve_inflow else INFLOW


@dataclass(frozen=True, slots=True)
class _Iterate:
    """The residual and its Jacobian at one Newton iterate, with what they came from."""

    R: Array  #: residual, shape (n,)
    J: Array  #: d R / d x, shape (n, 8): column INFLOW also when lambda is not an unknown
    pose: BladePose  #: blade pose of the complex-step batch
    thrust: Array  #: rotor thrust of the complex-step batch [N]
    angle_of_attack: Array  #: section angles of attack of the complex-step batch [rad]
    flexbeam: FlexbeamSolution  #: flexbeam solution at the tip pose
    tip_stiffness: Array  #: exact 6x6 flexbeam tip stiffness


def _equations(rotor: RotorModel, target: Target) -> _Equations:
    """Return the unknowns and scales of the equilibrium of ``rotor`` at ``target``.

    Trimmed to a thrust, momentum theory gives the inflow directly, ``lambda =
    sign(C_T) sqrt(|C_T|/2)``, and it is no unknown (Newton on ``lambda|lambda| =
    C_T/2`` would converge only linearly at zero thrust). The load scale ``F0`` of the
    residual is the centrifugal force or the weight; at (near) zero speed in vacuum
    1e-6 of the nominal centrifugal force, so that round-off is not mistaken for a
    residual. The flexbeam's residual is a tip displacement over ``l``; its load error
    is that times about ``EA``, so it is held to ``tol F0/EA`` (with a margin of 10,
    above round-off).
    """
    cfg, model = rotor.cfg, rotor.blade
    solve_inflow = rotor.inflow_is_solved
    lam_fixed = rotor.fixed_inflow_ratio()
    if solve_inflow and target.kind == "thrust":
        radius = model.radius
        c_t = target.value / (
            model.air_density * np.pi * radius**2 * (model.rotor_speed * radius) ** 2
        )
        lam_fixed = float(np.sign(c_t) * np.sqrt(abs(c_t) / 2.0))
        solve_inflow = False
    n = _N_UNKNOWNS if solve_inflow else INFLOW
    Omega = model.rotor_speed
    Omega_0 = cfg.rotor.nominal_speed
    F0 = model.mass * model.radius * max(Omega**2, 1e-6 * Omega_0**2)
    F0 = max(F0, model.mass * model.gravity)
    scale = np.ones(_N_UNKNOWNS)
    scale[TRANSLATION] = F0
    scale[ROTATION] = F0 * model.radius
    if target.kind == "thrust":
        scale[TARGET_ROW] = F0 * model.blades
    EA = max(
        [rotor.flexbeam.axial_stiffness] + [s.axial_stiffness for s in rotor.flexbeam.sections]
    )
    tol_flexbeam = max(0.1 * cfg.solver.tolerance * F0 / EA, 1e-15)
    return _Equations(
        rotor=rotor,
        target=target,
        solve_inflow=solve_inflow,
        inflow_ratio=lam_fixed,
        scale=scale[:n],
        tol_flexbeam=tol_flexbeam,
    )


def _on_branch(rotor: RotorModel, target: Target, guess: Equilibrium | None) -> Equilibrium | None:
    """Return ``guess`` if it lies on the branch of ``target``, else None.

    On the branch: solved for the same model (:attr:`RotorModel.key`) and the same
    kind of target, at another value; its tangent then predicts the new solution.
    """
    if guess is not None and guess.key == rotor.key and guess.target.kind == target.kind:
        return guess
    return None


def _starting_point(
    equations: _Equations, guess: Equilibrium | None, neighbour: Equilibrium | None
) -> tuple[Array, FlexbeamSolution | None]:
    """Return Newton's first iterate ``x_0`` and the flexbeam solution to start from.

    Without a guess, :func:`_initial_guess`; from a guess on the branch, the predictor
    of :func:`_predictor`; from another guess, the guess itself. A set inflow ratio
    replaces the start's.
    """
    if guess is None:
        x = _initial_guess(equations.rotor, equations.target)
        flexbeam_start: FlexbeamSolution | None = None
    else:
        x = _state(guess)
        flexbeam_start = guess.flexbeam
        if neighbour is not None:
            x += _predictor(neighbour, equations.target, equations.inflow_ratio)
    if not equations.solve_inflow:
        x[INFLOW] = equations.inflow_ratio
    return x, flexbeam_start


def _predictor(neighbour: Equilibrium, target: Target, inflow_ratio: float) -> Array:
    r"""Return the predicted change of ``x`` from a neighbour on the branch.

    :math:`(t + \tfrac12 \kappa\,\Delta v)\,\Delta v + t_\lambda\,\Delta\lambda`, with
    :math:`\Delta v` the change of the target value, :math:`t` the neighbour's tangent,
    :math:`\kappa` its curvature (second order when it was itself predicted from a
    neighbour), :math:`t_\lambda` its inflow tangent (zero when the inflow is solved for)
    and :math:`\Delta\lambda` the change of the set inflow ratio; limited like a Newton
    step (:func:`_limit_rotation`).
    """
    step = target.value - neighbour.target.value
    predicted = (neighbour.tangent + 0.5 * step * neighbour.curvature) * step
    predicted += neighbour.inflow_tangent * (inflow_ratio - neighbour.inflow_ratio)
    return _limit_rotation(predicted) * predicted


def _newton(
    equations: _Equations, x: Array, flexbeam_start: FlexbeamSolution | None
) -> tuple[Array, _Iterate, int, float]:
    """Return the converged ``x``, its last iterate, the iterations and the scaled residual.

    Newton's method on the residual of :func:`_residual`, each step limited by
    :func:`_limit_rotation`, until the largest scaled residual is below
    ``solver.tolerance``; each flexbeam solve starts from the previous one. ``x`` is
    updated in place.

    Raises
    ------
    ConvergenceError
        On a singular Jacobian, or after ``solver.max_iterations`` iterations.
    """
    rotor, target, n = equations.rotor, equations.target, equations.n
    tol, max_iter = rotor.cfg.solver.tolerance, rotor.cfg.solver.max_iterations
    debug = logger.isEnabledFor(logging.DEBUG)
    flexbeam = flexbeam_start
    res_norm = np.inf
    for iteration in range(1, max_iter + 1):
        it = _residual(equations, x, flexbeam)
        flexbeam = it.flexbeam
        scaled = np.abs(it.R / equations.scale)
        res_norm = float(scaled.max())
        if debug:
            logger.debug(
                "equilibrium iteration %d: scaled residual %.3e (row %d)",
                iteration,
                res_norm,
                int(np.argmax(scaled)),
            )
        if res_norm < tol:
            return x, it, iteration, res_norm
        try:
            dx = np.linalg.solve(it.J[:, :n], -it.R)
        except np.linalg.LinAlgError as exc:
            raise ConvergenceError(
                f"blade equilibrium: singular Jacobian at iteration {iteration} "
                f"({_operating_point(rotor, target)})"
            ) from exc
        x[:n] += _limit_rotation(dx) * dx
    raise ConvergenceError(
        f"blade equilibrium did not converge in {max_iter} iterations at "
        f"{_operating_point(rotor, target)} (residual {res_norm:.2e} > {tol:.0e})"
    )


def _residual(equations: _Equations, x: Array, flexbeam_start: FlexbeamSolution | None) -> _Iterate:
    """Return the residual and its exact Jacobian at ``x``.

    One batched evaluation of the blade loads, row ``k`` perturbing unknown ``k`` by a
    complex step (row ``INFLOW`` the inflow, also when it is set); the flexbeam solved
    for the tip pose from ``flexbeam_start``; then the rows: the generalized forces
    (:func:`_generalized_forces`), the target and the momentum balance.
    """
    rotor, target = equations.rotor, equations.target
    model, n = rotor.blade, equations.n
    xc = x + _STEPS
    loads = blade_loads(
        rotor, xc[:, BLADE], _ZERO_RATES, _ZERO_RATES, xc[:, CONTROL], xc[:, INFLOW]
    )
    fb = solve_tip_pose(
        rotor.flexbeam,
        x[TRANSLATION].copy(),
        np.ascontiguousarray(_value(loads.pose.C_el)),
        guess=flexbeam_start,
        steps=rotor.cfg.solver.flexbeam_steps,
        tol=equations.tol_flexbeam,
        max_iter=rotor.cfg.solver.max_iterations,
    )
    K_tip = tip_stiffness(fb)
    R = np.empty(n)
    J = np.empty((n, _N_UNKNOWNS))
    R[BLADE], J[BLADE] = _generalized_forces(loads, fb, K_tip)
    thrust_c = rotor_thrust(model, loads.aero_force)
    # [H79]'s theta_0.75 or the thrust, against the target value
    trimmed = pitch_075(loads.pose) if target.kind == "pitch" else thrust_c
    R[TARGET_ROW] = _value(trimmed) - target.value
    J[TARGET_ROW] = _derivative(trimmed)
    if equations.solve_inflow:
        r_in = momentum_inflow_residual(model, xc[:, INFLOW], thrust_c)
        R[INFLOW] = _value(r_in)
        J[INFLOW] = _derivative(r_in)
    return _Iterate(
        R=R,
        J=J,
        pose=loads.pose,
        thrust=thrust_c,
        angle_of_attack=loads.angle_of_attack,
        flexbeam=fb,
        tip_stiffness=K_tip,
    )


def _generalized_forces(
    loads: BladeLoads, fb: FlexbeamSolution, K_tip: Array
) -> tuple[Array, Array]:
    r"""Return the generalized forces :math:`T^T (L_b - L_{fb})` and their Jacobian.

    :math:`T = \mathrm{diag}(I, H)` maps the coordinate rates to :math:`(\delta r_P,
    \delta\phi)`. The Jacobian is :math:`T^T (\partial L_b/\partial x - K_{tip} T)`
    plus the change of :math:`H^T` itself acting on the moment unbalance: zero at the
    solution, but it keeps Newton quadratic on the way there.
    """
    pose = loads.pose
    T = np.eye(len(BLADE_DOFS))
    T[ROTATION, ROTATION] = _value(pose.H)
    L = np.concatenate((loads.force, loads.moment), axis=1)  # (8, 6)
    unbalance = _value(L) - np.concatenate((fb.tip_force, fb.tip_moment))
    R = T.T @ unbalance
    dL = L.imag.T / _COMPLEX_STEP  # (6, 8)
    dL[:, BLADE] -= K_tip @ T
    J = T.T @ dL
    # batch rows ROTATION perturb the angles
    J[ROTATION, ROTATION] += (unbalance[ROTATION] @ pose.H.imag[ROTATION]).T / _COMPLEX_STEP
    return R, J


def _tangents(equations: _Equations, J: Array) -> tuple[Array, Array]:
    """Return the tangents ``dx/dv`` and ``dx/d lambda`` of the branch at the solution.

    From the converged Jacobian, ``J dx = e_target dv - J_lambda d lambda``; the
    inflow tangent is zero when lambda is solved for. Both are zero (no predictor)
    when the Jacobian is singular.
    """
    n = equations.n
    rhs = np.zeros((n, 2))
    rhs[TARGET_ROW, 0] = 1.0
    rhs[:, 1] = -J[:, INFLOW]
    try:
        sens = np.linalg.solve(J[:, :n], rhs)
    except np.linalg.LinAlgError:
        sens = np.full((n, 2), np.nan)
    tangent, inflow_tangent = np.zeros(_N_UNKNOWNS), np.zeros(_N_UNKNOWNS)
    tangent[:n] = sens[:, 0]
    if not equations.solve_inflow:
        inflow_tangent[:n] = sens[:, 1]
        inflow_tangent[INFLOW] = 1.0
    # the entries that are not zero by construction: those solved for
    if not np.isfinite(sens if not equations.solve_inflow else sens[:, 0]).all():
        tangent[:], inflow_tangent[:] = 0.0, 0.0  # no predictor from a singular point
    return tangent, inflow_tangent


def _curvature(tangent: Array, neighbour: Equilibrium | None, target: Target) -> Array:
    r"""Return the change of the tangent from the neighbour, :math:`(t - t_g)/(v - v_g)`.

    Zero without a neighbour on the branch, at the neighbour's own value, or when the
    neighbour has no tangent.
    """
    if neighbour is not None:
        step = target.value - neighbour.target.value
        if step != 0.0 and np.any(neighbour.tangent):
            curvature: Array = (tangent - neighbour.tangent) / step
            return curvature
    return np.zeros(_N_UNKNOWNS)


def _value(batch: Array) -> Array:
    """Return the value at ``x`` of a complex-step batch: the real part of one row."""
    value: Array = batch[0].real
    return value


def _derivative(batch: Array) -> Array:
    """Return the derivatives of a complex-step batch of scalars along the unknowns."""
    derivative: Array = batch.imag / _COMPLEX_STEP
    return derivative


def _state(eq: Equilibrium) -> Array:
    """Return the unknowns ``x = (q, c, lambda)`` of an equilibrium."""
    return np.concatenate([eq.q, [eq.control_input, eq.inflow_ratio]])


def extrapolate(history: Sequence[Equilibrium], distances: ArrayLike) -> Equilibrium:
    r"""Return the predicted start of the next point of a sweep line from the points before.

    Lagrange's polynomial through the states :math:`x_i = (q, c, \lambda)_i` at
    distances :math:`s_i` before the new point along the line, evaluated at the new
    point :math:`s = 0`: :math:`x_0 = \sum_i x_i \prod_{j \ne i} s_j / (s_j - s_i)`.
    Exact when the state is a polynomial of degree ``len(history) - 1`` in ``s``; with
    three points the error of a smooth branch is of third order in the step. The change
    from the nearest point is limited like a Newton step (tip rotations at most 0.2 rad).

    Parameters
    ----------
    history
        Converged equilibria, the nearest first (one, two or three).
    distances
        Their distances from the new point along the sweep line, increasing and
        positive (any unit: only their ratios matter).

    Returns
    -------
    Equilibrium
        A guess for :func:`solve_equilibrium`, not a solution: only ``q``,
        ``control_input``, ``inflow_ratio`` (predicted) and ``flexbeam`` (that of the
        nearest point, which starts the flexbeam solve) are meaningful. Its ``key`` is
        empty, so the solve starts at it as it is, and ``iterations`` is 0 and
        ``residual`` NaN.

    Raises
    ------
    ValueError
        When the lengths differ, or the distances are not increasing and positive.
    """
    s = [float(d) for d in np.asarray(distances, dtype=float).ravel()]
    n = len(s)
    if len(history) != n or not 1 <= n <= 3:
        raise ValueError(f"extrapolate: 1 to 3 equilibria and as many distances, not {n}")
    if not (s[0] > 0.0 and all(b > a for a, b in itertools.pairwise(s)) and math.isfinite(s[-1])):
        raise ValueError(f"extrapolate: distances {s} must increase from above 0")
    states = np.empty((n, _N_UNKNOWNS))
    for row, e in zip(states, history, strict=True):
        row[BLADE], row[CONTROL], row[INFLOW] = e.q, e.control_input, e.inflow_ratio
    weights = [math.prod(s[j] / (s[j] - s[i]) for j in range(n) if j != i) for i in range(n)]
    change = np.asarray(weights) @ states - states[0]
    x = states[0] + _limit_rotation(change) * change
    zero = np.zeros(_N_UNKNOWNS)
    return replace(
        history[0],
        q=x[BLADE],
        control_input=float(x[CONTROL]),
        inflow_ratio=float(x[INFLOW]),
        iterations=0,
        residual=math.nan,
        tangent=zero,
        inflow_tangent=zero,
        key=b"",
        curvature=zero,
    )


def _limit_rotation(dx: Array) -> float:
    """Return the step factor that limits the rotation part of ``dx`` to 0.2 rad.

    A poor start (or a long predictor step) then cannot leave the branch.
    """
    zeta, beta, theta = dx[ROTATION].tolist()
    largest = max(abs(zeta), abs(beta), abs(theta), 1e-300)
    return min(1.0, 0.2 / largest)


def _operating_point(rotor: RotorModel, target: Target) -> str:
    """Describe the operating point for error messages."""
    return f"Omega = {rotor.blade.rotor_speed:.4g} rad/s, {target.describe()}"
