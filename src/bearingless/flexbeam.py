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
Shooting from the clamped root: given ``p = (F, M_R)`` the state ``(r, C)`` is an
initial-value problem, integrated by a fixed-step explicit Runge-Kutta scheme
(:data:`bearingless._flexbeam_kernel.RK8` by default) that carries the exact
sensitivities of the discrete map. Dead loads: Newton on ``M_R`` (3 unknowns). Given a
pose: Newton on ``p`` (6 unknowns). The tangent follows from the shooting Jacobian by
the implicit function theorem, exact for the discrete equations.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _flexbeam_kernel as _k
from .errors import ConfigError, ConvergenceError
from .frames import rotation_from_angles, rotation_from_vector, skew, vector_from_rotation

__all__ = [
    "FlexbeamProperties",
    "FlexbeamSection",
    "FlexbeamSolution",
    "PoseLoads",
    "solve_pose_dependent",
    "solve_tip_loads",
    "solve_tip_pose",
    "tip_stiffness",
    "tip_stiffness_perturbation",
]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: Runge-Kutta tableau used along the flexbeam (chosen by measurement, docs/performance.md).
TABLEAU = _k.RK8


def _require_positive(key: str, value: float, unit: str) -> float:
    """Return ``value`` as a float, or raise :class:`ConfigError` naming ``key``."""
    v = float(value)
    if not (np.isfinite(v) and v > 0.0):
        raise ConfigError(f"{key} = {value!r} {unit}: must be a finite number > 0")
    return v


@dataclass(frozen=True, slots=True, kw_only=True)
class FlexbeamSection:
    """Stiffnesses at one spanwise station of a tapered flexbeam."""

    station: float  #: s, distance from the root [m]
    axial_stiffness: float  #: EA [N]
    flap_stiffness: float  #: EI flapwise, bending about e2 [N m^2]
    lag_stiffness: float  #: EI chordwise, bending about e3 [N m^2]
    torsion_stiffness: float  #: GJ [N m^2]


@dataclass(frozen=True, slots=True, kw_only=True)
class FlexbeamProperties:
    """Flexbeam geometry and stiffness, [H79] Figs. 2-3.

    With ``sections`` empty the scalar stiffnesses hold along the span; otherwise the
    table replaces them: linear interpolation between stations, held constant before
    the first and after the last station.
    """

    length: float  #: l [m]
    axial_stiffness: float  #: EA [N]
    flap_stiffness: float  #: EI flapwise, bending about the chordwise axis e2 [N m^2]
    lag_stiffness: float  #: EI chordwise, bending about the flapwise axis e3 [N m^2]
    torsion_stiffness: float  #: GJ [N m^2]
    precone: float = 0.0  #: beta_f [rad]
    prelag: float = 0.0  #: zeta_f, positive lead [rad]
    pitch: float = 0.0  #: theta_f [rad]
    sections: tuple[FlexbeamSection, ...] = ()

    def __post_init__(self) -> None:
        length = _require_positive("flexbeam.length", self.length, "m")
        for name, unit in (
            ("axial_stiffness", "N"),
            ("flap_stiffness", "N m^2"),
            ("lag_stiffness", "N m^2"),
            ("torsion_stiffness", "N m^2"),
        ):
            _require_positive(f"flexbeam.{name}", getattr(self, name), unit)
            for i, sec in enumerate(self.sections):
                _require_positive(f"flexbeam.sections[{i}].{name}", getattr(sec, name), unit)
        for name in ("precone", "prelag", "pitch"):
            if not np.isfinite(float(getattr(self, name))):
                raise ConfigError(f"flexbeam.{name} = {getattr(self, name)!r} rad: must be finite")
        stations = [float(sec.station) for sec in self.sections]
        for i, s in enumerate(stations):
            if not (0.0 <= s <= length) or (i > 0 and s <= stations[i - 1]):
                raise ConfigError(
                    f"flexbeam.sections[{i}].station = {s!r} m: stations must increase "
                    f"strictly within [0, flexbeam.length = {length!r} m]"
                )

    @classmethod
    def uniform(
        cls,
        length: float,
        EA: float,
        EI_flap: float,
        EI_lag: float,
        GJ: float,
        precone: float = 0.0,
        prelag: float = 0.0,
        pitch: float = 0.0,
    ) -> FlexbeamProperties:
        """Return a uniform flexbeam: ``l`` [m], ``EA`` [N], ``EI, GJ`` [N m^2], angles [rad]."""
        return cls(
            length=length,
            axial_stiffness=EA,
            flap_stiffness=EI_flap,
            lag_stiffness=EI_lag,
            torsion_stiffness=GJ,
            precone=precone,
            prelag=prelag,
            pitch=pitch,
        )

    @classmethod
    def from_config(cls, cfg: Any) -> FlexbeamProperties:
        """Return the properties of ``cfg.flexbeam`` (any object with those attributes)."""
        fb = cfg.flexbeam
        sections = tuple(
            FlexbeamSection(
                station=float(s.station),
                axial_stiffness=float(s.axial_stiffness),
                flap_stiffness=float(s.flap_stiffness),
                lag_stiffness=float(s.lag_stiffness),
                torsion_stiffness=float(s.torsion_stiffness),
            )
            for s in getattr(fb, "sections", ())
        )
        return cls(
            length=float(fb.length),
            axial_stiffness=float(fb.axial_stiffness),
            flap_stiffness=float(fb.flap_stiffness),
            lag_stiffness=float(fb.lag_stiffness),
            torsion_stiffness=float(fb.torsion_stiffness),
            precone=float(fb.precone),
            prelag=float(fb.prelag),
            pitch=float(fb.pitch),
            sections=sections,
        )

    @property
    def C_hub_root(self) -> Array:
        """Root frame in hub components, ``R3(zeta_f) R2(-beta_f) R1(theta_f)`` [-]."""
        return np.asarray(rotation_from_angles(self.prelag, self.precone, self.pitch), float)

    @property
    def undeformed_tip(self) -> Array:
        """Undeformed tip position ``l C_hub_root e1`` relative to the root [m]."""
        return self.length * self.C_hub_root[:, 0]


@dataclass(frozen=True, slots=True)
class _Grid:
    """Integration grid and interpolation table of one (properties, steps) pair."""

    nodes: Array
    seg: NDArray[np.int64]
    st: Array
    tab: Array
    C0: Array
    length: float
    compliance: float  #: l / min(EA l^2, EI, GJ) [1/(N m)], scales the moment residual


@functools.lru_cache(maxsize=64)
def _grid(props: FlexbeamProperties, steps: int) -> _Grid:
    """Return the grid: ``steps`` uniform steps with every table station as a node."""
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise ValueError(f"steps = {steps!r}: must be an integer >= 1")
    length = float(props.length)
    keys = ("axial_stiffness", "torsion_stiffness", "flap_stiffness", "lag_stiffness")
    rows = props.sections or (props,)
    st = [float(getattr(r, "station", 0.0)) for r in rows]
    tab = [[float(getattr(r, k)) for k in keys] for r in rows]
    if st[0] > 0.0:
        st.insert(0, 0.0)
        tab.insert(0, tab[0])
    if st[-1] < length:
        st.append(length)
        tab.append(tab[-1])
    st_a = np.array(st)
    nodes = np.union1d(np.linspace(0.0, length, steps + 1), st_a)
    nodes = nodes[np.concatenate(([True], np.diff(nodes) > 1e-12 * length))]
    nodes[-1] = length
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    seg = np.clip(np.searchsorted(st_a, mid) - 1, 0, len(st_a) - 2).astype(np.int64)
    tab_a = np.array(tab)
    stiff_min = min(float(tab_a[:, 1:].min()), float(tab_a[:, 0].min()) * length**2)
    for a in (nodes, seg, st_a, tab_a):
        a.setflags(write=False)
    return _Grid(nodes, seg, st_a, tab_a, props.C_hub_root, length, length / stiff_min)


def _readonly(a: ArrayLike) -> Array:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, slots=True)
class FlexbeamSolution:
    """Flexbeam equilibrium: tip loads, tip pose, root loads and the deformed shape.

    All vectors in hub components; arrays are read-only copies.
    """

    tip_force: Array  #: F, force of the blade on the flexbeam tip (3,) [N]
    tip_moment: Array  #: M, moment of the blade on the tip, about the tip (3,) [N m]
    tip_displacement: Array  #: u = r_tip - l C_hub_root e1 (3,) [m]
    tip_rotation: Array  #: C = C_hub_tip C_hub_root^T, elastic rotation (3, 3) [-]
    root_force: Array  #: force of the hub on the flexbeam root, -F (3,) [N]
    root_moment: Array  #: moment of the hub on the root, about the root, -M_R (3,) [N m]
    stations: Array  #: s at the integration nodes (n,) [m]
    positions: Array  #: r(s) relative to the root point (n, 3) [m]
    rotations: Array  #: C_hub_section(s) (n, 3, 3) [-]
    iterations: int  #: Newton (or Levenberg-Marquardt) iterations [-]
    residual: float  #: final nondimensional residual [-]
    steps: int  #: uniform integration steps (0: adaptive integration) [-]
    #: d(u, phi)/d(F, M_R) (6, 6) of the discrete equations, None if not computed
    sensitivity: Array | None = field(default=None)

    def __post_init__(self) -> None:
        for name in (
            "tip_force",
            "tip_moment",
            "tip_displacement",
            "tip_rotation",
            "root_force",
            "root_moment",
            "stations",
            "positions",
            "rotations",
        ):
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        if self.sensitivity is not None:
            object.__setattr__(self, "sensitivity", _readonly(self.sensitivity))
        object.__setattr__(self, "iterations", int(self.iterations))
        object.__setattr__(self, "residual", float(self.residual))
        object.__setattr__(self, "steps", int(self.steps))

    @property
    def root_internal_moment(self) -> Array:
        """``M_R = M + r_tip x F``, internal moment at the root about the root (3,) [N m]."""
        return -self.root_moment

    def to_dict(self) -> dict[str, Any]:
        """Return the fields as JSON-ready Python lists and numbers."""
        out: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            v = getattr(self, name)
            out[name] = v.tolist() if isinstance(v, np.ndarray) else v
        return out


def _vec3(name: str, value: ArrayLike, unit: str) -> Array:
    """Return ``value`` as a finite float (3,) array or raise ``ValueError`` naming it."""
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} = {value!r} {unit}: expected 3 finite hub components")
    return v


def _fmt(v: ArrayLike) -> str:
    return "(" + ", ".join(f"{x:.6g}" for x in np.asarray(v, dtype=float)) + ")"


def _make_solution(
    g: _Grid, F: Array, MR: Array, ys: Array, Y: Array, iters: int, res: float, steps: int
) -> FlexbeamSolution:
    """Assemble the solution from the converged shooting state and sensitivities."""
    n = ys.shape[0] - 1
    r_tip = ys[n, 0:3]
    C_tip = ys[n, 3:12].reshape(3, 3)
    G = np.empty((6, 6))
    _k.pose_jacobian(ys[n], Y, G)
    return FlexbeamSolution(
        tip_force=F,
        tip_moment=MR - np.cross(r_tip, F),
        tip_displacement=r_tip - g.length * g.C0[:, 0],
        tip_rotation=C_tip @ g.C0.T,
        root_force=-F,
        root_moment=-MR,
        stations=g.nodes,
        positions=ys[:, 0:3],
        rotations=ys[:, 3:12].reshape(-1, 3, 3),
        iterations=iters,
        residual=res,
        steps=steps,
        sensitivity=G,
    )


def _check_guess(guess: FlexbeamSolution | None) -> None:
    if guess is not None and not isinstance(guess, FlexbeamSolution):
        raise TypeError(f"guess = {guess!r}: expected a FlexbeamSolution or None")


#: Load-continuation increments: first fraction, smallest fraction before giving up.
_FIRST_INCREMENT, _MIN_INCREMENT = 0.25, 1.0 / 4096.0


def _continuation(
    attempt: Callable[[float, Any], tuple[int, float, int, Any]], state0: Any, budget: int
) -> tuple[bool, int, float, float, Any]:
    """Follow ``attempt(fraction, state)`` from 0 to 1 with adaptive increments.

    ``attempt`` runs one Newton solve at a load (or pose) fraction from a converged
    state and returns ``(iterations, residual, status, state)``. Returns ``(ok,
    iterations, residual, fraction reached, state)``.
    """
    lam, dlam, state, total, res = 0.0, _FIRST_INCREMENT, state0, 0, np.inf
    while lam < 1.0:
        target = min(1.0, lam + dlam)
        iters, res, status, new = attempt(target, state)
        total += iters
        if status == _k.CONVERGED:
            lam, state = target, new
            if iters <= 4:
                dlam *= 2.0
        else:
            dlam *= 0.5
            if dlam < _MIN_INCREMENT or total > budget:
                return False, total, res, lam, state
    return True, total, res, lam, state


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
    r"""Return the flexbeam equilibrium under dead tip loads.

    Parameters
    ----------
    props
        Flexbeam geometry and stiffnesses.
    force
        ``F``, force of the blade on the flexbeam tip, hub components [N].
    moment
        ``M``, moment of the blade on the tip about the tip, hub components [N m].
    guess
        A previous solution to start from (warm start); its tip position transfers the
        new loads to the root, [H79] step 3.
    steps
        Uniform integration steps along the flexbeam (table stations add nodes) [-].
    tol
        Tolerance on the nondimensional residual ``|R|_inf l / min(EI, GJ)`` [-].
    max_iter
        Newton iterations per solve [-]; if the direct solve fails, a load
        continuation from ``guess`` (or from zero) is tried with the same limit per
        increment.

    Returns
    -------
    FlexbeamSolution
        The equilibrium, with the exact shooting sensitivity for :func:`tip_stiffness`.

    Raises
    ------
    ConvergenceError
        Naming the loads, the iteration count and the residual.

    Notes
    -----
    Shooting with the root moment as unknown ([H79] "Flexbeam Equilibrium Deflections";
    the paper shoots on the tip deflections instead, :mod:`bearingless.flexbeam_paper`):

    .. math:: R(M_R) = M_R - r_{tip}(F, M_R) \times F - M = 0,

    solved by Newton with the exact Jacobian :math:`I + [F]_\times \partial r_{tip} /
    \partial M_R` of the discrete integration.

    Examples
    --------
    >>> fb = FlexbeamProperties.uniform(1.0, 1e12, 1.0, 1.0, 1.0)
    >>> sol = solve_tip_loads(fb, [0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    >>> round(float(sol.tip_displacement[2]), 5)  # Bisshopp & Drucker (1945), PL^2/EI = 1
    0.30172
    """
    _check_guess(guess)
    g = _grid(props, steps)
    F = _vec3("force", force, "N")
    M = _vec3("moment", moment, "N m")
    r_guess = guess.positions[-1] if guess is not None else g.length * g.C0[:, 0]
    n = g.nodes.size
    ys = np.empty((n, _k.N_STATE))
    Y = np.empty((6, _k.N_STATE))
    A, b, c = TABLEAU

    def newton(F_: Array, M_: Array, MR_: Array) -> tuple[int, float, int]:
        return _k.newton_loads(
            g.nodes,
            g.seg,
            g.st,
            g.tab,
            A,
            b,
            c,
            g.C0,
            F_,
            M_,
            MR_,
            g.compliance,
            tol,
            max_iter,
            ys,
            Y,
        )

    MR = M + np.cross(r_guess, F)  # [H79] step 3 with the guessed tip position
    iters, res, status = newton(F, M, MR)
    if status != _k.CONVERGED:
        logger.info(
            "flexbeam: direct Newton failed at F = %s N, M = %s N m (residual %.1e); "
            "trying load continuation",
            _fmt(F),
            _fmt(M),
            res,
        )
        F0 = guess.tip_force if guess is not None else np.zeros(3)
        M0 = guess.tip_moment if guess is not None else np.zeros(3)
        r0 = r_guess

        def attempt(lam: float, r_prev: Array) -> tuple[int, float, int, Array]:
            F_ = F0 + lam * (F - F0)
            M_ = M0 + lam * (M - M0)
            MR_ = M_ + np.cross(r_prev, F_)
            it, rs, stt = newton(F_, M_, MR_)
            return it, rs, stt, ys[-1, 0:3].copy()

        ok, more, res, lam, _ = _continuation(attempt, r0, 20 * max_iter)
        iters += more
        if not ok:
            raise ConvergenceError(
                f"flexbeam equilibrium did not converge in {iters} iterations at "
                f"F = {_fmt(F)} N, M = {_fmt(M)} N m (residual {res:.1e} > {tol:.1e}; "
                f"max_iter = {max_iter} per Newton solve, load continuation reached "
                f"{lam:.3g} of the load)"
            )
        MR = M + np.cross(ys[-1, 0:3], F)
        _, res, status = newton(F, M, MR)
    logger.debug("flexbeam: converged in %d iterations, residual %.1e", iters, res)
    return _make_solution(g, F, MR, ys, Y, iters, res, steps)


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
    r"""Return the tip loads that hold the flexbeam tip at a given pose (displacement control).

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
    steps, max_iter
        As :func:`solve_tip_loads`.
    tol
        Tolerance on ``max(|r_tip - r_target| / l, |phi_error|)`` [-].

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
    Newton on :math:`p = (F, M_R)` for the six residuals
    :math:`((r_{tip} - r^*)/l,\ \log(C_{hub,tip} C^{*T}))`, whose Jacobian is the
    exact shooting sensitivity (the paper's six tip deflections of [H79] Eq. (3), in
    rotation-vector form).
    """
    _check_guess(guess)
    g = _grid(props, steps)
    u = _vec3("displacement", displacement, "m")
    C = np.asarray(rotation, dtype=float)
    if C.shape != (3, 3) or not np.allclose(C.T @ C, np.eye(3), atol=1e-9):
        raise ValueError(f"rotation = {rotation!r}: expected a (3, 3) rotation matrix")
    r_target = g.length * g.C0[:, 0] + u
    C_target = C @ g.C0
    n = g.nodes.size
    ys = np.empty((n, _k.N_STATE))
    Y = np.empty((6, _k.N_STATE))
    A, b, c = TABLEAU

    def newton(r_t: Array, C_t: Array, p_: Array) -> tuple[int, float, int]:
        return _k.newton_pose(
            g.nodes, g.seg, g.st, g.tab, A, b, c, g.C0, r_t, C_t, p_, tol, max_iter, ys, Y
        )

    p: Array
    if guess is not None:
        p = np.concatenate((guess.tip_force, guess.root_internal_moment))
    else:
        p = np.asarray(
            np.linalg.solve(_zero_load_sensitivity(props, steps), np.r_[u, _log(C)]), float
        )
    p_start = p.copy()
    iters, res, status = newton(r_target, C_target, p)
    if status != _k.CONVERGED:
        logger.info(
            "flexbeam: direct Newton failed at u = %s m (residual %.1e); trying pose continuation",
            _fmt(u),
            res,
        )
        u0 = guess.tip_displacement if guess is not None else np.zeros(3)
        C_el0 = guess.tip_rotation if guess is not None else np.eye(3)
        dphi = _log(C @ C_el0.T)

        def attempt(lam: float, p_prev: Array) -> tuple[int, float, int, Array]:
            r_t = g.length * g.C0[:, 0] + u0 + lam * (u - u0)
            C_t = rotation_from_vector(lam * dphi) @ C_el0 @ g.C0
            p_ = p_prev.copy()
            it, rs, stt = newton(r_t, C_t, p_)
            return it, rs, stt, p_

        ok, more, res, lam, p = _continuation(attempt, p_start, 20 * max_iter)
        iters += more
        if not ok:
            raise ConvergenceError(
                f"flexbeam equilibrium did not converge in {iters} iterations at tip pose "
                f"u = {_fmt(u)} m, phi = {_fmt(_log(C))} rad (residual {res:.1e} > "
                f"{tol:.1e}; max_iter = {max_iter} per Newton solve, pose continuation "
                f"reached {lam:.3g} of the pose)"
            )
        _, res, status = newton(r_target, C_target, p)
    return _make_solution(g, p[0:3].copy(), p[3:6].copy(), ys, Y, iters, res, steps)


def _log(C: Array) -> Array:
    return np.asarray(vector_from_rotation(C), dtype=float)


@functools.lru_cache(maxsize=64)
def _zero_load_sensitivity(props: FlexbeamProperties, steps: int) -> Array:
    """Return ``d(u, phi)/d(F, M_R)`` of the unloaded flexbeam (the linear predictor)."""
    sens = _shoot(_grid(props, steps), np.zeros(3), np.zeros(3))[2]
    sens.setflags(write=False)
    return sens


def _shoot(g: _Grid, F: Array, MR: Array) -> tuple[Array, Array, Array]:
    """Integrate once at ``(F, M_R)``; return the node states, ``Y`` and ``G`` (6, 6)."""
    ys = np.empty((g.nodes.size, _k.N_STATE))
    Y = np.empty((6, _k.N_STATE))
    A, b, c = TABLEAU
    _k.integrate(g.nodes, g.seg, g.st, g.tab, A, b, c, g.C0, F, MR, np.eye(6), ys, Y)
    G = np.empty((6, 6))
    _k.pose_jacobian(ys[-1], Y, G)
    return ys, Y, G


def _load_jacobian(r_tip: Array, F: Array, G: Array) -> Array:
    r"""Return ``d(F, M)/d(F, M_R)`` (6, 6) with ``M = M_R - r_tip x F``.

    :math:`dM = dM_R + [F]_\times dr_{tip} - [r_{tip}]_\times dF`, ``dr_tip = G[:3] dp``.
    """
    D = np.eye(6)
    D[3:, 0:3] = -skew(r_tip)
    D[3:, :] += skew(F) @ G[0:3, :]
    return D


def tip_stiffness(solution: FlexbeamSolution) -> Array:
    r"""Return the exact tip stiffness ``K = d(F, M)/d(u, phi)`` (6, 6) at an equilibrium.

    Parameters
    ----------
    solution
        An equilibrium from :func:`solve_tip_loads`, :func:`solve_tip_pose` or
        :func:`solve_pose_dependent` (it carries the shooting sensitivity).

    Returns
    -------
    ndarray, shape (6, 6)
        Blocks ``[[dF/du, dF/dphi], [dM/du, dM/dphi]]`` [N/m, N, N, N m]; ``phi`` is the
        hub-frame rotation increment of the tip, ``M`` is about the moving tip point.

    Notes
    -----
    Implicit function theorem on the shooting map ``G = d(u, phi)/d(F, M_R)``:

    .. math:: K = \begin{bmatrix} I & 0 \\ -[r_{tip}]_\times & I \end{bmatrix} G^{-1}
              + \begin{bmatrix} 0 & 0 \\ [F]_\times & 0 \end{bmatrix}.

    It replaces [H79] Eq. (5) (see :func:`tip_stiffness_perturbation`). ``K`` is
    symmetric at zero load and whenever the tip moment vanishes; with a dead moment
    ``M`` its antisymmetric part is fixed by the load,
    :math:`K_{\phi\phi} - K_{\phi\phi}^T = [M]_\times` (docs/theory.md).
    """
    if solution.sensitivity is None:
        raise ValueError(
            "solution.sensitivity is None (a solution of the paper's scheme): use "
            "tip_stiffness_perturbation for it"
        )
    r_tip = solution.positions[-1]
    B = np.eye(6)
    B[3:, 0:3] = -skew(r_tip)
    K = B @ np.linalg.inv(solution.sensitivity)
    K[3:, 0:3] += skew(solution.tip_force)
    return np.asarray(K, dtype=float)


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
    """Return the load units ``(min(EI, GJ) / l^2 [N], min(EI, GJ) / l [N m])`` of ``epsilon``."""
    g = _grid(props, 1)
    return 1.0 / (g.compliance * g.length), 1.0 / g.compliance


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
        :func:`bearingless.flexbeam_paper.solve_tip_loads_paper`).

    Returns
    -------
    ndarray, shape (6, 6)
        ``[F]^-1``, a one-sided difference estimate of :func:`tip_stiffness`.

    Notes
    -----
    [H79] Eqs. (4)-(5): column ``j`` of the flexibility is the change of the six tip
    deflections ``(u, phi)`` (``phi = log(C_j C^T)``) under the ``j``-th perturbed load,
    divided by the perturbation. Its error is ``O(epsilon)`` (truncation, geometric
    nonlinearity) plus ``O(delta / epsilon)`` with ``delta`` the relative error of the
    re-solved deflections, so the best ``epsilon`` is near ``sqrt(delta)``, as the paper
    says.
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
        flex[3:6, j] = _log(pert.tip_rotation @ solution.tip_rotation.T) / delta
    return np.asarray(np.linalg.inv(flex), dtype=float)


#: Signature of pose-dependent loads: ``(u [m], C [-]) -> (F [N], M [N m], J (6, 6))``.
PoseLoads = Callable[[Array, Array], tuple[ArrayLike, ArrayLike, ArrayLike]]


def solve_pose_dependent(
    props: FlexbeamProperties,
    loads: PoseLoads,
    *,
    guess: FlexbeamSolution | None = None,
    steps: int = 32,
    tol: float = 1e-10,
    max_iter: int = 50,
) -> FlexbeamSolution:
    r"""Return the equilibrium under tip loads that depend on the tip pose.

    Parameters
    ----------
    props
        Flexbeam geometry and stiffnesses.
    loads
        ``loads(u, C) -> (F, M, J)``: tip force [N] and moment about the tip [N m] for
        the tip displacement ``u`` [m] and elastic rotation ``C`` [-], and ``J =
        d(F, M)/d(u, phi)`` (6, 6) [N/m, N, N, N m] with ``dC = [dphi]x C``. An
        inexact ``J`` only slows the iteration.
    guess
        A previous solution (warm start).
    steps, max_iter
        As :func:`solve_tip_loads`.
    tol
        Tolerance on ``max(|F - F(u, C)| l^2, |M - M(u, C)| l) / min(EI, GJ)`` [-].

    Returns
    -------
    FlexbeamSolution
        The equilibrium; :func:`tip_stiffness` gives the flexbeam's own stiffness (the
        stiffness of the loaded system is ``K - J``).

    Raises
    ------
    ConvergenceError
        Naming the last iterate's loads, the iteration count and the residual.

    Notes
    -----
    [H79] steps 1-7 with the loads evaluated at the deflected pose (step 2), solved by
    Newton on ``p = (F, M_R)`` with the Jacobian ``d(F, M)/dp - J G``.
    """
    _check_guess(guess)
    g = _grid(props, steps)
    r0 = g.length * g.C0[:, 0]
    load_unit = np.r_[np.full(3, g.compliance * g.length), np.full(3, g.compliance)]

    def evaluate(p: Array, lam: float) -> tuple[Array, Array, Array, Array, Array]:
        ys, Y, G = _shoot(g, p[0:3], p[3:6])
        r_tip = ys[-1, 0:3]
        Fe, Me, Je = loads(r_tip - r0, ys[-1, 3:12].reshape(3, 3) @ g.C0.T)
        ext = lam * np.r_[_vec3("loads F", Fe, "N"), _vec3("loads M", Me, "N m")]
        own = np.r_[p[0:3], p[3:6] - np.cross(r_tip, p[0:3])]
        jac = _load_jacobian(r_tip, p[0:3], G) - lam * np.asarray(Je, float) @ G
        return (own - ext) * load_unit, jac * load_unit[:, None], ys, Y, G

    def newton(p: Array, lam: float) -> tuple[int, float, int, Array]:
        p = p.copy()
        R, jac, *_ = evaluate(p, lam)
        res = float(np.max(np.abs(R)))
        for it in range(max_iter + 1):
            if res <= tol:
                return it, res, _k.CONVERGED, p
            if it == max_iter or not np.isfinite(res):
                break
            step = np.linalg.solve(jac, -R)
            for _ in range(11):  # backtrack a step that increases the residual
                R_new, jac_new, *_ = evaluate(p + step, lam)
                res_new = float(np.max(np.abs(R_new)))
                if res_new < res:
                    break
                step *= 0.5
            else:
                return it + 1, res, _k.DIVERGED, p
            p, R, jac, res = p + step, R_new, jac_new, res_new
        return max_iter, res, _k.MAX_ITER, p

    if guess is not None:
        p0 = np.concatenate((guess.tip_force, guess.root_internal_moment))
    else:
        Fe, Me, _ = loads(np.zeros(3), np.eye(3))
        Fe = _vec3("loads F", Fe, "N")
        p0 = np.r_[Fe, _vec3("loads M", Me, "N m") + np.cross(r0, Fe)]

    def newton_scaled(lam: float, q: Array) -> tuple[int, float, int, Array]:
        return newton(q, lam)

    iters, res, status, p = newton(p0, 1.0)
    if status != _k.CONVERGED:
        # homotopy: scale the pose-dependent loads up from zero (the undeformed beam)
        ok, more, res, lam, p = _continuation(newton_scaled, np.zeros(6), 20 * max_iter)
        iters += more
        if not ok:
            raise ConvergenceError(
                f"flexbeam equilibrium under pose-dependent loads did not converge in "
                f"{iters} iterations at F = {_fmt(p[0:3])} N, M_R = {_fmt(p[3:6])} N m "
                f"(residual {res:.1e} > {tol:.1e}; load continuation reached {lam:.3g})"
            )
    ys, Y, _ = _shoot(g, p[0:3], p[3:6])
    return _make_solution(g, p[0:3].copy(), p[3:6].copy(), ys, Y, iters, res, steps)
