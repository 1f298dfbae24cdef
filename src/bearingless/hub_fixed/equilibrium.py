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
    StepBatch,
    blade_loads,
    blade_loads_reference,
    step_directions,
)
from .kernel import equilibrium_rows
from .target import Target

__all__ = [
    "BLADE",
    "CONTROL",
    "INFLOW",
    "TARGET_ROW",
    "UNKNOWNS",
    "BladeLoads",
    "Equilibrium",
    "LoadDerivatives",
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
#: Complex-step perturbations of the unknowns x = (q, c, lambda), one batch row each
#: (:class:`~bearingless.rotor.StepBatch`): row k moves unknown k; the real part of any
#: row is the value at x.
_DIRECTIONS = step_directions(UNKNOWNS)


def pitch_075(pose: BladePose) -> Array:
    """Return the blade pitch at 0.75 R, the third angle of ``C_hub_blade`` [rad], shape (n,)."""
    C = pose.C_hub_blade
    return np.arctan(C[:, 2, 1] / C[:, 2, 2])


@dataclass(frozen=True, slots=True)
class LoadDerivatives:
    """Derivatives of the blade-side loads at one state, from a complex-step batch."""

    #: the state ``x = (q, c, lambda)`` they were taken at [m, rad, rad or m, -], (8,)
    state: Array
    #: d(F_b, M_b)/dx (6, 8) [N/m, N, N m/m, N m per unit of x], column k along unknown k
    wrt_state: Array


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
    #: the blade-side loads' derivatives at the converged state, those of the last Newton
    #: iterate (whose state is the equilibrium's): :func:`bearingless.hub_fixed.linearize_hub_fixed`
    #: takes ``dL/dq`` from them when their state is this one's and ``key`` the model's.
    #: None where there are none (a guess of :func:`extrapolate`, a forward-flight mean state)
    load_derivatives: LoadDerivatives | None = None

    @property
    def state(self) -> Array:
        """The unknowns ``x = (q, c, lambda)`` [m, rad, rad or m, -], a new array (8,)."""
        return np.array([*self.q.tolist(), self.control_input, self.inflow_ratio])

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
    last = _Iterate.allocate(equations)
    iterations, residual, flexbeam = _newton(equations, x, flexbeam_start, last)
    tangent, inflow_tangent = _tangents(equations, last)
    return Equilibrium(
        q=x[BLADE].copy(),
        control_input=float(x[CONTROL]),
        inflow_ratio=float(x[INFLOW]),
        thrust=float(last.values[0]),
        pitch_075=float(last.values[1]),
        flexbeam=flexbeam,
        tip_stiffness=last.tip_stiffness,
        iterations=iterations,
        residual=residual,
        target=target,
        tangent=tangent,
        inflow_tangent=inflow_tangent,
        key=rotor.key,
        curvature=_curvature(tangent, neighbour, target),
        angles_of_attack=last.batch.angles[0].real[rotor.kernel.lifting],
        load_derivatives=LoadDerivatives(state=x, wrt_state=last.dL),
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
    #: 1/(rho pi R^2 (Omega R)^2), thrust to C_T in the momentum row [1/N]; 0 without it
    momentum_factor: float

    @property
    def n(self) -> int:
        """Number of unknowns: ``x[:n]``, the inflow ratio the last unless it is set."""
        return _N_UNKNOWNS if self.solve_inflow else INFLOW


@dataclass(slots=True)
class _Iterate:
    """The residual, its Jacobian and their solves at the latest Newton iterate.

    Work space of one solve, overwritten by each :func:`_residual`: the complex-step
    batch of the blade loads and the arrays :func:`bearingless.hub_fixed.kernel.equilibrium_rows`
    writes, with the flexbeam solution they were assembled with.
    """

    batch: StepBatch  #: the blade loads, row k perturbing unknown k of x
    R: Array  #: residual, shape (n,)
    J: Array  #: d R / d x, shape (n, 8): column INFLOW also when lambda is not an unknown
    dL: Array  #: d(F_b, M_b)/dx of the blade loads, shape (6, 8)
    #: J^{-1} (-R, e_target, -J[:, INFLOW]), shape (n, 3): the Newton step and the tangents
    solutions: Array
    values: Array  #: the thrust [N] and theta_0.75 [rad] at x
    scaled_residual: float = math.inf  #: the largest |R_i| / scale_i [-]
    singular: bool = False  #: whether the Jacobian has an exactly zero pivot
    tip_stiffness: Array = field(default_factory=lambda: np.zeros((6, 6)))  #: its 6x6 K_tip

    @classmethod
    def allocate(cls, equations: _Equations) -> _Iterate:
        """Return the work space of a solve of ``equations``."""
        n = equations.n
        return cls(
            batch=StepBatch.allocate(equations.rotor.kernel, _DIRECTIONS, _COMPLEX_STEP),
            R=np.empty(n),
            J=np.empty((n, _N_UNKNOWNS)),
            dL=np.empty((len(BLADE_DOFS), _N_UNKNOWNS)),
            solutions=np.empty((n, 3)),
            values=np.empty(2),
        )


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
    scale = [1.0] * _N_UNKNOWNS  # a list: a few numpy calls on 8 numbers cost more
    scale[TRANSLATION] = [F0] * 3
    scale[ROTATION] = [F0 * model.radius] * 3
    if target.kind == "thrust":
        scale[TARGET_ROW] = F0 * model.blades
    EA = max(
        [rotor.flexbeam.axial_stiffness] + [s.axial_stiffness for s in rotor.flexbeam.sections]
    )
    tol_flexbeam = max(0.1 * cfg.solver.tolerance * F0 / EA, 1e-15)
    momentum_factor = 0.0
    if solve_inflow:  # momentum_inflow_residual's C_T = T / (rho A (Omega R)^2)
        radius = model.radius
        area = np.pi * radius * radius
        momentum_factor = 1.0 / (model.air_density * area * (model.rotor_speed * radius) ** 2)
    return _Equations(
        rotor=rotor,
        target=target,
        solve_inflow=solve_inflow,
        inflow_ratio=lam_fixed,
        scale=np.array(scale[:n]),
        tol_flexbeam=tol_flexbeam,
        momentum_factor=momentum_factor,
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
        x = guess.state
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
    equations: _Equations,
    x: Array,
    flexbeam_start: FlexbeamSolution | None,
    it: _Iterate,
) -> tuple[int, float, FlexbeamSolution]:
    """Return the iterations, scaled residual and flexbeam solution of Newton's method.

    Newton's method on the residual of :func:`_residual`, each step limited by
    :func:`_limit_rotation`, until the largest scaled residual is below
    ``solver.tolerance``; each flexbeam solve starts from the previous one. ``x`` is
    updated in place to the converged state; ``it`` holds the last iterate's residual,
    Jacobian and solves.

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
        fb = _residual(equations, x, flexbeam, it)
        flexbeam, res_norm = fb, it.scaled_residual
        if debug:
            logger.debug(
                "equilibrium iteration %d: scaled residual %.3e (row %d)",
                iteration,
                res_norm,
                int(np.argmax(np.abs(it.R / equations.scale))),
            )
        if res_norm < tol:
            return iteration, res_norm, fb
        if it.singular:
            raise ConvergenceError(
                f"blade equilibrium: singular Jacobian at iteration {iteration} "
                f"({_operating_point(rotor, target)})"
            )
        dx = it.solutions[:, 0]
        x[:n] += _limit_rotation(dx) * dx
    raise ConvergenceError(
        f"blade equilibrium did not converge in {max_iter} iterations at "
        f"{_operating_point(rotor, target)} (residual {res_norm:.2e} > {tol:.0e})"
    )


def _residual(
    equations: _Equations, x: Array, flexbeam_start: FlexbeamSolution | None, it: _Iterate
) -> FlexbeamSolution:
    r"""Write into ``it`` the residual at ``x``, its Jacobian and solves; return the flexbeam.

    One batched evaluation of the blade loads (:class:`~bearingless.rotor.StepBatch`),
    row ``k`` perturbing unknown ``k`` by a complex step (row ``INFLOW`` the inflow,
    also when it is set); the flexbeam solved for the tip pose from ``flexbeam_start``;
    then the rows, compiled (:func:`bearingless.hub_fixed.kernel.equilibrium_rows`):
    the generalized forces :math:`T^T (L_b - L_{fb})` with :math:`T = \mathrm{diag}(I, H)`
    and their Jacobian :math:`T^T (\partial L_b/\partial x - K_{tip} T)` plus the change
    of :math:`H^T` itself acting on the moment unbalance (zero at the solution, but it
    keeps Newton quadratic on the way there); the target and the momentum balance; the
    Newton step and the tangents of :func:`_tangents` from one LU factorization.
    """
    rotor, target = equations.rotor, equations.target
    batch = it.batch
    batch.evaluate(x)
    fb = solve_tip_pose(
        rotor.flexbeam,
        x[TRANSLATION].copy(),
        np.ascontiguousarray(batch.matrices[0, 0].real),  # C_el at x
        guess=flexbeam_start,
        steps=rotor.cfg.solver.flexbeam_steps,
        tol=equations.tol_flexbeam,
        max_iter=rotor.cfg.solver.max_iterations,
    )
    K_tip = np.ascontiguousarray(tip_stiffness(fb), dtype=float)
    it.scaled_residual, it.singular = equilibrium_rows(
        batch.vectors,
        batch.matrices,
        float(x[INFLOW]),
        np.ascontiguousarray(fb.tip_force, dtype=float),
        np.ascontiguousarray(fb.tip_moment, dtype=float),
        K_tip,
        target.kind == "pitch",
        float(target.value),
        float(rotor.blade.blades),
        equations.momentum_factor,
        equations.scale,
        _COMPLEX_STEP,
        it.R,
        it.J,
        it.dL,
        it.solutions,
        it.values,
    )
    it.tip_stiffness = K_tip
    return fb


def _tangents(equations: _Equations, it: _Iterate) -> tuple[Array, Array]:
    """Return the tangents ``dx/dv`` and ``dx/d lambda`` of the branch at the solution.

    From the converged Jacobian, ``J dx = e_target dv - J_lambda d lambda`` (solved with
    the last iterate, :func:`_residual`); the inflow tangent is zero when lambda is
    solved for. Both are zero (no predictor) when the Jacobian is singular.
    """
    n = equations.n
    tangent, inflow_tangent = np.zeros(_N_UNKNOWNS), np.zeros(_N_UNKNOWNS)
    if it.singular:
        return tangent, inflow_tangent  # no predictor from a singular point
    sens = it.solutions[:, 1:]
    # the entries that are not zero by construction: those solved for
    if not np.isfinite(sens if not equations.solve_inflow else sens[:, 0]).all():
        return tangent, inflow_tangent
    tangent[:n] = sens[:, 0]
    if not equations.solve_inflow:
        inflow_tangent[:n] = sens[:, 1]
        inflow_tangent[INFLOW] = 1.0
    return tangent, inflow_tangent


def _curvature(tangent: Array, neighbour: Equilibrium | None, target: Target) -> Array:
    r"""Return the change of the tangent from the neighbour, :math:`(t - t_g)/(v - v_g)`.

    Zero without a neighbour on the branch, at the neighbour's own value, or when the
    neighbour has no tangent.
    """
    if neighbour is not None:
        step = target.value - neighbour.target.value
        if step != 0.0 and neighbour.tangent.any():
            curvature: Array = (tangent - neighbour.tangent) / step
            return curvature
    return np.zeros(_N_UNKNOWNS)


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
    states = np.array([e.state for e in history])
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
