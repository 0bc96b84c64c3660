#!/usr/bin/env python3
"""End-to-end cost per point of a one-thread `auxblade sweep --no-track`
with the full CSV written to a file, against scipy solving the same Eq. (28)
pencil per point, measured in the same run, alternating, medians of several
rounds (the targets: >= 20x undamped, >= 8x damped).

    cargo build --release -p auxblade-cli
    cargo run --release --example export_pencil -- undamped > /tmp/pencil-undamped.json
    cargo run --release --example export_pencil -- damped > /tmp/pencil-damped.json
    python3 cli/benches/compare/end_to_end.py [ROUNDS]

The auxblade side is the whole process (start-up, compile, 20 000 points,
CSV to a file) divided by the point count; the scipy side is only
scipy.linalg.eig(-F, E, right=False) on one point's pencil (no assembly, no
output): generous to scipy.

Each round runs auxblade twice: into a new file (removed after the run,
outside the timing), which `sweep` streams straight into, and over the
file of the round before, which `sweep` replaces atomically (a temporary
file renamed over it: an existing file is never clobbered by a failed
sweep). The target is stated for the new file. Replacing costs the file
system, not auxblade: on ext4 the rename starts the new file's writeback
(auto_da_alloc) and frees the old file's blocks, which on a file system
mounted with `discard` (this VM's root) waits for the discards, 10-25 ms
per 26 MB file (docs/performance.md, "Writing the output file").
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
    work = tempfile.mkdtemp()
    new, replaced = os.path.join(work, "new.csv"), os.path.join(work, "replaced.csv")
    us = lambda xs: ", ".join(f"{x * 1e6:.1f}" for x in xs)
    for case, args in CASES.items():
        pencil = json.load(open(f"/tmp/pencil-{case}.json"))
        ours, over, theirs = [], [], []
        for _ in range(rounds):
            ours.append(auxblade_per_point(binary, args, new))
            os.remove(new)
            over.append(auxblade_per_point(binary, args, replaced))
            theirs.append(scipy_per_point(pencil))
        # The machine drifts between rounds: the ratio of each round's pair,
        # then their median, is steadier than the ratio of the medians.
        ratio = lambda xs: float(np.median([t / o for o, t in zip(xs, theirs)]))
        print(f"{case}: auxblade {np.median(ours) * 1e6:.1f} us/point into a new file, {np.median(over) * 1e6:.1f} replacing one; "
              f"scipy eig {np.median(theirs) * 1e6:.1f} us/point; ratio {ratio(ours):.1f}x new file, {ratio(over):.1f}x replacing "
              f"(medians of per-round ratios)\n  rounds: new {us(ours)}; replacing {us(over)}; scipy {us(theirs)}")


if __name__ == "__main__":
    main()
