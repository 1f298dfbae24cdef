"""The ``bearingless`` command line: a thin shell over the Python API.

Each subcommand is a pair ``_add_<name>(subparsers)`` / ``_cmd_<name>(args) -> int``.
Exit status (``docs/cli.md``): 0 success; 1 numerical failure (a solve did not
converge, an analysis is not implemented yet) or an unexpected error; 2 bad input (an
invalid configuration, a missing file, a bad option). Errors are one line on stderr;
``--debug`` shows the traceback instead. ``--json`` output goes to stdout, human
tables otherwise; notes such as "wrote FILE" go to stderr.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, NoReturn

from .config import (
    DERIVED_QUANTITIES,
    Config,
    config_to_dict,
    derived_quantities,
    dumps_toml,
    list_presets,
    load_config,
    read_meta,
)
from .errors import BearinglessError, ConfigError, ConvergenceError, NotImplementedAnalysisError
from .io import json_document, to_json, write_csv, write_json

__all__ = ["main"]

PROG = "bearingless"


class _UsageError(Exception):
    """Bad command-line input that is not a configuration error (exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors become one line instead of usage + exit."""

    def error(self, message: str) -> NoReturn:
        """Raise :class:`_UsageError` for ``message``.

        Parameters
        ----------
        message
            The argparse error message.
        """
        raise _UsageError(f"{message} (see '{self.prog} --help')")


def _say(message: str) -> None:
    """Write one line to stderr (newlines inside ``message`` are folded)."""
    print(f"{PROG}: {' '.join(message.split())}", file=sys.stderr)


def _version() -> str:
    from . import __version__

    return __version__


# --------------------------------------------------------------------------- helpers


def _add_config_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config",
        nargs="?",
        default="nominal",
        metavar="CONFIG",
        help="preset name (see 'bearingless presets') or TOML file (default: nominal)",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        dest="overrides",
        metavar="KEY=VALUE",
        help="override a key, e.g. --set flexbeam.precone=0.05 (repeatable; VALUE is TOML)",
    )


def _add_output_arguments(p: argparse.ArgumentParser, out_help: str) -> None:
    p.add_argument("--json", action="store_true", help="print JSON on stdout instead of a table")
    p.add_argument("--out", metavar="FILE", type=Path, help=out_help)


def _load(args: argparse.Namespace) -> Config:
    return load_config(args.config, args.overrides)


def _write(
    path: Path,
    data: Mapping[str, Any],
    cfg: Config,
    table: tuple[Sequence[str], Sequence[Sequence[Any]]] | None = None,
) -> None:
    """Write ``data`` to ``path`` atomically: CSV of ``table`` for ``.csv``, else JSON."""
    try:
        if path.suffix.lower() == ".csv":
            if table is None:
                raise _UsageError(f"--out {path}: this command writes JSON, not CSV")
            write_csv(path, table[0], table[1], cfg)
        else:
            write_json(path, data, cfg)
    except OSError as error:
        raise _UsageError(f"cannot write {path}: {error.strerror or error}") from None
    _say(f"wrote {path}")


def _source(args: argparse.Namespace) -> str:
    text = f"{args.config}"
    return text + "".join(f" --set {o}" for o in args.overrides)


# --------------------------------------------------------------------------- presets


def _add_presets(subparsers: Any) -> None:
    subparsers.add_parser(
        "presets",
        help="list the built-in configurations",
        description="List the built-in configurations, one line each.",
    )


def _cmd_presets(args: argparse.Namespace) -> int:
    presets = list_presets()
    width = max(len(name) for name, _ in presets)
    for name, description in presets:
        print(f"{name:<{width}}  {description}")
    return 0


# --------------------------------------------------------------------------- show


def _add_show(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "show",
        help="print the resolved configuration and derived quantities",
        description="Print the resolved configuration as TOML (every key, defaults "
        "filled in) followed by the derived quantities as comments; the output loads "
        "back as a configuration file.",
    )
    _add_config_arguments(p)
    p.add_argument(
        "--json", action="store_true", help="print {config, derived, meta} as JSON instead"
    )


def _derived_block(cfg: Config, meta: Mapping[str, Any], overridden: bool) -> str:
    lines = ["", "# Derived quantities (computed from the keys above, not keys themselves):"]
    for name, value in derived_quantities(cfg).items():
        unit, definition = DERIVED_QUANTITIES[name]
        shown = f"{value:.6g}" + ("" if unit == "-" else f" {unit}")
        lines.append(f"#   {name:<34} = {shown:<16} {definition}")
    targets = meta.get("target_frequencies") or {}
    if targets:
        listed = ", ".join(f"{mode} ~{f:g}/rev" for mode, f in targets.items())
        lines.append(
            "# Target frequencies at Omega_0 documented for this preset (confirmed by "
            "the analysis: docs/presets.md):"
        )
        lines.append(f"#   {listed}" + ("  (for the file without --set)" if overridden else ""))
    return "\n".join(lines) + "\n"


def _cmd_show(args: argparse.Namespace) -> int:
    cfg = _load(args)
    meta = read_meta(args.config)
    if args.json:
        data = {"config": config_to_dict(cfg), "derived": derived_quantities(cfg), "meta": meta}
        print(to_json(data), end="")
        return 0
    header = f"bearingless {_version()}: resolved configuration of {_source(args)}"
    if meta["description"]:
        header += f"\n{meta['description']}"
    print(dumps_toml(cfg, header=header) + _derived_block(cfg, meta, bool(args.overrides)), end="")
    return 0


# --------------------------------------------------------------------------- analyze


def _add_analyze(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "analyze",
        help="stability analysis: equilibrium, eigenvalues, modes",
        description="Run the stability analysis selected by analysis.case and print the "
        "modes as a table, or JSON (schema in docs/cli.md).",
    )
    _add_config_arguments(p)
    _add_output_arguments(
        p, "also write the result to FILE (.csv: the modes table, otherwise JSON)"
    )


_MODE_COLUMNS = ("label", "sigma", "omega", "damping_ratio", "frequency_per_rev")


def _cmd_analyze(args: argparse.Namespace) -> int:
    cfg = _load(args)
    from .analysis import analyze  # the physics is imported only when it is needed

    result = analyze(cfg)
    data = result.to_dict()
    if args.out is not None:
        rows = [[mode.get(c) for c in _MODE_COLUMNS] for mode in data.get("modes", [])]
        _write(args.out, data, cfg, (_MODE_COLUMNS, rows))
    if args.json:
        print(to_json(data, cfg), end="")
    else:
        print(result.format_table())
    return 0


# --------------------------------------------------------------------------- flexbeam


def _add_flexbeam(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "flexbeam",
        help="flexbeam equilibrium and tip stiffness under tip loads",
        description="Solve the flexbeam alone under dead tip loads (the force and moment "
        "the blade exerts on the flexbeam tip, hub components) and print the tip "
        "displacement, rotation and the 6x6 tip stiffness.",
    )
    _add_config_arguments(p)
    p.add_argument(
        "--force",
        nargs=3,
        type=float,
        default=[0.0, 0.0, 0.0],
        metavar=("FX", "FY", "FZ"),
        help="tip force [N] (default 0 0 0)",
    )
    p.add_argument(
        "--moment",
        nargs=3,
        type=float,
        default=[0.0, 0.0, 0.0],
        metavar=("MX", "MY", "MZ"),
        help="tip moment about the tip [N m] (default 0 0 0)",
    )
    _add_output_arguments(p, "also write the JSON to FILE")


def _finite3(option: str, values: Sequence[float], unit: str) -> list[float]:
    if not all(math.isfinite(v) for v in values):
        raise _UsageError(f"{option} = {list(values)} {unit}: must be 3 finite numbers")
    return [float(v) for v in values]


def _matrix_lines(M: Any, width: int = 12) -> list[str]:
    return ["  " + " ".join(f"{float(x) + 0.0:{width}.5g}" for x in row) for row in M]


def _flexbeam_table(data: Mapping[str, Any], cfg: Config, source: str) -> str:
    fb = cfg.flexbeam
    lines = [
        f"flexbeam of {source}: l = {fb.length:g} m, {cfg.solver.flexbeam_steps} steps, "
        f"{data['iterations']} iterations, residual {data['residual']:.3g}",
        "",
    ]
    for key, label in (
        ("tip_force", "tip force F [N]"),
        ("tip_moment", "tip moment M [N m]"),
        ("tip_displacement", "tip displacement u [m]"),
        ("root_force", "root force [N]"),
        ("root_moment", "root moment [N m]"),
    ):
        lines.append(f"{label:<24}" + " ".join(f"{float(x) + 0.0:12.5g}" for x in data[key]))
    lines += [
        "",
        "tip rotation C = C_hub_tip C_hub_root^T [-]:",
        *_matrix_lines(data["tip_rotation"]),
    ]
    lines += [
        "",
        "tip stiffness K = d(F, M)/d(u, phi) [N/m, N; N, N m]:",
        *_matrix_lines(data["stiffness"]),
    ]
    return "\n".join(lines)


def _cmd_flexbeam(args: argparse.Namespace) -> int:
    cfg = _load(args)
    force = _finite3("--force", args.force, "N")
    moment = _finite3("--moment", args.moment, "N m")
    from .flexbeam import FlexbeamProperties, solve_tip_loads, tip_stiffness

    props = FlexbeamProperties.from_config(cfg)
    sol = solve_tip_loads(
        props,
        force,
        moment,
        steps=cfg.solver.flexbeam_steps,
        tol=cfg.solver.tolerance,
        max_iter=cfg.solver.max_iterations,
    )
    data = {
        "tip_force": force,
        "tip_moment": moment,
        "tip_displacement": sol.tip_displacement,
        "tip_rotation": sol.tip_rotation,
        "stiffness": tip_stiffness(sol),
        "root_force": sol.root_force,
        "root_moment": sol.root_moment,
        "iterations": sol.iterations,
        "residual": sol.residual,
    }
    if args.out is not None:
        _write(args.out, data, cfg)
    if args.json:
        print(to_json(data, cfg), end="")
    else:
        print(_flexbeam_table(json_document(data), cfg, _source(args)))
    return 0


# --------------------------------------------------------------------------- sweep


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be >= 1")
    return value


def _add_sweep(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "sweep",
        help="run the analysis over a range of one or more keys",
        description="Run the stability analysis over the values of one or more keys, with "
        "continuation, mode tracking and failed points recorded (docs/sweeps.md). Several "
        "--vary make a grid (the last varies fastest) unless --zip. Prints a table of the "
        "tracked modes; --out writes every point (CSV or JSON, with the resolved "
        "configuration), checkpointed as it runs so that --resume can continue it.",
    )
    _add_config_arguments(p)
    p.add_argument(
        "--vary",
        action="append",
        required=True,
        metavar="KEY=START:STOP:COUNT",
        help="a varied key: COUNT values from START to STOP, or KEY=V1,V2,... (repeatable)",
    )
    p.add_argument(
        "--zip",
        action="store_true",
        help="move several --vary keys together point by point instead of a grid",
    )
    p.add_argument(
        "--link",
        action="append",
        default=[],
        metavar="KEY=VARIED",
        help="KEY follows the varied key VARIED, e.g. flexbeam.pitch=analysis.pitch",
    )
    p.add_argument("--json", action="store_true", help="print the sweep's JSON on stdout")
    p.add_argument("--out", metavar="FILE", type=Path, help="write every point: FILE.csv or JSON")
    p.add_argument(
        "--plot",
        metavar="FILE",
        type=Path,
        help="draw the damping of the tracked modes (a grid of two keys: the stability map)",
    )
    p.add_argument(
        "--mode",
        action="append",
        default=None,
        metavar="LABEL",
        help="a mode to plot, by label (repeatable; default: the modes up to 3/rev)",
    )
    p.add_argument(
        "--jobs", type=_positive_int, default=1, metavar="N", help="local processes (default 1)"
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster at ADDRESS, e.g. tcp://127.0.0.1:8786 (needs the dask extra)",
    )
    p.add_argument(
        "--chunk-size",
        type=_positive_int,
        default=None,
        metavar="N",
        help="points per chunk, the unit of parallel work and of --resume (default 25)",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the chunks already in --out FILE (a partial output) and run the rest",
    )


def _parse_vary(text: str) -> tuple[str, list[float]]:
    """``KEY=START:STOP:COUNT`` or ``KEY=V1,V2,...`` -> (key, values)."""
    key, sep, spec = text.partition("=")
    key, spec = key.strip(), spec.strip()
    usage = f"--vary {text}: expected KEY=START:STOP:COUNT or KEY=V1,V2,..."
    if not sep or not key or not spec:
        raise _UsageError(usage)
    parts = spec.split(":")
    try:
        if len(parts) == 3:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise _UsageError(f"--vary {text}: COUNT must be >= 1")
            import numpy as np

            return key, np.linspace(start, stop, count).tolist()
        if len(parts) == 1:
            return key, [float(v) for v in spec.split(",")]
    except ValueError:
        pass
    raise _UsageError(usage)


def _parse_link(text: str) -> tuple[str, str]:
    key, sep, target = text.partition("=")
    if not sep or not key.strip() or not target.strip():
        raise _UsageError(f"--link {text}: expected KEY=VARIED, e.g. flexbeam.pitch=analysis.pitch")
    return key.strip(), target.strip()


class _ProgressBar:
    """A one-line progress bar on stderr, drawn only when stderr is a terminal."""

    def __init__(self, stream: Any) -> None:
        self.stream = stream
        self.shown = bool(getattr(stream, "isatty", lambda: False)())

    def update(self, done: int, total: int, failed: int, elapsed: float) -> None:
        if not self.shown:
            return
        width = 30
        filled = width * done // max(total, 1)
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = f", {(total - done) / rate:.0f} s left" if 0 < done < total and rate else ""
        text = f"{PROG} sweep [{'#' * filled}{'.' * (width - filled)}] {done}/{total} points"
        text += f", {failed} failed" if failed else ""
        self.stream.write(f"\r{text}{eta}\x1b[K")
        self.stream.flush()

    def close(self) -> None:
        if self.shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()


# a partial output is rewritten at most this often while a sweep runs [s]
_CHECKPOINT_SECONDS = 2.0


def _write_sweep(path: Path, result: Any) -> None:
    try:
        result.write(path)
    except OSError as error:
        raise _UsageError(f"cannot write {path}: {error.strerror or error}") from None


def _connect(address: str) -> Any:
    try:
        import distributed
    except ImportError:
        raise _UsageError(
            "--scheduler needs dask.distributed: pip install 'bearingless[dask]'"
        ) from None
    client: Any = distributed.Client
    try:
        return client(address, timeout=10)
    except (OSError, TimeoutError, ValueError) as error:
        raise _UsageError(f"--scheduler {address}: cannot connect ({error})") from None


def _sweep_table(result: Any, source: str, seconds: float) -> str:
    import numpy as np

    from .sweep import MAX_PER_REV

    keys = ", ".join(
        f"{k} = {a[0]:g}..{a[-1]:g} ({a.size})"
        for k, a in zip(result.keys, result.axes, strict=True)
    )
    n = len(result.points)
    lines = [
        f"sweep of {source}: {keys}{' (grid)' if result.grid else ''}, {n} points, "
        f"{len(result.failures)} failed, {seconds:.2f} s"
    ]
    rows = [t for t in result.tracks if np.nanmedian(t.frequency_per_rev) <= MAX_PER_REV]
    if not rows:
        return "\n".join(lines)
    key = result.keys[-1] if result.grid else result.keys[0]
    lines += [
        "",
        f"{'mode':<24} {'line':>4} {'min sigma [1/s]':>15} {'at ' + key:>22} "
        f"{'max sigma':>10} {'omega/Omega':>13}  unstable",
    ]
    for t in rows:
        ok = np.isfinite(t.sigma)
        s, x, f = t.sigma[ok], t.parameters[key][ok], t.frequency_per_rev[ok]
        i = int(np.argmin(s))
        lines.append(
            f"{t.label:<24} {t.line:>4} {s[i]:>15.4g} {x[i]:>22.4g} {np.max(s):>10.4g} "
            f"{f[0]:>6.3f}..{f[-1]:<6.3f} {'yes' if np.any(s < 0) else 'no'}"
        )
    return "\n".join(lines)


def _plot_sweep(path: Path, result: Any, modes: Sequence[str] | None) -> None:
    from .plots import plot_damping, plot_stability_map

    if result.grid and len(result.shape) == 2:
        fig = plot_stability_map(result)
    elif result.grid:
        raise _UsageError(f"--plot: a grid of {len(result.shape)} keys has no plot; vary 1 or 2")
    else:
        fig = plot_damping(result, modes)
    try:
        fig.savefig(path)
    except (OSError, ValueError) as error:
        raise _UsageError(f"cannot write {path}: {error}") from None
    _say(f"wrote {path}")


def _cmd_sweep(args: argparse.Namespace) -> int:
    cfg = _load(args)
    vary = dict(_parse_vary(v) for v in args.vary)
    if len(vary) != len(args.vary):
        raise _UsageError("--vary: a key is given twice")
    link = dict(_parse_link(v) for v in args.link)
    if args.resume and args.out is None:
        raise _UsageError("--resume needs --out FILE, the partial output to continue")
    if args.plot is not None and args.plot.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise _UsageError(f"--plot {args.plot}: the file must end in .png, .pdf or .svg")
    from .sweep import sweep
    from .sweepio import read_sweep

    resume = None
    if args.resume and args.out.exists():
        resume = read_sweep(args.out)
        done = sum(p is not None for p in resume.points)
        _say(f"resuming {args.out}: {done} of {len(resume.points)} points done")
    elif args.resume:
        _say(f"no partial output {args.out} yet: starting the sweep")
    bar = _ProgressBar(sys.stderr)
    last: dict[str, Any] = {"event": None, "written": 0.0}

    def progress(event: Any) -> None:
        last["event"] = event
        bar.update(event.done, event.total, event.failed, event.elapsed)
        if args.out is not None and event.elapsed - last["written"] >= _CHECKPOINT_SECONDS:
            _write_sweep(args.out, event.partial())
            last["written"] = event.elapsed

    client = _connect(args.scheduler) if args.scheduler else None
    started = time.perf_counter()
    try:
        result = sweep(
            cfg,
            vary,
            link=link,
            grid=not args.zip,
            jobs=args.jobs,
            client=client,
            chunk_size=args.chunk_size,
            progress=progress,
            resume=resume,
        )
    except KeyboardInterrupt:
        bar.close()
        event = last["event"]
        if args.out is not None and event is not None:
            _write_sweep(args.out, event.partial())
            _say(
                f"interrupted: {event.done} of {event.total} points in {args.out}; "
                "run again with --resume to continue"
            )
        raise
    finally:
        bar.close()
        if client is not None:
            client.close()
    seconds = time.perf_counter() - started
    if args.out is not None:
        _write_sweep(args.out, result)
        _say(f"wrote {args.out}")
    if args.plot is not None and result.converged.any():
        _plot_sweep(args.plot, result, args.mode)
    if args.json:
        from .sweepio import sweep_document

        print(json.dumps(sweep_document(result), indent=2, allow_nan=False))
    else:
        print(_sweep_table(result, _source(args), seconds))
    failures = result.failures
    if failures and not result.converged.any():
        _say(f"numerical failure: all {len(failures)} points failed; first: {failures[0][2]}")
        return 1
    if failures:
        _, values, message = failures[0]
        where = ", ".join(f"{k} = {v:g}" for k, v in values.items())
        _say(f"{len(failures)} of {len(result.points)} points failed; first at {where}: {message}")
    return 0


# --------------------------------------------------------------------------- figures


def _add_figures(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "figures",
        help="our analogs of [H79] Figs. 5-17, with the data and an index",
        description="Run the sweeps of our analogs of [H79] Figs. 5-17 (docs/sweeps.md) "
        "and write figNN.png, the CSV behind it and index.md (caption, what the paper "
        "found, what ours shows) to DIR. Exit status 1 when a figure could not be drawn "
        "(e.g. an analysis not implemented yet); the others are written all the same.",
    )
    p.add_argument("figure", nargs="*", type=int, help="figure numbers (default: 5-17)")
    p.add_argument(
        "--out",
        metavar="DIR",
        type=Path,
        default=Path("figures"),
        help="output directory (default: ./figures)",
    )
    p.add_argument(
        "--jobs", type=_positive_int, default=1, metavar="N", help="local processes (default 1)"
    )
    p.add_argument(
        "--points",
        type=_positive_int,
        default=None,
        metavar="N",
        help="points per sweep (default: 31 in pitch, 36 in rotor speed)",
    )


def _cmd_figures(args: argparse.Namespace) -> int:
    from .figures import FIGURES, write_figures

    unknown = [n for n in args.figure if n not in FIGURES]
    if unknown:
        raise _UsageError(
            f"figure {unknown[0]}: our analogs are of [H79] Figs. {min(FIGURES)}-{max(FIGURES)}"
        )
    started = time.perf_counter()

    def report(data: Any) -> None:
        fig = data.figure
        drawn = f"{len(data.drawn)} of {len(data.curves)} curves"
        where = args.out / f"fig{fig.number:02d}.png" if data.drawn else "not drawn"
        print(f"Fig. {fig.number:<3} {drawn:<16} {data.elapsed:6.1f} s  {where}", flush=True)
        for c in data.curves:
            if c.error:
                _say(f"Fig. {fig.number}, {c.curve.name}: {c.error}")

    try:
        figures = write_figures(
            args.out, args.figure or None, count=args.points, jobs=args.jobs, done=report
        )
    except OSError as error:
        raise _UsageError(f"cannot write to {args.out}: {error.strerror or error}") from None
    _say(f"wrote {args.out / 'index.md'} ({time.perf_counter() - started:.1f} s)")
    incomplete = [d.figure.number for d in figures if not d.complete]
    if incomplete:
        listed = ", ".join(str(n) for n in incomplete)
        _say(f"figures with curves not drawn: {listed} (reasons above and in index.md)")
        return 1
    return 0


# --------------------------------------------------------------------------- simulate


def _add_simulate(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="nonlinear time-domain simulation and damping identification",
        description="Integrate the nonlinear equations of motion (every blade in the "
        "rotating frame, the flexbeam solved at every instant, the body) from the "
        "equilibrium with a disturbance, identify frequency and damping of the response "
        "by the matrix pencil method and print them next to the eigenvalue "
        "(docs/simulation.md).",
    )
    _add_config_arguments(p)
    p.add_argument(
        "--disturb",
        action="append",
        required=True,
        metavar="MODE|COORD=VALUE",
        help="a mode label of 'bearingless analyze' (e.g. 'lag', 'regressing lag'), "
        "started at --amplitude; or an initial rate [m/s, rad/s] of a coordinate: "
        "zeta[2]=0.1 (rotating, blade 2), zeta_1c=0.1 (multiblade), roll=0.01 (body); "
        "rates are repeatable",
    )
    p.add_argument(
        "--amplitude",
        type=float,
        default=1e-3,
        metavar="RAD",
        help="largest angle of the mode's displacement [rad] (default 1e-3)",
    )
    p.add_argument(
        "--revolutions",
        type=float,
        default=10.0,
        metavar="N",
        help="length of the simulation in rotor revolutions (default 10)",
    )
    p.add_argument(
        "--rtol",
        type=float,
        default=1e-6,
        help="relative tolerance of the integrator (default 1e-6)",
    )
    p.add_argument(
        "--samples-per-rev",
        type=_positive_int,
        default=32,
        metavar="N",
        help="output samples per revolution (default 32)",
    )
    p.add_argument("--json", action="store_true", help="print JSON on stdout instead of a table")
    p.add_argument(
        "--out",
        metavar="FILE",
        type=Path,
        help="also write FILE: .csv the time histories, otherwise the JSON",
    )
    p.add_argument("--plot", metavar="FILE", type=Path, help="plot the transient to FILE (.png)")


def _simulate_disturbance(args: argparse.Namespace, model: Any, modes: Any) -> Any:
    from .simulate import mode_disturbance, rate_disturbance

    rates: dict[str, float] = {}
    labels = [d for d in args.disturb if "=" not in d]
    for item in args.disturb:
        if "=" not in item:
            continue
        name, _, text = item.partition("=")
        try:
            value = float(text)
        except ValueError:
            raise _UsageError(f"--disturb {item}: {text!r} is not a number") from None
        if not math.isfinite(value):
            raise _UsageError(f"--disturb {item}: the rate must be finite")
        rates[name.strip()] = rates.get(name.strip(), 0.0) + value
    if labels and (rates or len(labels) > 1):
        raise _UsageError("--disturb: give one mode, or coordinate rates, not both")
    if not math.isfinite(args.amplitude) or args.amplitude <= 0.0:
        raise _UsageError(f"--amplitude {args.amplitude}: must be a finite angle > 0 [rad]")
    try:
        if labels:
            return mode_disturbance(model, modes, labels[0], args.amplitude)
        return rate_disturbance(model, rates)
    except ValueError as error:
        raise _UsageError(f"--disturb: {error}") from None


def _simulate_table(data: Mapping[str, Any], source: str) -> str:
    sim, ident, mode = data["simulation"], data["identified"], data["eigenvalue"]
    Omega = data["rotor_speed"]
    lines = [
        f"simulate {source}: {data['disturbance']}, {sim['revolutions']:g} revolutions",
        f"  {sim['method']}, rtol {sim['rtol']:g}: {sim['evaluations']} evaluations, "
        f"{sim['flexbeam_solves']} flexbeam solves ({sim['flexbeam_reuses']} tangent "
        f"reuses), {sim['seconds']:.1f} s",
        "",
        f"{'':<16} {'sigma [1/s]':>12} {'omega [rad/s]':>14} {'omega/Omega':>11}",
        f"{'eigen-analysis':<16} {mode['sigma']:>12.6g} {mode['omega']:>14.6g} "
        f"{mode['omega'] / Omega:>11.4f}  {mode['label']} ({data['method']})",
        f"{'simulation':<16} {ident['sigma']:>12.6g} {ident['omega']:>14.6g} "
        f"{ident['omega'] / Omega:>11.4f}  {ident['frame']} frame, dominant in "
        f"{ident['dominant_channel']}",
        f"{'difference':<16} {ident['sigma'] - mode['sigma']:>12.3g} "
        f"{ident['omega'] - mode['omega']:>14.3g}",
    ]
    return "\n".join(lines)


def _cmd_simulate(args: argparse.Namespace) -> int:
    cfg = _load(args)
    if not (math.isfinite(args.revolutions) and args.revolutions > 0.0):
        raise _UsageError(f"--revolutions {args.revolutions}: must be > 0")
    if not (math.isfinite(args.rtol) and 0.0 < args.rtol < 1.0):
        raise _UsageError(f"--rtol {args.rtol}: must be in (0, 1)")
    if args.plot is not None and args.plot.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise _UsageError(f"--plot {args.plot}: the file must end in .png, .pdf or .svg")
    from .analysis import analyze
    from .simulate import simulate, simulation_model
    from .sysid import closest_mode, identify

    result = analyze(cfg)
    model = simulation_model(cfg, result.equilibrium)
    disturbance = _simulate_disturbance(args, model, result.modes)
    _say(f"simulating {args.revolutions:g} revolutions of {_source(args)} ...")
    sim = simulate(
        model,
        disturbance,
        args.revolutions,
        samples_per_revolution=args.samples_per_rev,
        rtol=args.rtol,
    )
    ident = identify(sim)
    labels = [d for d in args.disturb if "=" not in d]
    modes = result.modes
    j = modes.labels.index(labels[0]) if labels else closest_mode(modes, ident.eigenvalue)
    data = {
        "disturbance": disturbance.description,
        "rotor_speed": model.rotor_speed,
        "method": result.method,
        "eigenvalue": result.modes[j].to_dict(),
        "identified": ident.to_dict(),
        "simulation": sim.to_dict(),
    }
    if args.out is not None:
        _write(args.out, data, cfg, sim.table())
    if args.plot is not None:
        fig = sim.plot(ident)
        try:
            fig.savefig(args.plot)
        except (OSError, ValueError) as error:
            raise _UsageError(f"cannot write {args.plot}: {error}") from None
        _say(f"wrote {args.plot}")
    if args.json:
        print(to_json(data, cfg), end="")
    else:
        print(_simulate_table(data, _source(args)))
    return 0


# --------------------------------------------------------------------------- main

_COMMANDS: dict[str, tuple[Callable[[Any], None], Callable[[argparse.Namespace], int]]] = {
    "presets": (_add_presets, _cmd_presets),
    "show": (_add_show, _cmd_show),
    "analyze": (_add_analyze, _cmd_analyze),
    "flexbeam": (_add_flexbeam, _cmd_flexbeam),
    "sweep": (_add_sweep, _cmd_sweep),
    "figures": (_add_figures, _cmd_figures),
    "simulate": (_add_simulate, _cmd_simulate),
}


def _parser() -> _Parser:
    debug = _Parser(add_help=False)
    debug.add_argument(
        "--debug",
        action="store_true",
        default=argparse.SUPPRESS,
        help="show the full traceback of an error",
    )
    parser = _Parser(
        prog=PROG,
        parents=[debug],
        description="Aeroelastic stability of bearingless helicopter rotors after Hodges, "
        "AIAA J. 1979. CONFIG is a preset name or a TOML file.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {_version()}")
    subparsers = parser.add_subparsers(
        dest="command", metavar="COMMAND", required=True, parser_class=_Parser
    )
    for name, (add, _) in _COMMANDS.items():
        add(subparsers)
        subparsers.choices[name].add_argument(
            "--debug",
            action="store_true",
            default=argparse.SUPPRESS,
            help="show the full traceback of an error",
        )
    return parser


#: A negative number in scientific notation, which argparse mistakes for an option
#: (its own test accepts only ``-1`` and ``-1.5``).
_NEGATIVE_NUMBER = re.compile(r"-(\d+\.?\d*|\.\d+)[eE][+-]?\d+")


def _shield_negative(arg: str) -> str:
    """Return ``arg`` with a leading space if it is a negative number like ``-1e3``.

    argparse takes any token containing a space as a value, and ``float(" -1e3")``
    reads it, so ``--moment 0 -1e3 1e3`` works.
    """
    return " " + arg if _NEGATIVE_NUMBER.fullmatch(arg) else arg


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``bearingless`` command line.

    Parameters
    ----------
    argv
        Arguments without the program name; ``None`` reads ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 success, 1 numerical failure or unexpected error, 2 bad input.
    """
    raw = sys.argv[1:] if argv is None else list(argv)
    try:
        args = _parser().parse_args([_shield_negative(a) for a in raw])
    except _UsageError as error:
        _say(f"error: {error}")
        return 2
    except SystemExit as exit_:  # --help and --version
        return exit_.code if isinstance(exit_.code, int) else 0
    debug = bool(getattr(args, "debug", False))
    try:
        return _COMMANDS[args.command][1](args)
    except Exception as error:
        if debug:
            raise
        return _report(error)
    except KeyboardInterrupt:
        if debug:
            raise
        _say("interrupted")
        return 130


def _report(error: Exception) -> int:
    """Print the one-line message for ``error`` and return the exit status."""
    if isinstance(error, ConfigError | _UsageError):
        _say(f"error: {error}")
        return 2
    if isinstance(error, BrokenPipeError):  # e.g. 'bearingless show | head'
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    if isinstance(error, NotImplementedAnalysisError):
        _say(f"not implemented: {error}")
        return 1
    if isinstance(error, ConvergenceError):
        _say(f"numerical failure: {error}")
        return 1
    if isinstance(error, BearinglessError):
        _say(f"failed: {error}")
        return 1
    _say(f"internal error: {type(error).__name__}: {error} (run with --debug for the traceback)")
    return 1
