r"""The simulated system and the layout of its state.

As ``docs/simulation.md``, "What is integrated": :class:`SimulationModel` holds the
simulated blades (each with its own control system and lag damper), the body, the
hover equilibrium they start from and the inflow model, and defines the order of the
coordinates: the six ``(u, v, w, zeta, beta, theta)`` of [H79] "Generalized Forces"
per blade, blade-major, then the active body coordinates, then (first order) the
simulated inflow states. The hub-fixed case simulates blade 1 alone, on a hub turning
at ``Omega`` (in forward flight, ``flight.advance_ratio > 0``, on the hub of
:func:`bearingless.hub_fixed.flight_hub`, with the control input and the inflow of the
periodic equilibrium, :attr:`SimulationModel.flight`); the coupled cases all ``b``
blades. :class:`State` is one instantaneous state in the arrays of the residual of
:mod:`bearingless.simulate.model`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..config import Config
from ..coupled import BodyModel, RotorBodyModel, rotating_names, steady_torque, trim_target
from ..errors import ConfigError, NotImplementedAnalysisError
from ..hub_fixed import (
    Equilibrium,
    PeriodicEquilibrium,
    RotorModel,
    solve_equilibrium,
    solve_periodic_equilibrium,
)
from ..rotor import BLADE_DOFS, INFLOW_DOFS, InflowModel

__all__ = [
    "ANGLE_COORDINATES",
    "SimulationModel",
    "State",
    "check_forward_flight",
    "is_angle",
    "make_state",
    "simulation_model",
]

#: Coordinates measured in radians: blade lead, flap and pitch (``zeta_1``, ``beta_c``,
#: ``theta[2]``, ...) and body roll and pitch; the others are lengths or nondimensional.
ANGLE_COORDINATES = ("zeta", "beta", "theta", "roll", "pitch")


def is_angle(name: str) -> bool:
    """Return whether the coordinate ``name`` is an angle (its root in :data:`ANGLE_COORDINATES`).

    Parameters
    ----------
    name
        A coordinate name of the simulation, e.g. ``"zeta_1c"``, ``"theta[2]"``, ``"X"``.

    Returns
    -------
    bool
        True for an angle [rad].
    """
    return name.split("_")[0].split("[")[0] in ANGLE_COORDINATES


Array = NDArray[Any]


@dataclass(frozen=True, slots=True)
class SimulationModel:
    """The simulated blades and body, and the equilibrium they start from."""

    rotors: tuple[RotorModel, ...]  #: per simulated blade (own control and damper)
    numbers: tuple[int, ...]  #: blade numbers 1..b of the simulated blades
    azimuths: Array  #: azimuth of each simulated blade from blade 1 [rad]
    blades: int  #: b, blades of the rotor [-]
    body: BodyModel  #: body with its active coordinates (none for the hub-fixed blade)
    equilibrium: Equilibrium  #: hover equilibrium: blade state, control input, inflow
    steady_torque: float  #: rotor torque reacted in the body [N m]
    case: str  #: ``analysis.case``
    inflow: InflowModel  #: the inflow model ("frozen" or "dynamic")
    #: forward flight of the hub-fixed blade (``flight.advance_ratio > 0``): the periodic
    #: equilibrium whose hub motion, control input c(psi) and frozen inflow are simulated
    #: and whose orbit the departures are measured from; None in hover
    flight: PeriodicEquilibrium | None = None

    def orbit(self, psi: Array) -> tuple[Array, Array, Array]:
        r"""Return the blade's periodic orbit and its rates at azimuths ``psi``.

        Parameters
        ----------
        psi
            Azimuths of blade 1, shape (n,) [rad].

        Returns
        -------
        q, qd, qdd
            Shape (n, 6) [m, rad; /s; /s^2]: in forward flight the trigonometric
            interpolant of :attr:`flight`'s harmonics and its time derivatives
            (:math:`\dot q = \Omega\,dq/d\psi`); in hover the equilibrium and zeros.
        """
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        if self.flight is None:
            q = np.tile(self.equilibrium.q, (psi.size, 1))
            return q, np.zeros_like(q), np.zeros_like(q)
        return self.flight.orbit(psi, self.rotor_speed)

    @property
    def rotor(self) -> RotorModel:
        """The nominal rotor model (blade 1's, with the working lag damper)."""
        return self.rotors[0]

    @property
    def rotor_speed(self) -> float:
        """Omega [rad/s]."""
        return float(self.rotors[0].blade.rotor_speed)

    @property
    def n_blades(self) -> int:
        """Number of simulated blades (1 for the hub-fixed blade, else ``b``)."""
        return len(self.rotors)

    @property
    def body_dofs(self) -> tuple[str, ...]:
        """Active body coordinates."""
        return self.body.dofs

    @property
    def dofs(self) -> tuple[str, ...]:
        """Rotating-frame coordinate names: ``zeta[1]`` ... per blade, then the body."""
        if self.n_blades == 1:
            return BLADE_DOFS + self.body_dofs
        return rotating_names(BLADE_DOFS, self.n_blades) + self.body_dofs

    @property
    def size(self) -> int:
        """Number of second-order coordinates ``6 n_blades + n_body``."""
        return 6 * self.n_blades + len(self.body_dofs)

    @property
    def inflow_active(self) -> Array:
        """Indices into ``(nu_0, nu_c, nu_s)`` of the inflow states simulated.

        None for frozen inflow; ``nu_0`` alone for the hub-fixed blade (one of ``b``
        moving collectively, as in :func:`bearingless.rotor.inflow.hub_fixed_inflow`); all
        three for the coupled rotor.
        """
        if not self.inflow.has_states:
            return np.zeros(0, dtype=np.intp)
        return np.arange(1 if self.n_blades == 1 else 3, dtype=np.intp)

    @property
    def inflow_dofs(self) -> tuple[str, ...]:
        """Names of the simulated inflow states (first order, fixed frame)."""
        return tuple(INFLOW_DOFS[i] for i in self.inflow_active)


def simulation_model(
    cfg: Config,
    equilibrium: Equilibrium | None = None,
    *,
    flight: PeriodicEquilibrium | None = None,
) -> SimulationModel:
    """Return the simulation model of configuration ``cfg``.

    Parameters
    ----------
    cfg
        A validated :class:`bearingless.config.schema.Config`; ``analysis.case`` selects the
        hub-fixed blade (one blade, no body) or the coupled rotor-body system (all
        ``b`` blades, ``lag_damper.inoperative`` blades without damper).
    equilibrium
        The hover equilibrium (e.g. ``analyze(cfg).equilibrium``); solved here when
        ``None``, with the target of :func:`bearingless.analysis.analyze`. In forward
        flight the periodic equilibrium's mean state by default.
    flight
        Forward flight of the hub-fixed blade (``flight.advance_ratio > 0``): its
        periodic equilibrium (``analyze(cfg).flight``); solved here when ``None``
        (:func:`bearingless.hub_fixed.solve_periodic_equilibrium`). Ignored in hover.

    Returns
    -------
    SimulationModel
        Blades, body, equilibrium and inflow model.

    Raises
    ------
    NotImplementedAnalysisError
        For ``aero.inflow = "quasi_static"`` or dynamic inflow without apparent mass:
        algebraic inflow states, which the integrator of ODEs does not carry.
    ConfigError
        Forward flight (``flight.advance_ratio > 0``) other than of the hub-fixed blade
        with frozen inflow, or a ``flight`` solved for another rotor model.
    """
    mu = cfg.flight.advance_ratio
    if mu > 0.0:
        check_forward_flight(cfg)
    rb = RotorBodyModel.from_config(cfg)
    if rb.inflow.kind == "quasi_static" or (
        rb.inflow.has_states and np.min(rb.inflow.apparent_mass) <= 0.0
    ):
        raise NotImplementedAnalysisError(
            f"simulate: aero.inflow = {cfg.aero.inflow!r} with apparent masses "
            f"{rb.inflow.apparent_mass.tolist()}: inflow without apparent mass (algebraic "
            'inflow states) is not simulated; use aero.inflow = "dynamic" with '
            'aero.apparent_mass = "pitt_peters", or "momentum" (frozen inflow)'
        )
    hub_fixed = cfg.analysis.case == "hub_fixed"
    periodic: PeriodicEquilibrium | None = None
    if mu > 0.0:
        periodic = solve_periodic_equilibrium(rb.rotor) if flight is None else flight
        if periodic.key != rb.rotor.key:
            raise ConfigError(
                f"simulate: the periodic equilibrium given (flight.advance_ratio = "
                f"{periodic.advance_ratio:g}) was solved for another rotor model than "
                f"the configuration's (flight.advance_ratio = {mu:g})"
            )
        if equilibrium is None:
            equilibrium = periodic.mean_state(rb.rotor)
    if equilibrium is None:
        target = None if hub_fixed else trim_target(cfg)
        equilibrium = solve_equilibrium(rb.rotor, target)
    b = rb.b
    if hub_fixed:
        rotors: tuple[RotorModel, ...] = (rb.rotor,)
        numbers: tuple[int, ...] = (1,)
        body = dataclasses.replace(
            rb.body, dofs=(), gear_stiffness=np.zeros(4), gear_damping=np.zeros(4)
        )
    else:
        rotors, numbers, body = rb.blades, tuple(range(1, b + 1)), rb.body
    azimuths = 2.0 * np.pi * (np.asarray(numbers) - 1.0) / b
    model = SimulationModel(
        rotors=rotors,
        numbers=numbers,
        azimuths=azimuths,
        blades=b,
        body=body,
        equilibrium=equilibrium,
        steady_torque=0.0,
        case=cfg.analysis.case,
        inflow=rb.inflow,
        flight=periodic,
    )
    return dataclasses.replace(model, steady_torque=_steady_torque(model))


def check_forward_flight(cfg: Config) -> None:
    """Raise ConfigError for a forward flight the simulator does not carry.

    Parameters
    ----------
    cfg
        A validated configuration; nothing is checked in hover
        (``flight.advance_ratio = 0``).

    Raises
    ------
    ConfigError
        ``flight.advance_ratio > 0`` with ``analysis.case`` other than ``"hub_fixed"``
        (air resonance in forward flight is analyzed, not simulated), or with an inflow
        model other than frozen (``"momentum"`` or a number); the message names the keys
        and what is allowed.
    """
    if cfg.flight.advance_ratio <= 0.0:
        return
    mu = cfg.flight.advance_ratio
    if cfg.analysis.case != "hub_fixed":
        raise ConfigError(
            f"simulate: flight.advance_ratio = {mu:g} with analysis.case = "
            f"{cfg.analysis.case!r}: forward flight is simulated with the hub fixed only "
            "(analysis.case = 'hub_fixed'); use flight.advance_ratio = 0 for the coupled cases"
        )
    if isinstance(cfg.aero.inflow, str) and cfg.aero.inflow != "momentum":
        raise ConfigError(
            f"simulate: aero.inflow = {cfg.aero.inflow!r} with flight.advance_ratio = "
            f"{mu:g}: forward flight is simulated with the frozen inflow of the periodic "
            "equilibrium ('momentum' or a fixed inflow ratio)"
        )


def _steady_torque(model: SimulationModel) -> float:
    """Return the steady torque of the ``b`` blades about the shaft [N m]."""
    return steady_torque(model.rotor, model.body, model.blades, model.equilibrium)


def _zeros3() -> Array:
    return np.zeros(3)


@dataclass(frozen=True, slots=True)
class State:
    """One instantaneous state: blade (nb, 6), all four body coordinates, inflow (3,)."""

    q: Array
    qd: Array
    qdd: Array
    z: Array
    zd: Array
    zdd: Array
    nu: Array = dataclasses.field(default_factory=_zeros3)  #: (nu_0, nu_c, nu_s) [-]


def make_state(
    model: SimulationModel,
    q: Array,
    qd: Array,
    z: Array | None,
    zd: Array | None,
    qdd: Array | None = None,
    zdd: Array | None = None,
    nu: Array | None = None,
) -> State:
    """Return the :class:`State` of ``model`` from flat coordinates (None: zero)."""
    nb = model.n_blades
    zeros4 = np.zeros(4)

    def blade(x: Array | None) -> Array:
        return np.zeros((nb, 6)) if x is None else np.asarray(x, dtype=float).reshape(nb, 6)

    def body(x: Array | None) -> Array:
        return zeros4.copy() if x is None else np.asarray(x, dtype=float).reshape(4)

    nu3 = np.zeros(3) if nu is None else np.asarray(nu, dtype=float).reshape(3)
    return State(blade(q), blade(qd), blade(qdd), body(z), body(zd), body(zdd), nu3)
