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
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _flexbeam_kernel as _k
from .errors import ConfigError, ConvergenceError
from .frames import rotation_from_angles, vector_from_rotation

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
    cm: float  #: l / min(EA l^2, EI, GJ) [1/(N m)], turns moments into rotations
    ei_bending: float  #: min(EI_flap, EI_lag) along the span [N m^2]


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
    C0 = props.C_hub_root
    C0.setflags(write=False)
    return _Grid(nodes, seg, st_a, tab_a, C0, length, length / stiff_min, float(tab_a[:, 2:].min()))


#: Shooting segments per unit of ``k l = l sqrt(|F| / EI_min)``: Newton's basin for one
#: segment shrinks like ``exp(-k l_segment)`` (the tensioned beam's growing modes).
KL_PER_SEGMENT = 2.5


def _segment_nodes(g: _Grid, force: float) -> NDArray[np.int64]:
    """Return the node index of each segment boundary for a tip force magnitude [N]."""
    n = g.nodes.size - 1
    kl = g.length * np.sqrt(abs(force) / g.ei_bending)
    return _split(n, int(min(n, max(1, np.ceil(kl / KL_PER_SEGMENT)))))


@functools.lru_cache(maxsize=256)
def _split(n: int, count: int) -> NDArray[np.int64]:
    """Return ``count + 1`` node indices splitting ``n`` steps into near-equal segments."""
    sn = np.unique(np.round(np.linspace(0, n, count + 1)).astype(np.int64))
    sn.setflags(write=False)
    return sn


def _cross(a: Array, b: Array) -> Array:
    """Return ``a x b`` along the last axis (``np.cross`` costs ~20 us a call)."""
    return np.stack(
        (
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ),
        axis=-1,
    )


def _readonly(a: ArrayLike) -> Array:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, slots=True)
class FlexbeamSolution:
    """Flexbeam equilibrium: tip loads, tip pose, root loads, deformed shape, tangent.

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
    internal_moments: Array  #: m(s), moment of the outboard part about r(s) (n, 3) [N m]
    iterations: int  #: Newton (or Levenberg-Marquardt: integrations) iterations [-]
    residual: float  #: final nondimensional residual [-]
    steps: int  #: uniform integration steps (0: adaptive integration) [-]
    #: exact K = d(F, M)/d(u, phi) (6, 6) [N/m, N, N, N m]; None if not computed
    stiffness: Array | None = field(default=None)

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
            "internal_moments",
        ):
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        if self.stiffness is not None:
            object.__setattr__(self, "stiffness", _readonly(self.stiffness))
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


def _log(C: ArrayLike) -> Array:
    return np.asarray(vector_from_rotation(C), dtype=float)


def _check_guess(guess: FlexbeamSolution | None) -> None:
    if guess is not None and not isinstance(guess, FlexbeamSolution):
        raise TypeError(f"guess = {guess!r}: expected a FlexbeamSolution or None")


class _Shooting:
    """Multiple-shooting unknowns and work arrays on one grid (mutable, internal only)."""

    def __init__(self, g: _Grid, sn: NDArray[np.int64]) -> None:
        S = sn.size - 1
        self.g, self.sn, self.S = g, sn, S
        self.Rs = np.zeros((S, 3))
        self.Cs = np.empty((S, 3, 3))
        self.Ms = np.zeros((S, 3))
        self.F = np.zeros(3)
        self.ys = np.empty((g.nodes.size, _k.N_STATE))
        self.yend = np.empty((S, _k.N_STATE))
        self.Yend = np.zeros((S, _k.N_DIR, _k.N_STATE))

    def start(self, F: Array, M: Array, guess: FlexbeamSolution | None) -> None:
        """Set the unknowns from a guessed shape, moments by transferring ``(F, M)``."""
        g, nodes = self.g, self.g.nodes[self.sn[:-1]]
        if guess is not None and guess.stations.size == g.nodes.size:
            r = guess.positions[self.sn[:-1]]
            C = guess.rotations[self.sn[:-1]]
            r_tip = guess.positions[-1]
        else:  # the undeformed beam
            r = nodes[:, None] * g.C0[:, 0]
            C = np.broadcast_to(g.C0, (self.S, 3, 3))
            r_tip = g.length * g.C0[:, 0]
            if guess is not None:
                r_tip = guess.positions[-1]
        self.Rs[:] = r
        self.Rs[0] = 0.0
        self.Cs[:] = C
        self.Cs[0] = g.C0
        self.F[:] = F
        # [H79] step 3 at every segment node: m_k = M + (r_tip - r_k) x F
        self.Ms[:] = M + _cross(r_tip - self.Rs, F)

    def copy_from(self, other: _Shooting) -> None:
        self.Rs[:], self.Cs[:], self.Ms[:], self.F[:] = other.Rs, other.Cs, other.Ms, other.F

    def newton(
        self, mode: int, M_tip: Array, r_t: Array, C_t: Array, tol: float, max_iter: int
    ) -> tuple[int, float, int]:
        g, (A, b, c) = self.g, TABLEAU
        return _k.newton(
            g.nodes, g.seg, g.st, g.tab, A, b, c, self.sn, mode, self.Rs, self.Cs, self.Ms,
            self.F, M_tip, r_t, C_t, g.cm, tol, max_iter, self.ys, self.yend, self.Yend,
        )  # fmt: skip

    def stiffness(self, mode: int) -> Array:
        g, (A, b, c) = self.g, TABLEAU
        K = np.empty((6, 6))
        _k.stiffness(
            g.nodes, g.seg, g.st, g.tab, A, b, c, self.sn, mode, self.Rs, self.Cs, self.Ms,
            self.F, g.cm, self.ys, self.yend, self.Yend, K,
        )  # fmt: skip
        return K

    def solution(
        self, M_tip: Array, K: Array, iters: int, res: float, steps: int, where: str
    ) -> FlexbeamSolution:
        """Return the solution; raise if the stretch ``1 + N/EA`` is not positive."""
        g, ys, F = self.g, self.ys, self.F.copy()
        EA = np.interp(g.nodes, g.st, g.tab[:, 0])
        stretch = 1.0 + (ys[:, (3, 6, 9)] @ F) / EA
        if not np.min(stretch) > 0.0:
            raise ConvergenceError(
                f"flexbeam equilibrium converged in {iters} iterations at {where} (residual "
                f"{res:.1e}) to a state with axial stretch 1 + N/EA = {np.min(stretch):.3g} "
                "<= 0: compression beyond EA, no physical equilibrium"
            )
        tip = self.yend[-1]
        return FlexbeamSolution(
            tip_force=F,
            tip_moment=M_tip,
            tip_displacement=tip[0:3] - g.length * g.C0[:, 0],
            tip_rotation=tip[3:12].reshape(3, 3) @ g.C0.T,
            root_force=-F,
            root_moment=-self.Ms[0],
            stations=g.nodes,
            positions=ys[:, 0:3],
            rotations=ys[:, 3:12].reshape(-1, 3, 3),
            internal_moments=ys[:, 12:15],
            iterations=iters,
            residual=res,
            steps=steps,
            stiffness=K,
        )


#: Continuation increments: first fraction, smallest fraction before giving up.
_FIRST_INCREMENT, _MIN_INCREMENT = 0.25, 1.0 / 1024.0


def _continuation(
    attempt: Callable[[float, float], tuple[int, float, int]],
    accept: Callable[[float], None],
    budget: int,
) -> tuple[bool, int, float, float]:
    """Follow a path from fraction 0 to 1 with adaptive increments.

    ``attempt(done, target)`` runs one Newton solve at the fraction ``target`` from the
    state accepted at ``done``; ``accept(target)`` keeps its result. Returns ``(ok,
    iterations, residual, fraction reached)``.
    """
    done, dlam, total, res = 0.0, _FIRST_INCREMENT, 0, np.inf
    while done < 1.0:
        target = min(1.0, done + dlam)
        iters, res, status = attempt(done, target)
        total += iters
        if status == _k.CONVERGED:
            accept(target)
            done = target
            if iters <= 4:
                dlam *= 2.0
        else:
            dlam *= 0.5
            if dlam < _MIN_INCREMENT or total > budget:
                return False, total, res, done
    return True, total, res, done


_NO_POSE = (np.zeros(3), np.eye(3))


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
    :mod:`bearingless.flexbeam_paper`),

    .. math:: R(M_R) = M_R - r_{tip}(F, M_R) \times F - M = 0,

    in multiple-shooting form when tension makes it stiff (a segment per
    :data:`KL_PER_SEGMENT` of :math:`l\sqrt{|F|/EI}`), solved by Newton with the exact
    Jacobian of the discrete integration.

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
    where = f"F = {_fmt(F)} N, M = {_fmt(M)} N m"
    sh = _Shooting(g, _segment_nodes(g, float(np.linalg.norm(F))))
    sh.start(F, M, guess)
    iters, res, status = sh.newton(_k.LOADS, M, *_NO_POSE, tol, max_iter)
    if status != _k.CONVERGED:
        logger.info("flexbeam: Newton failed at %s (residual %.1e); continuing", where, res)
        F0 = guess.tip_force if guess is not None else np.zeros(3)
        M0 = guess.tip_moment if guess is not None else np.zeros(3)
        kept = _Shooting(g, sh.sn)
        kept.start(F0, M0, guess)
        kept_tip = [guess.positions[-1] if guess is not None else g.length * g.C0[:, 0]]

        def attempt(done: float, lam: float) -> tuple[int, float, int]:
            dF, dM = (lam - done) * (F - F0), (lam - done) * (M - M0)
            sh.copy_from(kept)
            sh.F += dF  # predictor: the load increment transferred along the last shape
            sh.Ms += dM + _cross(kept_tip[0] - sh.Rs, dF)
            return sh.newton(_k.LOADS, M0 + lam * (M - M0), *_NO_POSE, tol, max_iter)

        def accept(lam: float) -> None:
            kept.copy_from(sh)
            kept_tip[0] = sh.yend[-1, 0:3].copy()

        ok, more, res, lam = _continuation(attempt, accept, 20 * max_iter)
        iters += more
        if not ok:
            raise ConvergenceError(
                f"flexbeam equilibrium did not converge in {iters} iterations at {where} "
                f"(residual {res:.1e} > {tol:.1e}; max_iter = {max_iter} per Newton solve, "
                f"load continuation reached {lam:.3g} of the load)"
            )
    K = sh.stiffness(_k.LOADS)
    logger.debug("flexbeam: %s: %d iterations, residual %.1e", where, iters, res)
    return sh.solution(M, K, iters, res, steps, where)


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
    deflections of [H79] Eq. (3), in rotation-vector form.
    """
    _check_guess(guess)
    g = _grid(props, steps)
    u = _vec3("displacement", displacement, "m")
    C = np.asarray(rotation, dtype=float)
    if C.shape != (3, 3) or not np.allclose(C.T @ C, np.eye(3), atol=1e-9):
        raise ValueError(f"rotation = {rotation!r}: expected a (3, 3) rotation matrix")
    where = f"tip pose u = {_fmt(u)} m, phi = {_fmt(_log(C))} rad"
    tip0 = g.length * g.C0[:, 0]
    if guess is not None:
        F, M = guess.tip_force, guess.tip_moment
    else:
        F, M = _pose_predictor(props, steps, u, C)
    sh = _Shooting(g, _segment_nodes(g, float(np.linalg.norm(F))))
    sh.start(F, M, guess)
    iters, res, status = sh.newton(_k.POSE, M, tip0 + u, C @ g.C0, tol, max_iter)
    if status == _k.CONVERGED:
        K = sh.stiffness(_k.POSE)
        return sh.solution(sh.yend[-1, 12:15].copy(), K, iters, res, steps, where)
    logger.info("flexbeam: Newton failed at %s (residual %.1e); restarting", where, res)
    # fallbacks start from a dead-load equilibrium near the pose, whose shape is
    # consistent: no inconsistent interior state can drive the stiff axial direction
    # astray (the predictor reads geometric shortening as axial strain). If the pose
    # Newton fails from there too: Newton on the tip loads, each iterate a dead-load
    # equilibrium, with the exact flexibility.
    if guess is None:  # start bent but unstretched: the axial force is found below
        F = F - (F @ g.C0[:, 0]) * g.C0[:, 0]
    try:
        sol = solve_tip_loads(props, F, M, guess=guess, steps=steps, tol=tol, max_iter=max_iter)
    except ConvergenceError as exc:
        raise ConvergenceError(
            f"flexbeam equilibrium did not converge in {iters} iterations at {where} "
            f"(residual {res:.1e} > {tol:.1e}; max_iter = {max_iter}); the dead-load "
            f"fallback failed too: {exc}"
        ) from exc
    total = iters + sol.iterations
    # second try: the pose Newton again, now from that equilibrium (a consistent shape)
    sh.start(sol.tip_force, sol.tip_moment, sol)
    more, res, status = sh.newton(_k.POSE, M, tip0 + u, C @ g.C0, tol, max_iter)
    total += more
    if status == _k.CONVERGED:
        K = sh.stiffness(_k.POSE)
        return sh.solution(sh.yend[-1, 12:15].copy(), K, total, res, steps, where)

    def mismatch(s: FlexbeamSolution) -> tuple[Array, float]:
        e = np.r_[u - s.tip_displacement, _log(C @ s.tip_rotation.T)]
        return e, float(max(np.max(np.abs(e[0:3])) / g.length, np.max(np.abs(e[3:6]))))

    e, res = mismatch(sol)
    for _ in range(4 * max_iter):
        if res <= tol:
            break
        d = tip_stiffness(sol) @ e  # Newton on the loads with the exact flexibility
        for _ in range(11):  # backtrack a step that does not reduce the pose error
            try:
                trial = solve_tip_loads(
                    props, sol.tip_force + d[0:3], sol.tip_moment + d[3:6], guess=sol,
                    steps=steps, tol=tol, max_iter=max_iter,
                )  # fmt: skip
            except ConvergenceError:
                d *= 0.5
                continue
            total += trial.iterations
            e_new, res_new = mismatch(trial)
            if res_new < res:
                sol, e, res = trial, e_new, res_new
                break
            d *= 0.5
        else:
            break
    if res <= tol:
        return replace(sol, iterations=total, residual=res)
    raise ConvergenceError(
        f"flexbeam equilibrium did not converge in {total} iterations at {where} "
        f"(residual {res:.1e} > {tol:.1e}; max_iter = {max_iter} per Newton solve, "
        "also iterating on the tip loads)"
    )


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
    FM = _zero_load_stiffness(props, steps) @ np.r_[u + shortening * C0[:, 0], _log(C)]
    return FM[0:3], FM[3:6]


def tip_stiffness(solution: FlexbeamSolution) -> Array:
    r"""Return the exact tip stiffness ``K = d(F, M)/d(u, phi)`` (6, 6) at an equilibrium.

    Parameters
    ----------
    solution
        An equilibrium from :func:`solve_tip_loads`, :func:`solve_tip_pose` or
        :func:`solve_pose_dependent`.

    Returns
    -------
    ndarray, shape (6, 6)
        Blocks ``[[dF/du, dF/dphi], [dM/du, dM/dphi]]`` [N/m, N, N, N m]; ``phi`` is the
        hub-frame rotation increment of the tip (``dC = [dphi]x C``), ``M`` is about the
        moving tip point.

    Notes
    -----
    Computed with the solution, by the implicit function theorem on the discrete
    shooting equations: with the tip pose prescribed, :math:`J\,dx = -\partial R /
    \partial(u, \phi)`, where ``J`` is the exact Jacobian of the residuals with respect
    to the unknowns ``x`` (``F``, ``M_R`` and the interior shooting nodes); for a single
    segment this is

    .. math:: K = \begin{bmatrix} I & 0 \\ -[r_{tip}]_\times & I \end{bmatrix}
              \left(\frac{\partial(u, \phi)}{\partial(F, M_R)}\right)^{-1}
              + \begin{bmatrix} 0 & 0 \\ [F]_\times & 0 \end{bmatrix}.

    It replaces [H79] Eq. (5) (see :func:`tip_stiffness_perturbation`). ``K`` is
    symmetric at zero load and whenever the tip moment vanishes; with a tip moment
    ``M`` its antisymmetric part is fixed by the load,
    :math:`K_{\phi\phi} - K_{\phi\phi}^T = -[M]_\times`, because the rotation increments
    ``phi`` are not differentials of coordinates (docs/theory.md).
    """
    if solution.stiffness is None:
        raise ValueError(
            "solution.stiffness is None (a solution of the paper's scheme): use "
            "tip_stiffness_perturbation for it"
        )
    return np.array(solution.stiffness, dtype=float)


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
    """Return the units of ``epsilon``: ``min(EI, GJ) / l^2`` [N] and ``min(EI, GJ) / l`` [N m]."""
    g = _grid(props, 1)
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
        :func:`bearingless.flexbeam_paper.solve_tip_loads_paper`).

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
        Tolerance on the largest nondimensional residual; the tip rows are the load
        mismatch, force times ``l^2 / min(EI, GJ)`` and moment times ``l / min(EI, GJ)``
        [-].

    Returns
    -------
    FlexbeamSolution
        The equilibrium; ``stiffness`` is the flexbeam's own (the stiffness of the
        loaded system is ``K - J``).

    Raises
    ------
    ConvergenceError
        Naming the last iterate's loads, the iteration count and the residual.

    Notes
    -----
    [H79] steps 1-7 with the loads evaluated at the deflected pose (step 2): the
    shooting equations of :func:`solve_tip_pose` with the tip rows replaced by
    :math:`(F - F(u, C),\ M - M(u, C))`, Newton with the Jacobian
    :math:`\partial(F, M)/\partial x - J\,\partial(u, \phi)/\partial x`.
    """
    _check_guess(guess)
    g = _grid(props, steps)
    tip0 = g.length * g.C0[:, 0]
    A, b, c = TABLEAU

    def applied(sh: _Shooting, lam: float) -> tuple[Array, Array, Array]:
        tip = sh.yend[-1]
        Fe, Me, Je = loads(tip[0:3] - tip0, tip[3:12].reshape(3, 3) @ g.C0.T)
        ext = lam * np.r_[_vec3("loads F", Fe, "N"), _vec3("loads M", Me, "N m")]
        J = np.asarray(Je, dtype=float)
        if J.shape != (6, 6) or not np.all(np.isfinite(J)):
            raise ValueError(f"loads J = {Je!r}: expected a finite (6, 6) array")
        return ext[0:3], ext[3:6], lam * J

    def evaluate(sh: _Shooting, lam: float) -> tuple[Array, Array]:
        _k.integrate_segments(
            g.nodes, g.seg, g.st, g.tab, A, b, c, sh.sn, sh.Rs, sh.Cs, sh.Ms, sh.F, True,
            True, sh.ys, sh.yend, sh.Yend,
        )  # fmt: skip
        n = 9 * sh.S - 3
        R, Jac = np.empty(n), np.empty((n, n))
        tip = sh.yend[-1]
        # the POSE system about the current tip pose: its tip rows are d(pose)/dx
        _k.assemble(
            sh.sn, sh.Rs, sh.Cs, sh.Ms, sh.yend, sh.Yend, _k.POSE, tip[12:15], tip[0:3],
            tip[3:12].reshape(3, 3).copy(), g.length, g.cm, R, Jac,
        )  # fmt: skip
        Fe, Me, Je = applied(sh, lam)
        row = 9 * (sh.S - 1)
        dpose = Jac[row : row + 6].copy()
        dpose[0:3] *= g.length  # back to [m] and [rad] per scaled unknown
        # d(F, m_end)/dx per scaled unknown: F is the last three unknowns, m_end from
        # the last segment's moment, rotation and force sensitivities
        dload = np.zeros((6, n))
        dload[0:3, n - 3 :] = np.eye(3) / (g.cm * g.length)
        k, Y = sh.S - 1, sh.Yend[-1]
        cols_m = np.arange(3) if k == 0 else 3 + 9 * (k - 1) + 6 + np.arange(3)
        dload[3:6, cols_m] = Y[3:6, 12:15].T / g.cm
        if k > 0:
            dload[3:6, 3 + 9 * (k - 1) + 3 + np.arange(3)] = Y[0:3, 12:15].T
        dload[3:6, n - 3 :] = Y[6:9, 12:15].T / (g.cm * g.length)
        unit = np.r_[np.full(3, g.cm * g.length), np.full(3, g.cm)]
        R[row : row + 6] = unit * np.r_[sh.F - Fe, tip[12:15] - Me]
        Jac[row : row + 6] = unit[:, None] * (dload - Je @ dpose)
        return R, Jac

    def newton(sh: _Shooting, lam: float) -> tuple[int, float, int]:
        saved = _Shooting(g, sh.sn)
        R, Jac = evaluate(sh, lam)
        res, norm = float(np.max(np.abs(R))), float(R @ R)
        for it in range(max_iter + 1):
            if res <= tol:
                return it, res, _k.CONVERGED
            if it == max_iter or not np.isfinite(norm):
                return it, res, _k.MAX_ITER
            step: Array = np.asarray(np.linalg.solve(Jac, -R), dtype=float)
            saved.copy_from(sh)
            for _ in range(11):  # backtrack a step that increases the residual
                _k.apply_step(step, sh.S, _k.POSE, sh.Rs, sh.Cs, sh.Ms, sh.F, g.length, g.cm)
                R, Jac = evaluate(sh, lam)
                if float(R @ R) < norm:
                    break
                sh.copy_from(saved)
                step *= 0.5
            else:
                return it + 1, res, _k.DIVERGED
            res, norm = float(np.max(np.abs(R))), float(R @ R)
        return max_iter, res, _k.MAX_ITER

    if guess is not None:
        F, M = guess.tip_force, guess.tip_moment
    else:
        Fe, Me, _ = loads(np.zeros(3), np.eye(3))
        F, M = _vec3("loads F", Fe, "N"), _vec3("loads M", Me, "N m")
    sh = _Shooting(g, _segment_nodes(g, float(np.linalg.norm(F))))
    sh.start(F, M, guess)
    iters, res, status = newton(sh, 1.0)
    if status != _k.CONVERGED:
        # homotopy: scale the pose-dependent loads up from zero (the undeformed beam)
        kept = _Shooting(g, sh.sn)
        kept.start(np.zeros(3), np.zeros(3), None)

        def attempt(done: float, lam: float) -> tuple[int, float, int]:
            sh.copy_from(kept)
            return newton(sh, lam)

        def accept(lam: float) -> None:
            kept.copy_from(sh)

        ok, more, res, lam = _continuation(attempt, accept, 20 * max_iter)
        iters += more
        if not ok:
            raise ConvergenceError(
                f"flexbeam equilibrium under pose-dependent loads did not converge in "
                f"{iters} iterations at F = {_fmt(sh.F)} N, M_R = {_fmt(sh.Ms[0])} N m "
                f"(residual {res:.1e} > {tol:.1e}; load continuation reached {lam:.3g})"
            )
    where = f"pose-dependent loads F = {_fmt(sh.F)} N, M_R = {_fmt(sh.Ms[0])} N m"
    K = sh.stiffness(_k.POSE)
    return sh.solution(sh.yend[-1, 12:15].copy(), K, iters, res, steps, where)
