"""Python overheads against the Rust library and the CLI
(docs/performance.md, "Python"). A benchmark, not a test: it prints ratios.

Build both in release first:
    cargo build --release -p auxblade-cli
    maturin develop --release
    python python/benches/bench_python.py

1. m.modes() against the Rust call it makes (Study::solve, timed in the same
   process by Model._rust_solve_seconds): the target is ≤ 1.3× + 5 µs.
2. m.sweep of 20 000 points against `auxblade sweep` of the same grid with
   its output discarded (--out /dev/null): the target is ≤ 1.1×.
3. The GIL: two threads sweeping at once against one (a ratio near 1 on two
   cores means the solves ran in parallel; near 2, serialised).
"""

import os
import subprocess
import sys
import threading
import time

import numpy as np

import auxblade

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
AUX = os.path.join(ROOT, "examples", "constraints", "delta3_hinge.aux")
CLI = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "release", "auxblade")


def best(f, reps=5):
    ts = []
    for _ in range(reps):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return min(ts)


def modes_overhead(rounds=15):
    """Rust and Python rounds alternate (this machine drifts by 10-20 %
    between seconds), and the best of each is kept."""
    m = auxblade.Model(aux=AUX)
    n = 1000
    rust = python = with_arrays = float("inf")

    def py():
        for _ in range(n):
            m.modes()

    def py_arrays():
        for _ in range(n):
            md = m.modes()
            md.eigenvalues, md.frequency_hz, md.damping_ratio

    for _ in range(rounds):
        rust = min(rust, m._rust_solve_seconds(n) / n)
        python = min(python, best(py, reps=1) / n)
        with_arrays = min(with_arrays, best(py_arrays, reps=1) / n)
    print(f"modes: Rust Study::solve {rust * 1e6:.2f} µs, m.modes() {python * 1e6:.2f} µs "
          f"(ratio {python / rust:.3f}, +{(python - rust) * 1e6:.2f} µs); "
          f"with three arrays read {with_arrays * 1e6:.2f} µs")
    print(f"  target ≤ 1.3 × {rust * 1e6:.2f} + 5 = {(1.3 * rust + 5e-6) * 1e6:.2f} µs: {'met' if python <= 1.3 * rust + 5e-6 else 'NOT met'}")


def sweep_overhead(rounds=7):
    m = auxblade.Model(aux=AUX)
    grid = {"d3": np.linspace(0, 60, 100), "rotor_speed_rpm": np.linspace(0, 400, 200)}
    args = [CLI, "sweep", "--aux", AUX, "--vary", "d3=lin:0:60:100", "--vary", "rotor_speed_rpm=lin:0:400:200", "--out", "/dev/null"]
    py = cli = float("inf")
    for _ in range(rounds):
        py = min(py, best(lambda: m.sweep(grid), reps=1))
        cli = min(cli, best(lambda: subprocess.run(args, check=True, capture_output=True), reps=1))
    print(f"sweep of 20 000 points (12 modes each, tracked, 2 threads): m.sweep {py:.3f} s, CLI (--out /dev/null) {cli:.3f} s: ratio {py / cli:.3f} (target ≤ 1.1: {'met' if py <= 1.1 * cli else 'NOT met'})")


def gil_ratio():
    m = auxblade.Model(aux=AUX)
    grid = {"d3": np.linspace(0, 60, 50), "rotor_speed_rpm": np.linspace(0, 400, 100)}
    one = best(lambda: m.sweep(grid, threads=1), reps=3)

    def two():
        ts = [threading.Thread(target=m.sweep, args=(grid,), kwargs={"threads": 1}) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    both = best(two, reps=3)
    print(f"GIL: one single-threaded sweep {one:.3f} s, two at once on two Python threads {both:.3f} s: ratio {both / one:.2f} (1 = parallel, 2 = serialised; {os.cpu_count()} cores)")


if __name__ == "__main__":
    which = sys.argv[1:] or ["modes", "sweep", "gil"]
    if "modes" in which:
        modes_overhead()
    if "sweep" in which:
        sweep_overhead()
    if "gil" in which:
        gil_ratio()
