#!/usr/bin/env python3
"""End-to-end cost per point of a one-thread `auxblade sweep --no-track`
with the full CSV written to a file, against scipy solving the same Eq. (28)
pencil per point, measured in the same run, alternating, medians of several
rounds (issue 11's target: >= 20x undamped, >= 8x damped).

    cargo build --release -p auxblade-cli
    cargo run --release --example export_pencil -- undamped > /tmp/pencil-undamped.json
    cargo run --release --example export_pencil -- damped > /tmp/pencil-damped.json
    python3 cli/benches/compare/end_to_end.py [ROUNDS]

The auxblade side is the whole process (start-up, compile, 20 000 points,
CSV to a file) divided by the point count; the scipy side is only
scipy.linalg.eig(-F, E, right=False) on one point's pencil (no assembly, no
output): generous to scipy.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.linalg

POINTS = 20000
CASES = {
    "undamped": ["--aux", "examples/constraints/delta3_hinge.aux", "--vary", f"d3=lin:0deg:80deg:{POINTS}"],
    "damped": [
        "--aux", "examples/constraints/articulated.aux",
        "--set", "c_beta=300", "--set", "c_theta=10", "--set", "c_zeta=100",
        "--vary", f"k_beta=log:1e2:1e6:{POINTS}",
    ],
}


def auxblade_per_point(binary, args, out):
    t0 = time.perf_counter()
    subprocess.run([binary, "sweep", *args, "--no-track", "--threads", "1", "--out", out], check=True)
    return (time.perf_counter() - t0) / POINTS


def scipy_per_point(pencil, repeat=300):
    E = np.array(pencil["E"], dtype=float)
    F = np.array(pencil["F"], dtype=float)
    scipy.linalg.eig(-F, E, right=False)
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        scipy.linalg.eig(-F, E, right=False)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    binary = os.environ.get("AUXBLADE", "target/release/auxblade")
    out = os.path.join(tempfile.mkdtemp(), "sweep.csv")
    for case, args in CASES.items():
        pencil = json.load(open(f"/tmp/pencil-{case}.json"))
        ours, theirs = [], []
        for _ in range(rounds):
            ours.append(auxblade_per_point(binary, args, out))
            theirs.append(scipy_per_point(pencil))
        a, s = float(np.median(ours)), float(np.median(theirs))
        # The machine drifts between rounds: the ratio of each round's pair,
        # then their median, is steadier than the ratio of the medians.
        r = float(np.median([t / o for o, t in zip(ours, theirs)]))
        print(f"{case}: auxblade {a * 1e6:.1f} us/point, scipy eig {s * 1e6:.1f} us/point, ratio {r:.1f}x (median of per-round ratios) "
              f"(rounds: auxblade {', '.join(f'{x * 1e6:.1f}' for x in ours)}; scipy {', '.join(f'{x * 1e6:.1f}' for x in theirs)})")


if __name__ == "__main__":
    main()
