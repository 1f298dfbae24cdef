r"""Initial states of a simulation: a mode of the eigen-analysis, or coordinate rates.

``docs/simulation.md``, "Disturbances". Blades that differ start from the Floquet
solution of the simulation model's own linearization (:func:`periodic_system`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.integrate
import scipy.linalg
from numpy.typing import NDArray

from ..coupled import BODY_DOFS, inverse_multiblade_matrix, multiblade_derivatives, multiblade_names
from ..errors import ConvergenceError
from ..rotor import BLADE_DOFS, INFLOW_DOFS
from .flexbeams import flexbeams_at_pose, solve_flexbeams
from .model import derivatives, inflow_rate_factor, momentum_loading
from .system import SimulationModel, State, is_angle

if TYPE_CHECKING:
    from ..linear import Modes

__all__ = [
    "Disturbance",
    "mode_disturbance",
    "orbit_system",
    "periodic_system",
    "rate_disturbance",
]

Array = NDArray[Any]

#: Steps per revolution of the monodromy matrix about the orbit (fourth-order Magnus,
#: :func:`_orbit_floquet_start`). Measured at mu = 0.3 (nominal): the lag exponent's
#: sigma from the multiplier is 0.244216 1/s at 64 steps, 0.244190 at 128, 0.244190 at
#: 256 (Hill's method on the analysis' linearization: 0.244219); the start's vector
#: moves by 2e-3 of the amplitude from 64 to 128 steps (the reverse-flow kink of the
#: orbit's airloads slows the order), which puts a share of that size of other modes
#: into the start. One second for the 128 evaluations of the Jacobian.
MONODROMY_STEPS = 64


@dataclass(frozen=True, slots=True)
class Disturbance:
    """Initial departure from the equilibrium (rotating frame, all simulated blades)."""

    q: Array  #: blade coordinates minus their equilibrium values (n_blades, 6) [m, rad]
    qd: Array  #: blade rates (n_blades, 6) [m/s, rad/s]
    z: Array  #: body coordinates, all four (4,) [m, rad]
    zd: Array  #: body rates (4,) [m/s, rad/s]
    description: str  #: what was disturbed, for reports
    psi0: float = 0.0  #: azimuth of blade 1 at t = 0 [rad]
    #: inflow states (nu_0, nu_c, nu_s) (3,) [-]; zero (the equilibrium inflow) unless
    #: a mode of a dynamic-inflow analysis carries them
    nu: Array = field(default_factory=lambda: np.zeros(3))


def _split_inflow(
    model: SimulationModel, x: Array, names: Sequence[str]
) -> tuple[Array, tuple[str, ...], Array]:
    """Return the mode's coordinates without its inflow states, their names, and ``nu``.

    The inflow states of a dynamic-inflow analysis are fixed-frame coordinates, the
    same in the simulation; a mode of a frozen-inflow analysis leaves them at zero.
    """
    nu = np.zeros(3)
    keep = [i for i, name in enumerate(names) if name not in INFLOW_DOFS]
    for i, name in enumerate(names):
        if name in INFLOW_DOFS:
            if name not in model.inflow_dofs:
                raise ValueError(
                    f"mode coordinate {name!r}: the simulation model has the inflow states "
                    f"{model.inflow_dofs} (inflow model {model.inflow.kind!r}); analyse "
                    "the configuration that is simulated"
                )
            nu[INFLOW_DOFS.index(name)] = x[i]
    return x[keep], tuple(names[i] for i in keep), nu


def _fixed_frame_to_rotating(
    model: SimulationModel, x: Array, xd: Array, names: Sequence[str], psi0: float
) -> tuple[Array, Array, Array, Array]:
    """Map fixed-frame (multiblade + body) displacement and rate to rotating blades."""
    b, nb = model.blades, model.n_blades
    mb = multiblade_names(BLADE_DOFS, b)
    if nb != b or tuple(names[: len(mb)]) != mb:
        raise ValueError(
            f"mode coordinates {tuple(names[:4])}...: expected multiblade names "
            f"{mb[:4]}... of a {b}-bladed coupled model (analysis.case = {model.case!r})"
        )
    T, dT, _ = multiblade_derivatives(psi0, b, 6)
    Omega = model.rotor_speed
    q = (T @ x[: 6 * b]).reshape(b, 6)
    qd = (T @ xd[: 6 * b] + Omega * dT @ x[: 6 * b]).reshape(b, 6)
    z, zd = np.zeros(4), np.zeros(4)
    for name, xi, xdi in zip(names[6 * b :], x[6 * b :], xd[6 * b :], strict=True):
        z[BODY_DOFS.index(name)], zd[BODY_DOFS.index(name)] = xi, xdi
    return q, qd, z, zd


def mode_disturbance(
    model: SimulationModel,
    modes: Modes,
    mode: int | str,
    amplitude: float,
    *,
    psi0: float = 0.0,
) -> Disturbance:
    r"""Return the initial state of one mode of the eigen-analysis, at a given amplitude.

    Parameters
    ----------
    model
        The simulation model.
    modes
        Modes of the same configuration (``analyze(cfg).modes``): rotating-frame blade
        coordinates (hub fixed) or multiblade and body coordinates (coupled; also the
        dominant-harmonic vectors of a Floquet analysis).
    mode
        Index into ``modes`` or a label (``"lag"``, ``"regressing lag"``).
    amplitude
        Largest angle of the mode's displacement vector, blade (in the frame of the
        modes) or body [rad].
    psi0
        Azimuth of blade 1 at ``t = 0`` [rad].

    Returns
    -------
    Disturbance
        :math:`x_0 = \mathrm{Re}(a v)`, :math:`\dot x_0 = \mathrm{Re}(a s v)` (the
        inflow states, first order, take their part of :math:`x_0`), mapped to
        the rotating blades by :math:`q = T(\psi_0) x`, :math:`\dot q = T\dot x + \Omega
        T' x` (:func:`bearingless.coupled.multiblade.multiblade_derivatives`) for fixed-frame
        modes: the start of the linear system's free motion in that mode alone. In
        forward flight (and for blades that differ) the mode is a Floquet mode whose
        vector holds one harmonic only; the start is then the state at ``psi0`` of the
        whole Floquet solution, all harmonics (:func:`orbit_system`).

    Raises
    ------
    ValueError
        An unknown label, an index out of range, or modes of another kind of model.
    """
    labels = modes.labels
    if isinstance(mode, str):
        if mode not in labels:
            raise ValueError(f"mode {mode!r}: not a mode label; expected one of {list(labels)}")
        j = labels.index(mode)
    else:
        j = int(mode)
        if not -len(labels) <= j < len(labels):
            raise ValueError(f"mode = {j}: out of range for {len(labels)} modes")
    names = modes.dof_names
    v = modes.vectors[:, j]
    s = complex(modes.eigenvalues[j])
    if model.flight is not None:
        q, qd, z, zd, nu = _orbit_floquet_start(model, s, amplitude, psi0)
    elif len({id(rotor) for rotor in model.rotors}) > 1:
        q, qd, z, zd, nu = _floquet_start(model, s, amplitude, psi0)
    else:
        peak = max((abs(v[i]) for i, n in enumerate(names) if is_angle(n)), default=0.0)
        a = amplitude / (peak or float(np.max(np.abs(v))))
        x, names, nu = _split_inflow(model, (a * v).real, names)
        xd, _, _ = _split_inflow(model, (a * s * v).real, modes.dof_names)
        if tuple(names) == BLADE_DOFS:
            if model.n_blades != 1:
                raise ValueError(
                    f"modes of one blade (coordinates {BLADE_DOFS}) for a model of "
                    f"{model.n_blades} blades: use the modes of analysis.case = {model.case!r}"
                )
            q, qd, z, zd = x[None, :], xd[None, :], np.zeros(4), np.zeros(4)
        else:
            q, qd, z, zd = _fixed_frame_to_rotating(model, x, xd, names, psi0)
    label = labels[j]
    return Disturbance(
        q=q,
        qd=qd,
        z=z,
        zd=zd,
        description=f"mode {label!r}, amplitude {amplitude:g} rad",
        psi0=psi0,
        nu=nu,
    )


def periodic_system(model: SimulationModel, psi0: float) -> Callable[[float], Array]:
    """Return ``t -> J(t)``, the state matrix of the linearization about the equilibrium.

    The loads depend on the azimuth through ``R3(psi_k)`` only, so that ``M, C, K`` are
    trigonometric polynomials of degree 2 in ``psi`` (:mod:`bearingless.coupled.stability`): eight
    samples give them exactly, and ``J = [[0, I], [-M^-1 K, -M^-1 C]]`` follows. With
    inflow states, the derivatives of the inflow loading (degree 2 as well: a blade
    load turned by ``R3(psi_k)``, of inflow turned by it) give the inflow rows
    ``Omega/(S R M) (dl - S R G)`` and the blade rows gain ``-M^-1 K_x,nu``.
    """
    N, nb = model.size, model.n_blades
    n_nu = len(model.inflow_dofs)
    n_psi = 8
    q_eq = np.tile(model.equilibrium.q, (nb, 1))
    flex = flexbeams_at_pose(model, q_eq, (model.equilibrium.flexbeam,) * nb)
    zero6, zero4 = np.zeros_like(q_eq), np.zeros(4)
    eq_state = State(q_eq, zero6, zero6, zero4, zero4, zero4)
    samples = []
    for psi in 2.0 * np.pi * np.arange(n_psi) / n_psi:
        _, A = derivatives(model, psi, eq_state, flex, ("qdd", "zdd"))
        _, KC = derivatives(model, psi, eq_state, flex, ("q", "z", "qd", "zd", "nu"))
        samples.append(np.concatenate([A, KC], axis=1))
    coef = np.fft.rfft(np.array(samples), axis=0) / n_psi
    harmonics = np.arange(coef.shape[0])
    weight = np.where((harmonics == 0) | (harmonics == n_psi // 2), 1.0, 2.0)
    Omega = model.rotor_speed

    n = 2 * N + n_nu
    gain = momentum_loading(model, np.zeros(3))[1] if n_nu else np.zeros((0, 0))
    rate = inflow_rate_factor(model) if n_nu else np.zeros(0)

    def J(t: float) -> Array:
        AKC = np.einsum("h,hij->ij", weight * np.exp(1j * harmonics * (psi0 + Omega * t)), coef)
        AKC = AKC.real
        out = np.zeros((n, n))
        out[:N, N : 2 * N] = np.eye(N)
        out[N : 2 * N] = -np.linalg.solve(AKC[:N, :N], AKC[:N, N:])
        if n_nu:
            dl = AKC[N:, N:].copy()
            dl[:, 2 * N :] -= gain
            out[2 * N :] = rate[:, None] * dl
        return out

    return J


def _floquet_start(
    model: SimulationModel, s: complex, amplitude: float, psi0: float
) -> tuple[Array, Array, Array, Array, Array]:
    r"""Return the state of a Floquet solution at ``t = 0`` for the exponent nearest ``s``.

    The monodromy matrix :math:`\Phi(T)` of the linearization (DOP853, ``rtol =
    1e-10``), its eigenvector for the multiplier nearest :math:`e^{sT}`, scaled so that
    its largest fixed-frame angle is ``amplitude`` and real. A Floquet mode's
    fixed-frame vector (one harmonic of the periodic solution) would excite the other
    modes through the harmonics it leaves out; this start excites the one mode alone.
    """
    J = periodic_system(model, psi0)
    n = 2 * model.size + len(model.inflow_dofs)
    period = 2.0 * np.pi / model.rotor_speed
    sol = scipy.integrate.solve_ivp(
        lambda t, x: (J(t) @ x.reshape(n, n)).ravel(), (0.0, period), np.eye(n).ravel(),
        method="DOP853", rtol=1e-10, atol=1e-12,
    )  # fmt: skip
    if sol.status != 0:
        raise ConvergenceError(f"monodromy matrix: {sol.message}")
    mu, V = np.linalg.eig(sol.y[:, -1].reshape(n, n))
    v = V[:, int(np.argmin(np.abs(mu - np.exp(s * period))))]
    b, N = model.blades, model.size
    fixed = np.r_[inverse_multiblade_matrix(psi0, b, 6) @ v[: 6 * b], v[6 * b : N]]
    names = multiblade_names(BLADE_DOFS, b) + model.body_dofs
    angles = [i for i, name in enumerate(names) if is_angle(name)]
    i_peak = angles[int(np.argmax(np.abs(fixed[angles])))]
    x = (amplitude * v * abs(fixed[i_peak]) / fixed[i_peak] / abs(fixed[i_peak])).real
    z, zd = np.zeros(4), np.zeros(4)
    z[model.body.active], zd[model.body.active] = x[6 * b : N], x[N + 6 * b : 2 * N]
    nu = np.zeros(3)
    nu[model.inflow_active] = x[2 * N :]
    return x[: 6 * b].reshape(b, 6), x[N : N + 6 * b].reshape(b, 6), z, zd, nu


def orbit_system(model: SimulationModel, psi0: float) -> Callable[[float], Array]:
    r"""Return ``t -> J(t)``, the state matrix of the linearization about the periodic orbit.

    Parameters
    ----------
    model
        A simulation model in forward flight (:attr:`SimulationModel.flight`).
    psi0
        Azimuth of the blade at ``t = 0`` [rad].

    Returns
    -------
    callable
        ``J(t)``, shape (2 N, 2 N) [1/s, 1/s^2]: the Jacobian of the departures
        ``y = (q - q_p, qd - qd_p)`` from the orbit at ``y = 0``,
        :math:`J = [[0, I], [-A^{-1} D_q, -A^{-1} D_{\dot q}]]`, ``A`` the derivative
        of the residual in the accelerations and ``D`` in the coordinates and rates
        (complex steps of :func:`bearingless.simulate.model.derivatives`, the exact
        flexbeam tangent), at the orbit's pose, rates and accelerations at
        :math:`\psi = \psi_0 + \Omega t`: the simulator's own linearization, the
        Jacobian :class:`bearingless.simulate.run.Integrand` integrates with.

    Raises
    ------
    ValueError
        For a model in hover.
    """
    flight = model.flight
    if flight is None:
        raise ValueError("orbit_system: a model in forward flight (flight.advance_ratio > 0)")
    N, Omega = model.size, model.rotor_speed
    n_psi = flight.azimuths.size
    zero4 = np.zeros(4)

    def J(t: float) -> Array:
        psi = psi0 + Omega * t
        q, qd, qdd = (x[0][None, :] for x in model.orbit(np.array([psi])))
        j = round(psi / (2.0 * np.pi) * n_psi) % n_psi  # nearest collocation solution
        flex = solve_flexbeams(model, q, (flight.flexbeam[j],))
        state = State(q, qd, qdd, zero4, zero4, zero4)
        _, A = derivatives(model, psi, state, flex, ("qdd", "zdd"))
        _, D = derivatives(model, psi, state, flex, ("q", "z", "qd", "zd"))
        out = np.zeros((2 * N, 2 * N))
        out[:N, N:] = np.eye(N)
        out[N:] = -np.linalg.solve(A[:N], D[:N])
        return out

    return J


def _orbit_floquet_start(
    model: SimulationModel, s: complex, amplitude: float, psi0: float
) -> tuple[Array, Array, Array, Array, Array]:
    r"""Return the departure from the orbit at ``t = 0`` of the Floquet solution nearest ``s``.

    The monodromy matrix :math:`\Phi(T)` of :func:`orbit_system` and its eigenvector
    for the multiplier nearest :math:`e^{sT}`: the state at :math:`\psi_0` of the
    Floquet solution :math:`x(t) = e^{st} p(t)` with all its harmonics, :math:`x(0) =
    \sum_m x_m`, :math:`\dot x(0) = \sum_m (s + i m\Omega) x_m` of Hill's eigenvector,
    of which the modes keep the dominant harmonic only. Scaled so that its largest
    angle is ``amplitude`` and real there; the real part is the start. From the
    dominant harmonic alone the mode's other harmonics are missing and the other
    modes make them up (measured at mu = 0.3: 3.5 % on sigma).

    :math:`\Phi(T)` is the product over :data:`MONODROMY_STEPS` steps of the
    fourth-order Magnus integrator, :math:`\exp(\tfrac h2 (J_1 + J_2) + \tfrac{\sqrt3}{12}
    h^2 [J_2, J_1])`, :math:`J_{1,2}` at the two Gauss points of the step (Blanes,
    Casas, Oteo & Ros, "The Magnus expansion and some of its applications", Physics
    Reports 470, 2009, section 5): exact for a constant ``J`` whatever the step, so
    that the flexbeam translation modes (13-80 per rev) do not limit it as they limit
    an explicit method (DOP853 took 17 000 evaluations, 80 s, at mu = 0.3).
    """
    J = orbit_system(model, psi0)
    n = 2 * model.size
    h = 2.0 * np.pi / model.rotor_speed / MONODROMY_STEPS
    gauss = (0.5 - np.sqrt(3.0) / 6.0, 0.5 + np.sqrt(3.0) / 6.0)
    Phi = np.eye(n)
    for k in range(MONODROMY_STEPS):
        J1, J2 = (J(h * (k + c)) for c in gauss)
        step = 0.5 * h * (J1 + J2) + np.sqrt(3.0) / 12.0 * h**2 * (J2 @ J1 - J1 @ J2)
        Phi = scipy.linalg.expm(step) @ Phi
    period = MONODROMY_STEPS * h
    mu, V = np.linalg.eig(Phi)
    v = V[:, int(np.argmin(np.abs(mu - np.exp(s * period))))]
    angles = [i for i, name in enumerate(BLADE_DOFS) if is_angle(name)]
    i_peak = angles[int(np.argmax(np.abs(v[angles])))]
    x = (amplitude * v / v[i_peak]).real
    N = model.size
    return x[None, :N], x[None, N:], np.zeros(4), np.zeros(4), np.zeros(3)


def rate_disturbance(
    model: SimulationModel, rates: Mapping[str, float], *, psi0: float = 0.0
) -> Disturbance:
    """Return an initial state at the equilibrium with given coordinate rates.

    Parameters
    ----------
    model
        The simulation model.
    rates
        Rate per coordinate [m/s, rad/s]: rotating blade coordinates (``"zeta[2]"``;
        ``"zeta"`` for the single hub-fixed blade), multiblade coordinates
        (``"zeta_1c"``: mapped to the blades at ``psi0``) or body coordinates
        (``"roll"``).
    psi0
        Azimuth of blade 1 at ``t = 0`` [rad].

    Returns
    -------
    Disturbance
        Zero displacement, the given rates.

    Raises
    ------
    ValueError
        An unknown coordinate name (the message lists the valid ones).
    """
    nb, b = model.n_blades, model.blades
    qd, zd = np.zeros((nb, 6)), np.zeros(4)
    rotating = model.dofs[: 6 * nb]
    mb = multiblade_names(BLADE_DOFS, b) if nb == b else ()
    single = [f"{dof}[1]" for dof in BLADE_DOFS]  # the hub-fixed blade is blade 1
    x_fixed = np.zeros(6 * b)
    for name, value in rates.items():
        if name in rotating:
            i = rotating.index(name)
            qd[i // 6, i % 6] += value
        elif nb == 1 and name in single:
            qd[0, single.index(name)] += value
        elif name in mb:
            x_fixed[mb.index(name)] += value
        elif name in model.body_dofs:
            zd[BODY_DOFS.index(name)] += value
        else:
            valid = list(rotating) + list(mb) + list(model.body_dofs)
            raise ValueError(f"coordinate {name!r}: unknown; expected one of {valid}")
    if nb == b:
        qd += (multiblade_derivatives(psi0, b, 6)[0] @ x_fixed).reshape(b, 6)
    text = ", ".join(f"d({n})/dt = {v:g}" for n, v in rates.items())
    return Disturbance(
        q=np.zeros((nb, 6)), qd=qd, z=np.zeros(4), zd=zd, description=text, psi0=psi0
    )
