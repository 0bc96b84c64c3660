#!/usr/bin/env python3
"""pyBmodes on BModes' CertTest Test01 (tests/it/certtest.rs records the output).

    python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install pybmodes==1.19.1
    OPENBLAS_NUM_THREADS=1 /tmp/pyb/bin/python pybmodes_certtest.py DIR

DIR holds Test01_nonunif_blade.bmi and blade_sec_props.dat (old-NWTC/BModes,
CertTest/). Three blades, each in a temporary copy:

* a: the files as given;
* b: sc_offst (column 12) set to 0 on every row, nothing else changed;
* d16, d32: b with its table resampled onto 16 (32) equal sub-intervals of
  every station interval, every column interpolated linearly. pyBmodes (like
  BModes) interpolates the inertias as I/m; on the resampled table that is
  linear I between the original stations up to O(1/16²) of the difference.

a and b: element boundaries on every station, each interval split into
k = 8, 16, 32, 64 elements; midpoint properties, so h²: R = f32 + (f32 − f16)/3.
d16, d32: k = 1, 2 on the resampled table; R = f2 + (f2 − f1)/3.
Prints JSON: versions, every f_k and R, Hz, first 10 modes.
"""
import json, os, pathlib, re, sys, tempfile, warnings
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np, pybmodes
from pybmodes.models import RotatingBlade
from pybmodes.io.sec_props import read_sec_props

MODES = 10
BMI, SP = "Test01_nonunif_blade.bmi", "blade_sec_props.dat"


def table(text):
    lines = text.split("\n")
    idx = [i for i, l in enumerate(lines) if len(l.split()) == 13 and l.split()[0][0].isdigit()]
    return lines, idx, np.array([[float(v) for v in lines[i].split()] for i in idx])


def write(d, bmi_text, sp_text):
    d.mkdir()
    (d / BMI).write_text(bmi_text)
    (d / SP).write_text(sp_text)
    return d / BMI


def variant(src, tmp, name, sub=None):
    bmi = (src / BMI).read_text()
    lines, idx, A = table((src / SP).read_text())
    if name == "a":
        return write(tmp / name, bmi, (src / SP).read_text())
    A[:, 11] = 0.0
    if sub:
        x = A[:, 0]
        xs = np.concatenate([[x[0]]] + [np.linspace(p, q, sub + 1)[1:] for p, q in zip(x[:-1], x[1:])])
        A = np.column_stack([xs] + [np.interp(xs, x, A[:, j]) for j in range(1, 13)])
    head = [re.sub(r"^\s*\d+(\s+n_secs)", f"{len(A)}\\1", l) for l in lines[: idx[0]]]
    body = ["  ".join(repr(float(v)) for v in r) for r in A]
    return write(tmp / name, bmi, "\n".join(head + body + lines[idx[-1] + 1 :]))


def pyb(path, k):
    b = RotatingBlade(path)
    st = np.asarray(read_sec_props(b._bmi.resolve_sec_props_path()).span_loc, float)
    el = np.concatenate([[st[0]]] + [np.linspace(p, q, k + 1)[1:] for p, q in zip(st[:-1], st[1:])])
    b._bmi.el_loc, b._bmi.n_elements = el, len(el) - 1
    return np.array(b.run(n_modes=MODES + 4, check_model=False).frequencies[:MODES])


def main():
    src = pathlib.Path(sys.argv[1])
    out = {"pybmodes": pybmodes.__version__, "numpy": np.__version__,
           "OPENBLAS_NUM_THREADS": os.environ["OPENBLAS_NUM_THREADS"]}
    with tempfile.TemporaryDirectory() as t:
        t = pathlib.Path(t)
        for name, sub, ks in (("a", None, (8, 16, 32, 64)), ("b", None, (8, 16, 32, 64)),
                              ("d16", 16, (1, 2)), ("d32", 32, (1, 2))):
            p = variant(src, t, name, sub)
            f = {k: pyb(p, k) for k in ks}
            k1, k2 = (16, 32) if sub is None else (1, 2)
            r = f[k2] + (f[k2] - f[k1]) / 3.0
            out[name] = {"f": {k: v.tolist() for k, v in f.items()}, "R": r.tolist()}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
