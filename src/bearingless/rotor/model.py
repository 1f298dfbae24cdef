"""The rotor model of one configuration and the blade-side loads on it (private).

Private to :mod:`bearingless.hub_fixed.equilibrium`, which re-exports the names.
:class:`RotorModel` holds the blade, control-system, airload and flexbeam models of
one configuration, built once, with the fingerprint (:attr:`RotorModel.key`) of everything
but the trim target that an equilibrium depends on: a guess of the same key is
continued along its exact tangent. :func:`blade_loads` returns the blade-side loads
:math:`(F_b, M_b)` of the equilibrium residual, and of the linearization and the
simulation, on a batch of blade states: the loads of inertia and gravity ([H79]
"Generalized Forces"), aerodynamics, the pitch-control system and the lag damper
(``docs/theory.md`` §6-8), compiled (:mod:`bearingless.rotor.kernel`);
:func:`blade_loads_reference` is the same sum by whole-batch numpy operations, its
readable reference.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..flexbeam import FlexbeamProperties
from ..frames import cross
from .airloads import AirloadModel, aerodynamic_loads, airload_model, section_angles_of_attack
from .blade import (
    BladeModel,
    BladePose,
    HubMotion,
    blade_pose,
    hover_hub,
    inertia_gravity_loads,
)
from .control import ControlModel, control_loads, lag_damper_loads
from .kernel import KernelConstants, evaluate, pack

__all__ = [
    "BladeLoads",
    "RotorModel",
    "blade_loads",
    "blade_loads_reference",
]

Array = NDArray[Any]


@dataclass(frozen=True, slots=True)
class RotorModel:
    """Everything the stage functions need of one configuration, built once.

    ``kernel`` and ``key`` are derived from the other fields on construction (also by
    :func:`dataclasses.replace`), never passed.
    """

    cfg: Any  #: the validated configuration it was built from
    blade: BladeModel  #: geometry, mass properties and airloads quadrature
    control: ControlModel  #: pitch-control system and lag damper
    flexbeam: FlexbeamProperties  #: the flexbeam
    airloads: AirloadModel  #: the section airload model (``aero.airloads``)
    #: blade, control and airload constants packed for the compiled blade loads
    kernel: KernelConstants = field(init=False, repr=False, compare=False)
    #: fingerprint of everything but the trim target that the equilibrium depends on
    key: bytes = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "kernel", pack(self.blade, self.control, self.airloads))
        # The loads depend on the model through the packed constants only; the
        # equilibrium also on the flexbeam, b (thrust), the inflow model and the solver.
        cfg = self.cfg
        settings = (cfg.aero.inflow, cfg.solver, cfg.rotor.nominal_speed)
        key = _fingerprint(self.kernel, self.blade.blades, self.flexbeam, settings)
        object.__setattr__(self, "key", key)

    @classmethod
    def from_config(cls, cfg: Any) -> RotorModel:
        """Return the rotor model of ``cfg``.

        Parameters
        ----------
        cfg
            A validated :class:`bearingless.config.schema.Config`.

        Returns
        -------
        RotorModel
            Blade, control, flexbeam and airload models.

        Notes
        -----
        The models depend on the configuration but its operating point
        (``analysis.pitch``, ``analysis.thrust``: the trim target, which the stage
        functions read from :attr:`cfg`). A configuration that differs from the last
        one built only there, section by section the very same objects (the points of
        a sweep of the pitch: :func:`bearingless.config.replace_key` replaces one
        section and keeps the others), gets that model's parts again, the same objects,
        with its own ``cfg``: a sweep of the pitch builds them once.
        """
        parts = _model_parts(cfg)
        last = _LAST_BUILT[0]
        if last is not None and _same(last[0], parts):
            return last[1]._with_config(cfg)
        blade = BladeModel.from_config(cfg)
        model = cls(
            cfg=cfg,
            blade=blade,
            control=ControlModel.from_config(cfg, blade),
            flexbeam=FlexbeamProperties.from_config(cfg),
            airloads=airload_model(cfg),
        )
        _LAST_BUILT[0] = (parts, model)
        return model

    def _with_config(self, cfg: Any) -> RotorModel:
        """Return this model with the configuration ``cfg`` (same models, kernel and key).

        Field by field, without ``__post_init__``: the packed constants are shared.
        """
        clone = object.__new__(RotorModel)
        for name in _FIELDS:
            object.__setattr__(clone, name, getattr(self, name))
        object.__setattr__(clone, "cfg", cfg)
        return clone

    @property
    def inflow_is_solved(self) -> bool:
        """Whether the inflow ratio is an unknown of the equilibrium (momentum theory)."""
        inflow = self.cfg.aero.inflow
        return isinstance(inflow, str) and self.blade.air_density > 0.0

    def fixed_inflow_ratio(self) -> float:
        """Return the inflow ratio when it is not solved for.

        Returns
        -------
        float
            ``aero.inflow`` when it is a number; 0 for momentum theory in vacuum [-].
        """
        inflow = self.cfg.aero.inflow
        if isinstance(inflow, str):
            # "momentum", "quasi_static" and "dynamic" share the steady momentum inflow;
            # they differ in the perturbation (bearingless.rotor.inflow).
            return 0.0
        return float(inflow)


#: The fields of a rotor model, all set by :meth:`RotorModel._with_config`.
_FIELDS = tuple(RotorModel.__dataclass_fields__)
#: The operating point of a configuration: its values are not read by the models.
_OPERATING_POINT = ("pitch", "thrust")
#: The last model :meth:`RotorModel.from_config` built and the parts of the configuration
#: it was built from (:func:`_model_parts`); a memo of a pure function, invisible but for
#: the time: one entry, replaced as a whole (so that threads may share it).
_LAST_BUILT: list[tuple[tuple[Any, ...], RotorModel] | None] = [None]


def _model_parts(cfg: Any) -> tuple[Any, ...]:
    """Return every section of ``cfg`` and every analysis value but the operating point."""
    analysis = cfg.analysis
    return (
        *(getattr(cfg, name) for name in cfg.__dataclass_fields__ if name != "analysis"),
        *(getattr(analysis, n) for n in analysis.__dataclass_fields__ if n not in _OPERATING_POINT),
    )


def _same(a: tuple[Any, ...], b: tuple[Any, ...]) -> bool:
    """Return whether two tuples hold the very same objects (identity, not equality)."""
    return len(a) == len(b) and all(x is y for x, y in zip(a, b, strict=True))


def _fingerprint(kernel: KernelConstants, *others: Any) -> bytes:
    """Return a digest of the packed blade and control constants and the ``repr`` of others."""
    h = hashlib.blake2b(digest_size=16)
    arrays = (kernel.blade, kernel.springs, kernel.links, kernel.stations, kernel.hover)
    for array in arrays:
        h.update(array.tobytes())
    shapes = tuple(array.shape for array in arrays)
    h.update(repr((shapes, kernel.input_is_blade_pitch, *others)).encode())
    return h.digest()


@dataclass(frozen=True, slots=True)
class BladeLoads:
    """Blade-side loads on a batch of blade states (hub components, about ``P``)."""

    force: Array  #: (n, 3) [N]
    moment: Array  #: (n, 3) [N m]
    aero_force: Array  #: (n, 3) [N], the aerodynamic part of ``force``
    aero_moment: Array  #: (n, 3) [N m], the aerodynamic part of ``moment`` (about ``P``)
    external_force: Array  #: (n, 3) [N], inertia + gravity + aerodynamics (no hub attachment)
    external_moment: Array  #: (n, 3) [N m], the same, about ``P``
    pose: BladePose  #: the blade poses the loads were evaluated at
    #: (n, G) [rad], the section angle of attack at each lift station of the airloads
    #: (:func:`bearingless.rotor.section_angles_of_attack`; also in vacuum)
    angle_of_attack: Array


def blade_loads(
    rotor: RotorModel,
    q: Array,
    qd: Array,
    qdd: Array,
    control_input: Array | float,
    inflow_ratio: Array | float,
    hub: HubMotion | None = None,
    inflow_gradient: Array | None = None,
    control_rates: tuple[Array | float, Array | float] | None = None,
) -> BladeLoads:
    """Return all loads on the blades except the flexbeam's, for a batch of states.

    The compiled evaluation (:mod:`bearingless.rotor.kernel`) of
    :func:`blade_loads_reference`, equal to it to round-off.

    Parameters
    ----------
    rotor
        The rotor model.
    q, qd, qdd
        Blade coordinates, rates and accelerations, shape (n, 6) [m, rad, /s, /s^2];
        real or complex.
    control_input
        Control input ``c`` of the pitch-control system (:mod:`bearingless.rotor.control`;
        in case I the blade built-in pitch ``theta_b`` [rad]), shape ``()`` or ``(n,)``.
    inflow_ratio
        Induced inflow ratio at the shaft axis [-], shape ``()`` or ``(n,)``.
    hub
        Hub-frame motion; ``None`` for a hub fixed in space.
    inflow_gradient
        Linear inflow gradient ``(g1, g2)`` [-] (:mod:`bearingless.rotor.airloads`), shape (2,) or
        (n, 2); ``None`` for uniform inflow.
    control_rates
        Time rate and acceleration of the control input [/s, /s^2] (a cyclic input in
        forward flight), each of shape ``()`` or ``(n,)``; ``None`` for a constant input.
        In case I the blade then turns about its span axis relative to the flexbeam tip
        (``docs/theory.md`` 16.2).

    Returns
    -------
    BladeLoads
        Inertia + gravity + aerodynamic + control + lag-damper force and moment; float64
        or complex128 arrays (complex when any input is).
    """
    v, m, alpha = evaluate(
        rotor.kernel, q, qd, qdd, control_input, inflow_ratio, hub, inflow_gradient, control_rates
    )
    pose = BladePose(
        tip=v[6],
        tip_velocity=v[7],
        tip_acceleration=v[8],
        C_el=m[0],
        C_hub_tip=m[1],
        C_hub_blade=m[2],
        omega_rel=v[9],
        alpha_rel=v[10],
        H=m[3],
    )
    return BladeLoads(
        force=v[0],
        moment=v[1],
        aero_force=v[2],
        aero_moment=v[3],
        external_force=v[4],
        external_moment=v[5],
        pose=pose,
        angle_of_attack=alpha,
    )


def blade_loads_reference(
    rotor: RotorModel,
    q: Array,
    qd: Array,
    qdd: Array,
    control_input: Array | float,
    inflow_ratio: Array | float,
    hub: HubMotion | None = None,
    inflow_gradient: Array | None = None,
    control_rates: tuple[Array | float, Array | float] | None = None,
) -> BladeLoads:
    """Return :func:`blade_loads` by whole-batch numpy operations: the readable reference.

    Parameters
    ----------
    rotor
        The rotor model.
    q, qd, qdd
        Blade coordinates, rates and accelerations, shape (n, 6) [m, rad, /s, /s^2].
    control_input
        Control input ``c``, shape ``()`` or ``(n,)``.
    inflow_ratio
        Induced inflow ratio at the shaft axis [-], shape ``()`` or ``(n,)``.
    hub
        Hub-frame motion; ``None`` for a hub fixed in space.
    inflow_gradient
        Linear inflow gradient ``(g1, g2)`` [-], shape (2,) or (n, 2); ``None`` for zero.
    control_rates
        Time rate and acceleration of the control input [/s, /s^2]; ``None`` for zero.

    Returns
    -------
    BladeLoads
        Inertia + gravity + aerodynamic + control + lag-damper force and moment.

    Notes
    -----
    The sum of :func:`bearingless.rotor.blade.inertia_gravity_loads`,
    :func:`.airloads.aerodynamic_loads`, :func:`.control.control_loads`
    and :func:`bearingless.rotor.control.lag_damper_loads` at the pose of
    :func:`bearingless.rotor.blade.blade_pose`; the angles of attack of
    :func:`.airloads.section_angles_of_attack` there.
    """
    model = rotor.blade
    hub = hover_hub(model) if hub is None else hub
    system = rotor.control.system
    pose = blade_pose(model, q, qd, qdd, system.blade_pitch(control_input))
    if control_rates is not None and system.input_is_blade_pitch:
        # the blade turns at theta_b' about its span axis e1 relative to the flexbeam tip
        e1 = pose.C_hub_blade[..., :, 0]
        rate, acceleration = (np.asarray(r)[..., None] for r in control_rates)
        spin = rate * e1
        pose = dataclasses.replace(
            pose,
            omega_rel=pose.omega_rel + spin,
            alpha_rel=pose.alpha_rel + acceleration * e1 + cross(pose.omega_rel, spin),
        )
    F, M = inertia_gravity_loads(model, pose, hub)
    Fa, Ma = aerodynamic_loads(model, rotor.airloads, pose, hub, inflow_ratio, inflow_gradient)
    Fc, Mc = control_loads(model, system, pose, control_input)
    M_ld = lag_damper_loads(rotor.control, pose, q, qd)
    _, alpha = section_angles_of_attack(model, pose, hub, inflow_ratio, inflow_gradient)
    F_ext, M_ext = F + Fa, M + Ma
    return BladeLoads(
        force=F_ext + Fc,
        moment=M_ext + Mc + M_ld,
        aero_force=Fa,
        aero_moment=Ma,
        external_force=F_ext,
        external_moment=M_ext,
        pose=pose,
        angle_of_attack=alpha,
    )
