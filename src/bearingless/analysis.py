"""Top-level stability analysis: configuration in, :class:`StabilityResult` out.

:func:`analyze` dispatches on ``analysis.case``. The hub-fixed (isolated blade) case is
the pipeline of [H79]: the nonlinear equilibrium at ``analysis.pitch``
(:func:`bearingless.hub_fixed.equilibrium.solve_equilibrium`), the exact linearization
(:func:`bearingless.hub_fixed.linearize.linearize_hub_fixed`; the collective inflow
``nu_0`` of a "dynamic" ``aero.inflow`` added as a state, of a "quasi_static" one
condensed, by :func:`bearingless.rotor.hub_fixed_inflow`) and the eigen-analysis
(:func:`bearingless.linear.eigen.second_order_modes`, or
:func:`bearingless.linear.eigen.mixed_order_modes` with an inflow state). The coupled
rotor-body cases (``air_resonance``: hover, thrust trimmed to the weight, no gear;
``ground_resonance``: on the landing gear, thrust trimmed to ``analysis.thrust``, usually
0) solve the equilibrium at the trim target (:func:`bearingless.coupled.trim_target`)
and add the body and the b blades (:mod:`bearingless.coupled.stability`): the multiblade
transform when the blades are identical, Floquet analysis by Hill's method when a lag
damper is inoperative. The hub-fixed blade in forward flight (``flight.advance_ratio > 0``)
is the periodic equilibrium and Floquet analysis of
:mod:`bearingless.hub_fixed.periodic` (method ``"floquet"``, ``docs/theory.md`` section 16);
at ``advance_ratio = 0`` nothing of it runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .config import Config
from .errors import ConfigError, ConvergenceError
from .hub_fixed import (
    BladeLoading,
    Equilibrium,
    LinearSystem,
    PeriodicEquilibrium,
    RotorModel,
    blade_loading,
    forward_flight_collective_gain,
    forward_flight_inflow_modes,
    forward_flight_modes,
    linearize_hub_fixed,
    solve_equilibrium,
    solve_periodic_equilibrium,
)
from .linear import (
    Modes,
    mixed_order_modes,
    second_order_modes,
)
from .rotor import (
    BLADE_MODE_LABELS,
    INFLOW_LABELS,
    InflowModel,
    hub_fixed_inflow,
    motion_energy,
    name_blade_modes,
)

__all__ = ["BLADE_MODE_LABELS", "StabilityResult", "analyze", "hub_fixed_modes"]


@dataclass(frozen=True, slots=True)
class StabilityResult:
    """Result of one stability analysis: equilibrium, linear system and modes."""

    case: str  #: ``analysis.case``
    frame: str  #: "rotating" (hub fixed) or "fixed" (coupled rotor-body)
    rotor_speed: float  #: Omega [rad/s]
    equilibrium: Equilibrium
    system: LinearSystem | None  #: constant-coefficient system; None after Floquet
    modes: Modes
    #: C_T/sigma, the largest section angle of attack and where, of the equilibrium
    blade_loading: BladeLoading
    method: str = "eigenvalues"  #: "eigenvalues", "multiblade" or "floquet"
    notes: tuple[str, ...] = ()  #: what the analysis did that a user should know
    #: the periodic equilibrium in forward flight (``flight.advance_ratio > 0``), else None;
    #: ``equilibrium`` is then its mean state
    flight: PeriodicEquilibrium | None = None

    @property
    def warnings(self) -> tuple[str, ...]:
        """One-line warnings, each starting ``"warning: "``: where the result is doubtful.

        The sections past ``aero.stall_angle`` (:attr:`BladeLoading.warnings`); empty
        when there is nothing to say.
        """
        return self.blade_loading.warnings

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON of ``bearingless analyze --json`` (``docs/cli.md``).

        Returns
        -------
        dict
            ``{"case", "frame", "rotor_speed", "equilibrium": {...},
            "blade_loading": {...}, "warnings": [...], "modes": [...]}``, and
            ``"flight": {...}`` in forward flight.
        """
        out: dict[str, Any] = {
            "case": self.case,
            "frame": self.frame,
            "method": self.method,
            "notes": list(self.notes),
            "rotor_speed": self.rotor_speed,
            "equilibrium": self.equilibrium.to_dict(),
            "blade_loading": self.blade_loading.to_dict(),
            "warnings": list(self.warnings),
            "modes": [self.modes[j].to_dict() for j in range(len(self.modes))],
        }
        if self.flight is not None:
            out["flight"] = self.flight.to_dict()
        return out

    def format_table(self) -> str:
        """Return a human-readable summary: equilibrium and the table of modes.

        Returns
        -------
        str
            Several lines, no trailing newline.
        """
        eq = self.equilibrium
        u = eq.q[:3]
        lines = [
            f"case {self.case} ({self.frame} frame), Omega = {self.rotor_speed:.4g} rad/s",
            f"equilibrium: theta_0.75 = {eq.pitch_075:.4f} rad, thrust = {eq.thrust:.4g} N, "
            f"inflow ratio = {eq.inflow_ratio:.4f}, control input = {eq.control_input:.5g}",
            f"  tip displacement (u, v, w) = ({u[0]:.4e}, {u[1]:.4e}, {u[2]:.4e}) m",
            f"  tip angles (zeta, beta, theta) = ({_f(eq.q[3], '.5f')}, {_f(eq.q[4], '.5f')}, "
            f"{_f(eq.q[5], '.5f')}) rad  [{eq.iterations} iteration"
            f"{'' if eq.iterations == 1 else 's'}, residual {eq.residual:.1e}]",
            *_flight_lines(self.flight),
            self.blade_loading.format_line(),
            *(f"note: {n}" for n in self.notes),
            "",
        ]
        width = max([20, *(len(label) + 1 for label in self.modes.labels)])
        scale = float(np.max(np.abs(self.modes.eigenvalues), initial=1.0))
        # the shares that named the modes (kinetic energy by motion), else the
        # coordinates' participation
        column = "kinetic energy" if self.modes.motion_names else "participation"
        lines.append(
            f"{'mode':<{width}} {'sigma [1/s]':>12} {'omega [rad/s]':>14} {'zeta [-]':>10} "
            f"{'omega/Omega':>11}  {'stable':<7}  {column}"
        )
        for j in range(len(self.modes)):
            m = self.modes[j]
            shares = m.motion or m.participation
            part = ", ".join(
                f"{k} {v:.2f}"
                for k, v in sorted(shares.items(), key=lambda kv: -kv[1])
                if v >= 0.05
            )
            per_rev = m.frequency_per_rev if m.frequency_per_rev is not None else float("nan")
            lines.append(
                f"{m.label:<{width}} {_f(m.sigma, '>12.5g')} {_f(m.omega, '>14.5g')} "
                f"{_f(m.damping_ratio, '>10.4f')} {_f(per_rev, '>11.4f')}  "
                f"{_stability(m.sigma, scale):<7}  {part}"
            )
        return "\n".join(lines)


def _flight_lines(flight: PeriodicEquilibrium | None) -> list[str]:
    """Return the table's lines of the flight state (none in hover)."""
    if flight is None:
        return []
    t1c, t1s = flight.cyclic
    beta = flight.harmonics()[:3, 4]
    drees = ""
    if flight.drees is not None:
        drees = f" (Drees: k_x = {flight.drees[0]:.4g}, k_y = {flight.drees[1]:.4g})"
    return [
        f"forward flight: mu = {flight.advance_ratio:.4g}, alpha_s = {flight.shaft_angle:.4g} rad, "
        f"cyclic theta_1c = {t1c:.5f}, theta_1s = {t1s:.5f} rad ({flight.trim}), "
        f"inflow ratio = {flight.inflow_ratio:.4f}{drees}",
        f"  tip flap beta = {beta[0]:.5f} + {beta[1]:.5f} cos psi + {beta[2]:.5f} sin psi rad "
        f"[{flight.harmonic_count} harmonics; mean state above]",
    ]


#: A decay rate within this fraction of the largest eigenvalue is zero: a neutral mode
#: (a rigid-body mode of the body on its stand, a conservative one) [-].
NEUTRAL_RTOL = 1e-9


def _stability(sigma: float, scale: float) -> str:
    """Return ``"yes"``, ``"NO"`` or ``"neutral"`` (sigma zero to round-off of ``scale``)."""
    if abs(sigma) <= NEUTRAL_RTOL * scale:
        return "neutral"
    return "yes" if sigma > 0 else "NO"


def _f(x: float, spec: str) -> str:
    """Format ``x``, with no minus sign on a number that shows as zero (``-0.0000``)."""
    text = format(x, spec)
    if "-" in text and not any(c in "123456789" for c in text.split("e")[0]):
        text = format(abs(x), spec)
    return text


def hub_fixed_modes(rotor: RotorModel, system: LinearSystem, eq: Equilibrium) -> Modes:
    """Return the labelled modes of the hub-fixed blade.

    Parameters
    ----------
    rotor
        The rotor model (flexbeam length for the participation weights).
    system
        The rotating-frame linear system.
    eq
        The equilibrium it was linearized at (the pose of the kinetic-energy split).

    Returns
    -------
    Modes
        Sorted by frequency, named by the motion that carries their kinetic energy:
        lag, flap, torsion, flexbeam chordwise, flexbeam flapwise, flexbeam axial
        (and inflow for the ``nu_0`` state).

    Notes
    -----
    ``docs/theory.md``, "Mode names". The kinetic energy of each mode is split into the
    rigid blade's motions (:func:`bearingless.rotor.motion_energy`); the modes are
    assigned to the motions, two lag, two flap, one torsion, one axial (one per
    coordinate), so that the product of the assigned shares is largest
    (:func:`bearingless.linear.assign_motions`; a mode left over is the inflow's),
    and the lower-frequency mode of a motion with two is the rigid blade's (lag,
    flap), the higher the flexbeam's bending under the blade. The participation, a
    separate record, compares nondimensional amplitudes of the coordinates:
    translations divided by the flexbeam length ``l``, angles in radians (weights
    ``1/l^2`` and 1).
    """
    length = rotor.flexbeam.length
    weights = np.array([1.0 / length**2] * 3 + [1.0] * 3)
    if not system.first_order:
        modes = second_order_modes(
            system.M,
            system.C,
            system.K,
            system.dofs,
            labels=BLADE_MODE_LABELS,
            rotor_speed=system.rotor_speed,
            weights=weights,
        )
        inflow_inertia = None
    else:
        # nu_0: the air's apparent inertia against the b blades' flap inertia (angles weigh 1)
        inflow = InflowModel.from_config(rotor.cfg, rotor.blade.radius, rotor.blade.rotor_speed)
        inflow_inertia = float(inflow.weights()[0]) / rotor.blade.blades
        w_nu = inflow_inertia / float(rotor.blade.inertia[1, 1])
        modes = mixed_order_modes(
            system.M,
            system.C,
            system.K,
            system.dofs,
            [system.dofs.index(n) for n in system.first_order],
            weights=np.r_[weights, w_nu],
            labels={**BLADE_MODE_LABELS, **INFLOW_LABELS},
            rotor_speed=system.rotor_speed,
        )
    blade_pitch = rotor.control.system.blade_pitch(eq.control_input)
    E_blade = motion_energy(rotor.blade, eq.q, None if blade_pitch is None else float(blade_pitch))
    # the collective inflow moving with this blade: its share of the air's inertia,
    # moving at nu Omega R
    air = (
        None
        if inflow_inertia is None
        else (INFLOW_LABELS["nu_0"], inflow_inertia * rotor.blade.rotor_speed**2)
    )
    return name_blade_modes(modes, E_blade, air)


def _forward_flight(cfg: Config, orbit: PeriodicEquilibrium | None = None) -> StabilityResult:
    """Return the Floquet analysis of the hub-fixed blade in forward flight.

    The periodic equilibrium (:func:`bearingless.hub_fixed.solve_periodic_equilibrium`)
    and its Floquet modes (:func:`bearingless.hub_fixed.forward_flight_modes`);
    ``docs/theory.md`` section 16. ``orbit``: a neighbour's periodic equilibrium, the
    start (continuation in a sweep).
    """
    mu = cfg.flight.advance_ratio
    if cfg.analysis.case not in ("hub_fixed", "air_resonance"):
        raise ConfigError(
            f"flight.advance_ratio = {mu:g}: forward flight is analyzed with the hub fixed "
            f"or in air resonance (analysis.case = 'hub_fixed' or 'air_resonance', not "
            f"{cfg.analysis.case!r})"
        )
    if cfg.analysis.case == "air_resonance":
        return _air_resonance_forward_flight(cfg, orbit)
    rotor = RotorModel.from_config(cfg)
    periodic = solve_periodic_equilibrium(rotor, orbit=orbit)
    inflow = InflowModel.from_config(cfg, rotor.blade.radius, rotor.blade.rotor_speed)
    inflow_notes: tuple[str, ...] = ()
    if inflow.has_states:
        modes, harmonics, change = forward_flight_inflow_modes(rotor, periodic, inflow)
        inflow_notes = (
            f"{inflow.kind} inflow in forward flight: nu_0 driven by the thrust of "
            f"{rotor.blade.blades} blades moving with this one (collective motion), gain "
            f"2V = {forward_flight_collective_gain(periodic, inflow):.4f} (Pitt-Peters V/L_00); "
            "the cyclic inflow needs the coupled analysis",
        )
    else:
        modes, harmonics, change = forward_flight_modes(rotor, periodic)
    eq = periodic.mean_state(rotor)
    note = (
        f"forward flight: periodic equilibrium by harmonic balance with "
        f"{periodic.harmonic_count} harmonics (settled to {periodic.harmonic_change:.1e}); "
        f"Floquet exponents by Hill's method with {harmonics} harmonics (settled to "
        f"{change:.1e}); each frequency is that of the mode's dominant rotating-frame "
        "harmonic, omega >= 0; control "
        + ("frozen" if inflow.has_states else "and inflow frozen")
        + " in the perturbation"
    )
    return StabilityResult(
        case=cfg.analysis.case,
        frame="rotating",
        rotor_speed=rotor.blade.rotor_speed,
        equilibrium=eq,
        system=None,
        modes=modes,
        blade_loading=blade_loading(rotor, eq),
        method="floquet",
        notes=(note, *inflow_notes),
        flight=periodic,
    )


def _air_resonance_forward_flight(
    cfg: Config, orbit: PeriodicEquilibrium | None = None
) -> StabilityResult:
    """Return the Floquet analysis of air resonance in forward flight.

    The periodic trim of the identical blades, thrust to the weight, and the Floquet
    exponents of the rotor-body system in multiblade coordinates
    (:func:`bearingless.coupled.forward_flight_air_resonance`); ``docs/theory.md``
    section 16.6.
    """
    from .coupled import RotorBodyModel, forward_flight_air_resonance

    if cfg.lag_damper.inoperative:
        raise ConfigError(
            f"lag_damper.inoperative = {list(cfg.lag_damper.inoperative)}: air resonance in "
            f"forward flight (flight.advance_ratio = {cfg.flight.advance_ratio:g}) needs "
            "identical blades (lag_damper.inoperative = [])"
        )
    model = RotorBodyModel.from_config(cfg)
    result = forward_flight_air_resonance(model, guess=orbit)
    periodic, hill = result.orbit, result.hill
    eq = periodic.mean_state(model.rotor)
    note = (
        f"forward flight: periodic trim by harmonic balance with {periodic.harmonic_count} "
        f"harmonics (settled to {periodic.harmonic_change:.1e}), mean thrust to the target in "
        f"{result.thrust_iterations} periodic solve{'' if result.thrust_iterations == 1 else 's'}"
        f"; Floquet exponents of the rotor-body system in multiblade coordinates by Hill's "
        f"method with {hill.harmonics} harmonics (settled to {hill.change:.1e}); each "
        "frequency is that of the mode's dominant fixed-frame harmonic, omega >= 0; body "
        "at rest in its trim attitude, control "
        + ("frozen" if model.inflow.has_states else "and inflow frozen")
        + " in the perturbation"
    )
    inflow_notes: tuple[str, ...] = ()
    if model.inflow.has_states:
        inflow_notes = (
            f"{model.inflow.kind} inflow in forward flight: Pitt-Peters states nu_0, nu_c, nu_s "
            "with the mass-flow parameter V and the skewed-wake L (M nu' + V L^-1 nu = c)",
        )
    return StabilityResult(
        case=cfg.analysis.case,
        frame="fixed",
        rotor_speed=model.rotor.blade.rotor_speed,
        equilibrium=eq,
        system=None,
        modes=hill.modes,
        blade_loading=blade_loading(model.rotor, eq),
        method="floquet",
        notes=(note, *inflow_notes),
        flight=periodic,
    )


def analyze(cfg: Config, *, guess: StabilityResult | Equilibrium | None = None) -> StabilityResult:
    """Run the stability analysis selected by ``cfg.analysis.case``.

    Parameters
    ----------
    cfg
        A validated :class:`bearingless.config.schema.Config`.
    guess
        The result at a neighbouring configuration, or its equilibrium, or a start
        predicted from several (:func:`bearingless.hub_fixed.equilibrium.extrapolate`): it starts
        the Newton iteration (continuation in a sweep).

    Returns
    -------
    StabilityResult
        Equilibrium, eigenvalues and modes; ``.to_dict()`` gives the JSON of
        ``bearingless analyze --json`` and ``.format_table()`` the human table.

    Raises
    ------
    ConvergenceError
        When the equilibrium does not converge.
    """
    case = cfg.analysis.case
    previous = guess.equilibrium if isinstance(guess, StabilityResult) else guess
    if cfg.flight.advance_ratio > 0.0:
        orbit = guess.flight if isinstance(guess, StabilityResult) else None
        if orbit is not None:
            try:
                return _forward_flight(cfg, orbit)
            except ConvergenceError:
                pass  # the neighbour's orbit left the basin: the hover start below
        return _forward_flight(cfg)
    if case == "hub_fixed":
        rotor = RotorModel.from_config(cfg)
        eq = solve_equilibrium(rotor, guess=previous)
        system = linearize_hub_fixed(rotor, eq)
        inflow = InflowModel.from_config(cfg, rotor.blade.radius, rotor.blade.rotor_speed)
        notes: tuple[str, ...] = ()
        if inflow.has_states:
            system = hub_fixed_inflow(rotor, eq, system, inflow)
            notes = (
                f"{inflow.kind} inflow: nu_0 driven by the thrust of {rotor.blade.blades} "
                "blades moving with this one (collective motion); the cyclic inflow "
                "needs the coupled analysis",
            )
        return StabilityResult(
            case=case,
            frame="rotating",
            rotor_speed=rotor.blade.rotor_speed,
            equilibrium=eq,
            system=system,
            modes=hub_fixed_modes(rotor, system, eq),
            blade_loading=blade_loading(rotor, eq),
            notes=notes,
        )
    # Imported here: the coupled analysis and Floquet bring in scipy.integrate, which a
    # hub-fixed run (and every sweep worker's start) need not pay for.
    from .coupled import RotorBodyModel, coupled_modes, floquet_analysis, trim_target

    model = RotorBodyModel.from_config(cfg)
    eq = solve_equilibrium(model.rotor, trim_target(cfg), guess=previous)
    Omega = model.rotor.blade.rotor_speed
    inflow_notes: tuple[str, ...] = ()
    if model.inflow.kind == "dynamic":
        m0, mc, _ = model.inflow.apparent_mass
        inflow_notes = (
            f"dynamic inflow: Pitt-Peters states nu_0, nu_c, nu_s (apparent mass {m0:.4f}, "
            f"{mc:.4f}; gains 4 lambda, lambda, lambda with lambda = {eq.inflow_ratio:.4f})",
        )
    elif model.inflow.kind == "quasi_static":
        inflow_notes = ("quasi-static inflow: nu_0, nu_c, nu_s follow the loads instantly",)
    if model.identical:
        system, modes, variation = coupled_modes(model, eq)
        note = (
            f"multiblade transform: fixed-frame matrices constant to {variation:.1e} "
            "(relative, over 7 azimuths)"
        )
        return StabilityResult(
            case=case,
            frame="fixed",
            rotor_speed=Omega,
            equilibrium=eq,
            system=system,
            modes=modes,
            blade_loading=blade_loading(model.rotor, eq),
            method="multiblade",
            notes=(note, *inflow_notes),
        )
    floq = floquet_analysis(model, eq)
    failed = ", ".join(str(k) for k in cfg.lag_damper.inoperative)
    note = (
        f"blades differ (lag damper inoperative on blade {failed}): Floquet analysis of the "
        f"periodic system by Hill's method with {floq.harmonics} harmonics (exponents "
        f"settled to {floq.change:.1e}); frequencies are those of the dominant fixed-frame "
        "harmonic"
    )
    return StabilityResult(
        case=case,
        frame="fixed",
        rotor_speed=Omega,
        equilibrium=eq,
        system=None,
        modes=floq.modes,
        blade_loading=blade_loading(model.rotor, eq),
        method="floquet",
        notes=(note, *inflow_notes),
    )
