#!/usr/bin/env python3
"""Thread scaling of the three 20 000-point CLI sweeps of docs/performance.md.

Runs each sweep with --threads 1 and --threads 2, alternating, ROUNDS times
(default 15), full CSV output to a new file, and prints the median
whole-process wall times and their ratio. Build first:

    cargo build --release && python3 cli/benches/compare/sweep_scaling.py [ROUNDS]

Medians of alternated runs, because a shared machine's timings drift by
5-10 % between runs and single pairs say little.
"""
import os, statistics, subprocess, sys, tempfile, time

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
exe = os.path.join(root, "target", "release", "auxblade")
aux = os.path.join(root, "examples", "constraints")
rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 15
sweeps = {
    "undamped, tracked (the default)": ["--aux", f"{aux}/delta3_hinge.aux", "--vary", "d3=lin:0deg:80deg:20000"],
    "undamped, --no-track": ["--aux", f"{aux}/delta3_hinge.aux", "--vary", "d3=lin:0deg:80deg:20000", "--no-track"],
    "damped, tracked": ["--aux", f"{aux}/articulated.aux", "--set", "c_beta=300", "--set", "c_theta=10",
                        "--vary", "c_zeta=log:30:1e5:20000"],
}
out = os.path.join(tempfile.mkdtemp(), "sweep.csv")
times = {}
for _ in range(rounds):
    for name, args in sweeps.items():
        for threads in (1, 2):
            t0 = time.perf_counter()
            subprocess.run([exe, "sweep", *args, "--out", out, "--threads", str(threads)], check=True)
            times.setdefault((name, threads), []).append(time.perf_counter() - t0)
            # A new file each run (removed outside the timing): replacing the
            # last run's file adds the file system's serial rename cost
            # (end_to_end.py's docs), which is not the sweep's.
            os.remove(out)
print(f"| sweep | 1 thread | 2 threads | speed-up |  ({rounds} rounds, medians)")
print("|---|---:|---:|---:|")
for name in sweeps:
    one, two = statistics.median(times[(name, 1)]), statistics.median(times[(name, 2)])
    print(f"| {name} | {one:.3f} s | {two:.3f} s | {one / two:.2f}x |")
