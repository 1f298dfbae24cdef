"""Benchmark: one coupled rotor-body point and one Floquet analysis.

Targets (issue 5): a coupled point (trim, linearization, multiblade transform,
eigenvalues) under 10 ms warm-started for b = 4; a Floquet analysis under 1 s. Run:

    python bench/bench_coupled.py

Prints medians in milliseconds, one core.
"""

from __future__ import annotations

import statistics
import time

from bearingless.analysis import analyze
from bearingless.config import load_config


def median_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main() -> None:
    print(f"{'case':<46} {'cold [ms]':>10} {'warm [ms]':>10}")
    for name, extra in (
        ("air-resonance-IIA", []),
        ("ground-resonance-IIB", []),
        ("air-resonance-IIA", ["rotor.blades=3"]),
        ("air-resonance-IIA", ["rotor.blades=5"]),
    ):
        cfg = load_config(name, extra)
        near = load_config(name, [*extra, "rotor.speed_ratio=1.01"])
        base = analyze(cfg)
        cold = median_ms(lambda c=cfg: analyze(c), 20)
        warm = median_ms(lambda c=near, g=base: analyze(c, guess=g), 20)
        print(f"{name + ' ' + ' '.join(extra):<46} {cold:>10.1f} {warm:>10.1f}")
    cfg = load_config(
        "ground-resonance-IIB", ["lag_damper.damping=3000", "lag_damper.inoperative=[1]"]
    )
    analyze(cfg)
    floq = median_ms(lambda: analyze(cfg), 3)
    print(f"{'Floquet (Hill), ground-resonance-IIB, damper 1 failed':<46} {floq:>10.1f}")


if __name__ == "__main__":
    main()
