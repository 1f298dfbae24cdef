"""Compiled blade loads against the numpy reference (bearingless.rotor.kernel).

Oracle: :func:`bearingless.hub_fixed.equilibrium.blade_loads_reference`, the whole-batch numpy
implementation of the same equations (pose, inertia and gravity, strip-theory airloads,
control systems I-IV, lag damper). The kernel evaluates them row by row in another
order, so the two agree to round-off: each quantity to 1e-13 of its largest entry, the
real part (the loads) and the imaginary part of a complex step (their derivatives, the
step 1e-30 so that the imaginary part is the exact directional derivative times it).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.config import list_presets, load_config, replace_key
from bearingless.hub_fixed import (
    BladeLoads,
    RotorModel,
    blade_loads,
    blade_loads_reference,
)
from bearingless.rotor import CONTROL_SYSTEM_CLASSES, STEP_DIRECTIONS, StepBatch, step_directions
from blade_states import random_inputs

PRESETS = [name for name, _ in list_presets()]
# round-off of O(100) operations on numbers of one scale, with margin
RTOL = 1e-13

# Departures from the presets that exercise every term: lag damper on, twist, mass and
# aerodynamic-center offsets, built-in angles, tip loss and root cutout.
VARIANT = {
    "lag_damper.damping": 2.0e3,
    "lag_damper.stiffness": 5.0e4,
    "blade.twist": -0.14,
    "blade.mass_offset": 0.01,
    "blade.aerodynamic_offset": 0.02,
    "blade.precone": 0.03,
    "blade.prelag": -0.02,
    "flexbeam.precone": 0.02,
    "flexbeam.pitch": 0.05,
    "aero.tip_loss": 0.97,
    "aero.root_cutout": 0.3,
}


def _rotor(name: str, variant: str) -> RotorModel:
    cfg = load_config(name)
    if variant in ("variant", "vacuum"):
        for key, value in VARIANT.items():
            cfg = replace_key(cfg, key, value)
    if variant == "vacuum":
        cfg = replace_key(cfg, "aero.air_density", 0.0)
    return RotorModel.from_config(cfg)


def _assert_same(kernel: BladeLoads, reference: BladeLoads, what: str) -> None:
    quantities = {f.name: getattr(kernel, f.name) for f in dataclasses.fields(BladeLoads)}
    expected = {f.name: getattr(reference, f.name) for f in dataclasses.fields(BladeLoads)}
    for pose_field in dataclasses.fields(kernel.pose):
        quantities[pose_field.name] = getattr(kernel.pose, pose_field.name)
        expected[pose_field.name] = getattr(reference.pose, pose_field.name)
    del quantities["pose"], expected["pose"]
    for name, value in quantities.items():
        ref = np.broadcast_to(expected[name], value.shape)
        assert value.dtype == np.result_type(ref, np.float64), f"{what}: {name} dtype"
        for part in (np.real, np.imag):
            r = part(ref)
            atol = RTOL * float(np.max(np.abs(r)))
            assert_allclose(
                part(value), r, rtol=0.0, atol=atol, err_msg=f"{what}: {name}, {part.__name__}"
            )


@pytest.mark.parametrize("derivative", [False, True], ids=["value", "complex-step"])
@pytest.mark.parametrize("hub_kind", ["hover", "constant", "per-row"])
@pytest.mark.parametrize("variant", ["preset", "variant", "vacuum"])
@pytest.mark.parametrize("preset", PRESETS)
def test_kernel_equals_numpy(preset: str, variant: str, hub_kind: str, derivative: bool) -> None:
    rotor = _rotor(preset, variant)
    seed = [PRESETS.index(preset), len(variant), len(hub_kind), derivative]
    args = random_inputs(np.random.default_rng(seed), hub_kind, derivative)
    what = f"{preset} ({rotor.control.system.name}), {variant}, hub {hub_kind}"
    _assert_same(blade_loads(rotor, **args), blade_loads_reference(rotor, **args), what)


def test_presets_cover_every_control_system() -> None:
    # so that test_kernel_equals_numpy compares the kernel with the reference for each
    systems = {load_config(name).control.system for name in PRESETS}
    assert systems == set(CONTROL_SYSTEM_CLASSES)


def test_default_inflow_gradient_is_uniform_inflow() -> None:
    rotor = _rotor("case-III-L", "variant")
    args = random_inputs(np.random.default_rng(3), "hover", derivative=True)
    zero = blade_loads(rotor, **{**args, "inflow_gradient": np.zeros(2)})
    none = blade_loads(rotor, **args)
    assert_allclose(zero.force, none.force, rtol=0.0, atol=0.0)
    assert_allclose(zero.moment, none.moment, rtol=0.0, atol=0.0)


def test_replaced_control_is_repacked() -> None:
    # dataclasses.replace (the coupled analysis removes failed dampers) rebuilds the packed
    # constants and the model key
    rotor = _rotor("case-II", "variant")
    bare = dataclasses.replace(
        rotor, control=dataclasses.replace(rotor.control, lag_damping=0.0, lag_stiffness=0.0)
    )
    assert bare.key != rotor.key
    args = random_inputs(np.random.default_rng(4), "hover", derivative=False)
    _assert_same(blade_loads(bare, **args), blade_loads_reference(bare, **args), "no damper")


@pytest.mark.parametrize("variant", ["preset", "variant", "vacuum"])
@pytest.mark.parametrize("preset", ["nominal", "case-II", "case-IV-T"])
def test_step_batch_is_the_kernel_of_its_complex_inputs(preset: str, variant: str) -> None:
    # StepBatch builds the complex-step rows itself and skips the wrapper; the compiled
    # rows are the same, so the numbers are those of blade_loads of the same complex
    # inputs bit for bit (in every direction of STEP_DIRECTIONS, in a shuffled order)
    rotor = _rotor(preset, variant)
    rng = np.random.default_rng(len(preset) + len(variant))
    names = list(STEP_DIRECTIONS)
    rng.shuffle(names)
    state = np.concatenate([0.02 * rng.standard_normal(6), [0.1, 0.05]])
    batch = StepBatch.allocate(rotor.kernel, step_directions(names), 1e-30)
    batch.evaluate(state)
    n = len(names)
    z = np.zeros((n, 20), dtype=complex)
    z[:, :18] = np.concatenate([state[:6], np.zeros(12)])
    z[:, 18:] = state[6:]
    z[np.arange(n), step_directions(names)] += 1e-30j
    loads = blade_loads(rotor, z[:, :6], z[:, 6:12], z[:, 12:18], z[:, 18], z[:, 19])
    for k, name in enumerate(("force", "moment", "aero_force", "aero_moment")):
        assert np.array_equal(batch.vectors[k], getattr(loads, name)), name
    for k, name in enumerate(("C_el", "C_hub_tip", "C_hub_blade", "H")):
        assert np.array_equal(batch.matrices[k], getattr(loads.pose, name)), name
    lifting = rotor.kernel.lifting
    assert np.array_equal(batch.angles[:, lifting], loads.angle_of_attack)


def test_step_directions_name_the_unknown_direction() -> None:
    with pytest.raises(ValueError, match=r"\['pitch'\]"):
        step_directions(["u", "pitch"])
