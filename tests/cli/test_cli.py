"""Tests of the ``bearingless`` command line: output, exit status 0/1/2, one-line errors."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import bearingless.analysis
from bearingless.cli import main
from bearingless.config import config_from_dict, config_from_toml, load_config
from bearingless.errors import ConvergenceError, NotImplementedAnalysisError


def run(capsys: Any, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def assert_one_line_error(err: str, pattern: str) -> None:
    assert "Traceback" not in err
    assert err.count("\n") == 1, f"expected one line on stderr, got {err!r}"
    assert re.fullmatch(pattern, err.rstrip("\n")), err


# ---------------------------------------------------------------------------- success


def test_presets(capsys: Any) -> None:
    status, out, err = run(capsys, "presets")
    assert status == 0
    assert err == ""
    names = [line.split()[0] for line in out.splitlines()]
    assert "nominal" in names
    assert "case-IV-T" in names


def test_show_prints_a_loadable_configuration_and_derived_quantities(capsys: Any) -> None:
    status, out, err = run(capsys, "show", "nominal")
    assert status == 0
    assert err == ""
    assert config_from_toml(out) == load_config("nominal")
    for name in ("radius", "lock_number", "solidity", "flexbeam_lag_stiffness_nondim"):
        assert f"#   {name} " in out
    assert "lag ~0.7/rev, flap ~1.1/rev, torsion ~2.5/rev" in out
    assert "confirmed by the analysis" in out


def test_show_is_the_default_config(capsys: Any) -> None:
    assert (
        run(capsys, "show")[1].splitlines()[1:]
        == run(capsys, "show", "nominal")[1].splitlines()[1:]
    )


def test_show_with_overrides(capsys: Any) -> None:
    status, out, _ = run(
        capsys,
        "show",
        "case-II",
        "--set",
        "rotor.speed_ratio=0.8",
        "--set",
        "landing_gear.damping=[0,0,0,0]",
    )
    assert status == 0
    cfg = config_from_toml(out)
    assert cfg.rotor.speed_ratio == 0.8
    assert cfg.landing_gear.damping == (0.0, 0.0, 0.0, 0.0)
    assert "--set rotor.speed_ratio=0.8" in out.splitlines()[0]


def test_show_file(capsys: Any, write_toml: Any) -> None:
    path = write_toml("[rotor]\nblades = 3\n")
    status, out, _ = run(capsys, "show", str(path))
    assert status == 0
    assert config_from_toml(out).rotor.blades == 3


def test_show_json(capsys: Any) -> None:
    status, out, _ = run(capsys, "show", "case-II", "--json")
    assert status == 0
    data = json.loads(out)
    assert config_from_dict(data["config"]) == load_config("case-II")
    assert data["derived"]["torque_tube_stiffness_nondim"] == pytest.approx(0.009, rel=1e-12)


@pytest.mark.parametrize(
    "argv", [["--help"], ["show", "--help"], ["--version"]], ids=["help", "command-help", "version"]
)
def test_help_and_version(capsys: Any, argv: list[str]) -> None:
    assert run(capsys, *argv)[0] == 0


# ---------------------------------------------------------------------------- analyze


class FakeResult:
    """Stands in for the StabilityResult of the lead's analysis module."""

    def to_dict(self) -> dict[str, Any]:
        """Return a result of the documented JSON schema (docs/cli.md)."""
        mode = {
            "label": "lag",
            "sigma": 0.5,
            "omega": 31.0,
            "damping_ratio": 0.016,
            "frequency_per_rev": 0.7,
            "participation": {"zeta": 1.0},
        }
        return {
            "case": "hub_fixed",
            "frame": "rotating",
            "rotor_speed": 44.4,
            "equilibrium": {"tip_displacement": np.zeros(3)},
            "modes": [mode],
        }

    def format_table(self) -> str:
        """Return a table."""
        return "mode  sigma\nlag   0.5"


def test_analyze_runs_the_analysis_of_the_configuration(capsys: Any, monkeypatch: Any) -> None:
    seen: list[Any] = []
    monkeypatch.setattr(
        bearingless.analysis, "analyze", lambda cfg: seen.append(cfg) or FakeResult()
    )
    assert run(capsys, "analyze", "case-IV-T", "--set", "rotor.speed_ratio=0.9")[0] == 0
    assert seen == [load_config("case-IV-T", ["rotor.speed_ratio=0.9"])]


def test_analyze_table_json_and_files(capsys: Any, monkeypatch: Any, tmp_path: Path) -> None:
    monkeypatch.setattr(bearingless.analysis, "analyze", lambda cfg: FakeResult())
    status, out, _ = run(capsys, "analyze", "case-II")
    assert (status, out) == (0, "mode  sigma\nlag   0.5\n")
    status, out, _ = run(capsys, "analyze", "case-II", "--json", "--out", str(tmp_path / "r.json"))
    assert status == 0
    document = json.loads(out)
    assert document["modes"][0]["label"] == "lag"
    assert config_from_dict(document["provenance"]["config"]) == load_config("case-II")
    assert json.loads((tmp_path / "r.json").read_text(encoding="utf-8")) == document
    status, _, err = run(capsys, "analyze", "--out", str(tmp_path / "modes.csv"))
    assert status == 0
    assert err == f"bearingless: wrote {tmp_path / 'modes.csv'}\n"
    rows = [r for r in (tmp_path / "modes.csv").read_text().splitlines() if not r.startswith("#")]
    assert rows == ["label,sigma,omega,damping_ratio,frequency_per_rev", "lag,0.5,31.0,0.016,0.7"]


def test_stall_warning_on_stderr_with_exit_status_0(capsys: Any) -> None:
    """Past stall: one stderr line per warning, the result as usual, exit status 0.

    Half speed with thrust = weight: C_T/sigma ~ 0.25, past aero.stall_angle = 0.2
    (tests/hub_fixed/test_loading.py).
    """
    argv = ("analyze", "air-resonance-IIA", "--set", "rotor.speed_ratio=0.5")
    status, out, err = run(capsys, *argv, "--json")
    assert status == 0
    document = json.loads(out)
    (warning,) = document["warnings"]
    assert warning.startswith("warning: sections past stall: alpha = ")
    assert document["blade_loading"]["past_stall"] is True
    assert err == f"bearingless: {warning}\n"
    status, out, err = run(capsys, *argv)
    assert status == 0
    assert "blade loading: C_T/sigma = " in out
    assert err == f"bearingless: {warning}\n"


def test_no_warning_below_stall(capsys: Any) -> None:
    status, out, err = run(capsys, "analyze", "nominal", "--json")
    assert (status, err) == (0, "")
    document = json.loads(out)
    assert document["warnings"] == []
    assert document["blade_loading"]["past_stall"] is False


def test_stall_angle_out_of_range_is_a_one_line_error(capsys: Any) -> None:
    status, _, err = run(capsys, "analyze", "--set", "aero.stall_angle=2")
    assert status == 2
    assert_one_line_error(
        err, r"bearingless: error: .*aero\.stall_angle = 2(\.0)? rad: must be in \(0, pi/2\).*"
    )


def test_unwritable_output_is_bad_input(capsys: Any, monkeypatch: Any, tmp_path: Path) -> None:
    monkeypatch.setattr(bearingless.analysis, "analyze", lambda cfg: FakeResult())
    status, _, err = run(capsys, "analyze", "--out", str(tmp_path / "no" / "r.json"))
    assert status == 2
    # found before the analysis (the check of the directory), not by the write after it
    assert_one_line_error(err, r"bearingless: error: cannot write .*r\.json: no directory .*no")


def _raise(error: Exception) -> Any:
    def analyze(cfg: Any) -> Any:
        raise error

    return analyze


@pytest.mark.parametrize(
    ("error", "status", "pattern"),
    [
        (
            ConvergenceError("flexbeam equilibrium did not converge in 40 iterations"),
            1,
            r"bearingless: numerical failure: flexbeam equilibrium did not converge in 40 "
            r"iterations",
        ),
        (
            NotImplementedAnalysisError("inflow 'dynamic'"),
            1,
            r"bearingless: not implemented: inflow 'dynamic'",
        ),
        (
            ZeroDivisionError("division by zero"),
            1,
            r"bearingless: internal error: ZeroDivisionError: division by zero "
            r"\(run with --debug for the traceback\)",
        ),
        (
            ValueError("line 1\nline 2"),
            1,
            r"bearingless: internal error: ValueError: line 1 line 2 .*",
        ),
    ],
    ids=["convergence", "not-implemented", "bug", "multi-line-message"],
)
def test_failures_are_one_line(
    capsys: Any, monkeypatch: Any, error: Exception, status: int, pattern: str
) -> None:
    monkeypatch.setattr(bearingless.analysis, "analyze", _raise(error))
    got, out, err = run(capsys, "analyze")
    assert got == status
    assert out == ""
    assert_one_line_error(err, pattern)


@pytest.mark.parametrize("position", ["before", "after"])
def test_debug_shows_the_traceback(capsys: Any, monkeypatch: Any, position: str) -> None:
    monkeypatch.setattr(bearingless.analysis, "analyze", _raise(ZeroDivisionError("x")))
    argv = ["--debug", "analyze"] if position == "before" else ["analyze", "--debug"]
    with pytest.raises(ZeroDivisionError):
        main(argv)


def test_debug_on_bad_input(capsys: Any) -> None:
    from bearingless.errors import ConfigError

    with pytest.raises(ConfigError, match=r"rotor\.blades = 2"):
        main(["--debug", "show", "--set", "rotor.blades=2"])


# ---------------------------------------------------------------------------- bad input

BAD_INPUT = [
    (
        ["show", "--set", "rotor.blades=2"],
        r"bearingless: error: rotor\.blades = 2: must be an integer in \[3, 64\] "
        r"\(preset 'nominal' with --set rotor\.blades=2\)",
    ),
    (
        ["show", "--set", "flexbeam.lenght=0.5"],
        r"bearingless: error: unknown key 'flexbeam\.lenght'; "
        r"did you mean 'length'\? .*",
    ),
    (
        ["show", "--set", "precone=0.05"],
        r"bearingless: error: --set precone=0\.05: the key must be .*",
    ),
    (
        ["analyze", "no/such.toml"],
        r"bearingless: error: configuration file not found: no/such\.toml",
    ),
    (
        ["analyze", "nominl"],
        r"bearingless: error: 'nominl' is neither a preset nor a file; did you "
        r"mean 'nominal'\?",
    ),
    (["bogus"], r"bearingless: error: argument COMMAND: invalid choice: 'bogus' .*"),
    ([], r"bearingless: error: the following arguments are required: COMMAND .*"),
    (["show", "--frobnicate"], r"bearingless: error: unrecognized arguments: --frobnicate .*"),
    (
        ["flexbeam", "--force", "1", "2"],
        r"bearingless: error: argument --force: expected 3 arguments .*",
    ),
    (
        ["flexbeam", "--force", "1", "2", "x"],
        r"bearingless: error: argument --force: invalid float value: 'x' .*",
    ),
    (
        ["flexbeam", "--force", "nan", "0", "0"],
        r"bearingless: error: --force = \[nan, 0\.0, 0\.0\] N: must be 3 finite numbers",
    ),
]


@pytest.mark.parametrize(
    ("argv", "pattern"), BAD_INPUT, ids=[" ".join(a) or "none" for a, _ in BAD_INPUT]
)
def test_bad_input_exits_2(capsys: Any, argv: list[str], pattern: str) -> None:
    status, out, err = run(capsys, *argv)
    assert status == 2
    assert out == ""
    assert_one_line_error(err, pattern)


def test_bad_file_names_the_file(capsys: Any, write_toml: Any) -> None:
    path = write_toml("[flexbeam]\nlength = -0.5\n")
    status, _, err = run(capsys, "analyze", str(path))
    assert status == 2
    assert_one_line_error(
        err, rf"bearingless: error: flexbeam\.length = -0\.5 m: must be > 0 \({path}\)"
    )


# ---------------------------------------------------------------------------- flexbeam


def test_flexbeam_json_matches_the_api(capsys: Any) -> None:
    from bearingless.flexbeam import FlexbeamProperties, solve_tip_loads, tip_stiffness

    status, out, err = run(
        capsys, "flexbeam", "--force", "0", "0", "100", "--moment", "0", "5", "0", "--json"
    )
    assert status == 0
    assert err == ""
    data = json.loads(out)
    cfg = load_config("nominal")
    sol = solve_tip_loads(
        FlexbeamProperties.from_config(cfg),
        [0, 0, 100],
        [0, 5, 0],
        steps=cfg.solver.flexbeam_steps,
        tol=cfg.solver.tolerance,
        max_iter=cfg.solver.max_iterations,
    )
    np.testing.assert_array_equal(data["tip_displacement"], sol.tip_displacement)
    np.testing.assert_array_equal(data["tip_rotation"], sol.tip_rotation)
    np.testing.assert_array_equal(data["stiffness"], tip_stiffness(sol))
    np.testing.assert_array_equal(data["root_force"], sol.root_force)
    np.testing.assert_array_equal(data["root_moment"], sol.root_moment)
    assert (data["iterations"], data["residual"]) == (sol.iterations, sol.residual)
    assert np.shape(data["stiffness"]) == (6, 6)


def test_flexbeam_table(capsys: Any) -> None:
    status, out, _ = run(capsys, "flexbeam", "case-II", "--set", "solver.flexbeam_steps=8")
    assert status == 0
    assert "tip stiffness K" in out
    assert "8 steps" in out


def test_flexbeam_out_file(capsys: Any, tmp_path: Path) -> None:
    status, _, _ = run(capsys, "flexbeam", "--out", str(tmp_path / "fb.json"))
    assert status == 0
    assert "stiffness" in json.loads((tmp_path / "fb.json").read_text(encoding="utf-8"))
    status, _, err = run(capsys, "flexbeam", "--out", str(tmp_path / "fb.csv"))
    assert status == 2
    assert_one_line_error(
        err, r"bearingless: error: --out .*fb\.csv: this command writes JSON, not CSV"
    )


def test_flexbeam_convergence_failure_exits_1(capsys: Any, monkeypatch: Any) -> None:
    import bearingless.flexbeam

    def fail(*args: Any, **kwargs: Any) -> Any:
        raise ConvergenceError("flexbeam equilibrium did not converge in 1 iterations")

    monkeypatch.setattr(bearingless.flexbeam, "solve_tip_loads", fail)
    status, _, err = run(capsys, "flexbeam", "--moment", "0", "2e5", "0")
    assert status == 1
    assert_one_line_error(err, r"bearingless: numerical failure: flexbeam equilibrium did not .*")


def test_flexbeam_takes_negative_numbers_in_scientific_notation(capsys: Any) -> None:
    """A bare argparse reads ``-1e3`` as an option; the CLI takes it as the number."""
    status, out, err = run(capsys, "flexbeam", "--moment", "0", "-1e3", "1E+3", "--json")
    assert status == 0, err
    assert json.loads(out)["tip_moment"] == [0.0, -1000.0, 1000.0]
    status, _, err = run(capsys, "flexbeam", "--force", "-2.5e2", "-.5e1", "-1", "--json")
    assert status == 0, err


# ---------------------------------------------------------------------------- a real process


@pytest.mark.parametrize(
    ("argv", "status"),
    [
        (["show", "nominal"], 0),
        (["presets"], 0),
        (["show", "--set", "rotor.blades=2"], 2),
        (["analyze", "no/such.toml"], 2),
    ],
    ids=["show", "presets", "bad-value", "missing-file"],
)
def test_python_dash_m(argv: list[str], status: int) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "bearingless", *argv],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == status, proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == (0 if status == 0 else 1)


def test_numerical_failure_in_a_real_process() -> None:
    # a solve that fails, whatever the state of the physics: exit 1, one line, no traceback
    code = (
        "import sys, bearingless.analysis as a\n"
        "from bearingless.errors import ConvergenceError\n"
        "def analyze(cfg):\n"
        "    raise ConvergenceError('equilibrium did not converge in 40 iterations')\n"
        "a.analyze = analyze\n"
        "from bearingless.cli.main import main\n"
        "sys.exit(main(['analyze', 'nominal']))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert proc.returncode == 1
    assert proc.stdout == ""
    assert (
        proc.stderr
        == "bearingless: numerical failure: equilibrium did not converge in 40 iterations\n"
    )


# --------------------------------------------------------------------------- inputs checked first


def _fails_before_work(monkeypatch: Any, capsys: Any, *argv: str) -> str:
    """Run the command with the analysis made to fail if reached; return its one line."""

    def reached(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the analysis ran before the input was checked")

    monkeypatch.setattr(bearingless.analysis, "analyze", reached)
    status, _, err = run(capsys, *argv)
    assert status == 2, err
    (line,) = err.splitlines()
    return line


@pytest.mark.parametrize("command", ["analyze", "flexbeam"])
def test_an_unwritable_out_is_refused_before_the_work(
    monkeypatch: Any, capsys: Any, command: str
) -> None:
    line = _fails_before_work(monkeypatch, capsys, command, "nominal", "--out", "/no/such/x.json")
    assert line == "bearingless: error: cannot write /no/such/x.json: no directory /no/such"


@pytest.mark.parametrize(
    ("revolutions", "message"),
    [
        ("0.01", "1 output sample; the identification of the damping needs at least 8: "
         "give --revolutions 0.219 or more"),
        ("0.03", "2 output samples; the identification of the damping needs at least 8"),
        ("1e9", "3.2e+10 output samples, more than 1e+07 (memory): at most 312500 revolutions"),
    ],
)  # fmt: skip
def test_a_simulation_that_cannot_be_identified_or_held_is_refused_first(
    monkeypatch: Any, capsys: Any, revolutions: str, message: str
) -> None:
    """Oracle: the output sample count, round(revolutions x 32) + 1, against 8 and 1e7."""
    line = _fails_before_work(
        monkeypatch, capsys, "simulate", "nominal", "--disturb", "lag", "--revolutions", revolutions
    )
    assert line.startswith(
        f"bearingless: error: --revolutions {float(revolutions):g} at --samples-per-rev 32: "
    )
    assert message in line


def test_an_unknown_plot_mode_is_refused_before_the_sweep(capsys: Any) -> None:
    argv = ["sweep", "nominal", "--vary", "analysis.pitch=0:0.3:5", "--mode", "nosuchmode"]
    status, _, err = run(capsys, *argv, "--plot", "/tmp/never.png")
    assert status == 2
    (line,) = err.splitlines()
    assert line.startswith("bearingless: error: --mode nosuchmode: no mode has this label at")
    assert "lag" in line
    assert not Path("/tmp/never.png").exists()
    # a label of the sweep's last point only is accepted: the second real root of the
    # lag mode, overdamped by the strongest damper (coupled: regressing lag)
    argv = ["sweep", "nominal", "--vary", "lag_damper.damping=0,2000,20000", "--mode", "lag 2"]
    status, _, err = run(capsys, *argv)
    assert status == 0, err


def test_jobs_beyond_the_cores_are_capped_with_a_note(capsys: Any) -> None:
    import os

    cores = os.cpu_count() or 1
    status, _, err = run(
        capsys, "sweep", "nominal", "--vary", "analysis.pitch=0,0.1", "--jobs", "1000"
    )
    assert status == 0
    assert f"note: --jobs 1000: this machine has {cores} cores; running {cores}" in err


def test_a_magnitude_out_of_range_is_bad_input_with_no_warning(capsys: Any) -> None:
    """Out-of-range magnitudes: one line, no numpy warning on stderr.

    A rotor speed of 1e300 rad/s overflows the arithmetic: exit 2. A flexbeam 1e300
    times too stiff is a solve that does not converge: exit 1, with its operating point.
    """
    status, _, err = run(capsys, "analyze", "nominal", "--set", "rotor.nominal_speed=1e300")
    assert status == 2
    assert_one_line_error(err, r"bearingless: error: a value is out of range for the .*")
    status, _, err = run(capsys, "analyze", "nominal", "--set", "flexbeam.flap_stiffness=1e300")
    assert status == 1
    assert_one_line_error(err, r"bearingless: numerical failure: .* at tip pose .*")
    assert "Warning" not in err


def test_a_first_run_says_that_the_kernels_compile(capsys: Any, monkeypatch: Any) -> None:
    """On a terminal, when the cache has no compiled kernel: one note before the work."""
    import bearingless.cli.common
    import bearingless.jit
    from bearingless.flexbeam import FlexbeamProperties, solve_tip_loads

    # a kernel this process ran is on disk (numba's index file); an object that is not
    # a numba kernel counts as cached (no note rather than a wrong one)
    solve_tip_loads(FlexbeamProperties.from_config(load_config("nominal")), [0, 0, 0], [0, 0, 0])
    from bearingless.flexbeam import kernel

    ran = [getattr(kernel, n) for n in dir(kernel) if hasattr(getattr(kernel, n), "_cache")]
    ran = [k for k in ran if k.signatures]  # compiled in this process
    assert ran
    assert bearingless.jit.cached(ran)
    assert bearingless.jit.cached([object()])
    monkeypatch.setattr(bearingless.jit, "cached", lambda: True)
    monkeypatch.setattr(bearingless.cli.common, "_terminal", lambda: True)
    status, _, err = run(capsys, "flexbeam", "nominal")
    assert status == 0
    assert "compiling" not in err
    monkeypatch.setattr(bearingless.jit, "cached", lambda: False)
    status, _, err = run(capsys, "flexbeam", "nominal")
    assert status == 0
    assert err.startswith(
        "bearingless: compiling the numerical kernels (first run, about 45 s; cached afterwards)"
    )


def test_the_modes_table_shows_zero_and_neutral_as_such() -> None:
    """The table prints no ``-0.0000`` and calls a zero decay rate ``neutral``.

    A decay rate zero to round-off is ``neutral``, not ``NO``; one iteration is
    singular. Oracle: the formatting rules, on values chosen to hit them.
    """
    from bearingless.analysis import _f, _stability

    assert _f(-1e-17, ".4f") == "0.0000"
    assert _f(-0.0, ">8.3f") == "   0.000"
    assert _f(-2e-4, ".4f") == "-0.0002"
    assert _f(-3e-20, ".3g") == "-3e-20"  # a tiny number that shows is kept
    assert _stability(1e-12, 100.0) == "neutral"
    assert _stability(-1e-12, 100.0) == "neutral"
    assert _stability(-1e-6, 100.0) == "NO"
    assert _stability(0.01, 100.0) == "yes"
    text = bearingless.analysis.analyze(load_config("nominal")).format_table()
    assert re.search(r"\[\d+ iterations?, residual", text)
    assert "-0.0000" not in text


def test_show_then_show_of_its_output_keeps_the_meta_table(capsys: Any, tmp_path: Path) -> None:
    """``show CONFIG > mine.toml`` keeps ``[meta]``: the file shows as the preset does.

    Oracle: the preset's own ``[meta]`` (``show --json``), and the text of ``show`` of
    the written file, equal line for line but for the first (which names the source).
    """
    status, first, _ = run(capsys, "show", "nominal")
    assert status == 0
    mine = tmp_path / "mine.toml"
    mine.write_text(first)
    meta = [json.loads(run(capsys, "show", c, "--json")[1])["meta"] for c in ("nominal", str(mine))]
    assert meta[0] == meta[1]
    assert meta[0]["description"]
    status, second, _ = run(capsys, "show", str(mine))
    assert status == 0
    assert first.splitlines()[1:] == second.splitlines()[1:]


def test_a_varied_value_out_of_its_range_is_refused_before_the_sweep(
    monkeypatch: Any, capsys: Any
) -> None:
    """A varied value out of its key's range is refused before the sweep.

    A speed ratio of 0 (must be > 0) among the varied values: exit 2, one line naming
    the key, before any analysis; also for a key linked to the varied one, and among
    the 2001 values of a long sweep (its ends are checked).
    """
    argv = ["sweep", "nominal", "--vary", "rotor.speed_ratio=0:0.2:2"]
    line = _fails_before_work(monkeypatch, capsys, *argv)
    assert line == (
        "bearingless: error: --vary rotor.speed_ratio: rotor.speed_ratio = 0.0: must be > 0"
    )
    argv = ["sweep", "nominal", "--vary", "analysis.pitch=-0.1:0.1:3"]
    line = _fails_before_work(
        monkeypatch, capsys, *argv, "--link", "rotor.speed_ratio=analysis.pitch"
    )
    assert line.startswith("bearingless: error: --vary analysis.pitch (linked to")
    argv = ["sweep", "nominal", "--vary", "rotor.speed_ratio=-1:1.2:2001"]
    line = _fails_before_work(monkeypatch, capsys, *argv)
    assert "rotor.speed_ratio" in line
