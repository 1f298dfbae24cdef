"""The sections of a configuration: one frozen dataclass per TOML table.

Private to :mod:`bearingless.config.schema`, which re-exports everything here and is where to
import from. One class per table of ``docs/config.md``, ``[rotor]`` to ``[solver]``,
after the model of [H79] ("Analytical Model", Figs. 1-4). Each field carries its
default, unit, symbol and rule (see :func:`bearingless.config.rules.key`), from which the
error messages, ``bearingless show``, the ``Parameters`` section appended to each class
docstring and the documentation are drawn, so they agree. The rules within a section
(the ``flexbeam.sections`` stations, the blade's resolved defaults and parallel-axis
bounds) are checked on construction; the rules across sections are those of
:class:`bearingless.config.schema.Config`.

The defaults are the values of the ``nominal`` preset, so that a file that gives nothing
is the nominal rotor (``tests/config/test_defaults.py``); the preset still gives every
key, as every preset does.

Examples
--------
>>> Blade(length=3.0, mass=30.0).mass_center
1.5
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any, TypeVar

from ..errors import ConfigError
from .messages import fail, show
from .rules import (
    ANGLE,
    FINITE,
    NONNEGATIVE,
    POSITIVE,
    Choice,
    Integer,
    Numbers,
    Real,
    Subset,
    Vector,
    check_keys,
    key,
    validate_fields,
)

__all__ = [
    "ANALYSIS_CASES",
    "APPARENT_MASSES",
    "CONTROL_SYSTEMS",
    "CONTROL_SYSTEM_STIFFNESS",
    "FLIGHT_TRIMS",
    "FUSELAGE_DEGREES_OF_FREEDOM",
    "INFLOW_MODELS",
    "SECTION_KEYS",
    "Aero",
    "Analysis",
    "Blade",
    "Control",
    "Flexbeam",
    "FlexbeamSection",
    "Flight",
    "Fuselage",
    "LagDamper",
    "LandingGear",
    "Rotor",
    "Solver",
]

#: ``control.system``: pitch-control cases I-IV of [H79] Fig. 4, each with the ``[control]``
#: stiffness keys that must be > 0 for it. Each name is the name of one class of
#: :mod:`bearingless.rotor.control`, which reads these keys (``tests/rotor/test_control.py``).
CONTROL_SYSTEM_STIFFNESS: dict[str, tuple[str, ...]] = {
    "none": (),
    "torque_tube": ("torque_tube_stiffness",),
    "pitch_link": ("pitch_link_stiffness",),
    "pitch_link_snubber": ("pitch_link_stiffness", "snubber_stiffness"),
}
#: ``control.system`` values.
CONTROL_SYSTEMS = tuple(CONTROL_SYSTEM_STIFFNESS)
#: ``analysis.case``: hub-fixed blade, air resonance (subcase A), ground resonance (B).
ANALYSIS_CASES = ("hub_fixed", "air_resonance", "ground_resonance")
#: ``aero.inflow`` models by name; a number is a fixed inflow ratio instead.
INFLOW_MODELS = ("momentum", "quasi_static", "dynamic")
#: ``aero.apparent_mass`` by name; a number scales the Pitt-Peters matrix instead.
APPARENT_MASSES = ("pitt_peters", "uncorrected")
#: ``aero.inflow_distribution``: the steady inflow over the disk in forward flight.
INFLOW_DISTRIBUTIONS = ("uniform", "drees")
#: ``flight.trim``: the cyclic pitch solved for zero mean hub roll and pitch moments, or given.
FLIGHT_TRIMS = ("zero_moment", "fixed")
#: The largest ``flight.advance_ratio`` accepted: beyond mu = 1 the whole retreating
#: side is in reverse flow, outside the quasi-steady strip theory of the airloads.
MAX_ADVANCE_RATIO = 1.0
#: The largest ``|flight.shaft_angle|``: Glauert's inflow has one root for
#: tan^2(alpha_s) < 8 (:func:`bearingless.rotor.glauert_inflow`).
MAX_SHAFT_ANGLE = math.atan(2.0 * math.sqrt(2.0))
#: ``fuselage.degrees_of_freedom`` in canonical order, [H79] Fig. 1.
FUSELAGE_DEGREES_OF_FREEDOM = ("X", "Y", "roll", "pitch")

# relative slack on the parallel-axis and station checks: a user typing the product
# m * x**2 by hand must not be rejected for the last bit of round-off
_REL = 1e-12

_S = TypeVar("_S")

# default of the keys whose default depends on other keys: None until __post_init__
# replaces it, so the stored value always has the annotated type
_RESOLVED: Any = None


def _documented(cls: type[_S]) -> type[_S]:
    """Append a numpydoc ``Parameters`` section listing the keys of a section."""
    lines = ["", "", "    Parameters", "    ----------"]
    for f in fields(cls):  # type: ignore[arg-type]
        unit, symbol = f.metadata["unit"], f.metadata["symbol"]
        detail = " ".join(x for x in (symbol, f"[{unit}]" if unit else "") if x)
        lines.append(f"    {f.name} : {f.type}")
        lines.append(
            f"        {detail}{'; ' if detail else ''}{f.metadata['allowed']};"
            f" default {f.default!r}."
        )
    cls.__doc__ = (cls.__doc__ or "").rstrip() + "\n".join(lines) + "\n"
    return cls


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Rotor:
    """``[rotor]``: number of blades and rotor speed, [H79] "Analytical Model"."""

    blades: int = key(4, Integer(3, 64), "", "b")
    nominal_speed: float = key(44.4, POSITIVE, "rad/s", "Omega_0")
    speed_ratio: float = key(1.0, POSITIVE, "", "Omega-bar = Omega / Omega_0")
    hub_radius: float = key(0.3, NONNEGATIVE, "m", "shaft axis to flexbeam root")

    def __post_init__(self) -> None:
        validate_fields(self, "rotor")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class FlexbeamSection:
    """One station of ``flexbeam.sections``: stiffnesses at a distance from the root.

    Between stations the flexbeam model interpolates (see :mod:`bearingless.flexbeam.solve`).
    """

    station: float = key(0.0, NONNEGATIVE, "m", "s, from the flexbeam root")
    axial_stiffness: float = key(2.0e8, POSITIVE, "N", "EA")
    flap_stiffness: float = key(2.0e4, POSITIVE, "N m^2", "EI, flapwise")
    lag_stiffness: float = key(8.1e4, POSITIVE, "N m^2", "EI, chordwise")
    torsion_stiffness: float = key(1.5e3, POSITIVE, "N m^2", "GJ")

    def __post_init__(self) -> None:
        validate_fields(self, "flexbeam.sections[]")


#: keys every table of ``flexbeam.sections`` must give (no per-station defaults)
SECTION_KEYS = tuple(f.name for f in fields(FlexbeamSection))


def _section_from(index: int, raw: Any) -> FlexbeamSection:
    """Return ``flexbeam.sections[index]`` built from a table, with indexed messages."""
    if isinstance(raw, FlexbeamSection):
        return raw
    path = f"flexbeam.sections[{index}]"
    if not isinstance(raw, Mapping):
        raise fail(path, raw, "", "a table {" + ", ".join(SECTION_KEYS) + "}")
    check_keys(path, raw, SECTION_KEYS)
    missing = [k for k in SECTION_KEYS if k not in raw]
    if missing:
        raise ConfigError(
            f"{path}: missing key {missing[0]!r} (each station gives all of "
            f"{', '.join(SECTION_KEYS)})"
        )
    for f in fields(FlexbeamSection):  # validate here so the message carries the index
        f.metadata["rule"].check(f"{path}.{f.name}", raw[f.name], f.metadata["unit"])
    return FlexbeamSection(**raw)


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Flexbeam:
    """``[flexbeam]``: the elastic strap joining a blade to the hub, [H79] Figs. 2-3.

    The scalar stiffnesses describe a uniform flexbeam; a non-empty ``sections`` list
    (stations strictly increasing from 0 to ``length``) replaces them along the span.
    ``damping_coefficient`` adds the viscous structural damping ``beta_s K_tip`` to the
    flexbeam's tip loads (``docs/theory.md`` §4.9); it does not change the equilibrium.
    """

    length: float = key(0.5, POSITIVE, "m", "l")
    axial_stiffness: float = key(2.0e8, POSITIVE, "N", "EA")
    flap_stiffness: float = key(2.0e4, POSITIVE, "N m^2", "EI, flapwise bending")
    lag_stiffness: float = key(8.1e4, POSITIVE, "N m^2", "EI, chordwise bending")
    torsion_stiffness: float = key(1.5e3, POSITIVE, "N m^2", "GJ")
    precone: float = key(0.0, ANGLE, "rad", "beta_f")
    prelag: float = key(0.0, ANGLE, "rad", "zeta_f, positive lead")
    pitch: float = key(0.0, ANGLE, "rad", "theta_f")
    damping_coefficient: float = key(0.0, NONNEGATIVE, "s", "beta_s, damping / tip stiffness")
    sections: tuple[FlexbeamSection, ...] = key(
        (),
        None,
        "",
        "spanwise stiffness table",
        allowed="tables {station, axial_stiffness, flap_stiffness, lag_stiffness, "
        "torsion_stiffness}, stations strictly increasing from 0 to length",
    )

    def __post_init__(self) -> None:
        validate_fields(self, "flexbeam")
        raw = self.sections
        if not isinstance(raw, list | tuple):
            raise fail("flexbeam.sections", raw, "", "a list of tables (an array of tables)")
        sections = tuple(_section_from(i, s) for i, s in enumerate(raw))
        object.__setattr__(self, "sections", sections)
        if not sections:
            return
        stations = [s.station for s in sections]
        slack = _REL * self.length
        if abs(stations[0]) > slack:
            raise fail("flexbeam.sections[0].station", stations[0], "m", "0 (the flexbeam root)")
        for i in range(1, len(stations)):
            if stations[i] <= stations[i - 1]:
                raise fail(
                    f"flexbeam.sections[{i}].station",
                    stations[i],
                    "m",
                    f"> flexbeam.sections[{i - 1}].station = {show(stations[i - 1], 'm')}"
                    " (stations strictly increasing)",
                )
        if abs(stations[-1] - self.length) > slack:
            raise fail(
                f"flexbeam.sections[{len(stations) - 1}].station",
                stations[-1],
                "m",
                f"flexbeam.length = {show(self.length, 'm')} (the last station is the tip)",
            )

    @property
    def is_uniform(self) -> bool:
        """Whether the scalar stiffnesses hold along the whole span (no ``sections``)."""
        return not self.sections


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Blade:
    """``[blade]``: the rigid blade, root at the flexbeam tip, [H79] Fig. 3.

    ``mass_center`` defaults to ``length / 2`` and ``flap_inertia`` to
    ``mass * length**2 / 3`` (a uniform blade); both are resolved to numbers on
    construction. The blade is a thin rigid plate in its chord plane, so its lag
    inertia about the root is :attr:`lag_inertia` = ``flap_inertia + pitch_inertia``.
    """

    length: float = key(4.4, POSITIVE, "m", "L, flexbeam tip to blade tip")
    mass: float = key(30.0, POSITIVE, "kg", "m")
    mass_center: float = key(
        _RESOLVED,
        None,
        "m",
        "x_g, from the blade root",
        allowed="in (0, length]; default length / 2",
    )
    flap_inertia: float = key(
        _RESOLVED,
        None,
        "kg m^2",
        "I_beta, about the blade root",
        allowed=">= mass * mass_center**2; default mass * length**2 / 3",
    )
    pitch_inertia: float = key(0.3, POSITIVE, "kg m^2", "I_theta, about the pitch axis")
    chord: float = key(0.27, POSITIVE, "m", "c")
    precone: float = key(0.0, ANGLE, "rad", "beta_b")
    prelag: float = key(0.0, ANGLE, "rad", "zeta_b")
    pitch: float = key(0.0, ANGLE, "rad", "theta_b")
    twist: float = key(0.0, ANGLE, "rad", "theta_tw, linear, root to tip")
    mass_offset: float = key(0.0, FINITE, "m", "y_g, mass center ahead of the pitch axis")
    aerodynamic_offset: float = key(0.0, FINITE, "m", "y_ac, aerodynamic center ahead of it")

    def __post_init__(self) -> None:
        validate_fields(self, "blade")
        L, m = self.length, self.mass
        if self.mass_center is None:
            object.__setattr__(self, "mass_center", L / 2)
        x_cg = POSITIVE.check("blade.mass_center", self.mass_center, "m")
        if x_cg > L:
            raise fail("blade.mass_center", x_cg, "m", f"in (0, blade.length = {show(L, 'm')}]")
        object.__setattr__(self, "mass_center", x_cg)
        if self.flap_inertia is None:
            default = m * L * L / 3
            if not math.isfinite(default):
                raise fail(
                    "blade.flap_inertia",
                    default,
                    "kg m^2",
                    "finite (its default mass * length**2 / 3 overflowed)",
                )
            object.__setattr__(self, "flap_inertia", default)
        I_beta = POSITIVE.check("blade.flap_inertia", self.flap_inertia, "kg m^2")
        object.__setattr__(self, "flap_inertia", I_beta)
        # parallel-axis theorem: an inertia about an axis is at least that of the whole
        # mass concentrated at the mass center
        bound = m * x_cg * x_cg
        if I_beta < bound * (1 - _REL):
            raise fail(
                "blade.flap_inertia",
                I_beta,
                "kg m^2",
                f">= mass * mass_center**2 = {show(bound, 'kg m^2')} (parallel-axis "
                "bound for the inertia about the blade root)",
            )
        bound = m * self.mass_offset * self.mass_offset
        if self.pitch_inertia < bound * (1 - _REL):
            raise fail(
                "blade.pitch_inertia",
                self.pitch_inertia,
                "kg m^2",
                f">= mass * mass_offset**2 = {show(bound, 'kg m^2')} (parallel-axis "
                "bound for the inertia about the pitch axis)",
            )

    @property
    def lag_inertia(self) -> float:
        """Lag inertia about the blade root [kg m^2]: ``flap_inertia + pitch_inertia``.

        Thin rigid plate in its chord plane (perpendicular-axis theorem).
        """
        return self.flap_inertia + self.pitch_inertia


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Aero:
    """``[aero]``: strip-theory airloads and inflow, [H79] "Generalized Forces".

    ``airloads`` names the section airload model, one class of
    :mod:`bearingless.rotor.airloads` each (``tests/rotor/test_airloads.py``).
    """

    air_density: float = key(1.225, NONNEGATIVE, "kg/m^3", "rho; 0 means vacuum")
    lift_slope: float = key(5.7, NONNEGATIVE, "1/rad", "a")
    drag_coefficient: float = key(0.01, NONNEGATIVE, "", "c_d0")
    moment_coefficient: float = key(0.0, FINITE, "", "c_m0, about the aerodynamic center")
    airloads: str = key(
        "greenberg", Choice(("lift", "quasi_steady", "greenberg")), "", "section airload model"
    )
    inflow: str | float = key(
        "momentum",
        Choice(INFLOW_MODELS, number=FINITE),
        "",
        "lambda, model name or fixed inflow ratio",
    )
    apparent_mass: str | float = key(
        "pitt_peters",
        Choice(APPARENT_MASSES, number=NONNEGATIVE),
        "",
        "M of the dynamic inflow; a number scales the Pitt-Peters matrix",
    )
    inflow_distribution: str = key(
        "uniform",
        Choice(INFLOW_DISTRIBUTIONS),
        "",
        "steady inflow over the disk in forward flight: uniform, or Drees' linear one",
    )
    tip_loss: float = key(1.0, Real(low=0.0, high=1.0, low_open=True), "", "B")
    root_cutout: float = key(0.0, NONNEGATIVE, "m", "from the blade root")
    stall_angle: float = key(
        0.2,
        Real(low=0.0, high=math.pi / 2, low_open=True, high_open=True, allowed="in (0, pi/2)"),
        "rad",
        "alpha_s, stall angle of the sections",
    )

    def __post_init__(self) -> None:
        validate_fields(self, "aero")


_POINT = "m"


def _point(*names: str) -> Vector:
    return Vector(FINITE, (_POINT,) * 3, names)


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Control:
    """``[control]``: pitch-control system, [H79] Fig. 4 (cases I-IV) and Fig. 3.

    The swashplate point S and snubber ground point are measured from the flexbeam
    root O in root axes, the pitch-arm and snubber-arm points J from the flexbeam tip P
    in tip axes.
    """

    system: str = key("none", Choice(CONTROL_SYSTEMS), "", "case I-IV")
    torque_tube_stiffness: float = key(0.0, NONNEGATIVE, "N m/rad", "K_theta")
    pitch_link_stiffness: float = key(0.0, NONNEGATIVE, "N/m", "")
    swashplate_point: tuple[float, float, float] = key(
        (0.0, 0.0, 0.0), _point("u1", "v1", "w1"), _POINT, "S = (u1, v1, w1)"
    )
    pitch_arm_point: tuple[float, float, float] = key(
        (0.0, 0.0, 0.0), _point("x1", "y1", "z1"), _POINT, "J = (x1, y1, z1)"
    )
    snubber_stiffness: float = key(0.0, NONNEGATIVE, "N/m", "")
    snubber_ground_point: tuple[float, float, float] = key(
        (0.0, 0.0, 0.0), _point("u2", "v2", "w2"), _POINT, "(u2, v2, w2)"
    )
    snubber_arm_point: tuple[float, float, float] = key(
        (0.0, 0.0, 0.0), _point("x2", "y2", "z2"), _POINT, "(x2, y2, z2)"
    )

    def __post_init__(self) -> None:
        validate_fields(self, "control")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class LagDamper:
    """``[lag_damper]``: linear lag damper between blade root and hub (beyond [H79])."""

    damping: float = key(0.0, NONNEGATIVE, "N m s/rad", "")
    stiffness: float = key(0.0, NONNEGATIVE, "N m/rad", "")
    inoperative: tuple[int, ...] = key((), Numbers(1), "", "blade numbers 1..b")

    def __post_init__(self) -> None:
        validate_fields(self, "lag_damper")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Fuselage:
    """``[fuselage]``: rigid body with hub, mast and gear, [H79] Fig. 1."""

    mass: float = key(2200.0, POSITIVE, "kg", "m_f")
    roll_inertia: float = key(1500.0, POSITIVE, "kg m^2", "I_x, about the body mass center")
    pitch_inertia: float = key(5000.0, POSITIVE, "kg m^2", "I_y")
    hub_height: float = key(1.2, FINITE, "m", "h, hub above the reference center")
    mass_center_below_reference: float = key(0.4, FINITE, "m", "z")
    degrees_of_freedom: tuple[str, ...] = key(
        FUSELAGE_DEGREES_OF_FREEDOM, Subset(FUSELAGE_DEGREES_OF_FREEDOM), "", "X, Y, Phi_x, Phi_y"
    )

    def __post_init__(self) -> None:
        validate_fields(self, "fuselage")


_GEAR = ("X", "Y", "roll", "pitch")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class LandingGear:
    """``[landing_gear]``: springs and dampers on X, Y, roll, pitch, [H79] Fig. 1."""

    stiffness: tuple[float, float, float, float] = key(
        (1.0e5, 1.0e5, 2.0e5, 6.0e5),
        Vector(NONNEGATIVE, ("N/m", "N/m", "N m/rad", "N m/rad"), _GEAR),
        "N/m (X, Y); N m/rad (roll, pitch)",
        "",
    )
    damping: tuple[float, float, float, float] = key(
        (2.0e3, 2.0e3, 3.0e3, 8.0e3),
        Vector(NONNEGATIVE, ("N s/m", "N s/m", "N m s/rad", "N m s/rad"), _GEAR),
        "N s/m (X, Y); N m s/rad (roll, pitch)",
        "",
    )

    def __post_init__(self) -> None:
        validate_fields(self, "landing_gear")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Analysis:
    """``[analysis]``: which problem to solve and at what operating point."""

    case: str = key("hub_fixed", Choice(ANALYSIS_CASES), "", "")
    pitch: float = key(0.1, ANGLE, "rad", "theta_0.75, pitch at 0.75 R")
    thrust: str | float = key("weight", Choice(("weight",), number=FINITE), "N", "T")
    gravity: float = key(9.81, NONNEGATIVE, "m/s^2", "g")

    def __post_init__(self) -> None:
        validate_fields(self, "analysis")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Flight:
    """``[flight]``: forward flight (issue #17); ``advance_ratio = 0`` is hover.

    The collective target stays ``analysis.pitch`` (hub fixed); the cyclic pitch is a
    once-per-revolution variation of the pitch-control system's own control input
    (``docs/theory.md`` section 16).
    """

    advance_ratio: float = key(
        0.0, Real(low=0.0, high=MAX_ADVANCE_RATIO), "", "mu = V cos(alpha_s) / (Omega R)"
    )
    shaft_angle: float = key(
        0.0,
        Real(
            low=-MAX_SHAFT_ANGLE,
            high=MAX_SHAFT_ANGLE,
            low_open=True,
            high_open=True,
            allowed="in (-1.2310, 1.2310) (|alpha_s| < atan(2 sqrt 2): one Glauert inflow)",
        ),
        "rad",
        "alpha_s, disk tilted forward positive",
    )
    trim: str = key("zero_moment", Choice(FLIGHT_TRIMS), "", "cyclic pitch trim")
    cyclic: tuple[float, float] = key(
        (0.0, 0.0),
        Vector(FINITE, ("rad", "rad"), ("theta_1c", "theta_1s")),
        "rad",
        "theta_1c, theta_1s (the start of a zero_moment trim)",
    )

    def __post_init__(self) -> None:
        validate_fields(self, "flight")


@_documented
@dataclass(frozen=True, slots=True, kw_only=True)
class Solver:
    """``[solver]``: numerical settings shared by the nonlinear solves and quadratures."""

    tolerance: float = key(1e-10, POSITIVE, "", "relative residual of the nonlinear solves")
    max_iterations: int = key(50, Integer(1, 100_000), "", "per nonlinear solve")
    flexbeam_steps: int = key(32, Integer(4, 10_000), "", "integration steps along the flexbeam")
    gauss_points: int = key(12, Integer(2, 1_000), "", "spanwise quadrature of the airloads")

    def __post_init__(self) -> None:
        validate_fields(self, "solver")
