r"""Inflow states of the hub-fixed blade in forward flight (issue #17).

``docs/theory.md`` section 16.7. As in hover (:func:`bearingless.rotor.hub_fixed_inflow`,
section 15) the blade is one of ``b`` moving collectively with it, and the collective
inflow :math:`\nu_0` is driven by their thrust, :math:`\ell = b R T_{blade}`. In forward
flight the perturbation equations are Pitt and Peters' :math:`M\nu' + V L^{-1}\nu = c`
with the mass-flow parameter :math:`V` and the skewed-wake matrix :math:`L` of
:func:`bearingless.rotor.pitt_peters_forward_flight`. The hub-fixed blade has no cyclic
motion: its loading is the thrust alone, :math:`c = (C_T, 0, 0)`, and its collective
inflow row is the :math:`\nu_0` row of the equivalent form :math:`L M\nu' + V\nu = L c`
with the cyclic states left out,

.. math:: M_0\,\nu_0' + \frac{V}{L_{00}}\,\nu_0 = C_T, \qquad \frac{V}{L_{00}} = 2V,

whose quasi-static response :math:`\nu_0 = L_{00} C_T/V` is Pitt and Peters' for that
loading exactly (the cyclic response :math:`\nu_c = L_{10} C_T/V` is not fed back: that
is the coupled analysis's). At :math:`\mu = 0`, :math:`2V = 4|\bar\lambda|`, the hover
gain. The blade-inflow couplings :math:`\partial L_b/\partial\nu_0` and
:math:`\partial\ell/\partial(q, \dot q, \nu_0)` are periodic: complex steps of the exact
loads at each azimuth's point of the orbit, as the blade rows of
:func:`bearingless.hub_fixed.periodic_linearization` are. ``"quasi_static"`` condenses
:math:`\nu_0` at every azimuth (:func:`bearingless.rotor.condense`: exact, the state has
no rate of its own).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..linear import Modes, floquet_hill
from ..rotor import (
    BLADE_DOFS,
    BLADE_MODE_LABELS,
    INFLOW_LABELS,
    InflowModel,
    RotorModel,
    blade_loads,
    condense,
    motion_energy,
    name_blade_modes,
    pitt_peters_forward_flight,
)
from .linearize import LinearSystem
from .periodic import (
    HILL_MAX_HARMONICS,
    PeriodicEquilibrium,
    flight_hub,
    periodic_linearization,
)

__all__ = [
    "forward_flight_collective_gain",
    "forward_flight_inflow_modes",
    "periodic_inflow_systems",
]

Array = NDArray[Any]
_H = 1e-30  # complex step
_N = len(BLADE_DOFS)
#: Hill's method's azimuth samples (:func:`bearingless.linear.floquet_hill`)
_HILL_SAMPLES = 64
#: rows of one azimuth's batch: q (0..5), q' (6..11), the induced inflow (12)
_ROWS = 2 * _N + 1
_STEPS = 1j * _H * np.eye(_ROWS)


def forward_flight_collective_gain(eq: PeriodicEquilibrium, inflow: InflowModel) -> float:
    r"""Return the collective inflow gain :math:`V/L_{00} = 2V` of the hub-fixed blade [-].

    Parameters
    ----------
    eq
        The periodic equilibrium (its advance ratio, total and induced inflow ratios).
    inflow
        The inflow model (its apparent masses).

    Returns
    -------
    float
        :math:`V/L_{00}` of :func:`bearingless.rotor.pitt_peters_forward_flight`; at
        :math:`\mu = 0` the hover gain :math:`4|\bar\lambda|`.
    """
    _, L, V = pitt_peters_forward_flight(
        eq.advance_ratio, eq.inflow_ratio, eq.induced_inflow_ratio, inflow.apparent_mass
    )
    return float(V / L[0, 0])


def periodic_inflow_systems(
    rotor: RotorModel, eq: PeriodicEquilibrium, psi: Array, inflow: InflowModel
) -> list[LinearSystem]:
    r"""Return the periodic linearization with the collective inflow state at ``psi``.

    Parameters
    ----------
    rotor
        The rotor model.
    eq
        The periodic equilibrium.
    psi
        Azimuths [rad], shape (n,).
    inflow
        The inflow model, "quasi_static" or "dynamic".

    Returns
    -------
    list of LinearSystem
        "dynamic": ``(u, v, w, zeta, beta, theta, nu_0)``, ``nu_0`` first order;
        "quasi_static": the six blade coordinates with ``nu_0`` condensed out.

    Notes
    -----
    The blade rows are :func:`bearingless.hub_fixed.periodic_linearization`'s; the
    couplings are complex steps of the loads at the orbit's
    :math:`q(\psi), \dot q(\psi), \ddot q(\psi)`, control input :math:`c(\psi)` and
    the hub motion of :func:`bearingless.hub_fixed.flight_hub` (module docstring):
    :math:`K_{x\nu} = -T^T\partial L_b/\partial\lambda_i`, the inflow row
    :math:`(S R M_0/\Omega)\dot\nu_0 + (S R\,2V - \partial\ell/\partial\nu_0)\nu_0 -
    \partial\ell/\partial q\,x - \partial\ell/\partial\dot q\,\dot x = 0`,
    :math:`\ell = b R F_3` (the airloads at the orbit's acceleration, whose
    perturbation does not drive the inflow, as in hover).
    """
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    base = periodic_linearization(rotor, eq, psi)
    Omega = rotor.blade.rotor_speed
    q, qd, qdd = eq.orbit(psi, Omega)
    n = psi.size
    loads = blade_loads(
        rotor,
        np.repeat(q, _ROWS, axis=0) + np.tile(_STEPS[:, :_N], (n, 1)),
        np.repeat(qd, _ROWS, axis=0) + np.tile(_STEPS[:, _N : 2 * _N], (n, 1)),
        np.repeat(qdd, _ROWS, axis=0),
        np.repeat(eq.control_inputs(psi), _ROWS),
        eq.induced_inflow_ratio + np.tile(_STEPS[:, 2 * _N], n),
        flight_hub(rotor, eq.advance_ratio, eq.shaft_angle, np.repeat(psi, _ROWS)),
        eq.inflow_gradients(np.repeat(psi, _ROWS)),
        control_rates=eq.control_rates(np.repeat(psi, _ROWS), Omega),
    )
    L = np.concatenate([loads.force, loads.moment], axis=1).imag.reshape(n, _ROWS, 6) / _H
    ell = (rotor.blade.blades * rotor.blade.radius / _H) * loads.aero_force[:, 2].imag
    ell = ell.reshape(n, _ROWS)
    Hm = loads.pose.H.reshape(n, _ROWS, 3, 3)[:, 0].real
    SR = inflow.load_scale
    gain = SR * forward_flight_collective_gain(eq, inflow)
    rate = SR * float(inflow.apparent_mass[0]) / Omega
    out = []
    for k, system in enumerate(base):
        T = np.eye(_N)
        T[3:, 3:] = Hm[k]
        M, C, K = (np.zeros((_N + 1, _N + 1)) for _ in range(3))
        M[:_N, :_N], C[:_N, :_N], K[:_N, :_N] = system.M, system.C, system.K
        K[:_N, _N] = -T.T @ L[k, 2 * _N]
        K[_N, :_N] = -ell[k, :_N]
        C[_N, :_N] = -ell[k, _N : 2 * _N]
        K[_N, _N] = gain - ell[k, 2 * _N]
        C[_N, _N] = rate
        full = dataclasses.replace(
            system, M=M, C=C, K=K, dofs=(*BLADE_DOFS, "nu_0"), first_order=("nu_0",)
        )
        out.append(condense(full, ("nu_0",)) if inflow.kind == "quasi_static" else full)
    return out


def _hill_system(
    rotor: RotorModel, eq: PeriodicEquilibrium, inflow: InflowModel
) -> Callable[[float], tuple[Array, Array, Array]]:
    """Return ``psi -> (M, C, K)``, Hill's 64 azimuths from one batch, others on demand."""
    psis = 2.0 * np.pi * np.arange(_HILL_SAMPLES) / _HILL_SAMPLES
    table = {
        round(float(p) * 1e9): s
        for p, s in zip(psis, periodic_inflow_systems(rotor, eq, psis, inflow), strict=True)
    }

    def system(psi: float) -> tuple[Array, Array, Array]:
        s = table.get(round(float(psi) * 1e9))
        if s is None:
            s = periodic_inflow_systems(rotor, eq, np.array([psi]), inflow)[0]
        return s.M, s.C, s.K

    return system


def forward_flight_inflow_modes(
    rotor: RotorModel, eq: PeriodicEquilibrium, inflow: InflowModel, *, rtol: float = 1e-9
) -> tuple[Modes, int, float]:
    r"""Return the Floquet modes of the blade with the collective inflow state.

    Parameters
    ----------
    rotor
        The rotor model.
    eq
        The periodic equilibrium.
    inflow
        The inflow model, "quasi_static" or "dynamic".
    rtol
        Accepted change of the exponents, relative to the largest, when Hill's
        truncation grows by 2 [-]; 1e-9, not the frozen model's 1e-10: the QZ of the
        singular leading matrix ("dynamic") leaves 2.5e-10 of round-off between
        truncations (nominal rotor, mu = 1e-6).

    Returns
    -------
    modes, harmonics, change
        As :func:`bearingless.hub_fixed.forward_flight_modes`; "dynamic" adds one real
        exponent (the ``nu_0`` state is first order), labelled ``inflow``.

    Notes
    -----
    Hill's method with ``nu_0`` a first-order coordinate (:func:`floquet_hill`,
    ``first_order``) on :func:`periodic_inflow_systems`. Weights and names as in hover
    (:func:`bearingless.analysis.hub_fixed_modes`): the blade's translations over the
    flexbeam length, its angles 1, ``nu_0`` the air's apparent inertia of this blade's
    share (``rho pi R^5 M_0 / b``) over the blade's flap inertia; the kinetic energy of
    the dominant harmonic's eigenvector at the orbit's mean pose, ``nu_0``'s that inertia
    moving at :math:`\nu_0\Omega R`.
    """
    length = rotor.flexbeam.length
    weights = np.array([1.0 / length**2] * 3 + [1.0] * 3)
    dynamic = inflow.kind == "dynamic"
    inertia = float(inflow.weights()[0]) / rotor.blade.blades
    dofs = (*BLADE_DOFS, "nu_0") if dynamic else BLADE_DOFS
    if dynamic:
        weights = np.r_[weights, inertia / float(rotor.blade.inertia[1, 1])]
    result = floquet_hill(
        _hill_system(rotor, eq, inflow),
        rotor.blade.rotor_speed,
        dofs,
        weights=weights,
        labels={**BLADE_MODE_LABELS, **INFLOW_LABELS},
        rtol=rtol,
        first_order=("nu_0",) if dynamic else (),
        max_harmonics=HILL_MAX_HARMONICS,
    )
    modes = result.modes
    pitch = rotor.control.system.blade_pitch(eq.collective_input)
    E_blade = motion_energy(rotor.blade, eq.harmonics()[0], None if pitch is None else float(pitch))
    air = (INFLOW_LABELS["nu_0"], inertia * rotor.blade.rotor_speed**2) if dynamic else None
    labelled = name_blade_modes(modes, E_blade, air)
    return labelled, result.harmonics, result.change
