r"""Compiled blade loads (numba): the loads of :func:`bearingless.rotor.blade_loads`.

One kernel computes, row by row of a batch, what the readable numpy implementation
computes with whole-batch array operations
(:func:`bearingless.hub_fixed.equilibrium.blade_loads_reference`: the pose of
:func:`bearingless.rotor.blade.blade_pose`, the inertia and gravity loads of
:func:`bearingless.rotor.blade.inertia_gravity_loads`, the airloads of
:func:`bearingless.rotor.airloads.aerodynamic_loads` (of every airload model), the
control-system loads of :func:`bearingless.rotor.control.control_loads` and the lag
damper's moment of
:func:`bearingless.rotor.control.lag_damper_loads`), with the same equations; on the way
it keeps the section angles of attack of
:func:`bearingless.rotor.airloads.section_angles_of_attack` (the stall check of an
equilibrium then costs nothing). It exists for
speed: the numpy version's cost is numpy's per-call overhead on small arrays (about 150
operations per evaluation), not arithmetic. The numpy implementation stays the
reference and the test oracle (``tests/rotor/test_blade_kernel.py``).

The kernel computes in complex128: complex-step derivatives need it, and real input
runs with zero imaginary parts, which gives the real results (exactly for ``+ - * /``,
``sqrt``, ``cos`` and ``sin``; ``arctan`` to an ulp) and saves compiling a second
specialization (about 2 s from an empty cache). It uses only analytic operations
(``arctan(y/x)``, complex ``sqrt``), so the imaginary part of a complex-step
evaluation is the exact derivative.

Model constants are packed once per rotor model (:func:`pack`) into float64 arrays:
``blade`` with the index names below, among them the coefficients of the airload model
(:attr:`bearingless.rotor.airloads.AirloadModel.coefficients`: the kernel evaluates the
one formula of :mod:`bearingless.rotor.airloads` with them, and skips a term whose
coefficients are zero, so that ``"lift"`` adds nothing to the lift and drag); the
elements of the pitch-control system (:mod:`bearingless.rotor.control`), one row per
torsional spring about the pitch axis (``springs``) and per link (``links``), with the
column names below; and ``stations``, one row ``(x, e2, e3, w_lift, w_drag)`` per
spanwise quadrature station. The kernel knows
the elements, not the systems: a system is the elements it packs; nor does it know the
airload models, only their coefficients.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..jit import jit
from .airloads import AirloadModel
from .blade import BLADE_DOFS, BladeModel, HubMotion
from .control import ControlModel

__all__ = ["STEP_DIRECTIONS", "KernelConstants", "StepBatch", "evaluate", "pack", "step_directions"]

Array = NDArray[Any]
Vec = tuple[Any, Any, Any]

# Indices into the packed blade constants.
_OMEGA, _RADIUS, _MASS = 0, 1, 2
_FIRST_MOMENT = 3  # m (x_g, y_g, 0), blade axes (3)
_INERTIA = 6  # J_P, blade axes, row-major (9)
_C_HUB_ROOT = 15  # row-major (9)
_TIP0 = 24  # P_0, hub components (3)
_BLADE_ANGLES = 27  # zeta_b, beta_b, theta_b (3)
_CHORD, _AC_OFFSET, _RHO, _LIFT_SLOPE, _CD0 = 30, 31, 32, 33, 34
_C_LAG, _K_LAG = 35, 36  # lag damper
# airload model (airloads.AirloadModel.coefficients): k_q, k_m, k_I, c_m0
_PITCH_RATE, _APPARENT_MASS, _APPARENT_INERTIA, _CM0 = 37, 38, 39, 40
_N_BLADE = 41
# Columns of a packed torsional spring (control.PitchSpring): K, g.
_SPRING_K, _SPRING_GAIN = 0, 1
_N_SPRING = 2
# Columns of a packed link (control.Link): k, A_0 (3), e (3), a (3), d_0.
_LINK_K, _LINK_HUB, _LINK_DIRECTION, _LINK_ARM, _LINK_LENGTH = 0, 1, 4, 7, 10
_N_LINK = 11
#: Rows of the vector output: force, moment, aero force, aero moment, external force,
#: external moment (loads, hub components, about P); then the pose vectors.
VECTORS: tuple[str, ...] = (
    "force",
    "moment",
    "aero_force",
    "aero_moment",
    "external_force",
    "external_moment",
    "tip",
    "tip_velocity",
    "tip_acceleration",
    "omega_rel",
    "alpha_rel",
)
#: Rows of the matrix output (pose).
MATRICES: tuple[str, ...] = ("C_el", "C_hub_tip", "C_hub_blade", "H")
#: What a row of a :class:`StepBatch` perturbs by its complex step, by index: the blade
#: coordinates ``q``, their rates (``"u'"`` ...) and accelerations (``"u''"`` ...), the
#: control input and the inflow ratio.
STEP_DIRECTIONS: tuple[str, ...] = (
    *BLADE_DOFS,
    *(f"{name}'" for name in BLADE_DOFS),
    *(f"{name}''" for name in BLADE_DOFS),
    "control_input",
    "inflow_ratio",
)
_N_Q = len(BLADE_DOFS)
_STEP_RATE, _STEP_ACCELERATION = _N_Q, 2 * _N_Q
_STEP_CONTROL, _STEP_INFLOW = 3 * _N_Q, 3 * _N_Q + 1


@dataclass(frozen=True, slots=True)
class KernelConstants:
    """The blade and control model packed for the kernel (float64 arrays)."""

    #: blade, airload-model and lag-damper constants, indices ``_OMEGA ...`` of this module
    blade: Array
    springs: Array  #: (n_s, 2) torsional springs about the pitch axis, columns ``_SPRING_K ...``
    links: Array  #: (n_l, 11) links, columns ``_LINK_K ...``
    #: whether the control input is the blade built-in pitch (else it enters the elements)
    input_is_blade_pitch: bool
    stations: Array  #: (G, 9) per station: x [m], e2, e3 (blade axes), lift, drag weight [m]
    hover: Array  #: (1, 15) complex hub motion of a hub fixed in space (:func:`hub_rows`)
    #: the rows of ``stations`` with lift, in order: the lift stations of the blade model
    lifting: Array


def pack(model: BladeModel, control: ControlModel, airloads: AirloadModel) -> KernelConstants:
    """Return the constants of ``model``, ``control`` and ``airloads`` packed for :func:`evaluate`.

    Parameters
    ----------
    model
        The blade model.
    control
        The control model.
    airloads
        The section airload model.

    Returns
    -------
    KernelConstants
        Flat float64 arrays.
    """
    blade = np.zeros(_N_BLADE)
    blade[_OMEGA] = model.rotor_speed
    blade[_RADIUS] = model.radius
    blade[_MASS] = model.mass
    blade[_FIRST_MOMENT : _FIRST_MOMENT + 3] = model.first_moment
    blade[_INERTIA : _INERTIA + 9] = np.ravel(model.inertia)
    blade[_C_HUB_ROOT : _C_HUB_ROOT + 9] = np.ravel(model.C_hub_root)
    blade[_TIP0 : _TIP0 + 3] = model.tip_position0
    blade[_BLADE_ANGLES : _BLADE_ANGLES + 3] = model.blade_angles
    blade[_CHORD] = model.chord
    blade[_AC_OFFSET] = model.aerodynamic_offset
    blade[_RHO] = model.air_density
    blade[_LIFT_SLOPE] = model.lift_slope
    blade[_CD0] = model.drag_coefficient
    blade[_C_LAG] = control.lag_damping
    blade[_K_LAG] = control.lag_stiffness
    blade[_PITCH_RATE : _CM0 + 1] = airloads.coefficients
    system = control.system
    springs = np.zeros((len(system.springs), _N_SPRING))
    for row, spring in zip(springs, system.springs, strict=True):
        row[_SPRING_K] = spring.stiffness
        row[_SPRING_GAIN] = spring.input_gain
    links = np.zeros((len(system.links), _N_LINK))
    for row, link in zip(links, system.links, strict=True):
        row[_LINK_K] = link.stiffness
        row[_LINK_HUB : _LINK_HUB + 3] = link.hub_point
        row[_LINK_DIRECTION : _LINK_DIRECTION + 3] = link.input_direction
        row[_LINK_ARM : _LINK_ARM + 3] = link.arm_point
        row[_LINK_LENGTH] = link.length
    stations = _merged_stations(
        np.column_stack(
            [
                model.stations,
                model.section_chord,
                model.section_normal,
                model.lift_weights,
                model.drag_weights,
            ]
        )
    )
    hover = np.zeros((1, 15))
    hover[0, 8] = model.rotor_speed
    hover[0, 14] = -model.gravity
    return KernelConstants(
        blade=blade,
        springs=springs,
        links=links,
        input_is_blade_pitch=system.input_is_blade_pitch,
        stations=np.ascontiguousarray(stations, dtype=float),
        hover=hover.astype(complex),
        lifting=np.flatnonzero(stations[:, 7] != 0.0),
    )


def _merged_stations(stations: Array) -> Array:
    """Return the station rows with each lift station merged with its drag station.

    :class:`bearingless.rotor.blade.BladeModel` integrates lift and drag on two sets of
    Gauss points (lift to the tip-loss station, drag to the tip), the lift set first.
    Without tip loss they are the same points to a few ulps, and one evaluation of
    the section wind serves both (half the work); the drag is then taken at the lift
    station, a relative position change of 1e-15.
    """
    G = stations.shape[0] // 2
    if stations.shape[0] != 2 * G:
        return stations
    lift, drag = stations[:G], stations[G:]
    layout = not np.any(lift[:, 8]) and not np.any(drag[:, 7])
    same = np.abs(lift[:, :7] - drag[:, :7]) <= 1e-14 * (1.0 + np.abs(drag[:, :7]))
    if not (layout and same.all()):  # np.allclose, without its 30 us of generality
        return stations
    merged = lift.copy()
    merged[:, 8] = drag[:, 8]
    return merged


def hub_rows(hub: HubMotion, n: int, dtype: Any) -> Array:
    """Return the hub motion as rows ``(v_h, a_h, omega_h, alpha_h, g)``, shape (1 or n, 15)."""
    fields = (
        hub.velocity,
        hub.acceleration,
        hub.angular_velocity,
        hub.angular_acceleration,
        hub.gravity,
    )
    m = n if any(np.ndim(f) == 2 for f in fields) else 1
    out = np.empty((m, 15), dtype=dtype)
    for k, f in enumerate(fields):
        out[:, 3 * k : 3 * k + 3] = f
    return out


def evaluate(
    constants: KernelConstants,
    q: Array,
    qd: Array,
    qdd: Array,
    control_input: Array | float,
    inflow_ratio: Array | float,
    hub: HubMotion | None,
    inflow_gradient: Array | None,
    control_rates: tuple[Array | float, Array | float] | None = None,
) -> tuple[Array, Array, Array]:
    """Return the loads, pose and section angles of attack of a batch of blade states.

    Parameters
    ----------
    constants
        The packed rotor model (:func:`pack`).
    q, qd, qdd
        Blade coordinates, rates and accelerations, shape (n, 6).
    control_input
        Control input (the blade built-in pitch when
        :attr:`KernelConstants.input_is_blade_pitch`), shape ``()`` or ``(n,)``.
    inflow_ratio
        Induced inflow ratio at the shaft axis [-], shape ``()`` or ``(n,)``.
    hub
        Hub-frame motion; ``None`` for a hub fixed in space.
    inflow_gradient
        ``(g1, g2)`` of the linear inflow [-], shape (2,) or (n, 2); ``None`` for zero.
    control_rates
        The control input's time rate and acceleration [/s, /s^2], each of shape ``()``
        or ``(n,)``; ``None`` for a constant input. They move the blade only when the
        input is the blade built-in pitch (its rotation about the blade span axis).

    Returns
    -------
    vectors, matrices, angles
        (11, n, 3) rows :data:`VECTORS`, (4, n, 3, 3) rows :data:`MATRICES` and the
        section angle of attack at the lift stations (n, G) [rad] (of
        :func:`bearingless.rotor.airloads.section_angles_of_attack`, also in vacuum),
        complex128 when any input is complex, else float64.
    """
    parts = [q, qd, qdd, control_input, inflow_ratio]
    if hub is not None:
        parts += [hub.velocity, hub.acceleration, hub.angular_velocity]
        parts += [hub.angular_acceleration, hub.gravity]
    if inflow_gradient is not None:
        parts.append(inflow_gradient)
    if control_rates is not None:
        parts += list(control_rates)
    real = np.result_type(*parts).kind != "c"
    dtype = np.complex128  # also for real input (module docstring)
    n = q.shape[0]
    q = np.ascontiguousarray(q, dtype=dtype)
    qd = np.ascontiguousarray(qd, dtype=dtype)
    qdd = np.ascontiguousarray(qdd, dtype=dtype)
    c = np.asarray(control_input, dtype=dtype)
    lam = np.asarray(inflow_ratio, dtype=dtype)
    grad = None if inflow_gradient is None else np.asarray(inflow_gradient, dtype=dtype)
    rates = tuple(np.asarray(r, dtype=dtype) for r in control_rates or ())
    per_row = c.ndim > 0 or lam.ndim > 0 or (grad is not None and grad.ndim == 2)
    per_row = per_row or any(r.ndim > 0 for r in rates)
    u = np.zeros((n if per_row else 1, 6), dtype=dtype)
    u[:, 0] = c
    u[:, 1] = lam
    if grad is not None:
        u[:, 2:4] = grad
    if rates:
        u[:, 4], u[:, 5] = rates
    rows = constants.hover if hub is None else hub_rows(hub, n, dtype)
    vectors = np.empty((len(VECTORS), n, 3), dtype=dtype)
    matrices = np.empty((len(MATRICES), n, 3, 3), dtype=dtype)
    angles = np.empty((n, constants.stations.shape[0]), dtype=dtype)
    _blade_loads(
        q,
        qd,
        qdd,
        u,
        rows,
        constants.blade,
        constants.springs,
        constants.links,
        constants.input_is_blade_pitch,
        constants.stations,
        vectors,
        matrices,
        angles,
    )
    angles = angles[:, constants.lifting]  # a copy
    if real:
        return vectors.real.copy(), matrices.real.copy(), angles.real.copy()
    return vectors, matrices, angles


def step_directions(names: Sequence[str]) -> Array:
    """Return the indices into :data:`STEP_DIRECTIONS` of ``names``, for :class:`StepBatch`.

    Parameters
    ----------
    names
        Entries of :data:`STEP_DIRECTIONS`, one per batch row.

    Returns
    -------
    ndarray of int64, shape (n,)
        Their indices.

    Raises
    ------
    ValueError
        Naming an entry that is not a direction.
    """
    unknown = [name for name in names if name not in STEP_DIRECTIONS]
    if unknown:
        raise ValueError(f"step directions {unknown}: expected entries of {STEP_DIRECTIONS}")
    return np.array([STEP_DIRECTIONS.index(name) for name in names], dtype=np.int64)


@dataclass(frozen=True, slots=True)
class StepBatch:
    r"""A complex-step batch of the blade loads at rest in a hub fixed in space.

    Row ``k`` of :meth:`evaluate` is the blade at the state ``x = (q, c, lambda)`` with
    :math:`\dot q = \ddot q = 0` (hover, :func:`evaluate` with ``hub=None``), the entry
    ``STEP_DIRECTIONS[directions[k]]`` of :math:`(q, \dot q, \ddot q, c, \lambda)`
    moved by the imaginary step ``1j step``: the imaginary part of the row is then
    ``step`` times the loads' derivative in that direction, to round-off. The same
    numbers as :func:`evaluate` of the same complex inputs (the same compiled rows),
    without its per-call work: the equilibrium's Newton iterations and the linearization
    call it with the same directions again and again.

    The arrays are work space that each :meth:`evaluate` overwrites, laid out as the
    output of :func:`evaluate` (:data:`VECTORS`, :data:`MATRICES`; ``angles`` at every
    row of :attr:`KernelConstants.stations`, the lift stations ``constants.lifting``):
    one batch per solve, never shared between threads.
    """

    constants: KernelConstants  #: the packed rotor model
    directions: Array  #: (n,) int64 indices into :data:`STEP_DIRECTIONS`, one per row
    step: float  #: the imaginary step [unit of each direction]
    vectors: Array  #: (11, n, 3) complex128, rows :data:`VECTORS`
    matrices: Array  #: (4, n, 3, 3) complex128, rows :data:`MATRICES`
    angles: Array  #: (n, S) complex128 section angles of attack [rad]

    @classmethod
    def allocate(cls, constants: KernelConstants, directions: Array, step: float) -> StepBatch:
        """Return a batch with its work arrays for ``directions`` (:func:`step_directions`).

        Parameters
        ----------
        constants
            The packed rotor model (:func:`pack`).
        directions
            Indices into :data:`STEP_DIRECTIONS`, int64, one per row.
        step
            The imaginary step (1e-30 for exact derivatives).

        Returns
        -------
        StepBatch
            Not yet evaluated.
        """
        n = directions.shape[0]
        return cls(
            constants=constants,
            directions=directions,
            step=step,
            vectors=np.empty((len(VECTORS), n, 3), dtype=np.complex128),
            matrices=np.empty((len(MATRICES), n, 3, 3), dtype=np.complex128),
            angles=np.empty((n, constants.stations.shape[0]), dtype=np.complex128),
        )

    def evaluate(self, state: Array) -> None:
        """Evaluate the rows at the state ``x = (q, c, lambda)`` into the work arrays.

        Parameters
        ----------
        state
            ``(u, v, w, zeta, beta, theta, c, lambda)``, float64, shape (8,) [m, rad,
            rad or m, -].
        """
        c = self.constants
        _step_rows(
            state,
            self.directions,
            self.step,
            c.blade,
            c.springs,
            c.links,
            c.input_is_blade_pitch,
            c.stations,
            c.hover,
            self.vectors,
            self.matrices,
            self.angles,
        )


@jit
def _cross(a: Vec, b: Vec) -> Vec:
    """Return ``a x b``."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@jit
def _dot(a: Vec, b: Vec) -> Any:
    """Return ``a . b``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@jit
def _add(a: Vec, b: Vec) -> Vec:
    """Return ``a + b``."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@jit
def _sub(a: Vec, b: Vec) -> Vec:
    """Return ``a - b``."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@jit
def _scale(s: Any, a: Vec) -> Vec:
    """Return ``s a``."""
    return (s * a[0], s * a[1], s * a[2])


@jit
def _rmul(s: float, z: Any) -> Any:
    """Return ``s z`` for a real ``s`` and a complex ``z``, componentwise (:func:`_rscale`)."""
    return complex(s * z.real, s * z.imag)


@jit
def _rdiv(z: Any, s: float) -> Any:
    """Return ``z / s`` for a complex ``z`` and a real ``s``, componentwise.

    numba's complex division (CPython's algorithm) by ``s + 0j`` divides each part of
    ``z`` by ``s`` after adding ``0 * z``: the same numbers but the sign of a zero.
    """
    return complex(z.real / s, z.imag / s)


@jit
def _rscale(s: float, a: Vec) -> Vec:
    """Return ``s a`` for a real ``s``.

    Componentwise: the complex product with ``s + 0j`` adds the terms ``0 * a.imag`` and
    ``0 * a.real``, which change nothing but the sign of a zero, at twice the cost.
    """
    return (
        complex(s * a[0].real, s * a[0].imag),
        complex(s * a[1].real, s * a[1].imag),
        complex(s * a[2].real, s * a[2].imag),
    )


@jit
def _mv_real(A: Array, v: Array) -> Vec:
    """Return ``A v`` for a complex (3, 3) array ``A`` and a real 1-D array ``v`` of 3.

    The sums of :func:`_mv` in the same order, each product real times complex (as
    :func:`_rscale`).
    """
    x, y, z = v[0], v[1], v[2]
    return (
        complex(
            A[0, 0].real * x + A[0, 1].real * y + A[0, 2].real * z,
            A[0, 0].imag * x + A[0, 1].imag * y + A[0, 2].imag * z,
        ),
        complex(
            A[1, 0].real * x + A[1, 1].real * y + A[1, 2].real * z,
            A[1, 0].imag * x + A[1, 1].imag * y + A[1, 2].imag * z,
        ),
        complex(
            A[2, 0].real * x + A[2, 1].real * y + A[2, 2].real * z,
            A[2, 0].imag * x + A[2, 1].imag * y + A[2, 2].imag * z,
        ),
    )


@jit
def _mv(A: Array, v: Vec) -> Vec:
    """Return ``A v`` for a (3, 3) array ``A``."""
    return (
        A[0, 0] * v[0] + A[0, 1] * v[1] + A[0, 2] * v[2],
        A[1, 0] * v[0] + A[1, 1] * v[1] + A[1, 2] * v[2],
        A[2, 0] * v[0] + A[2, 1] * v[1] + A[2, 2] * v[2],
    )


@jit
def _mtv(A: Array, v: Vec) -> Vec:
    """Return ``A^T v`` for a (3, 3) array ``A``."""
    return (
        A[0, 0] * v[0] + A[1, 0] * v[1] + A[2, 0] * v[2],
        A[0, 1] * v[0] + A[1, 1] * v[1] + A[2, 1] * v[2],
        A[0, 2] * v[0] + A[1, 2] * v[1] + A[2, 2] * v[2],
    )


@jit
def _matmul(out: Array, A: Array, B: Array) -> None:
    """Write ``A B`` of (3, 3) arrays into ``out``."""
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]


@jit
def _rotation(out: Array, cz: Any, sz: Any, cb: Any, sb: Any, ct: Any, st: Any) -> None:
    """Write ``R3(zeta) R2(-beta) R1(theta)`` from the cosines and sines of the angles.

    As :func:`bearingless.frames.rotation_from_angles`.
    """
    out[0, 0] = cz * cb
    out[0, 1] = -sz * ct - cz * sb * st
    out[0, 2] = sz * st - cz * sb * ct
    out[1, 0] = sz * cb
    out[1, 1] = cz * ct - sz * sb * st
    out[1, 2] = -cz * st - sz * sb * ct
    out[2, 0] = sb
    out[2, 1] = cb * st
    out[2, 2] = cb * ct


@jit
def _store(out: Array, v: Vec) -> None:
    """Write the vector ``v`` into the 1-D array ``out``."""
    out[0] = v[0]
    out[1] = v[1]
    out[2] = v[2]


@jit
def _vec(a: Array, zero: Any) -> Vec:
    """Return the 1-D array ``a`` of length 3 as a vector of the working type."""
    return (zero + a[0], zero + a[1], zero + a[2])


@jit
def _link(tip: Vec, C_hub_tip: Array, link: Array, c: Any, zero: Any) -> Any:
    """Return force and moment about ``P`` of a packed link (``control.control_loads``)."""
    hub_point = _vec(link[_LINK_HUB : _LINK_HUB + 3], zero)
    direction = _vec(link[_LINK_DIRECTION : _LINK_DIRECTION + 3], zero)
    arm = _vec(link[_LINK_ARM : _LINK_ARM + 3], zero)
    k, d0 = link[_LINK_K], link[_LINK_LENGTH]
    arm_hub = _mv(C_hub_tip, arm)
    d = _sub(_add(tip, arm_hub), _add(hub_point, _scale(c, direction)))
    dist = np.sqrt(_dot(d, d))
    f = _scale(-(k * (dist - d0) / dist), d)
    return f, _cross(arm_hub, f)


@jit
def _airloads(
    C: Array,
    tip: Vec,
    v_P: Vec,
    a_P: Vec,
    omega_B: Vec,
    alpha_B: Vec,
    lam: Any,
    g1: Any,
    g2: Any,
    blade: Array,
    stations: Array,
    zero: Any,
    angles: Array,
) -> Any:
    """Return aerodynamic force and moment about ``P`` (``airloads.aerodynamic_loads``).

    Writes the angle of attack of each lift station into ``angles`` (one per station
    row; a drag-only station's is left as it was).

    The terms beyond lift and drag in section components: with ``omega_i``, ``alpha_i``
    the components of ``omega_B``, ``alpha_B`` along ``e_i`` and the midchord at
    ``x e1 + y_m e2``, the upwash rate is ``V_m . (omega x e3) - a_m . e3`` =
    ``(V . e1 + c omega_3 / 4) omega_2 + U_T omega_1 - (a_P . e3 + y_m alpha_1 - x alpha_2
    + omega_3 (x omega_1 + y_m omega_2))`` and the moment of ``f e3`` there is
    ``f (y_m e1 - x e2)``.
    """
    R, Omega = blade[_RADIUS], blade[_OMEGA]
    chord, y_ac = blade[_CHORD], blade[_AC_OFFSET]
    rho, a, cd0 = blade[_RHO], blade[_LIFT_SLOPE], blade[_CD0]
    kq = blade[_PITCH_RATE] * rho * chord * chord * chord
    cm = 0.5 * rho * chord * chord * blade[_CM0]
    km = blade[_APPARENT_MASS] * rho * chord * chord
    kI = blade[_APPARENT_INERTIA] * rho * chord * chord * chord * chord
    circulatory_couple = kq != 0.0 or cm != 0.0
    noncirculatory = km != 0.0 or kI != 0.0
    y_m = y_ac - 0.25 * chord
    e1 = (C[0, 0], C[1, 0], C[2, 0])
    omega_1 = _dot(omega_B, e1)
    alpha_1 = _dot(alpha_B, e1)
    F = (zero, zero, zero)
    M = (zero, zero, zero)
    couple = zero  # about e1
    for g in range(stations.shape[0]):
        x = stations[g, 0]
        e2 = _mv_real(C, stations[g, 1:4])
        e3 = _mv_real(C, stations[g, 4:7])
        # aerodynamic center and three-quarter-chord point relative to P
        r_ac = _add(_rscale(x, e1), _rscale(y_ac, e2))
        r_34 = _sub(r_ac, _rscale(0.5 * chord, e2))
        # linear inflow at the three-quarter-chord point, measured from the shaft axis
        lam_r = lam + _rdiv(g1 * (tip[0] + r_34[0]) + g2 * (tip[1] + r_34[1]), R)
        V = _rscale(-1.0, _add(v_P, _cross(omega_B, r_34)))
        V = (V[0], V[1], V[2] - _rmul(R, _rmul(Omega, lam_r)))
        UT = -_dot(V, e2)
        UP = -_dot(V, e3)
        W = np.sqrt(UT * UT + UP * UP)
        q_c = _rmul(0.5 * rho * chord, W)
        lift = zero  # a drag-only station: no angle of attack needed
        w_lift, w_drag = stations[g, 7], stations[g, 8]
        if w_lift != 0.0:
            # airloads.angle_of_attack: no division by a vanishing U_T (reverse flow)
            if UT.real > 0.0:
                alpha = -np.arctan(UP / UT)
            elif W - UT != 0.0:
                alpha = 2.0 * np.arctan(UP / (W - UT))
            else:
                alpha = zero
            angles[g] = alpha
            lift = _rmul(w_lift, _rmul(a, q_c) * alpha)
            if circulatory_couple:
                couple = couple + _rmul(w_lift, _rmul(cm, W * W) - _rmul(kq, UT) * omega_1)
        drag = _rmul(w_drag, _rmul(cd0, q_c))
        c2 = -UP * lift - UT * drag
        c3 = UT * lift - UP * drag
        f = _add(_scale(c2, e2), _scale(c3, e3))
        F = _add(F, f)
        M = _add(M, _cross(r_ac, f))
        if noncirculatory and w_drag != 0.0:
            omega_2, omega_3 = _dot(omega_B, e2), _dot(omega_B, e3)
            V_m1 = _dot(V, e1) + _rmul(0.25 * chord, omega_3)
            a_m3 = _dot(a_P, e3) + _rmul(y_m, alpha_1) - _rmul(x, _dot(alpha_B, e2))
            a_m3 = a_m3 + omega_3 * (_rmul(x, omega_1) + _rmul(y_m, omega_2))
            f_nc = _rmul(w_drag, _rmul(km, V_m1 * omega_2 + UT * omega_1 - a_m3))
            F = _add(F, _scale(f_nc, e3))
            M = _add(M, _scale(f_nc, _sub(_rscale(y_m, e1), _rscale(x, e2))))
            couple = couple - _rmul(w_drag, _rmul(kI, alpha_1))
    if circulatory_couple or noncirculatory:
        M = _add(M, _scale(couple, e1))
    return F, M


@jit
def _blade_loads(
    q: Array,
    qd: Array,
    qdd: Array,
    u: Array,
    hub: Array,
    blade: Array,
    springs: Array,
    links: Array,
    input_is_blade_pitch: bool,
    stations: Array,
    vectors: Array,
    matrices: Array,
    angles: Array,
) -> None:
    """Fill ``vectors``, ``matrices`` and ``angles`` (see :func:`evaluate`) for each row of ``q``.

    ``u`` (1 or n, 6) holds the control input, the inflow ratio, the inflow gradient and
    the control input's rate and acceleration of each row, ``hub`` (1 or n, 15) the hub
    motion; ``springs`` and ``links`` are the packed elements of the pitch-control
    system (:func:`pack`).
    """
    n = q.shape[0]
    if n == 0:
        return
    zero = 0.0 * q[0, 0]
    R0 = np.empty((3, 3), dtype=q.dtype)
    R0T = np.empty((3, 3), dtype=q.dtype)
    JP = np.empty((3, 3), dtype=q.dtype)
    for i in range(3):
        for j in range(3):
            R0[i, j] = zero + blade[_C_HUB_ROOT + 3 * i + j]
            R0T[j, i] = R0[i, j]
            JP[i, j] = zero + blade[_INERTIA + 3 * i + j]
    C_tip_blade = np.empty((3, 3), dtype=q.dtype)
    Cr = np.empty((3, 3), dtype=q.dtype)
    m = blade[_MASS]
    first_moment = blade[_FIRST_MOMENT : _FIRST_MOMENT + 3]
    tip0 = _vec(blade[_TIP0 : _TIP0 + 3], zero)
    zb, bb = blade[_BLADE_ANGLES], blade[_BLADE_ANGLES + 1]
    czb, szb = zero + np.cos(zb), zero + np.sin(zb)
    cbb, sbb = zero + np.cos(bb), zero + np.sin(bb)
    for i in range(n):
        iu = i if u.shape[0] > 1 else 0
        ih = i if hub.shape[0] > 1 else 0
        # pose (blade.blade_pose)
        zeta, beta, theta = q[i, 3], q[i, 4], q[i, 5]
        zd, bd, td = qd[i, 3], qd[i, 4], qd[i, 5]
        C_el, C_hub_tip = matrices[0, i], matrices[1, i]
        C, H = matrices[2, i], matrices[3, i]
        cz, sz, cb, sb = np.cos(zeta), np.sin(zeta), np.cos(beta), np.sin(beta)
        _rotation(C_el, cz, sz, cb, sb, np.cos(theta), np.sin(theta))
        H[0, 0], H[0, 1], H[0, 2] = zero, sz, cz * cb
        H[1, 0], H[1, 1], H[1, 2] = zero, -cz, sz * cb
        H[2, 0], H[2, 1], H[2, 2] = zero + 1.0, zero, sb
        if input_is_blade_pitch or i == 0:
            theta_b = u[iu, 0] if input_is_blade_pitch else zero + blade[_BLADE_ANGLES + 2]
            _rotation(C_tip_blade, czb, szb, cbb, sbb, np.cos(theta_b), np.sin(theta_b))
        _matmul(C_hub_tip, C_el, R0)
        _matmul(C, C_hub_tip, C_tip_blade)
        omega_rel = _mv(H, (zd, bd, td))
        Hdot_ad = _add(
            _scale(bd, (cz * zd, sz * zd, zero)),
            _scale(td, (-sz * cb * zd - cz * sb * bd, cz * cb * zd - sz * sb * bd, cb * bd)),
        )
        alpha_rel = _add(_mv(H, (qdd[i, 3], qdd[i, 4], qdd[i, 5])), Hdot_ad)
        if input_is_blade_pitch and (u[iu, 4] != 0.0 or u[iu, 5] != 0.0):
            # a time-varying blade pitch theta_b (cyclic, case I) turns the blade about
            # its own span axis e1 = C[:, 0] relative to the flexbeam tip (blade.blade_pose)
            e1 = (C[0, 0], C[1, 0], C[2, 0])
            spin = _scale(u[iu, 4], e1)
            alpha_rel = _add(_add(alpha_rel, _scale(u[iu, 5], e1)), _cross(omega_rel, spin))
            omega_rel = _add(omega_rel, spin)
        r = _add(tip0, (q[i, 0], q[i, 1], q[i, 2]))
        rd = (qd[i, 0], qd[i, 1], qd[i, 2])
        rdd = (qdd[i, 0], qdd[i, 1], qdd[i, 2])
        # inertial kinematics (blade.inertial_kinematics)
        hub_i = hub[ih]
        v_h = (hub_i[0], hub_i[1], hub_i[2])
        a_h = (hub_i[3], hub_i[4], hub_i[5])
        w_h = (hub_i[6], hub_i[7], hub_i[8])
        al_h = (hub_i[9], hub_i[10], hub_i[11])
        gravity = (hub_i[12], hub_i[13], hub_i[14])
        v_P = _add(_add(v_h, _cross(w_h, r)), rd)
        a_P = _add(_add(a_h, _cross(al_h, r)), _cross(w_h, _cross(w_h, r)))
        a_P = _add(_add(a_P, _rscale(2.0, _cross(w_h, rd))), rdd)
        omega_B = _add(w_h, omega_rel)
        alpha_B = _add(_add(al_h, alpha_rel), _cross(w_h, omega_rel))
        # inertia and gravity (blade.inertia_gravity_loads), J = C J_P C^T
        S = _mv_real(C, first_moment)
        J_alpha = _mv(C, _mv(JP, _mtv(C, alpha_B)))
        J_omega = _mv(C, _mv(JP, _mtv(C, omega_B)))
        F_in = _add(_add(_rscale(m, a_P), _cross(alpha_B, S)), _cross(omega_B, _cross(omega_B, S)))
        F_in = _add(_rscale(-1.0, F_in), _rscale(m, gravity))
        M_in = _add(_add(_cross(S, a_P), J_alpha), _cross(omega_B, J_omega))
        M_in = _add(_rscale(-1.0, M_in), _cross(S, gravity))
        # aerodynamics (airloads.aerodynamic_loads); none in vacuum, where the
        # sections' angles of attack are still those of the kinematics
        F_a, M_a = _airloads(
            C, r, v_P, a_P, omega_B, alpha_B, u[iu, 1], u[iu, 2], u[iu, 3], blade,
            stations, zero, angles[i],
        )  # fmt: skip
        if blade[_RHO] == 0.0:
            F_a = (zero, zero, zero)
            M_a = (zero, zero, zero)
        # pitch-control system (control.control_loads): the springs, then the links
        F_c = (zero, zero, zero)
        M_c = (zero, zero, zero)
        if springs.shape[0] > 0:
            _matmul(Cr, R0T, C_hub_tip)
            c11, c12, c21, c22 = Cr[1, 1], Cr[1, 2], Cr[2, 1], Cr[2, 2]
            c01, c02 = Cr[0, 1], Cr[0, 2]
            den = c21 * c21 + c22 * c22
            vartheta = np.arctan(c21 / c22)
            grad_psi = ((c22 * c11 - c21 * c12) / den, (c21 * c02 - c22 * c01) / den, zero)
            grad_phi = _mv(R0, grad_psi)
            for k in range(springs.shape[0]):
                K, g = springs[k, _SPRING_K], springs[k, _SPRING_GAIN]
                M_c = _add(M_c, _scale(-(K * (vartheta - g * u[iu, 0])), grad_phi))
        for k in range(links.shape[0]):
            f, mom = _link(r, C_hub_tip, links[k], u[iu, 0], zero)
            F_c, M_c = _add(F_c, f), _add(M_c, mom)
        # lag damper (control.lag_damper_loads): H^T M = (torque, 0, 0)
        torque = -(blade[_K_LAG] * zeta + blade[_C_LAG] * zd)
        M_ld = (-cz * sb / cb * torque, -sz * sb / cb * torque, torque)
        F_ext, M_ext = _add(F_in, F_a), _add(M_in, M_a)
        _store(vectors[0, i], _add(F_ext, F_c))
        _store(vectors[1, i], _add(_add(M_ext, M_c), M_ld))
        _store(vectors[2, i], F_a)
        _store(vectors[3, i], M_a)
        _store(vectors[4, i], F_ext)
        _store(vectors[5, i], M_ext)
        _store(vectors[6, i], r)
        _store(vectors[7, i], rd)
        _store(vectors[8, i], rdd)
        _store(vectors[9, i], omega_rel)
        _store(vectors[10, i], alpha_rel)


@jit
def _step_rows(
    state: Array,
    directions: Array,
    step: float,
    blade: Array,
    springs: Array,
    links: Array,
    input_is_blade_pitch: bool,
    stations: Array,
    hover: Array,
    vectors: Array,
    matrices: Array,
    angles: Array,
) -> None:
    """Fill the rows of a :class:`StepBatch` at ``state`` (:meth:`StepBatch.evaluate`)."""
    n = directions.shape[0]
    q = np.empty((n, _N_Q), dtype=np.complex128)
    qd = np.zeros((n, _N_Q), dtype=np.complex128)
    qdd = np.zeros((n, _N_Q), dtype=np.complex128)
    u = np.zeros((n, 6), dtype=np.complex128)
    h = 1j * step
    for i in range(n):
        for j in range(_N_Q):
            q[i, j] = state[j]
        u[i, 0] = state[_N_Q]
        u[i, 1] = state[_N_Q + 1]
        d = directions[i]
        if d < _STEP_RATE:
            q[i, d] += h
        elif d < _STEP_ACCELERATION:
            qd[i, d - _STEP_RATE] = h
        elif d < _STEP_CONTROL:
            qdd[i, d - _STEP_ACCELERATION] = h
        elif d == _STEP_CONTROL:
            u[i, 0] += h
        else:
            u[i, 1] += h
    _blade_loads(
        q,
        qd,
        qdd,
        u,
        hover,
        blade,
        springs,
        links,
        input_is_blade_pitch,
        stations,
        vectors,
        matrices,
        angles,
    )
