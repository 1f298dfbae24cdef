"""Benchmark: sweeps, parallel runs and the figures.

Targets (issue 6): a warm-started sweep costs under 2 ms per point hub-fixed and under
10 ms coupled (b = 4); ``--jobs 2`` is at least 1.7x faster than ``--jobs 1`` on a
400-point sweep; ``bearingless figures`` makes all 13 figures in under 60 s on two cores.
Run (the guard below is needed: parallel runs spawn processes that import this file):

    python bench/bench_sweep.py [--repeat N] [--skip-figures]

Prints, for each measurement, the best of ``N`` repeats (default 3; on a shared machine
the best is the least disturbed) and, for the parallel comparison, both timings of each
repeat, taken back to back so that a change of load hits both.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import statistics
import tempfile
import time
from collections.abc import Callable

import numpy as np

from bearingless.analysis import analyze
from bearingless.config import load_config, replace_key
from bearingless.errors import NotImplementedAnalysisError
from bearingless.figures import write_figures
from bearingless.sweep import sweep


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


def per_point(preset: str, key: str, values: np.ndarray, repeat: int) -> None:
    cfg = load_config(preset)
    try:
        analyze(cfg)  # JIT caches loaded, first-call overheads paid
    except NotImplementedAnalysisError as error:
        print(f"{preset:<22} not implemented: {error}")
        return

    def bare() -> None:  # analyze alone, each point from its neighbour
        guess = None
        for v in values:
            guess = analyze(replace_key(cfg, key, float(v)), guess=guess)

    n = values.size
    t_bare = best(bare, repeat)
    t_sweep = best(lambda: sweep(cfg, {key: values}), repeat)
    result = sweep(cfg, {key: values})
    iterations = statistics.mean(int(i) for i in result.iterations if i > 0)
    refined = sum(len(t.refined) for t in result.tracking)
    print(
        f"{preset:<22} {n:>4} points  analyze {1e3 * t_bare / n:6.2f} ms/point  "
        f"sweep {1e3 * t_sweep / n:6.2f} ms/point (tracking, {refined} refined steps, "
        f"chunk cold starts)  {iterations:.1f} Newton iterations/point"
    )


def parallel(preset: str, key: str, values: np.ndarray, repeat: int) -> None:
    """Time jobs=1 and jobs=2 back to back: wall and CPU time, workers included."""
    cfg = load_config(preset)
    try:
        analyze(cfg)
    except NotImplementedAnalysisError as error:
        print(f"{preset:<22} not implemented: {error}")
        return
    vary = {key: values}
    rows = []
    for _ in range(repeat):
        b0, c0, t0 = machine_busy(), own_cpu(), time.perf_counter()
        serial = sweep(cfg, vary, jobs=1)
        b1, c1, t1 = machine_busy(), own_cpu(), time.perf_counter()
        two = sweep(cfg, vary, jobs=2)
        t2 = time.perf_counter()
        time.sleep(0.5)  # let the workers exit, so that their CPU time is counted
        b2, c2 = machine_busy(), own_cpu()
        rows.append((t1 - t0, t2 - t1))
        same = all(
            (p.modes is None and q.modes is None)
            or np.array_equal(p.modes.eigenvalues, q.modes.eigenvalues)
            for p, q in zip(serial.points, two.points, strict=True)
        )
        # the other processes' CPU time during each run: a fair comparison needs ~0
        other = ((b1 - b0) - (c1 - c0), (b2 - b1) - (c2 - c1))
        print(
            f"{preset:<22} {values.size:>5} points: jobs 1 {t1 - t0:6.2f} s "
            f"(CPU {c1 - c0:5.2f} s, others {other[0]:5.2f}), jobs 2 {t2 - t1:6.2f} s "
            f"(CPU {c2 - c1:5.2f} s, others {other[1]:5.2f}), speedup "
            f"{(t1 - t0) / (t2 - t1):4.2f}x, bitwise equal: {same}"
        )
    s, p = min(r[0] for r in rows), min(r[1] for r in rows)
    print(f"{'':<22} best of {repeat}: jobs 1 {s:.2f} s, jobs 2 {p:.2f} s, speedup {s / p:.2f}x")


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
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start")
    per_point("nominal", "analysis.pitch", np.linspace(0.0, 0.3, 121), args.repeat)
    per_point("case-III-T", "analysis.pitch", np.linspace(0.0, 0.3, 121), args.repeat)
    per_point("air-resonance-IIA", "rotor.speed_ratio", np.linspace(0.5, 1.2, 36), args.repeat)
    per_point("ground-resonance-IIB", "rotor.speed_ratio", np.linspace(0.5, 1.2, 36), args.repeat)
    pitch = "analysis.pitch"
    parallel("nominal", pitch, np.linspace(0.0, 0.3, 400), args.repeat)
    parallel("nominal", pitch, np.linspace(0.0, 0.3, 1600), args.repeat)
    parallel("air-resonance-IIA", "rotor.speed_ratio", np.linspace(0.5, 1.2, 400), 1)
    if not args.skip_figures:
        figures(args.repeat)
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
