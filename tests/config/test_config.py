"""Tests of bearingless.config.schema: defaults, validation, round trips, overrides, presets.

The expected defaults are the example rotor of docs/presets.md ("Derivation outline",
with the tuned lag stiffness EI_lag = 8.1e4 N m^2 of every preset: the defaults are the
nominal preset, tests/config/test_defaults.py); every validation rule is matched by its
message, as the CLI shows it to a user.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import tomli_w
from hypothesis import given
from hypothesis import strategies as st

from bearingless.config import (
    DERIVED_QUANTITIES,
    SECTIONS,
    Blade,
    Config,
    Flexbeam,
    FlexbeamSection,
    Rotor,
    config_from_dict,
    config_from_toml,
    config_to_dict,
    derived_quantities,
    dumps_toml,
    list_presets,
    load_config,
    preset_path,
    read_meta,
    replace_key,
)
from bearingless.errors import ConfigError

ALL_KEYS = [(s, f.name) for s, cls in SECTIONS.items() for f in dataclasses.fields(cls)]
KEY_IDS = [f"{s}.{k}" for s, k in ALL_KEYS]

# ---------------------------------------------------------------------------- defaults

# the example rotor of docs/presets.md, "Derivation outline"; blade.mass_center and
# flap_inertia are its defaults L/2 and m L^2/3, the keys the derivation does not set are
# the documented defaults of docs/config.md
DEFAULTS: dict[str, Any] = {
    "rotor.blades": 4,
    "rotor.nominal_speed": 44.4,
    "rotor.speed_ratio": 1.0,
    "rotor.hub_radius": 0.3,
    "flexbeam.length": 0.5,
    "flexbeam.axial_stiffness": 2.0e8,
    "flexbeam.flap_stiffness": 2.0e4,
    "flexbeam.lag_stiffness": 8.1e4,
    "flexbeam.torsion_stiffness": 1.5e3,
    "flexbeam.precone": 0.0,
    "flexbeam.prelag": 0.0,
    "flexbeam.pitch": 0.0,
    "flexbeam.damping_coefficient": 0.0,
    "flexbeam.sections": (),
    "blade.length": 4.4,
    "blade.mass": 30.0,
    "blade.mass_center": 4.4 / 2,
    "blade.flap_inertia": 30.0 * 4.4 * 4.4 / 3,
    "blade.pitch_inertia": 0.3,
    "blade.chord": 0.27,
    "blade.precone": 0.0,
    "blade.prelag": 0.0,
    "blade.pitch": 0.0,
    "blade.twist": 0.0,
    "blade.mass_offset": 0.0,
    "blade.aerodynamic_offset": 0.0,
    "aero.air_density": 1.225,
    "aero.lift_slope": 5.7,
    "aero.drag_coefficient": 0.01,
    "aero.moment_coefficient": 0.0,
    "aero.airloads": "greenberg",
    "aero.inflow": "momentum",
    "aero.apparent_mass": "pitt_peters",
    "aero.inflow_distribution": "uniform",
    "aero.tip_loss": 1.0,
    "aero.root_cutout": 0.0,
    "aero.stall_angle": 0.2,
    "control.system": "none",
    "control.torque_tube_stiffness": 0.0,
    "control.pitch_link_stiffness": 0.0,
    "control.swashplate_point": (0.0, 0.0, 0.0),
    "control.pitch_arm_point": (0.0, 0.0, 0.0),
    "control.snubber_stiffness": 0.0,
    "control.snubber_ground_point": (0.0, 0.0, 0.0),
    "control.snubber_arm_point": (0.0, 0.0, 0.0),
    "lag_damper.damping": 0.0,
    "lag_damper.stiffness": 0.0,
    "lag_damper.inoperative": (),
    "fuselage.mass": 2200.0,
    "fuselage.roll_inertia": 1500.0,
    "fuselage.pitch_inertia": 5000.0,
    "fuselage.hub_height": 1.2,
    "fuselage.mass_center_below_reference": 0.4,
    "fuselage.degrees_of_freedom": ("X", "Y", "roll", "pitch"),
    "landing_gear.stiffness": (1.0e5, 1.0e5, 2.0e5, 6.0e5),
    "landing_gear.damping": (2.0e3, 2.0e3, 3.0e3, 8.0e3),
    "analysis.case": "hub_fixed",
    "analysis.pitch": 0.1,
    "analysis.thrust": "weight",
    "analysis.gravity": 9.81,
    "flight.advance_ratio": 0.0,
    "flight.shaft_angle": 0.0,
    "flight.trim": "zero_moment",
    "flight.cyclic": (0.0, 0.0),
    "solver.tolerance": 1e-10,
    "solver.max_iterations": 50,
    "solver.flexbeam_steps": 32,
    "solver.gauss_points": 12,
}


def _get(cfg: Config, path: str) -> Any:
    section, key = path.split(".")
    return getattr(getattr(cfg, section), key)


def test_defaults_cover_every_key() -> None:
    assert sorted(DEFAULTS) == sorted(KEY_IDS)


@pytest.mark.parametrize("path", KEY_IDS)
def test_default(path: str) -> None:
    assert _get(Config(), path) == DEFAULTS[path]


def test_empty_document_is_the_default() -> None:
    assert config_from_dict({}) == Config()
    assert config_from_toml("") == Config()


def test_omitted_keys_take_defaults() -> None:
    cfg = config_from_dict({"rotor": {"blades": 5}})
    assert cfg.rotor == Rotor(blades=5)
    assert cfg.flexbeam == Flexbeam()


def test_configuration_is_frozen(nominal: Config) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        nominal.rotor.blades = 5  # type: ignore[misc]


def test_configuration_pickles() -> None:
    # sweeps send configurations to worker processes
    import pickle

    cfg = config_from_dict(NON_DEFAULT)
    assert pickle.loads(pickle.dumps(cfg)) == cfg
    assert hash(pickle.loads(pickle.dumps(cfg))) == hash(cfg)


def test_int_is_stored_as_float() -> None:
    cfg = config_from_dict({"flexbeam": {"length": 1}})
    assert type(cfg.flexbeam.length) is float


def test_numpy_values_are_accepted() -> None:
    cfg = replace_key(Config(), "control.swashplate_point", np.array([0.5, 0.1, -0.3]))
    assert cfg.control.swashplate_point == (0.5, 0.1, -0.3)
    assert replace_key(cfg, "rotor.blades", np.int64(5)).rotor.blades == 5
    assert replace_key(cfg, "rotor.speed_ratio", np.float64(0.9)).rotor.speed_ratio == 0.9


# ---------------------------------------------------------------------------- resolved defaults


def test_mass_center_and_flap_inertia_follow_the_blade() -> None:
    blade = Blade(length=6.0, mass=40.0)
    assert blade.mass_center == 3.0  # L / 2
    assert blade.flap_inertia == pytest.approx(40.0 * 36.0 / 3, rel=1e-15)  # m L^2 / 3


def test_lag_inertia_is_flap_plus_pitch_inertia() -> None:
    # thin rigid plate in its chord plane (docs/theory.md section 5): I_zeta = I_beta + I_theta
    blade = Blade(flap_inertia=190.0, pitch_inertia=0.5)
    assert blade.lag_inertia == 190.5


def test_parallel_axis_bound_accepts_a_point_mass_at_the_tip() -> None:
    # I = m L^2 exactly as a user types it: must not fail on round-off
    Blade(length=4.4, mass=30.0, mass_center=4.4, flap_inertia=580.8)


def test_resolved_defaults_are_written_as_numbers() -> None:
    text = dumps_toml(config_from_dict({"blade": {"length": 6.0}}))
    assert re.search(r"^mass_center = 3\.0 ", text, re.M)
    assert re.search(r"^flap_inertia = 360\.0 ", text, re.M)


# ---------------------------------------------------------------------------- round trip

# a value different from the default for every key, consistent as a whole
NON_DEFAULT: dict[str, dict[str, Any]] = {
    "rotor": {"blades": 5, "nominal_speed": 40.0, "speed_ratio": 0.8, "hub_radius": 0.25},
    "flexbeam": {
        "length": 0.6,
        "axial_stiffness": 1.5e8,
        "flap_stiffness": 2.5e4,
        "lag_stiffness": 3.0e5,
        "torsion_stiffness": 1.2e3,
        "precone": 0.05,
        "prelag": -0.02,
        "pitch": 0.1,
        "damping_coefficient": 6.4e-4,
        "sections": [
            {
                "station": 0.0,
                "axial_stiffness": 2e8,
                "flap_stiffness": 3e4,
                "lag_stiffness": 4e5,
                "torsion_stiffness": 1.5e3,
            },
            {
                "station": 0.6,
                "axial_stiffness": 1e8,
                "flap_stiffness": 1e4,
                "lag_stiffness": 2e5,
                "torsion_stiffness": 1.0e3,
            },
        ],
    },
    "blade": {
        "length": 4.0,
        "mass": 28.0,
        "mass_center": 1.9,
        "flap_inertia": 160.0,
        "pitch_inertia": 0.4,
        "chord": 0.3,
        "precone": 0.025,
        "prelag": 0.01,
        "pitch": -0.1,
        "twist": -0.14,
        "mass_offset": 0.01,
        "aerodynamic_offset": -0.005,
    },
    "aero": {
        "air_density": 1.0,
        "lift_slope": 6.0,
        "drag_coefficient": 0.012,
        "moment_coefficient": -0.02,
        "airloads": "lift",
        "inflow": 0.05,
        "apparent_mass": 0.5,
        "inflow_distribution": "drees",
        "tip_loss": 0.97,
        "root_cutout": 0.5,
        "stall_angle": 0.25,
    },
    "control": {
        "system": "pitch_link_snubber",
        "torque_tube_stiffness": 3000.0,
        "pitch_link_stiffness": 1.2e5,
        "swashplate_point": [0.5, 0.15, -0.3],
        "pitch_arm_point": [0.0, 0.15, 0.0],
        "snubber_stiffness": 1.0e5,
        "snubber_ground_point": [0.5, -0.15, -0.3],
        "snubber_arm_point": [0.0, -0.15, 0.0],
    },
    "lag_damper": {"damping": 500.0, "stiffness": 1000.0, "inoperative": [4, 2]},
    "fuselage": {
        "mass": 2000.0,
        "roll_inertia": 1400.0,
        "pitch_inertia": 4800.0,
        "hub_height": 1.1,
        "mass_center_below_reference": 0.3,
        "degrees_of_freedom": ["pitch", "roll"],
    },
    "landing_gear": {"stiffness": [1e3, 2e3, 3e3, 4e3], "damping": [5e3, 6e3, 7e3, 8e3]},
    "analysis": {"case": "air_resonance", "pitch": 0.2, "thrust": 0.0, "gravity": 9.80665},
    "flight": {
        "advance_ratio": 0.25,
        "shaft_angle": -0.05,
        "trim": "fixed",
        "cyclic": (0.01, -0.02),
    },
    "solver": {"tolerance": 1e-9, "max_iterations": 40, "flexbeam_steps": 16, "gauss_points": 8},
}


def test_non_default_table_changes_every_key() -> None:
    cfg = config_from_dict(NON_DEFAULT)
    same = [p for p in KEY_IDS if _get(cfg, p) == DEFAULTS[p]]
    assert not same, f"NON_DEFAULT does not change {same}"


@pytest.mark.parametrize("path", KEY_IDS)
def test_every_key_round_trips_through_toml(path: str) -> None:
    cfg = config_from_dict(NON_DEFAULT)
    back = config_from_toml(dumps_toml(cfg))
    assert _get(back, path) == _get(cfg, path)
    assert type(_get(back, path)) is type(_get(cfg, path))


def test_whole_configuration_round_trips() -> None:
    cfg = config_from_dict(NON_DEFAULT)
    assert config_from_toml(dumps_toml(cfg)) == cfg
    assert config_from_dict(config_to_dict(cfg)) == cfg
    assert config_from_toml(tomli_w.dumps(config_to_dict(cfg))) == cfg


def test_canonical_order_of_lists() -> None:
    cfg = config_from_dict(NON_DEFAULT)
    assert cfg.fuselage.degrees_of_freedom == ("roll", "pitch")
    assert cfg.lag_damper.inoperative == (2, 4)


@pytest.mark.parametrize(
    "x", [0.1, 1e-10, 2.0e8, 193.60000000000002, 5e-324, 1.7976931348623157e308, -0.0, 1 / 3]
)
def test_floats_are_written_exactly(x: float) -> None:
    cfg = replace_key(Config(), "blade.aerodynamic_offset", x)
    back = config_from_toml(dumps_toml(cfg)).blade.aerodynamic_offset
    assert back == x
    assert math.copysign(1, back) == math.copysign(1, x)


@pytest.mark.parametrize("name", [name for name, _ in list_presets()])
def test_presets_round_trip(name: str) -> None:
    cfg = load_config(name)
    assert config_from_toml(dumps_toml(cfg)) == cfg


# ---------------------------------------------------------------------------- validation

PI_2 = math.pi / 2
NAN, INF = math.nan, math.inf

# (key path, bad value, message): one row per rule of docs/config.md
BAD_VALUES = [
    ("rotor.blades", 2, r"rotor\.blades = 2: must be an integer in \[3, 64\]$"),
    ("rotor.blades", 3.0, r"rotor\.blades = 3\.0: must be an integer in \[3, 64\]$"),
    ("rotor.blades", True, r"rotor\.blades = True: must be an integer in \[3, 64\]$"),
    ("rotor.blades", "4", r"rotor\.blades = '4': must be an integer in \[3, 64\]$"),
    ("rotor.nominal_speed", 0, r"rotor\.nominal_speed = 0 rad/s: must be > 0$"),
    (
        "rotor.nominal_speed",
        "fast",
        r"rotor\.nominal_speed = 'fast': must be a number in rad/s, > 0$",
    ),
    ("rotor.nominal_speed", False, r"rotor\.nominal_speed = False: must be a number in rad/s"),
    ("rotor.speed_ratio", -1.0, r"rotor\.speed_ratio = -1\.0: must be > 0$"),
    ("rotor.hub_radius", -0.1, r"rotor\.hub_radius = -0\.1 m: must be >= 0$"),
    ("flexbeam.length", -0.5, r"flexbeam\.length = -0\.5 m: must be > 0$"),
    ("flexbeam.length", NAN, r"flexbeam\.length = nan m: must be finite and > 0$"),
    ("flexbeam.length", INF, r"flexbeam\.length = inf m: must be finite and > 0$"),
    (
        "flexbeam.length",
        10**400,
        r"flexbeam\.length = 100000000000\.\.\.\(401 digits\) m: must be a "
        r"finite number, > 0$",
    ),
    ("flexbeam.length", [0.5], r"flexbeam\.length = \[0\.5\] m: must be a number in m, > 0$"),
    ("flexbeam.axial_stiffness", 0.0, r"flexbeam\.axial_stiffness = 0\.0 N: must be > 0$"),
    ("flexbeam.flap_stiffness", -1.0, r"flexbeam\.flap_stiffness = -1\.0 N m\^2: must be > 0$"),
    ("flexbeam.lag_stiffness", 0, r"flexbeam\.lag_stiffness = 0 N m\^2: must be > 0$"),
    (
        "flexbeam.torsion_stiffness",
        NAN,
        r"flexbeam\.torsion_stiffness = nan N m\^2: must be finite",
    ),
    ("flexbeam.precone", 2.0, r"flexbeam\.precone = 2\.0 rad: must be in \(-pi/2, pi/2\)$"),
    ("flexbeam.prelag", -1.6, r"flexbeam\.prelag = -1\.6 rad: must be in \(-pi/2, pi/2\)$"),
    ("flexbeam.pitch", PI_2, r"flexbeam\.pitch = 1\.5707963267948966 rad: must be in \(-pi/2"),
    (
        "flexbeam.damping_coefficient",
        -1e-4,
        r"flexbeam\.damping_coefficient = -0\.0001 s: must be >= 0$",
    ),
    ("flexbeam.sections", "x", r"flexbeam\.sections = 'x': must be a list of tables"),
    ("blade.length", 0.0, r"blade\.length = 0\.0 m: must be > 0$"),
    ("blade.mass", -30.0, r"blade\.mass = -30\.0 kg: must be > 0$"),
    ("blade.mass_center", 0.0, r"blade\.mass_center = 0\.0 m: must be > 0$"),
    (
        "blade.mass_center",
        5.0,
        r"blade\.mass_center = 5\.0 m: must be in \(0, blade\.length = 4\.4 m\]$",
    ),
    ("blade.mass_center", "half", r"blade\.mass_center = 'half': must be a number in m"),
    ("blade.flap_inertia", -1.0, r"blade\.flap_inertia = -1\.0 kg m\^2: must be > 0$"),
    (
        "blade.flap_inertia",
        100.0,
        r"blade\.flap_inertia = 100\.0 kg m\^2: must be >= mass \* mass_center\*\*2 = "
        r"145\.2\d* kg m\^2 "
        r"\(parallel-axis bound",
    ),
    ("blade.pitch_inertia", 0.0, r"blade\.pitch_inertia = 0\.0 kg m\^2: must be > 0$"),
    ("blade.chord", -0.27, r"blade\.chord = -0\.27 m: must be > 0$"),
    ("blade.precone", 3.0, r"blade\.precone = 3\.0 rad: must be in \(-pi/2, pi/2\)$"),
    ("blade.prelag", INF, r"blade\.prelag = inf rad: must be finite and in \(-pi/2, pi/2\)$"),
    ("blade.pitch", -PI_2, r"blade\.pitch = -1\.57\d* rad: must be in \(-pi/2, pi/2\)$"),
    ("blade.twist", 2.0, r"blade\.twist = 2\.0 rad: must be in \(-pi/2, pi/2\)$"),
    ("blade.mass_offset", NAN, r"blade\.mass_offset = nan m: must be finite$"),
    (
        "blade.mass_offset",
        0.2,
        r"blade\.pitch_inertia = 0\.3 kg m\^2: must be >= mass \* mass_offset\*\*2 = "
        r"1\.2\d* kg m\^2",
    ),
    (
        "blade.aerodynamic_offset",
        "ahead",
        r"blade\.aerodynamic_offset = 'ahead': must be a number in m",
    ),
    ("aero.air_density", -1.0, r"aero\.air_density = -1\.0 kg/m\^3: must be >= 0$"),
    ("aero.lift_slope", -5.7, r"aero\.lift_slope = -5\.7 1/rad: must be >= 0$"),
    ("aero.drag_coefficient", -0.01, r"aero\.drag_coefficient = -0\.01: must be >= 0$"),
    ("aero.moment_coefficient", INF, r"aero\.moment_coefficient = inf: must be finite$"),
    (
        "aero.airloads",
        "theodorsen",
        r"aero\.airloads = 'theodorsen': must be one of 'lift' \| 'quasi_steady' \| 'greenberg'$",
    ),
    (
        "aero.inflow",
        "uniform",
        r"aero\.inflow = 'uniform': must be 'momentum' \| 'quasi_static' \| 'dynamic' "
        r"or a number \(finite\)$",
    ),
    (
        "aero.inflow",
        "momentun",
        r"aero\.inflow = 'momentun': must be .*; did you mean 'momentum'\?$",
    ),
    ("aero.inflow", NAN, r"aero\.inflow = nan: must be finite$"),
    (
        "aero.apparent_mass",
        "tuckerman",
        r"aero\.apparent_mass = 'tuckerman': must be 'pitt_peters' \| 'uncorrected' or a number",
    ),
    ("aero.apparent_mass", -1.0, r"aero\.apparent_mass = -1(\.0)?: must be >= 0"),
    (
        "aero.inflow_distribution",
        "dress",
        r"aero\.inflow_distribution = 'dress': must be one of 'uniform' \| 'drees'; "
        r"did you mean 'drees'\?$",
    ),
    ("aero.inflow", True, r"aero\.inflow = True: must be 'momentum'"),
    ("aero.tip_loss", 0.0, r"aero\.tip_loss = 0\.0: must be in \(0, 1\]$"),
    ("aero.tip_loss", 1.1, r"aero\.tip_loss = 1\.1: must be in \(0, 1\]$"),
    ("aero.root_cutout", -1.0, r"aero\.root_cutout = -1\.0 m: must be >= 0$"),
    ("aero.root_cutout", 4.4, r"aero\.root_cutout = 4\.4 m: must be < blade\.length = 4\.4 m$"),
    ("aero.stall_angle", 0.0, r"aero\.stall_angle = 0\.0 rad: must be in \(0, pi/2\)$"),
    ("aero.stall_angle", 1.6, r"aero\.stall_angle = 1\.6 rad: must be in \(0, pi/2\)$"),
    (
        "control.system",
        "swashplate",
        r"control\.system = 'swashplate': must be one of 'none' \| 'torque_tube' \| "
        r"'pitch_link' \| "
        r"'pitch_link_snubber'$",
    ),
    ("control.system", "pitch-link", r"did you mean 'pitch_link'\?$"),
    (
        "control.torque_tube_stiffness",
        -1.0,
        r"control\.torque_tube_stiffness = -1\.0 N m/rad: must be >= 0$",
    ),
    (
        "control.pitch_link_stiffness",
        -1.0,
        r"control\.pitch_link_stiffness = -1\.0 N/m: must be >= 0$",
    ),
    ("control.snubber_stiffness", NAN, r"control\.snubber_stiffness = nan N/m: must be finite"),
    (
        "control.swashplate_point",
        [0.0, 0.0],
        r"control\.swashplate_point = \[0\.0, 0\.0\]: must be a list of 3 numbers \(u1, v1, w1\)$",
    ),
    (
        "control.swashplate_point",
        [0.0, 0.0, NAN],
        r"control\.swashplate_point\[2\] = nan m: must be finite$",
    ),
    (
        "control.pitch_arm_point",
        "tip",
        r"control\.pitch_arm_point = 'tip': must be a list of 3 numbers \(x1, y1, z1\)",
    ),
    (
        "control.pitch_arm_point",
        [0, True, 0],
        r"control\.pitch_arm_point\[1\] = True: must be a number in m",
    ),
    (
        "control.snubber_ground_point",
        [1, 2, 3, 4],
        r"control\.snubber_ground_point = \[1, 2, 3, 4\]: must be a list of 3",
    ),
    (
        "control.snubber_arm_point",
        [INF, 0, 0],
        r"control\.snubber_arm_point\[0\] = inf m: must be finite$",
    ),
    ("lag_damper.damping", -1.0, r"lag_damper\.damping = -1\.0 N m s/rad: must be >= 0$"),
    ("lag_damper.stiffness", -1.0, r"lag_damper\.stiffness = -1\.0 N m/rad: must be >= 0$"),
    ("lag_damper.inoperative", [0], r"lag_damper\.inoperative\[0\] = 0: must be an integer >= 1$"),
    (
        "lag_damper.inoperative",
        [1.5],
        r"lag_damper\.inoperative\[0\] = 1\.5: must be an integer >= 1$",
    ),
    (
        "lag_damper.inoperative",
        [1, 1],
        r"lag_damper\.inoperative = \[1, 1\]: must be .*without duplicates",
    ),
    (
        "lag_damper.inoperative",
        1,
        r"lag_damper\.inoperative = 1: must be a list of distinct integers",
    ),
    (
        "lag_damper.inoperative",
        [5],
        r"lag_damper\.inoperative = \[5\]: must be blade numbers in 1\.\.4 \(rotor\.blades = 4\)$",
    ),
    ("fuselage.mass", 0.0, r"fuselage\.mass = 0\.0 kg: must be > 0$"),
    ("fuselage.roll_inertia", -1.0, r"fuselage\.roll_inertia = -1\.0 kg m\^2: must be > 0$"),
    ("fuselage.pitch_inertia", 0, r"fuselage\.pitch_inertia = 0 kg m\^2: must be > 0$"),
    ("fuselage.hub_height", NAN, r"fuselage\.hub_height = nan m: must be finite$"),
    (
        "fuselage.mass_center_below_reference",
        -INF,
        r"fuselage\.mass_center_below_reference = -inf m: must be finite$",
    ),
    (
        "fuselage.degrees_of_freedom",
        ["Z"],
        r"fuselage\.degrees_of_freedom contains 'Z': must be a list of distinct names from "
        r"'X', 'Y', "
        r"'roll', 'pitch'$",
    ),
    ("fuselage.degrees_of_freedom", ["rol"], r"contains 'rol': .*; did you mean 'roll'\?$"),
    ("fuselage.degrees_of_freedom", ["roll", "roll"], r"without duplicates"),
    (
        "fuselage.degrees_of_freedom",
        "roll",
        r"fuselage\.degrees_of_freedom = 'roll': must be a list",
    ),
    (
        "landing_gear.stiffness",
        [1.0, 2.0, 3.0],
        r"landing_gear\.stiffness = \[1\.0, 2\.0, 3\.0\]: must be a list of 4 numbers "
        r"\(X, Y, roll, pitch\), each >= 0$",
    ),
    (
        "landing_gear.stiffness",
        [1, 2, 3, -4],
        r"landing_gear\.stiffness\[3\] = -4 N m/rad: must be >= 0$",
    ),
    (
        "landing_gear.damping",
        [NAN, 0, 0, 0],
        r"landing_gear\.damping\[0\] = nan N s/m: must be finite",
    ),
    (
        "analysis.case",
        "hover",
        r"analysis\.case = 'hover': must be one of 'hub_fixed' \| 'air_resonance' \| "
        r"'ground_resonance'$",
    ),
    ("analysis.pitch", 1.6, r"analysis\.pitch = 1\.6 rad: must be in \(-pi/2, pi/2\)$"),
    (
        "analysis.thrust",
        "mass",
        r"analysis\.thrust = 'mass': must be 'weight' or a number \(finite\)",
    ),
    ("analysis.thrust", NAN, r"analysis\.thrust = nan N: must be finite$"),
    ("analysis.gravity", -9.81, r"analysis\.gravity = -9\.81 m/s\^2: must be >= 0$"),
    ("flight.advance_ratio", 1.5, r"flight\.advance_ratio = 1\.5: must be in \[0, 1\]$"),
    ("flight.advance_ratio", -0.1, r"flight\.advance_ratio = -0\.1: must be in \[0, 1\]$"),
    ("flight.shaft_angle", 1.3, r"flight\.shaft_angle = 1\.3 rad: must be in \(-1\.2310, 1\.23"),
    ("flight.trim", "zero", r"flight\.trim = 'zero': must be one of 'zero_moment' \| 'fixed'$"),
    ("flight.cyclic", [0.0], r"flight\.cyclic = \[0\.0\]: must be a list of 2 numbers"),
    ("flight.cyclic", [0.0, NAN], r"flight\.cyclic"),
    ("solver.tolerance", 0.0, r"solver\.tolerance = 0\.0: must be > 0$"),
    (
        "solver.max_iterations",
        0,
        r"solver\.max_iterations = 0: must be an integer in \[1, 100000\]$",
    ),
    (
        "solver.max_iterations",
        10.0,
        r"solver\.max_iterations = 10\.0: must be an integer in \[1, 100000\]$",
    ),
    (
        "solver.flexbeam_steps",
        3,
        r"solver\.flexbeam_steps = 3: must be an integer in \[4, 10000\]$",
    ),
    ("solver.gauss_points", 1, r"solver\.gauss_points = 1: must be an integer in \[2, 1000\]$"),
]


def _one(path: str, value: Any) -> dict[str, dict[str, Any]]:
    section, key = path.split(".")
    return {section: {key: value}}


@pytest.mark.parametrize(
    ("path", "value", "message"), BAD_VALUES, ids=[f"{p}={v!r}" for p, v, _ in BAD_VALUES]
)
def test_bad_value(path: str, value: Any, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        config_from_dict(_one(path, value))


def test_every_key_has_a_validation_row() -> None:
    tested = {p for p, _, _ in BAD_VALUES}
    untested = [p for p in KEY_IDS if p not in tested]
    assert not untested


@pytest.mark.parametrize(
    ("path", "value"),
    [(p, v) for p, v, _ in BAD_VALUES],
    ids=[f"{p}={v!r}" for p, v, _ in BAD_VALUES],
)
def test_bad_value_through_replace_key_and_override(path: str, value: Any, write_toml: Any) -> None:
    with pytest.raises(ConfigError, match=re.escape(path.split(".")[0])):
        replace_key(Config(), path, value)


# control.system -> the stiffness that must then be > 0 ([H79] cases II-IV need their element)
CONTROL_CROSS = [
    (
        "torque_tube",
        {},
        r"control\.torque_tube_stiffness = 0\.0 N m/rad: must be > 0 when "
        r"control\.system = 'torque_tube'$",
    ),
    (
        "pitch_link",
        {},
        r"control\.pitch_link_stiffness = 0\.0 N/m: must be > 0 when "
        r"control\.system = 'pitch_link'$",
    ),
    (
        "pitch_link_snubber",
        {},
        r"control\.pitch_link_stiffness = 0\.0 N/m: must be > 0 when "
        r"control\.system = 'pitch_link_snubber'$",
    ),
    (
        "pitch_link_snubber",
        {"pitch_link_stiffness": 1e5},
        r"control\.snubber_stiffness = 0\.0 N/m: must be > 0 when "
        r"control\.system = 'pitch_link_snubber'$",
    ),
]


@pytest.mark.parametrize(
    ("system", "extra", "message"), CONTROL_CROSS, ids=["II", "III", "IV-link", "IV-snubber"]
)
def test_control_system_needs_its_stiffness(
    system: str, extra: dict[str, Any], message: str
) -> None:
    with pytest.raises(ConfigError, match=message):
        config_from_dict({"control": {"system": system, **extra}})


def test_inoperative_dampers_follow_the_blade_count() -> None:
    cfg = config_from_dict({"rotor": {"blades": 5}, "lag_damper": {"inoperative": [5]}})
    assert cfg.lag_damper.inoperative == (5,)


@pytest.mark.parametrize("inflow", ["momentum", "quasi_static", "dynamic", 0.05, 0, -0.01])
def test_inflow_accepts_models_and_numbers(inflow: Any) -> None:
    assert config_from_dict({"aero": {"inflow": inflow}}).aero.inflow == inflow


def test_vacuum_is_allowed() -> None:
    assert config_from_dict({"aero": {"air_density": 0}}).lock_number == 0.0


# ---------------------------------------------------------------------------- sections

STIFF = {
    "axial_stiffness": 2e8,
    "flap_stiffness": 2e4,
    "lag_stiffness": 4e5,
    "torsion_stiffness": 1.5e3,
}


def _sections(*stations: float, **change: Any) -> dict[str, Any]:
    return {"flexbeam": {"sections": [{"station": s, **STIFF, **change} for s in stations]}}


def test_sections_are_frozen_dataclasses() -> None:
    fb = config_from_dict(_sections(0.0, 0.2, 0.5)).flexbeam
    assert fb.sections == tuple(FlexbeamSection(station=s, **STIFF) for s in (0.0, 0.2, 0.5))
    assert not fb.is_uniform
    assert Flexbeam().is_uniform


def test_last_station_within_round_off_of_the_length() -> None:
    config_from_dict(_sections(0.0, 0.5 * (1 + 1e-13)))


BAD_SECTIONS = [
    (
        _sections(0.1, 0.5),
        r"flexbeam\.sections\[0\]\.station = 0\.1 m: must be 0 \(the flexbeam root\)$",
    ),
    (
        _sections(0.0, 0.3, 0.3, 0.5),
        r"flexbeam\.sections\[2\]\.station = 0\.3 m: "
        r"must be > flexbeam\.sections\[1\]\.station = 0\.3 m",
    ),
    (
        _sections(0.0, 0.4),
        r"flexbeam\.sections\[1\]\.station = 0\.4 m: must be flexbeam\.length = 0\.5 m \(the last",
    ),
    (
        _sections(0.0, 0.5, 1.0),
        r"flexbeam\.sections\[2\]\.station = 1\.0 m: must be flexbeam\.length",
    ),
    (
        _sections(0.0),
        r"flexbeam\.sections\[0\]\.station = 0\.0 m: must be flexbeam\.length = 0\.5 m",
    ),
    (_sections(-0.1, 0.5), r"flexbeam\.sections\[0\]\.station = -0\.1 m: must be >= 0$"),
    (
        _sections(0.0, 0.5, flap_stiffness=-1),
        r"flexbeam\.sections\[0\]\.flap_stiffness = -1 N m\^2: must be > 0$",
    ),
    (
        _sections(0.0, 0.5, torsion_stiffness=NAN),
        r"flexbeam\.sections\[0\]\.torsion_stiffness = nan",
    ),
    (
        {"flexbeam": {"sections": [{"station": 0.0}]}},
        r"flexbeam\.sections\[0\]: missing key 'axial_stiffness'",
    ),
    (
        {"flexbeam": {"sections": [{"station": 0.0, "stiffness": 1, **STIFF}]}},
        r"unknown key 'flexbeam\.sections\[0\]\.stiffness'",
    ),
    (
        {"flexbeam": {"sections": [3.0]}},
        r"flexbeam\.sections\[0\] = 3\.0: must be a table \{station, ",
    ),
]


@pytest.mark.parametrize(
    ("doc", "message"),
    BAD_SECTIONS,
    ids=[
        "first-not-0",
        "not-increasing",
        "short",
        "long",
        "single",
        "negative",
        "bad-stiffness",
        "nan-stiffness",
        "missing-key",
        "unknown-key",
        "not-a-table",
    ],
)
def test_bad_sections(doc: dict[str, Any], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        config_from_dict(doc)


# ---------------------------------------------------------------------------- unknown names


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ({"rotr": {}}, r"^unknown section 'rotr'; did you mean 'rotor'\?$"),
        ({"zzz": {}}, r"^unknown section 'zzz'; valid: rotor, flexbeam, .*, solver, meta$"),
        (
            {"flexbeam": {"lenght": 0.5}},
            r"^unknown key 'flexbeam\.lenght'; did you mean 'length'\?$",
        ),
        ({"blade": {"mass_centre": 2.0}}, r"did you mean 'mass_center'\?$"),
        ({"rotor": {"qqq": 1}}, r"^unknown key 'rotor\.qqq'; valid: blades, nominal_speed, "),
        ({"rotor": 5}, r"^rotor = 5: must be a table \(a \[rotor\] section\)$"),
        (
            {"meta": {"descripton": "x"}},
            r"unknown key 'meta\.descripton'; did you mean 'description'",
        ),
        ({"meta": {"description": 3}}, r"meta\.description = 3: must be a one-line string"),
        (
            {"meta": {"target_frequencies": {"lag": -1}}},
            r"meta\.target_frequencies\.lag = -1 1/rev",
        ),
    ],
    ids=[
        "section",
        "section-far",
        "key",
        "key-2",
        "key-far",
        "not-a-table",
        "meta-key",
        "meta-description",
        "meta-target",
    ],
)
def test_unknown_names_and_shapes(doc: dict[str, Any], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        config_from_dict(doc)


def test_replace_key_suggests() -> None:
    with pytest.raises(
        ConfigError, match=r"unknown key 'rotor\.speed_ration'; did you mean 'speed_ratio'"
    ):
        replace_key(Config(), "rotor.speed_ration", 0.8)
    with pytest.raises(ConfigError, match=r"unknown section 'roter'; did you mean 'rotor'"):
        replace_key(Config(), "roter.speed_ratio", 0.8)


def test_replace_key_returns_a_validated_copy(nominal: Config) -> None:
    new = replace_key(nominal, "rotor.speed_ratio", 0.8)
    assert new.rotor.speed_ratio == 0.8
    assert nominal.rotor.speed_ratio == 1.0
    assert new.rotor_speed == pytest.approx(0.8 * 44.4, rel=1e-15)
    with pytest.raises(
        ConfigError, match=r"control\.torque_tube_stiffness = 0\.0 N m/rad: must be > 0"
    ):
        replace_key(nominal, "control.system", "torque_tube")


# ---------------------------------------------------------------------------- files and sources


def test_file_error_names_the_file(write_toml: Any) -> None:
    path = write_toml("[flexbeam]\nlength = -0.5\n")
    with pytest.raises(
        ConfigError, match=rf"^flexbeam\.length = -0\.5 m: must be > 0 \({re.escape(str(path))}\)$"
    ):
        load_config(path)
    with pytest.raises(ConfigError, match=r"must be > 0 \(.*rotor\.toml\)$"):
        load_config(str(path))


def test_missing_file() -> None:
    with pytest.raises(ConfigError, match=r"^configuration file not found: no/such\.toml$"):
        load_config("no/such.toml")


def test_invalid_toml(write_toml: Any) -> None:
    path = write_toml("[rotor\nblades = 4\n")
    with pytest.raises(ConfigError, match=r"^invalid TOML: .*line 1.* \(.*rotor\.toml\)$"):
        load_config(path)


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.toml"
    path.write_bytes(b'[meta]\ndescription = "\xe9"\n')
    with pytest.raises(ConfigError, match=r"not UTF-8"):
        load_config(path)


def test_directory_is_not_a_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"cannot read"):
        load_config(tmp_path)


def test_unknown_preset_suggests() -> None:
    with pytest.raises(
        ConfigError, match=r"^'nominl' is neither a preset nor a file; did you mean 'nominal'\?$"
    ):
        load_config("nominl")
    with pytest.raises(ConfigError, match=r"^unknown preset 'case-V'; did you mean"):
        preset_path("case-V")


def test_file_with_meta_loads(write_toml: Any) -> None:
    path = write_toml('[meta]\ndescription = "mine"\n[rotor]\nblades = 3\n')
    assert load_config(path).rotor.blades == 3
    assert read_meta(path) == {"description": "mine", "target_frequencies": {}}


# ---------------------------------------------------------------------------- overrides


@pytest.mark.parametrize(
    ("override", "path", "expected"),
    [
        ("flexbeam.precone=0.05", "flexbeam.precone", 0.05),
        ("rotor.blades=5", "rotor.blades", 5),
        ("rotor.speed_ratio = 1", "rotor.speed_ratio", 1.0),
        ("flexbeam.lag_stiffness=5.5e4", "flexbeam.lag_stiffness", 5.5e4),
        ("landing_gear.damping=[0,0,0,0]", "landing_gear.damping", (0.0, 0.0, 0.0, 0.0)),
        (
            "fuselage.degrees_of_freedom=['roll', 'pitch']",
            "fuselage.degrees_of_freedom",
            ("roll", "pitch"),
        ),
        ("fuselage.degrees_of_freedom=[]", "fuselage.degrees_of_freedom", ()),
        ("aero.inflow=dynamic", "aero.inflow", "dynamic"),
        ('aero.inflow="quasi_static"', "aero.inflow", "quasi_static"),
        ("aero.inflow=0.04", "aero.inflow", 0.04),
        ("analysis.thrust=weight", "analysis.thrust", "weight"),
        ("analysis.case=ground_resonance", "analysis.case", "ground_resonance"),
        ("lag_damper.inoperative=[3]", "lag_damper.inoperative", (3,)),
    ],
    ids=lambda x: x if isinstance(x, str) else None,
)
def test_override(override: str, path: str, expected: Any) -> None:
    assert _get(load_config("nominal", [override]), path) == expected


def test_overrides_together_and_resolved_defaults() -> None:
    cfg = load_config("nominal", ["control.system=pitch_link", "control.pitch_link_stiffness=1e5"])
    assert cfg.control.system == "pitch_link"
    with pytest.raises(
        ConfigError,
        match=r"\(preset 'nominal' with --set rotor\.blades=5 "
        r"--set control\.system=pitch_link\)$",
    ):
        load_config("nominal", ["rotor.blades=5", "control.system=pitch_link"])
    # the preset gives mass_center explicitly, so it stays; a file without it follows L
    cfg = config_from_dict({"blade": {"length": 5.0}})
    assert cfg.blade.mass_center == 2.5


def test_override_on_a_file_without_the_section(write_toml: Any) -> None:
    path = write_toml("[rotor]\nblades = 3\n")
    assert load_config(path, ["solver.gauss_points=4"]).solver.gauss_points == 4


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("flexbeam.precone", r"^--set flexbeam\.precone: expected SECTION\.KEY=VALUE"),
        ("flexbeam.precone=", r"^--set flexbeam\.precone=: expected SECTION\.KEY=VALUE"),
        ("precone=0.05", r"^--set precone=0\.05: the key must be SECTION\.KEY"),
        ("a.b.c=1", r"the key must be SECTION\.KEY"),
        (
            "landing_gear.damping=[0,0,0",
            r"^--set landing_gear\.damping=\[0,0,0: the value is not a TOML value",
        ),
        ("control.system=pitch link", r"the value is not a TOML value"),
        (
            "flexbeam.lenght=0.5",
            r"^unknown key 'flexbeam\.lenght'; did you mean 'length'\? "
            r"\(preset 'nominal' with --set flexbeam\.lenght=0\.5\)$",
        ),
        (
            "flexbeam.length=-1",
            r"^flexbeam\.length = -1 m: must be > 0 \(preset 'nominal' with --set",
        ),
        (
            "control.system=pitch_link",
            r"control\.pitch_link_stiffness = 0\.0 N/m: must be > 0 when",
        ),
        ("rotor.blades=four", r"rotor\.blades = 'four': must be an integer in \[3, 64\]"),
        (
            "landing_gear.damping=[0,0,0]",
            r"landing_gear\.damping = \[0, 0, 0\]: must be a list of 4",
        ),
        ("rotor.speed_ratio=nan", r"rotor\.speed_ratio = nan: must be finite"),
    ],
    ids=[
        "no-equals",
        "empty-value",
        "no-section",
        "too-deep",
        "bad-toml",
        "two-words",
        "unknown-key",
        "range",
        "cross-check",
        "bare-word",
        "short-list",
        "nan",
    ],
)
def test_bad_override(override: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        load_config("nominal", [override])


# ---------------------------------------------------------------------------- derived quantities


def test_derived_quantities_of_nominal(nominal: Config) -> None:
    # hand computation from the preset values (docs/presets.md)
    R = 0.3 + 0.5 + 4.4
    I_beta = 193.6
    Omega0 = 44.4
    assert nominal.rotor_speed == 44.4
    assert nominal.radius == pytest.approx(R, rel=1e-15)
    assert nominal.solidity == pytest.approx(4 * 0.27 / (math.pi * R), rel=1e-15)
    assert nominal.lock_number == pytest.approx(1.225 * 5.7 * 0.27 * R**4 / I_beta, rel=1e-14)
    assert nominal.flexbeam_flap_stiffness_nondim == pytest.approx(
        2e4 / (0.5 * I_beta * Omega0**2), rel=1e-14
    )
    assert nominal.flexbeam_lag_stiffness_nondim == pytest.approx(
        8.1e4 / (0.5 * I_beta * Omega0**2), rel=1e-14
    )
    assert nominal.flexbeam_torsion_stiffness_nondim == pytest.approx(
        1.5e3 / (0.5 * I_beta * Omega0**2), rel=1e-14
    )
    derived = derived_quantities(nominal)
    assert list(derived) == list(DERIVED_QUANTITIES)
    assert derived["lag_inertia"] == pytest.approx(193.9, rel=1e-15)


def test_case_II_torque_tube_is_the_paper_nominal() -> None:
    # [H79] Fig. 8: nominal K-theta-bar = 0.009, defined here as K_theta / (I_beta Omega_0^2)
    for name in ("case-II", "air-resonance-IIA", "ground-resonance-IIB"):
        assert load_config(name).torque_tube_stiffness_nondim == pytest.approx(0.009, rel=1e-12)


# ---------------------------------------------------------------------------- presets

PRESETS = [name for name, _ in list_presets()]


def test_preset_names() -> None:
    required = {
        "nominal",
        "case-I",
        "case-II",
        "case-III-L",
        "case-III-T",
        "case-IV-L",
        "case-IV-T",
        "case-III-L-inboard",
        "case-III-T-inboard",
        "air-resonance-IIA",
        "ground-resonance-IIB",
    }
    assert required <= set(PRESETS)


@pytest.mark.parametrize("name", PRESETS)
def test_preset_gives_every_key_and_a_description(name: str) -> None:
    import tomllib

    raw = tomllib.loads(preset_path(name).read_text(encoding="utf-8"))
    missing = [f"{s}.{k}" for s, k in ALL_KEYS if k not in raw.get(s, {})]
    assert not missing, f"preset {name} relies on defaults for {missing}"
    description = dict(list_presets())[name]
    assert description
    assert "\n" not in description
    assert len(description) <= 100


def test_case_I_is_nominal() -> None:
    assert load_config("case-I") == load_config("nominal")


# (preset, system, pitch arm J, swashplate S): the geometry of docs/presets.md,
# "Pitch-control systems"
LINK_GEOMETRY = [
    ("case-III-L", "pitch_link", (0.0, 0.15, 0.0), (0.5, 0.15, -0.3)),
    ("case-III-T", "pitch_link", (0.0, -0.15, 0.0), (0.5, -0.15, -0.3)),
    ("case-III-L-inboard", "pitch_link", (-0.5, 0.15, 0.0), (0.0, 0.15, -0.3)),
    ("case-III-T-inboard", "pitch_link", (-0.5, -0.15, 0.0), (0.0, -0.15, -0.3)),
    ("case-IV-L", "pitch_link_snubber", (0.0, 0.15, 0.0), (0.5, 0.15, -0.3)),
    ("case-IV-T", "pitch_link_snubber", (0.0, -0.15, 0.0), (0.5, -0.15, -0.3)),
]


@pytest.mark.parametrize(
    ("name", "system", "arm", "swashplate"), LINK_GEOMETRY, ids=[g[0] for g in LINK_GEOMETRY]
)
def test_pitch_link_geometry(
    name: str, system: str, arm: tuple[float, ...], swashplate: tuple[float, ...]
) -> None:
    c = load_config(name).control
    assert (c.system, c.pitch_arm_point, c.swashplate_point) == (system, arm, swashplate)
    assert c.pitch_link_stiffness == 1.5e5
    if system == "pitch_link_snubber":
        # the snubber is on the opposite edge, its link as long as the pitch link
        assert c.snubber_arm_point == (0.0, -arm[1], 0.0)
        assert c.snubber_ground_point == (0.5, -arm[1], -0.3)
        assert c.snubber_stiffness == 1.5e5


def test_inboard_geometry_is_the_paper_fig_11() -> None:
    # [H79] Fig. 11: u1-tilde = u1 / l = 0, x1-tilde = x1 / l = -1
    cfg = load_config("case-III-T-inboard")
    assert cfg.control.swashplate_point[0] / cfg.flexbeam.length == 0.0
    assert cfg.control.pitch_arm_point[0] / cfg.flexbeam.length == -1.0


def test_coupled_presets() -> None:
    a, b = load_config("air-resonance-IIA"), load_config("ground-resonance-IIB")
    assert (a.analysis.case, a.analysis.thrust, a.fuselage.degrees_of_freedom) == (
        "air_resonance",
        "weight",
        ("roll", "pitch"),
    )
    assert (b.analysis.case, b.analysis.thrust, b.fuselage.degrees_of_freedom) == (
        "ground_resonance",
        0.0,
        ("X", "Y", "roll", "pitch"),
    )
    assert a.control == b.control == load_config("case-II").control


def test_nominal_targets() -> None:
    # [H79] "Isolated Blade Stability": lag ~0.7, flap ~1.1, torsion ~2.5 per rev
    assert read_meta("nominal")["target_frequencies"] == {"lag": 0.7, "flap": 1.1, "torsion": 2.5}


# ---------------------------------------------------------------------------- documentation

DOCS = Path(__file__).resolve().parents[2] / "docs" / "config.md"


@pytest.mark.skipif(not DOCS.exists(), reason="docs/ not shipped with this copy")
@pytest.mark.parametrize("path", KEY_IDS)
def test_every_key_is_documented(path: str) -> None:
    section, key = path.split(".")
    text = DOCS.read_text(encoding="utf-8")
    part = text.split(f"## `[{section}]`")[1].split("\n## ")[0]
    assert re.search(rf"^\| `{key}` \|", part, re.M), f"{path} missing from docs/config.md"


# ---------------------------------------------------------------------------- property tests

KEY_NAMES = sorted({k for _, k in ALL_KEYS} | {"description", "target_frequencies", "station"})
WORDS = [
    "momentum",
    "dynamic",
    "weight",
    "none",
    "torque_tube",
    "pitch_link",
    "pitch_link_snubber",
    "hub_fixed",
    "air_resonance",
    "ground_resonance",
    "X",
    "Y",
    "roll",
    "pitch",
    "",
]

scalars = (
    st.booleans()
    | st.integers(min_value=-(2**63), max_value=2**63 - 1)
    | st.integers(min_value=-5, max_value=60)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.floats(min_value=-2.0, max_value=2.0)
    | st.sampled_from([1e308, -1e308, 5e-324, 1e200, 10**30])
    | st.sampled_from(WORDS)
    | st.text(max_size=6)
)
values = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=5)
        | st.dictionaries(st.sampled_from(KEY_NAMES) | st.text(max_size=4), inner, max_size=5)
    ),
    max_leaves=12,
)
tables = st.dictionaries(st.sampled_from(KEY_NAMES) | st.text(max_size=6), values, max_size=8)
documents = st.dictionaries(
    st.sampled_from([*SECTIONS, "meta"]) | st.text(max_size=6),
    tables | values,
    max_size=6,
)


def _perturb(changes: list[tuple[tuple[str, str], Any]]) -> dict[str, Any]:
    doc = config_to_dict(config_from_dict(NON_DEFAULT))
    for (section, key), value in changes:
        doc[section][key] = value
    return doc


# values of the right kind for some key: a perturbed document is often still valid
_PLAUSIBLE = [
    v for d in (NON_DEFAULT, config_to_dict(Config())) for t in d.values() for v in t.values()
]
plausible = st.sampled_from(_PLAUSIBLE) | st.floats(min_value=-1.0, max_value=10.0)

# a valid document with a few keys replaced: reaches the cross-section checks
perturbed = st.lists(st.tuples(st.sampled_from(ALL_KEYS), plausible | values), max_size=3).map(
    _perturb
)


def _config_or_config_error(build: Any) -> Config | None:
    try:
        cfg = build()
    except ConfigError:
        return None
    assert isinstance(cfg, Config)
    return cfg


@given(documents | perturbed)
def test_any_document_gives_a_config_or_a_config_error(doc: dict[str, Any]) -> None:
    cfg = _config_or_config_error(lambda: config_from_dict(doc))
    if cfg is not None:
        assert config_from_toml(dumps_toml(cfg)) == cfg
        derived_quantities(cfg)


@given(documents | perturbed)
def test_any_toml_file_gives_a_config_or_a_config_error(doc: dict[str, Any]) -> None:
    try:
        text = tomli_w.dumps(doc)
    except (TypeError, ValueError):
        return  # not representable in TOML (a non-table at the top level, ...)
    _config_or_config_error(lambda: config_from_toml(text))


@given(st.text(max_size=200))
def test_any_text_gives_a_config_or_a_config_error(text: str) -> None:
    _config_or_config_error(lambda: config_from_toml(text))


@given(
    st.lists(
        st.text(max_size=30)
        | st.builds(
            lambda s, k, v: f"{s}.{k}={v}",
            st.sampled_from(list(SECTIONS)),
            st.sampled_from(KEY_NAMES),
            st.text(max_size=12),
        ),
        max_size=3,
    )
)
def test_any_override_gives_a_config_or_a_config_error(overrides: list[str]) -> None:
    _config_or_config_error(lambda: load_config("nominal", overrides))


@pytest.mark.skipif(not DOCS.exists(), reason="docs/ not shipped with this copy")
def test_toml_examples_in_the_docs_load() -> None:
    text = DOCS.read_text(encoding="utf-8")
    blocks = re.findall(r"```toml\n(.*?)```", text, re.S)
    assert blocks
    for block in blocks:
        assert isinstance(config_from_toml(block, source="docs/config.md"), Config)
