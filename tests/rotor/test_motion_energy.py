"""The kinetic energy of a blade split into its motions (bearingless.rotor.motion_energy).

Oracles: the kinetic energy of the relative motion written about the flexbeam tip P,
``T2 = 1/2 m |r_P'|^2 + r_P' . (omega x S) + 1/2 omega . J omega`` (a second form, not
König's decomposition the code uses); the mass matrix of the linearization in vacuum
with the lift airloads (no apparent mass), which is that kinetic energy's Hessian; and
rigid motions whose split is known by construction; and the numpy implementation that
the compiled kernel replaced, kept here as the reference of its round-off.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.config import load_config
from bearingless.frames import angular_velocity_matrix, cross, rotation_from_angles
from bearingless.hub_fixed import RotorModel, linearize_hub_fixed, solve_equilibrium
from bearingless.rotor import MOTIONS, BladeModel, blade_pose, motion_energy

LAG, FLAP, TORSION, AXIAL = (MOTIONS.index(m) for m in ("lag", "flap", "torsion", "axial"))


def _kinetic_about_P(rotor: RotorModel, q: np.ndarray, qd: np.ndarray, pitch: float | None):
    """T2 of the relative motion about P, hub components (simulate/energy.py's form)."""
    blade = rotor.blade
    pose = blade_pose(blade, q[None], qd[None], np.zeros((1, 6)), pitch)
    C = pose.C_hub_blade[0]
    S = C @ blade.first_moment
    J = C @ blade.inertia @ C.T
    v, w = pose.tip_velocity[0], pose.omega_rel[0]
    return 0.5 * blade.mass * v @ v + v @ cross(w[None], S[None])[0] + 0.5 * w @ J @ w


@pytest.mark.parametrize("preset", ["nominal", "case-III-T", "case-IV-L"])
def test_the_motions_add_up_to_the_kinetic_energy_about_P(preset: str) -> None:
    """Sum over motions of 1/2 qd E_f qd = T2, at random poses and rates (round-off)."""
    rotor = RotorModel.from_config(load_config(preset, ["blade.mass_offset=0.02"]))
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.normal(scale=[0.01, 0.02, 0.05, 0.1, 0.1, 0.2])
        qd = rng.normal(size=6)
        pitch = float(rng.uniform(-0.3, 0.3))
        E = motion_energy(rotor.blade, q, pitch)
        assert_allclose(E, np.swapaxes(E, 1, 2), atol=0.0)  # symmetric by construction
        T = 0.5 * sum(qd @ Ef @ qd for Ef in E)
        assert pytest.approx(_kinetic_about_P(rotor, q, qd, pitch), rel=1e-13) == T


@pytest.mark.parametrize("preset", ["nominal", "case-II", "case-IV-T"])
def test_the_motions_add_up_to_the_mass_matrix_in_vacuum(preset: str) -> None:
    """The motions add up to the linearization's mass matrix in vacuum.

    In vacuum with the lift airloads the linearization's M is the kinetic energy's
    Hessian at the equilibrium: equal to the sum of the motions' matrices (1e-13 of the
    largest entry: round-off of the complex-step linearization).
    """
    cfg = load_config(preset, ["aero.air_density=0.0", 'aero.airloads="lift"'])
    rotor = RotorModel.from_config(cfg)
    eq = solve_equilibrium(rotor)
    M = linearize_hub_fixed(rotor, eq).M
    pitch = rotor.control.system.blade_pitch(eq.control_input)
    E = motion_energy(rotor.blade, eq.q, None if pitch is None else float(pitch))
    assert_allclose(E.sum(axis=0), M, rtol=0, atol=1e-13 * np.abs(M).max())


def test_rigid_motions_split_as_constructed() -> None:
    """Rigid motions split as constructed.

    Without built-in angles or a chordwise mass offset, at the undeformed pose: a lag
    rotation is all lag, a flap rotation all flap, a feathering rotation all torsion, a
    spanwise translation all axial, an in-plane translation all lag (round-off). With
    the offset y_g a lag rotation also moves the center of mass along the span, by
    exactly m y_g^2 of its energy.
    """
    zero = [f"{k}=0.0" for k in ("blade.prelag", "blade.precone", "blade.pitch")]
    zero += [f"{k}=0.0" for k in ("flexbeam.prelag", "flexbeam.precone", "flexbeam.pitch")]
    rotor = RotorModel.from_config(load_config("nominal", [*zero, "blade.mass_offset=0.0"]))
    E = motion_energy(rotor.blade, np.zeros(6), 0.0)
    cases = {"zeta": LAG, "beta": FLAP, "theta": TORSION, "u": AXIAL, "v": LAG, "w": FLAP}
    names = ("u", "v", "w", "zeta", "beta", "theta")
    for dof, motion in cases.items():
        qd = np.zeros(6)
        qd[names.index(dof)] = 1.0
        e = np.array([qd @ Ef @ qd for Ef in E])
        assert e[motion] / e.sum() == pytest.approx(1.0, abs=1e-14), dof
    y_g = 0.02
    offset = RotorModel.from_config(load_config("nominal", [*zero, f"blade.mass_offset={y_g}"]))
    E = motion_energy(offset.blade, np.zeros(6), 0.0)
    lag = np.array([Ef[3, 3] for Ef in E])
    assert lag[AXIAL] == pytest.approx(offset.blade.mass * y_g**2, rel=1e-14)


def test_a_pitched_blade_still_lags_in_the_plane_of_rotation() -> None:
    """A pitched blade still lags in the plane of rotation.

    With 0.3 rad of built-in pitch a lag rotation stays lag to within the feathering
    inertia's cross term, I_theta sin^2 of the pitch over the lag inertia (< 1e-3 here),
    where the coordinate-axis split of a blade frame would move sin^2(0.3) = 8.7 % of it
    to flap.
    """
    rotor = RotorModel.from_config(load_config("nominal"))
    E = motion_energy(rotor.blade, np.zeros(6), 0.3)
    qd = np.zeros(6)
    qd[3] = 1.0
    e = np.array([qd @ Ef @ qd for Ef in E])
    blade = rotor.blade
    bound = float(blade.inertia[0, 0] / blade.inertia[2, 2])
    assert 1.0 - e[LAG] / e.sum() <= bound


def _motion_energy_numpy(model: BladeModel, q: np.ndarray, pitch: float | None) -> np.ndarray:
    """motion_energy's formulas by numpy products (the implementation before the kernel)."""
    zb, bb, tb = model.blade_angles
    C = (
        rotation_from_angles(*(float(x) for x in q[3:]))
        @ model.C_hub_root
        @ rotation_from_angles(zb, bb, tb if pitch is None else pitch)
    )
    H = angular_velocity_matrix(float(q[3]), float(q[4]), float(q[5]))
    m = model.mass
    rho = C @ model.first_moment / m
    J_c = C @ model.inertia @ C.T - m * (float(rho @ rho) * np.eye(3) - np.outer(rho, rho))
    a1 = C[:, 0]
    a2 = np.array([-a1[1], a1[0], 0.0]) / np.hypot(a1[0], a1[1])
    A = np.array([a1, a2, np.cross(a1, a2)])
    rho_x = np.array([[0.0, -rho[2], rho[1]], [rho[2], 0.0, -rho[0]], [-rho[1], rho[0], 0.0]])
    V = np.hstack([np.eye(3), -rho_x @ H])
    W = np.hstack([np.zeros((3, 3)), H])
    Va, Wa = A @ V, A @ W
    JWa = (A @ J_c @ A.T) @ Wa

    def rot(i: int) -> np.ndarray:
        term = np.outer(Wa[i], JWa[i])
        return 0.5 * (term + term.T)

    def trans(i: int) -> np.ndarray:
        return m * np.outer(Va[i], Va[i])

    return np.array([trans(1) + rot(2), trans(2) + rot(1), rot(0), trans(0)])


@pytest.mark.parametrize("preset", ["nominal", "case-II", "case-III-T", "case-IV-L"])
def test_the_compiled_kernel_is_the_numpy_formulas(preset: str) -> None:
    """The compiled motion_energy equals the numpy products to round-off.

    The kernel sums the 3 x 3 products in its own order (BLAS in another): a few
    dozen roundings of entries of order max |E| (measured 9e-16 of it), bounded here by
    1e-14, at random poses, rates and pitches, with and without the control's pitch.
    """
    rotor = RotorModel.from_config(load_config(preset, ["blade.mass_offset=0.02"]))
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = rng.normal(scale=[0.01, 0.02, 0.05, 0.1, 0.1, 0.2])
        for pitch in (float(rng.uniform(-0.3, 0.3)), None):
            E = motion_energy(rotor.blade, q, pitch)
            ref = _motion_energy_numpy(rotor.blade, q, pitch)
            assert_allclose(E, ref, rtol=0, atol=1e-14 * np.abs(ref).max(), err_msg=preset)
