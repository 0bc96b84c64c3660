#!/usr/bin/env python3
"""Solve the same Eq. (28) pencil with scipy, for a ratio against auxblade.

    cargo run --release --example export_pencil -- damped > /tmp/pencil.json
    python3 cli/benches/compare/scipy_pencil.py /tmp/pencil.json

Prints the median time of scipy.linalg.eig(-F, E) (eigenvalues only, and
with right eigenvectors) and the lowest finite eigenvalues, which must match
`auxblade modes` for the same case. `cli/benches/compare/run.sh` runs both sides
in one go.
"""
import json
import sys
import time

import numpy as np
import scipy.linalg


def median_time(fn, repeat=200):
    fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main():
    data = json.load(open(sys.argv[1] if len(sys.argv) > 1 else "/tmp/pencil.json"))
    E = np.array(data["E"], dtype=float)
    F = np.array(data["F"], dtype=float)
    t_vals = median_time(lambda: scipy.linalg.eig(-F, E, right=False))
    t_vecs = median_time(lambda: scipy.linalg.eig(-F, E))
    w = scipy.linalg.eig(-F, E, right=False)
    w = w[np.isfinite(w)]
    w = w[np.abs(w) < 1e8]
    w = sorted([x for x in w if x.imag >= 0], key=lambda x: abs(x.imag))
    print(f"case {data['case']}: order {E.shape[0]} (N = {data['n']}, N_lambda = {data['n_lambda']})")
    print(f"scipy.linalg.eig eigenvalues only: median {t_vals * 1e6:.1f} us")
    print(f"scipy.linalg.eig with vectors:     median {t_vecs * 1e6:.1f} us")
    for x in w[:6]:
        print(f"  s = {x.real:+.6e} {x.imag:+.6f}i")


if __name__ == "__main__":
    main()
