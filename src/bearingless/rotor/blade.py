r"""Rigid blade on the flexbeam tip: geometry, exact kinematics, inertia and gravity loads.

[H79] "Analytical Model" and "Generalized Forces": each blade is a rigid body whose root
is fixed to the flexbeam tip ``P``. Its six degrees of freedom are the tip translations
``u, v, w`` (hub components, from the undeformed tip) and the elastic tip rotations
``zeta, beta, theta`` of the [H79] sequence, :math:`C_{el} = R_3(\zeta) R_2(-\beta)
R_1(\theta)` in hub components. The frames chain as

.. math:: C_{hub,blade} = C_{el}\, C_{hub,root}\, C_{tip,blade},

with :math:`C_{hub,root}` from the flexbeam built-in angles ``(zeta_f, beta_f, theta_f)``
and :math:`C_{tip,blade}` from the blade built-in angles ``(zeta_b, beta_b, theta_b)``.

Every load here is a force ``F`` and a moment ``M`` about ``P`` acting *on the blade*,
in hub components, exact for arbitrarily large motion (no ordering scheme). All
functions broadcast over a leading batch axis so that complex-step differentiation
evaluates all perturbation directions in one call (see :mod:`bearingless.hub_fixed.linearize`).

The blade is a thin rigid plate in its chord plane (``docs/theory.md``, "Blade mass
properties"): about ``P`` in blade axes its inertia tensor is

.. math:: J_P = \begin{pmatrix} I_\theta & -m x_g y_g & 0 \\ -m x_g y_g & I_\beta & 0 \\
          0 & 0 & I_\beta + I_\theta \end{pmatrix}.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..config import Config
from ..frames import angular_velocity_matrix, cross, rot1, rotation_from_angles
from ..jit import jit
from ..linear import Modes, assign_motions, motion_shares, number_duplicates

__all__ = [
    "BLADE_DOFS",
    "BLADE_MODE_LABELS",
    "MOTIONS",
    "MOTION_MODES",
    "ROTATION",
    "TRANSLATION",
    "BladeModel",
    "BladePose",
    "HubMotion",
    "blade_pose",
    "hover_hub",
    "inertia_gravity_loads",
    "motion_energy",
    "motion_names",
    "name_blade_modes",
]

Array = NDArray[Any]

#: Degrees of freedom of one blade, in the order used everywhere ([H79] "Generalized Forces").
BLADE_DOFS: tuple[str, ...] = ("u", "v", "w", "zeta", "beta", "theta")
#: Physical name of a mode dominated by each blade coordinate (rotating frame).
BLADE_MODE_LABELS: dict[str, str] = {
    "u": "flexbeam axial",
    "v": "flexbeam chordwise",
    "w": "flexbeam flapwise",
    "zeta": "lag",
    "beta": "flap",
    "theta": "torsion",
}
#: The motions of the rigid blade that a mode's kinetic energy is split into
#: (:func:`motion_energy`, ``docs/theory.md`` "Mode names"): in-plane (lag), out-of-plane
#: (flap), rotation about the span axis (torsion), translation along it (axial).
MOTIONS: tuple[str, ...] = ("lag", "flap", "torsion", "axial")
#: Names of the modes of each motion, in the order of their frequency: the six
#: coordinates of a blade give two lag and two flap modes (the rigid blade swinging on
#: the flexbeam, then the flexbeam's own bending under the blade), one torsion and one
#: axial.
MOTION_MODES: dict[str, tuple[str, ...]] = {
    "lag": ("lag", "flexbeam chordwise"),
    "flap": ("flap", "flexbeam flapwise"),
    "torsion": ("torsion",),
    "axial": ("flexbeam axial",),
}


def motion_names(given: tuple[str, ...], count: int, each: int) -> list[str]:
    """Return the names of ``count`` modes of one motion, in the order of frequency.

    Parameters
    ----------
    given
        The motion's mode names in frequency order (:data:`MOTION_MODES`).
    count
        How many modes the analysis assigned to the motion.
    each
        Modes per name: 1 for one blade (or a collective or differential group), 2 for
        a cyclic group (regressing and progressing).

    Returns
    -------
    list of str
        ``each`` of every name in turn; modes beyond ``each * len(given)`` are the
        second roots of overdamped pairs, the rigid blade's: they take its name.

    Examples
    --------
    >>> motion_names(("lag", "flexbeam chordwise"), 3, 1)
    ['lag', 'lag', 'flexbeam chordwise']
    """
    extra = max(0, count - each * len(given))
    names = [given[0]] * extra + [name for name in given for _ in range(each)]
    return names[:count]


#: Slices of the translations and the rotation angles in a blade coordinate vector.
TRANSLATION = slice(0, 3)
ROTATION = slice(3, 6)


@functools.lru_cache(maxsize=16)
def _gauss_legendre(n: int) -> tuple[Array, Array]:
    """Return the ``n``-point Gauss-Legendre nodes and weights on [-1, 1] (read-only)."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


@dataclass(frozen=True, slots=True, kw_only=True)
class BladeModel:
    """Configuration-derived constants of one blade, its flexbeam attachment and airloads.

    Built once per operating point by :meth:`from_config`; every stage function reads it.
    """

    blades: int  #: b [-]
    rotor_speed: float  #: Omega [rad/s]
    radius: float  #: R, shaft axis to blade tip [m]
    root_position: Array  #: r_O, flexbeam root in hub components [m]
    C_hub_root: Array  #: flexbeam root frame in hub components [-]
    tip_position0: Array  #: undeformed flexbeam tip P_0 in hub components [m]
    blade_angles: tuple[float, float, float]  #: (zeta_b, beta_b, theta_b) [rad]
    mass: float  #: m [kg]
    first_moment: Array  #: m (x_g, y_g, 0) in blade axes [kg m]
    inertia: Array  #: J_P in blade axes [kg m^2]
    blade_length: float  #: L [m]
    chord: float  #: c [m]
    twist: float  #: linear twist over the blade length, zero at 0.75 R [rad]
    aerodynamic_offset: float  #: aerodynamic center ahead of the pitch axis [m]
    air_density: float  #: rho [kg/m^3]
    lift_slope: float  #: a [1/rad]
    drag_coefficient: float  #: c_d0 [-]
    stations: Array  #: spanwise quadrature stations from the blade root [m]
    section_chord: Array  #: chord direction of each station's section, blade axes (G, 3) [-]
    section_normal: Array  #: normal direction of each station's section, blade axes (G, 3) [-]
    lift_weights: Array  #: quadrature weights of the lift (zero beyond the tip-loss station) [m]
    drag_weights: Array  #: quadrature weights of the profile drag [m]
    gravity: float  #: g [m/s^2]

    @classmethod
    def from_config(cls, cfg: Config) -> BladeModel:
        """Return the blade model of configuration ``cfg``.

        Parameters
        ----------
        cfg
            A validated :class:`bearingless.config.schema.Config`.

        Returns
        -------
        BladeModel
            Geometry, mass properties and quadrature of one blade.
        """
        fb, bl, ae = cfg.flexbeam, cfg.blade, cfg.aero
        C_hub_root = rotation_from_angles(fb.prelag, fb.precone, fb.pitch)
        root = np.array([cfg.rotor.hub_radius, 0.0, 0.0])
        tip0 = root + fb.length * C_hub_root[:, 0]
        xg, yg = bl.mass_center, bl.mass_offset
        J = np.array(
            [
                [bl.pitch_inertia, -bl.mass * xg * yg, 0.0],
                [-bl.mass * xg * yg, bl.flap_inertia, 0.0],
                [0.0, 0.0, bl.flap_inertia + bl.pitch_inertia],
            ]
        )
        radius = cfg.rotor.hub_radius + fb.length + bl.length
        x0 = ae.root_cutout
        # [H79] neglects tip loss; with B < 1 the lift stops at r = B R (Prandtl's
        # approximation), the profile drag does not.
        x_lift = min(bl.length, ae.tip_loss * radius - (radius - bl.length))
        nodes, weights = _gauss_legendre(cfg.solver.gauss_points)
        lift_x = x0 + 0.5 * (x_lift - x0) * (nodes + 1.0)
        drag_x = x0 + 0.5 * (bl.length - x0) * (nodes + 1.0)
        zeros = np.zeros_like(weights)
        stations = np.concatenate([lift_x, drag_x])
        # Linear twist, zero at 0.75 R, rotates each section about the blade axis.
        theta_tw = bl.twist * (radius - bl.length + stations - 0.75 * radius) / bl.length
        C_blade_sec = rot1(theta_tw)
        return cls(
            blades=cfg.rotor.blades,
            rotor_speed=cfg.rotor.speed_ratio * cfg.rotor.nominal_speed,
            radius=radius,
            root_position=root,
            C_hub_root=C_hub_root,
            tip_position0=tip0,
            blade_angles=(bl.prelag, bl.precone, bl.pitch),
            mass=bl.mass,
            first_moment=bl.mass * np.array([xg, yg, 0.0]),
            inertia=J,
            blade_length=bl.length,
            chord=bl.chord,
            twist=bl.twist,
            aerodynamic_offset=bl.aerodynamic_offset,
            air_density=ae.air_density,
            lift_slope=ae.lift_slope,
            drag_coefficient=ae.drag_coefficient,
            stations=stations,
            section_chord=C_blade_sec[:, :, 1].copy(),
            section_normal=C_blade_sec[:, :, 2].copy(),
            lift_weights=np.concatenate([0.5 * (x_lift - x0) * weights, zeros]),
            drag_weights=np.concatenate([zeros, 0.5 * (bl.length - x0) * weights]),
            gravity=cfg.analysis.gravity,
        )


@dataclass(frozen=True, slots=True)
class HubMotion:
    """Inertial motion of one blade's rotating hub frame, in that frame's components.

    Arrays broadcast against the batch axis of the blade state, shape ``(3,)`` or ``(n, 3)``.
    """

    velocity: Array  #: inertial velocity of the hub center [m/s]
    acceleration: Array  #: inertial acceleration of the hub center [m/s^2]
    angular_velocity: Array  #: inertial angular velocity of the hub frame [rad/s]
    angular_acceleration: Array  #: its inertial time derivative [rad/s^2]
    gravity: Array  #: gravitational acceleration [m/s^2]


def hover_hub(model: BladeModel) -> HubMotion:
    """Return the motion of a hub fixed in space, turning at ``Omega`` about ``+n3``.

    Parameters
    ----------
    model
        The blade model (rotor speed and gravity).

    Returns
    -------
    HubMotion
        Zero translation, ``omega = Omega n3``, gravity ``-g n3``.
    """
    zero = np.zeros(3)
    return HubMotion(
        velocity=zero,
        acceleration=zero,
        angular_velocity=np.array([0.0, 0.0, model.rotor_speed]),
        angular_acceleration=zero,
        gravity=np.array([0.0, 0.0, -model.gravity]),
    )


@dataclass(frozen=True, slots=True)
class BladePose:
    """Position, orientation and relative rates of a batch of blades (hub components)."""

    tip: Array  #: r_P, flexbeam tip (blade root), shape (n, 3) [m]
    tip_velocity: Array  #: dr_P/dt relative to the hub frame [m/s]
    tip_acceleration: Array  #: d2r_P/dt2 relative to the hub frame [m/s^2]
    C_el: Array  #: elastic tip rotation, shape (n, 3, 3) [-]
    C_hub_tip: Array  #: flexbeam tip frame [-]
    C_hub_blade: Array  #: blade frame [-]
    omega_rel: Array  #: angular velocity of the blade relative to the hub frame [rad/s]
    alpha_rel: Array  #: its time derivative in the hub frame [rad/s^2]
    H: Array  #: d(phi)/d(zeta, beta, theta), shape (n, 3, 3) [-]


def blade_pose(
    model: BladeModel, q: Array, qd: Array, qdd: Array, blade_pitch: Array | float | None = None
) -> BladePose:
    r"""Return the exact pose and relative rates of blades with coordinates ``q``.

    Parameters
    ----------
    model
        The blade model.
    q, qd, qdd
        Blade coordinates ``(u, v, w, zeta, beta, theta)`` and their time derivatives,
        shape ``(n, 6)`` [m, rad; /s; /s^2]; real or complex.
    blade_pitch
        Built-in blade pitch ``theta_b`` [rad] replacing the model's (case I trims with
        it); ``None`` keeps the model's. Shape ``()`` or ``(n,)``.

    Returns
    -------
    BladePose
        Batch of poses.

    Notes
    -----
    Relative angular velocity and acceleration (hub frame) of the [H79] sequence:

    .. math:: \omega_{rel} = H \dot a, \qquad
              \alpha_{rel} = H \ddot a + \dot H \dot a, \qquad a = (\zeta, \beta, \theta).
    """
    zeta, beta, theta = q[:, 3], q[:, 4], q[:, 5]
    zd, bd, td = qd[:, 3], qd[:, 4], qd[:, 5]
    C_el = rotation_from_angles(zeta, beta, theta)
    H = angular_velocity_matrix(zeta, beta, theta)
    zb, bb, tb = model.blade_angles
    if blade_pitch is not None:
        tb = blade_pitch  # type: ignore[assignment]
    C_tip_blade = rotation_from_angles(zb, bb, tb)
    C_hub_tip = C_el @ model.C_hub_root
    C_hub_blade = C_hub_tip @ C_tip_blade
    omega_rel = np.einsum("nij,nj->ni", H, qd[:, ROTATION])
    cz, sz, cb, sb = np.cos(zeta), np.sin(zeta), np.cos(beta), np.sin(beta)
    # dH/dt a_dot: the beta column turns with zeta, the theta column with zeta and beta.
    Hdot_ad = bd[:, None] * np.stack([cz * zd, sz * zd, 0.0 * zd], axis=-1) + td[:, None] * (
        np.stack(
            [-sz * cb * zd - cz * sb * bd, cz * cb * zd - sz * sb * bd, cb * bd],
            axis=-1,
        )
    )
    alpha_rel = np.einsum("nij,nj->ni", H, qdd[:, ROTATION]) + Hdot_ad
    return BladePose(
        tip=model.tip_position0 + q[:, TRANSLATION],
        tip_velocity=qd[:, TRANSLATION],
        tip_acceleration=qdd[:, TRANSLATION],
        C_el=C_el,
        C_hub_tip=C_hub_tip,
        C_hub_blade=C_hub_blade,
        omega_rel=omega_rel,
        alpha_rel=alpha_rel,
        H=H,
    )


def inertial_kinematics(pose: BladePose, hub: HubMotion) -> tuple[Array, Array, Array, Array]:
    r"""Return the inertial velocity and acceleration of ``P`` and the blade's inertial rates.

    Parameters
    ----------
    pose
        Blade poses (hub components).
    hub
        Motion of the hub frame.

    Returns
    -------
    v_P, a_P, omega_B, alpha_B
        Inertial velocity [m/s] and acceleration [m/s^2] of ``P``; inertial angular
        velocity [rad/s] and acceleration [rad/s^2] of the blade; hub components.

    Notes
    -----
    For a point at :math:`r` (hub components) in a frame turning at :math:`\omega_h`:

    .. math:: v = v_h + \omega_h \times r + \dot r, \qquad
              a = a_h + \alpha_h\times r + \omega_h\times(\omega_h\times r)
                  + 2\,\omega_h\times\dot r + \ddot r,

    and :math:`\omega_B = \omega_h + \omega_{rel}`,
    :math:`\alpha_B = \alpha_h + \alpha_{rel} + \omega_h\times\omega_{rel}`.
    """
    w_h, al_h = hub.angular_velocity, hub.angular_acceleration
    r, rd, rdd = pose.tip, pose.tip_velocity, pose.tip_acceleration
    w_h = np.broadcast_to(w_h, r.shape)
    v_P = hub.velocity + cross(w_h, r) + rd
    a_P = hub.acceleration + cross(al_h, r) + cross(w_h, cross(w_h, r)) + 2.0 * cross(w_h, rd) + rdd
    omega_B = w_h + pose.omega_rel
    alpha_B = al_h + pose.alpha_rel + cross(w_h, pose.omega_rel)
    return v_P, a_P, omega_B, alpha_B


def inertia_gravity_loads(
    model: BladeModel, pose: BladePose, hub: HubMotion
) -> tuple[Array, Array]:
    r"""Return the inertial plus gravitational force and moment about ``P`` on the blades.

    Parameters
    ----------
    model
        The blade model (mass properties).
    pose
        Blade poses.
    hub
        Motion of the hub frame (and gravity, hub components).

    Returns
    -------
    F, M
        Force [N] and moment about ``P`` [N m] on the blade, hub components, shape (n, 3).

    Notes
    -----
    D'Alembert's principle for a rigid body, [H79] "Generalized Forces", with
    :math:`\rho = C_{hub,blade}\, (x_g, y_g, 0)` and :math:`J = C J_P C^T`:

    .. math:: F = -m\,(a_P + \alpha_B\times\rho + \omega_B\times(\omega_B\times\rho)) + m g,

    .. math:: M = -(m\,\rho\times a_P + J\alpha_B + \omega_B\times J\omega_B)
              + \rho\times m g.
    """
    _, a_P, omega_B, alpha_B = inertial_kinematics(pose, hub)
    C = pose.C_hub_blade
    S = C @ model.first_moment  # m rho
    J = C @ model.inertia @ np.swapaxes(C, 1, 2)
    m = model.mass
    g = np.broadcast_to(hub.gravity, a_P.shape)
    F = -(m * a_P + cross(alpha_B, S) + cross(omega_B, cross(omega_B, S))) + m * g
    J_alpha = (J @ alpha_B[:, :, None])[:, :, 0]
    J_omega = (J @ omega_B[:, :, None])[:, :, 0]
    M = -(cross(S, a_P) + J_alpha + cross(omega_B, J_omega)) + cross(S, g)
    return F, M


def motion_energy(model: BladeModel, q: Array, blade_pitch: float | None = None) -> Array:
    r"""Return the kinetic-energy matrices of the blade's motions at the pose ``q``.

    Parameters
    ----------
    model
        The blade model (mass properties, built-in angles).
    q
        Blade coordinates ``(u, v, w, zeta, beta, theta)`` of the pose [m, rad], shape (6,).
    blade_pitch
        Built-in blade pitch ``theta_b`` replacing the model's (case I), or ``None``.

    Returns
    -------
    ndarray, shape (4, 6, 6)
        ``E_f`` [kg, kg m, kg m^2 by entry], real symmetric, one per motion of
        :data:`MOTIONS`, such that a rate ``qd`` of the coordinates has the kinetic
        energy (relative to the hub frame) :math:`T_f = \tfrac12\,\mathrm{Re}(\bar{\dot q}
        \cdot E_f \dot q)` in motion ``f`` and :math:`\sum_f E_f` is the blade's mass
        matrix of the relative motion (the :math:`T_2` of
        :func:`bearingless.simulate.energy.jacobi_integral`).

    Notes
    -----
    ``docs/theory.md``, "Mode names". The blade's velocity field is that of its center
    of mass :math:`c` and its angular velocity, :math:`2T = m|v_c|^2 + \omega\cdot J_c\omega`
    (König), with :math:`v_c = \dot r_P + \omega\times\rho` and :math:`J_c = J - m(|\rho|^2 I -
    \rho\rho^T)` (:math:`\rho, J` as in :func:`inertia_gravity_loads`). Both are resolved
    on the axes of the blade's span: :math:`a_1` along the span, :math:`a_2 = n_3\times
    a_1/|n_3\times a_1|` in the plane of rotation (toward the leading edge),
    :math:`a_3 = a_1\times a_2` out of it. Then

    .. math:: 2T_{lag} = m|v_{c2}|^2 + \mathrm{Re}(\bar\omega_3 (J_c\omega)_3), \quad
              2T_{flap} = m|v_{c3}|^2 + \mathrm{Re}(\bar\omega_2 (J_c\omega)_2),

    .. math:: 2T_{torsion} = \mathrm{Re}(\bar\omega_1 (J_c\omega)_1), \qquad
              2T_{axial} = m|v_{c1}|^2 .

    About the center of mass the thin plate's inertia is diagonal in blade axes, so
    the cross terms are those of the pitch alone (``I_theta`` small against
    ``I_beta``). Unlike shares of the coordinates, these do not depend on where the
    coordinates are measured from: the torsion mode's flap content counts as flap
    only in so far as the blade flaps.

    A compiled kernel (numba) evaluates these 3 x 3 and 6 x 6 products in loops: about
    2 us against some forty numpy calls (50-60 us) for every named mode set; the numpy
    products it replaced are the reference of its round-off in
    ``tests/rotor/test_motion_energy.py``.
    """
    q_ = np.asarray(q, dtype=np.float64)
    zb, bb, tb = model.blade_angles
    return _motion_energy(
        float(q_[3]),
        float(q_[4]),
        float(q_[5]),
        zb,
        bb,
        tb if blade_pitch is None else float(blade_pitch),
        model.C_hub_root,
        model.first_moment,
        model.inertia,
        model.mass,
    )


@jit
def _rotation(zeta: float, beta: float, theta: float) -> Array:
    """Return :func:`bearingless.frames.rotation_from_angles` of one pose (compiled)."""
    cz, sz = math.cos(zeta), math.sin(zeta)
    cb, sb = math.cos(beta), math.sin(beta)
    ct, st = math.cos(theta), math.sin(theta)
    R = np.empty((3, 3))
    R[0, 0], R[0, 1], R[0, 2] = cz * cb, -sz * ct - cz * sb * st, sz * st - cz * sb * ct
    R[1, 0], R[1, 1], R[1, 2] = sz * cb, cz * ct - sz * sb * st, -cz * st - sz * sb * ct
    R[2, 0], R[2, 1], R[2, 2] = sb, cb * st, cb * ct
    return R


@jit
def _product(X: Array, Y: Array, transpose: bool) -> Array:
    """Return ``X @ Y`` (``X @ Y.T`` with ``transpose``) of small real matrices (compiled)."""
    n, k = X.shape
    m = Y.shape[0] if transpose else Y.shape[1]
    Z = np.zeros((n, m))
    for i in range(n):
        for j in range(m):
            acc = 0.0
            for r in range(k):
                acc += X[i, r] * (Y[j, r] if transpose else Y[r, j])
            Z[i, j] = acc
    return Z


@jit
def _motion_energy(
    zeta: float,
    beta: float,
    theta: float,
    zeta_b: float,
    beta_b: float,
    theta_b: float,
    C_hub_root: Array,
    first_moment: Array,
    inertia: Array,
    m: float,
) -> Array:
    """Return :func:`motion_energy` from the pose angles and the mass properties (compiled).

    The formulas of :func:`motion_energy`'s Notes with loops over the 3 x 3 and 3 x 6
    matrices instead of some forty numpy calls on them (the products summed in
    another order than BLAS's: the same numbers to round-off). Scalar loops only: numba
    compiles array expressions and slice assignments many times slower.
    """
    C_hub_tip = _product(_rotation(zeta, beta, theta), C_hub_root, False)
    C = _product(C_hub_tip, _rotation(zeta_b, beta_b, theta_b), False)
    # omega per unit angle rate (frames.angular_velocity_matrix)
    cz, sz = math.cos(zeta), math.sin(zeta)
    cb, sb = math.cos(beta), math.sin(beta)
    H = np.zeros((3, 3))
    H[0, 1], H[0, 2] = sz, cz * cb
    H[1, 1], H[1, 2] = -cz, sz * cb
    H[2, 0], H[2, 2] = 1.0, sb
    rho = np.zeros(3)
    for i in range(3):
        rho[i] = (
            C[i, 0] * first_moment[0] + C[i, 1] * first_moment[1] + C[i, 2] * first_moment[2]
        ) / m
    rr = rho[0] * rho[0] + rho[1] * rho[1] + rho[2] * rho[2]
    J_c = _product(_product(C, inertia, False), C, True)
    for i in range(3):
        for j in range(3):
            J_c[i, j] -= m * ((rr if i == j else 0.0) - rho[i] * rho[j])
    # rows a_1 (span), a_2 = n_3 x a_1 / |n_3 x a_1|, a_3 = a_1 x a_2 (hub components)
    A = np.zeros((3, 3))
    h = math.hypot(C[0, 0], C[1, 0])
    A[0, 0], A[0, 1], A[0, 2] = C[0, 0], C[1, 0], C[2, 0]
    A[1, 0], A[1, 1], A[1, 2] = -C[1, 0] / h, C[0, 0] / h, 0.0
    A[2, 0] = A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]
    A[2, 1] = A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]
    A[2, 2] = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    # per unit rate of each coordinate: omega = (0 | H), v_c = v_P + omega x rho = (I | -[rho]x H)
    rho_x = np.zeros((3, 3))
    rho_x[0, 1], rho_x[0, 2] = -rho[2], rho[1]
    rho_x[1, 0], rho_x[1, 2] = rho[2], -rho[0]
    rho_x[2, 0], rho_x[2, 1] = -rho[1], rho[0]
    rho_x_H = _product(rho_x, H, False)
    V = np.zeros((3, 6))
    W = np.zeros((3, 6))
    for i in range(3):
        V[i, i] = 1.0
        for j in range(3):
            V[i, 3 + j] = -rho_x_H[i, j]
            W[i, 3 + j] = H[i, j]
    Va, Wa = _product(A, V, False), _product(A, W, False)
    J_a = _product(_product(A, J_c, False), A, True)  # J_c on the span axes
    JWa = _product(J_a, Wa, False)
    E = np.zeros((4, 6, 6))  # the motions of MOTIONS
    for a in range(6):
        for b in range(6):
            # translation of the center of mass along a_i, rotation about a_i (symmetrized)
            t0 = m * (Va[0, a] * Va[0, b])
            t1 = m * (Va[1, a] * Va[1, b])
            t2 = m * (Va[2, a] * Va[2, b])
            r0 = 0.5 * (Wa[0, a] * JWa[0, b] + Wa[0, b] * JWa[0, a])
            r1 = 0.5 * (Wa[1, a] * JWa[1, b] + Wa[1, b] * JWa[1, a])
            r2 = 0.5 * (Wa[2, a] * JWa[2, b] + Wa[2, b] * JWa[2, a])
            E[0, a, b] = t1 + r2
            E[1, a, b] = t2 + r1
            E[2, a, b] = r0
            E[3, a, b] = t0
    return E


def name_blade_modes(modes: Modes, energy: Array, inflow: tuple[str, float] | None = None) -> Modes:
    """Return the modes of one blade named by the motion that carries their kinetic energy.

    Parameters
    ----------
    modes
        Modes in the blade coordinates :data:`BLADE_DOFS` (hover eigenvalues or the
        dominant harmonics of Floquet exponents), with the collective inflow state
        ``nu_0`` after them when ``inflow`` is given.
    energy
        The blade's kinetic-energy matrices at the pose, shape (4, 6, 6)
        (:func:`motion_energy`).
    inflow
        ``(label, energy)`` of the inflow state: its mode label and the kinetic energy
        of the air moving with it [J per unit state squared], or ``None`` without one.

    Returns
    -------
    Modes
        The same modes, labelled and with their shares (``motion_names``, ``motion``).

    Notes
    -----
    ``docs/theory.md`` 10.1: the shares of :func:`bearingless.linear.motion_shares`,
    the slots of :data:`MOTION_MODES` filled by :func:`bearingless.linear.assign_motions`
    (the inflow state's modes those left over), and within a motion the modes in the
    order of ``|s|`` (:func:`motion_names`).
    """
    n = len(modes.dof_names)
    names = list(MOTIONS)
    capacity: list[int | None] = list(_CAPACITY)
    if inflow is None and n == energy.shape[-1]:
        E = energy
    else:
        E = np.zeros((len(names) + (inflow is not None), n, n))
        E[: len(names), :6, :6] = energy
    if inflow is not None:
        E[-1, 6, 6] = inflow[1]
        names.append(inflow[0])
        capacity.append(None)
    states = None if inflow is None else [name == inflow[0] for name in names]
    shares = motion_shares(modes.vectors, E, modes.eigenvalues, states)
    which = assign_motions(shares, capacity).tolist()
    members: list[list[int]] = [[] for _ in names]
    for j, f in enumerate(which):
        members[f].append(j)
    raw = [""] * len(modes)
    size = np.abs(modes.eigenvalues).tolist()
    for motion, group in zip(names, members, strict=True):
        if len(group) > 1:
            group.sort(key=lambda j: (size[j], j))
        given = MOTION_MODES.get(motion, (motion,))
        if len(group) > len(given):  # the second roots of overdamped pairs
            given = tuple(motion_names(given, len(group), 1))
        for j, name in zip(group, given, strict=False):  # (given[: len(group)])
            raw[j] = name
    shares.setflags(write=False)  # motion_shares' own array
    return Modes(
        eigenvalues=modes.eigenvalues,
        vectors=modes.vectors,
        participation=modes.participation,
        dof_names=modes.dof_names,
        weights=modes.weights,
        labels=number_duplicates(raw),
        rotor_speed=modes.rotor_speed,
        motion_names=tuple(names),
        motion=shares,
    )


#: The number of modes of each motion of :data:`MOTIONS` (:data:`MOTION_MODES`).
_CAPACITY: tuple[int, ...] = tuple(len(MOTION_MODES[m]) for m in MOTIONS)
