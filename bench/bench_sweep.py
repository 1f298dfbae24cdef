"""Benchmark: sweeps, parallel runs and the figures.

Targets (docs/performance.md, "Sweeps"): a warm-started sweep costs under 2 ms per
point hub-fixed and under 10 ms coupled (b = 4); ``--jobs 2`` is at least 1.7x faster
than ``--jobs 1`` on a 400-point sweep, wall clock, through the API and the command
line; ``bearingless figures`` makes all 13 figures in under 60 s on two cores. Run:

    python bench/bench_sweep.py [--repeat N] [--skip-figures] [--parallel-only] [--storage]
    taskset -c 1 python bench/bench_sweep.py --slope [--repeat N]
    taskset -c 1 python bench/bench_sweep.py --in-process [--repeat N]

``--storage`` (issue "Design sweeps at scale"): a 1000-point sweep without ``--out`` and
with each format (CSV, JSON, the SQLite store), whole processes, their ratios and the
bytes per point and mode; and the per-point cost of a command-line sweep with and
without ``--out``, the slope between 31 and 241 points. ``--slope``: those slopes alone,
without ``--out`` and with ``--out s.csv``, hub fixed (``nominal`` over
``analysis.pitch``, goal at most 1.2 ms with ``--out``) and ground resonance
(``ground-resonance-IIB`` over ``rotor.speed_ratio``). ``--in-process``: the hub-fixed
slopes of the command line called in this one process (``bearingless.cli.main``), the
figure that scatters least here.

Prints, for each measurement, the best of ``N`` repeats (default 3; on a shared machine
the best is the least disturbed). The parallel comparisons time ``jobs=1`` and
``jobs=2`` back to back in each repeat, so that a change of load hits both, and report
the CPU time that other processes used meanwhile (from ``/proc/stat``; a fair repeat
has about 0), the ratio of each repeat, their median and the ratio of the best times,
and, as the ceiling, the ratio that the two halves of the sweep reach when run at once
as independent serial sweeps in two processes (this VM's two vCPUs do not always give
two processes the speed of one: ``_halves``).
The timed ``jobs=2`` runs include starting the worker processes; the command-line ones
are whole processes (``python -m bearingless sweep ...``), interpreter start included,
and also report the sweep's own time as the command prints it.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from bearingless.analysis import analyze
from bearingless.config import load_config, replace_key
from bearingless.errors import NotImplementedAnalysisError
from bearingless.figures import write_figures
from bearingless.sweep import stability_boundaries, sweep


def machine_busy() -> float:
    """CPU time used by every process on the machine so far [core-seconds] (Linux)."""
    try:
        with open("/proc/stat") as f:
            fields = f.readline().split()[1:]
    except OSError:
        return math.nan
    ticks = [int(x) for x in fields]
    return (sum(ticks) - ticks[3] - ticks[4]) / os.sysconf("SC_CLK_TCK")


def own_cpu() -> float:
    """CPU time of this process and its reaped children [s]."""
    multiprocessing.active_children()  # reaps finished workers, so that they count
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def best(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def per_point(
    preset: str, key: str, values: np.ndarray, repeat: int, link: dict[str, str] | None = None
) -> None:
    cfg = load_config(preset)
    try:
        analyze(cfg)  # JIT caches loaded, first-call overheads paid
    except NotImplementedAnalysisError as error:
        print(f"{preset:<22} not implemented: {error}")
        return

    def bare() -> None:  # analyze alone, each point from its neighbour (no extrapolation)
        guess = None
        for v in values:
            point = replace_key(cfg, key, float(v))
            for linked in link or {}:
                point = replace_key(point, linked, float(v))
            guess = analyze(point, guess=guess)

    n = values.size
    t_bare = best(bare, repeat)
    t_sweep = best(lambda: sweep(cfg, {key: values}, link=link), repeat)
    result = sweep(cfg, {key: values}, link=link)
    iterations = statistics.mean(int(i) for i in result.iterations if i > 0)
    refined = sum(len(t.refined) for t in result.tracking)
    swept = key if not link else f"{key} (+ {', '.join(link)})"
    print(
        f"{preset:<22} {swept}, {n:>4} points  analyze {1e3 * t_bare / n:6.2f} ms/point  "
        f"sweep {1e3 * t_sweep / n:6.2f} ms/point (tracking, {refined} refined steps, "
        f"chunk cold starts)  {iterations:.1f} Newton iterations/point"
    )


def boundaries(
    preset: str, key: str, values: np.ndarray, repeat: int, settings: tuple[str, ...] = ()
) -> None:
    """Time locating the stability boundaries of a sweep (Brent's method per crossing)."""
    cfg = load_config(preset, list(settings))
    result = sweep(cfg, {key: values})
    found = stability_boundaries(result)
    seconds = best(lambda: stability_boundaries(result), repeat)
    spent = [b.evaluations for b in found]
    print(
        f"{preset:<22} {' '.join(settings)} {key}, {values.size:>4} points: "
        f"{len(found)} boundaries in "
        f"{seconds:.3f} s, {min(spent, default=0)}-{max(spent, default=0)} analyses each"
    )


#: Pause after a parallel run before the next timing [s] (see ``parallel``).
_SETTLE_SECONDS = 0.5


def _ratios(rows: list[tuple[float, float]], repeat: int) -> str:
    s, p = min(r[0] for r in rows), min(r[1] for r in rows)
    median = statistics.median(a / b for a, b in rows)
    return (
        f"best of {repeat}: jobs 1 {s:.2f} s, jobs 2 {p:.2f} s, ratio of the best {s / p:.2f}x, "
        f"median ratio {median:.2f}x"
    )


def _halves(cfg: object, key: str, values: np.ndarray) -> float:
    """Wall time of the sweep's two halves run at once as independent serial sweeps [s].

    Two processes (this one and a forked one), each a ``jobs=1`` sweep of half the
    values, sharing nothing: the speed-up this machine gives this work at this moment
    (the ceiling of a ``jobs=2`` run, which also shares out the chunks, returns their
    results and tracks the whole row). On this VM two independent processes sometimes
    run at the speed of one each and sometimes take up to 1.7 times as long (measured
    with a pure-Python loop), so the ceiling is measured in every repeat, next to the
    runs it bounds.
    """
    context = multiprocessing.get_context("fork")
    half = values.size // 2
    # as a jobs=2 sweep runs: BLAS limited before the fork (after it, OpenBLAS restarts
    # its threads, which spin for tens of milliseconds), one half in a forked process,
    # the other here
    with threadpool_limits(limits=1, user_api="blas"):
        t0 = time.perf_counter()
        other = context.Process(target=sweep, args=(cfg, {key: values[half:]}))
        other.start()
        sweep(cfg, {key: values[:half]})
        other.join()
        return time.perf_counter() - t0


def parallel(preset: str, key: str, values: np.ndarray, repeat: int) -> None:
    """Time jobs=1, jobs=2 and the two independent halves back to back."""
    cfg = load_config(preset)
    try:
        analyze(cfg)
    except NotImplementedAnalysisError as error:
        print(f"{preset:<22} not implemented: {error}")
        return
    vary = {key: values}
    rows, ceilings = [], []
    for _ in range(repeat):
        b0, c0, t0 = machine_busy(), own_cpu(), time.perf_counter()
        serial = sweep(cfg, vary, jobs=1)
        b1, c1, t1 = machine_busy(), own_cpu(), time.perf_counter()
        two = sweep(cfg, vary, jobs=2)
        t2 = time.perf_counter()
        b2, c2 = machine_busy(), own_cpu()  # the workers have exited: their time counts
        # the OpenBLAS threads restarted when jobs=2 restores the BLAS limit spin for
        # about 0.1 s each (0.19 s of CPU): let them go idle before the next timing
        time.sleep(_SETTLE_SECONDS)
        ceiling = (t1 - t0) / _halves(cfg, key, values)
        time.sleep(_SETTLE_SECONDS)  # its BLAS limit restored: the same spinning threads
        ceilings.append(ceiling)
        rows.append((t1 - t0, t2 - t1))
        same = all(
            (p.modes is None and q.modes is None)
            or np.array_equal(p.modes.eigenvalues, q.modes.eigenvalues)
            for p, q in zip(serial.points, two.points, strict=True)
        )
        refined = sum(len(t.refined) for t in serial.tracking)
        # the other processes' CPU time during each run: a fair comparison needs ~0
        other = ((b1 - b0) - (c1 - c0), (b2 - b1) - (c2 - c1))
        print(
            f"{preset:<22} {values.size:>5} points ({refined} refined steps): "
            f"jobs 1 {t1 - t0:6.2f} s (CPU {c1 - c0:5.2f} s, others {other[0]:5.2f}), "
            f"jobs 2 {t2 - t1:6.2f} s (CPU {c2 - c1:5.2f} s, others {other[1]:5.2f}), "
            f"ratio {(t1 - t0) / (t2 - t1):4.2f}x (two independent halves {ceiling:4.2f}x), "
            f"bitwise equal: {same}"
        )
    print(f"{'':<22} {_ratios(rows, repeat)}")
    efficiency = statistics.median((a / b) / c for (a, b), c in zip(rows, ceilings, strict=True))
    print(
        f"{'':<22} two independent halves: median {statistics.median(ceilings):.2f}x; "
        f"jobs 2 reaches a median {efficiency:.0%} of it"
    )


def command_line(preset: str, vary: str, repeat: int) -> None:
    """Time ``python -m bearingless sweep PRESET --vary VARY --jobs N``, N = 1 and 2."""
    rows, inner = [], []
    for _ in range(repeat):
        timed = []
        for jobs in (1, 2):
            argv = [sys.executable, "-m", "bearingless", "sweep", preset, "--vary", vary]
            b0, c0, t0 = machine_busy(), own_cpu(), time.perf_counter()
            out = subprocess.run(
                [*argv, "--jobs", str(jobs)], capture_output=True, text=True, check=True
            ).stdout
            b1, c1, t1 = machine_busy(), own_cpu(), time.perf_counter()
            found = re.search(r"failed, ([0-9.]+) s$", out.splitlines()[0])
            seconds = float(found.group(1)) if found else math.nan
            timed.append((t1 - t0, seconds, c1 - c0, (b1 - b0) - (c1 - c0)))
        (w1, s1, cpu1, o1), (w2, s2, cpu2, o2) = timed
        rows.append((w1, w2))
        inner.append((s1, s2))
        print(
            f"bearingless sweep {preset} --vary {vary}: --jobs 1 {w1:5.2f} s (sweep {s1:4.2f} s, "
            f"CPU {cpu1:4.2f} s, others {o1:4.2f}), --jobs 2 {w2:5.2f} s (sweep {s2:4.2f} s, "
            f"CPU {cpu2:4.2f} s, others {o2:4.2f}), ratio {w1 / w2:4.2f}x "
            f"(sweep alone {s1 / s2:4.2f}x)"
        )
    print(f"{'whole processes:':<22} {_ratios(rows, repeat)}")
    print(f"{'sweep as printed:':<22} {_ratios(inner, repeat)}")


def _cli_seconds(argv: list[str]) -> tuple[float, float]:
    """Run ``python -m bearingless sweep ARGV``; return (wall time, sweep time printed) [s]."""
    wall, printed, _ = _cli_run(argv)
    return wall, printed


def _cli_run(argv: list[str]) -> tuple[float, float, float]:
    """Run ``python -m bearingless sweep ARGV``; return wall, printed sweep and CPU time [s].

    The CPU time is the child's user + system time (``RUSAGE_CHILDREN``).
    """
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run(
        [sys.executable, "-m", "bearingless", "sweep", *argv], capture_output=True, text=True
    )
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if run.returncode != 0:
        raise RuntimeError(f"sweep {' '.join(argv)}: exit {run.returncode}: {run.stderr}")
    out = run.stdout
    found = re.search(r"failed, ([0-9.]+) s$", out.splitlines()[0])
    return wall, float(found.group(1)) if found else math.nan, cpu


_FORMATS = ("", ".csv", ".json", ".sqlite")


def storage(preset: str, vary: str, points: int, repeat: int) -> None:
    """Time one sweep without ``--out`` and with each format, back to back in each repeat.

    Prints the wall time of each (whole process), its ratio to the run without
    ``--out`` (target: at most 1.2), the file's size and its bytes per point and mode.
    """
    key = vary.split("=")[0]
    spec = f"{vary}:{points}"
    rows: dict[str, list[float]] = {f: [] for f in _FORMATS}
    sizes: dict[str, tuple[int, int]] = {}
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as where:
            for fmt in _FORMATS:
                argv = [preset, "--vary", spec]
                if fmt:
                    path = os.path.join(where, f"s{fmt}")
                    argv += ["--out", path]
                wall, _ = _cli_seconds(argv)
                rows[fmt].append(wall)
                if fmt:
                    from bearingless.sweep import read_sweep

                    result = read_sweep(path)
                    modes = sum(len(p.modes) for p in result.points if p and p.modes)
                    sizes[fmt] = (os.path.getsize(path), modes)
    base = min(rows[""])
    print(f"sweep {preset} --vary {key}:{points} (best of {repeat}, whole processes):")
    for fmt in _FORMATS:
        t = min(rows[fmt])
        if not fmt:
            print(f"  {'no --out':<14} {t:7.2f} s")
            continue
        size, modes = sizes[fmt]
        print(
            f"  {'--out s' + fmt:<14} {t:7.2f} s  ratio {t / base:4.2f}  "
            f"{size / 1e6:6.2f} MB, {size / modes:6.0f} B per point and mode"
        )


def slope(preset: str, vary: str, repeat: int, formats: tuple[str, ...] = _FORMATS) -> None:
    """Per-point cost of a command-line sweep: the slope between 31 and 241 points [ms].

    Without ``--out`` and with each of ``formats`` (default: CSV, JSON and the store);
    the start-up cancels. The two sizes alternate within each repeat (so that a change
    of the machine's speed hits both), and the slope is given of the best wall times and
    of the best CPU times of the processes. On 2026-12-21 the same command gave 0.3 to
    4.3 ms per point (wall) within an hour, and later 6.0 wall and 6.0 CPU while the VM
    ran about 3x slower (LAPACK timings 2.2x): the CPU time does not remove a slow
    host, compare revisions alternated in one run instead.
    """
    for fmt in formats:
        wall: dict[int, list[float]] = {31: [], 241: []}
        cpu: dict[int, list[float]] = {31: [], 241: []}
        for _ in range(repeat):
            for n in (31, 241):
                with tempfile.TemporaryDirectory() as where:
                    argv = [preset, "--vary", f"{vary}:{n}"]
                    if fmt:
                        argv += ["--out", os.path.join(where, f"s{fmt}")]
                    w, _, c = _cli_run(argv)
                    wall[n].append(w)
                    cpu[n].append(c)
        per_wall = 1e3 * (min(wall[241]) - min(wall[31])) / 210
        per_cpu = 1e3 * (min(cpu[241]) - min(cpu[31])) / 210
        label = f"--out s{fmt}" if fmt else "no --out"
        print(
            f"  {preset} {vary}, {label:<14}: {per_wall:6.2f} ms per point wall, "
            f"{per_cpu:6.2f} ms CPU (31 -> 241 points)"
        )


def slope_in_process(preset: str, vary: str, repeat: int) -> None:
    """Print the slopes of :func:`slope` for the command line run in this process [ms].

    ``bearingless.cli.main`` called with the arguments of the command, its output
    discarded: the interpreter's start-up, the imports and the numba cache loading are
    out of the figure (they cancel in the slope anyway) and so is most of the scatter of
    whole processes on this VM. Without ``--out`` and with ``--out s.csv``, the two
    sizes alternated in each repeat, the slope of the best times.
    """
    import contextlib
    import io

    from bearingless.cli import main as cli_main

    def run(argv: list[str]) -> float:
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            try:
                cli_main(["sweep", *argv])
            except SystemExit as stop:
                if stop.code:
                    message = f"bearingless sweep {' '.join(argv)}: exit {stop.code}"
                    raise RuntimeError(message) from None
        return time.perf_counter() - t0

    with tempfile.TemporaryDirectory() as where:
        for fmt in ("", ".csv"):
            best = {31: math.inf, 241: math.inf}
            for k in range(repeat + 1):  # the first round warms the caches, not counted
                for n in (31, 241):
                    argv = [preset, "--vary", f"{vary}:{n}"]
                    if fmt:  # a new file each time: an existing one is read first
                        argv += ["--out", os.path.join(where, f"s{n}-{k}{fmt}")]
                    t = run(argv)
                    if k:
                        best[n] = min(best[n], t)
            label = f"--out s{fmt}" if fmt else "no --out"
            print(
                f"  {preset} {vary}, {label:<14}: {1e3 * (best[241] - best[31]) / 210:6.3f} ms "
                "per point (in process, 31 -> 241 points)"
            )


def figures(repeat: int) -> None:
    for jobs in (2, 1):
        times = []
        for _ in range(repeat):
            with tempfile.TemporaryDirectory() as out:
                t0 = time.perf_counter()
                data = write_figures(out, jobs=jobs)
                times.append(time.perf_counter() - t0)
        drawn = sum(d.complete for d in data)
        print(
            f"bearingless figures --jobs {jobs}: {min(times):.1f} s (best of {repeat}), "
            f"{drawn} of {len(data)} figures complete"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--skip-figures", action="store_true")
    parser.add_argument("--parallel-only", action="store_true", help="only jobs 1 against 2")
    parser.add_argument(
        "--storage", action="store_true", help="only --out: each format against none, per point"
    )
    parser.add_argument(
        "--slope", action="store_true", help="only the per-point slopes, no --out and CSV"
    )
    parser.add_argument(
        "--in-process",
        action="store_true",
        help="only the hub-fixed slopes, the command line run in this process",
    )
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start")
    if args.in_process:
        slope_in_process("nominal", "analysis.pitch=0:0.3", args.repeat)
        print(f"load average {os.getloadavg()[0]:.2f} at the end")
        return
    if args.slope:
        slope("nominal", "analysis.pitch=0:0.3", args.repeat, ("", ".csv"))
        slope("ground-resonance-IIB", "rotor.speed_ratio=0.5:1.2", args.repeat, ("", ".csv"))
        print(f"load average {os.getloadavg()[0]:.2f} at the end")
        return
    if args.storage:
        storage("air-resonance-IIA", "rotor.speed_ratio=0.5:1.2", 1000, args.repeat)
        storage("nominal", "analysis.pitch=0:0.3", 1000, args.repeat)
        slope("nominal", "analysis.pitch=0:0.3", args.repeat)
        slope("ground-resonance-IIB", "rotor.speed_ratio=0.5:1.2", args.repeat)
        print(f"load average {os.getloadavg()[0]:.2f} at the end")
        return
    pitch = "analysis.pitch"
    if not args.parallel_only:
        per_point("nominal", pitch, np.linspace(0.0, 0.3, 121), args.repeat)
        per_point("case-III-T", pitch, np.linspace(0.0, 0.3, 121), args.repeat)
        # keys that change the model: the start extrapolated from the previous points
        per_point("nominal", "flexbeam.precone", np.linspace(0.0, 0.05, 61), args.repeat)
        fig5 = {"flexbeam.pitch": pitch}
        per_point("nominal", pitch, np.linspace(0.0, 0.3, 121), args.repeat, link=fig5)
        per_point("air-resonance-IIA", "rotor.speed_ratio", np.linspace(0.5, 1.2, 36), args.repeat)
        per_point(
            "ground-resonance-IIB", "rotor.speed_ratio", np.linspace(0.5, 1.2, 36), args.repeat
        )
        boundaries("air-resonance-IIA", "rotor.speed_ratio", np.linspace(0.5, 1.2, 36), args.repeat)
        precone = ("flexbeam.precone=0.025",)  # [H79] Fig. 6: unstable at low pitch
        boundaries("case-I", pitch, np.linspace(0.0, 0.3, 31), args.repeat, precone)
    # the criterion: a 400-point hub-fixed sweep, through the API and the command line
    parallel("nominal", pitch, np.linspace(0.0, 0.3, 400), args.repeat)
    command_line("nominal", f"{pitch}=0:0.3:400", args.repeat)
    parallel("air-resonance-IIA", "rotor.speed_ratio", np.linspace(0.5, 1.2, 400), 1)
    if not args.parallel_only:
        parallel("nominal", pitch, np.linspace(0.0, 0.3, 1600), 1)
    if not (args.skip_figures or args.parallel_only):
        figures(args.repeat)
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
