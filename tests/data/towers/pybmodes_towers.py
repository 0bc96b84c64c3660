#!/usr/bin/env python3
"""Converged pyBmodes frequencies of BModes towers (tests/it/tower.rs records the output).

    python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install pybmodes==1.19.1
    OPENBLAS_NUM_THREADS=1 /tmp/pyb/bin/python pybmodes_towers.py FILE.bmi ...

Each tower is solved with its element boundaries on every station of its
section table, at every wire attachment (node_attach renumbered onto
the new mesh) and at every station of a distributed foundation
stiffness, each interval split into k = 8, 16, 32 elements. pyBmodes'
elements take midpoint properties, so the error goes as h²:
R = f32 + (f32 − f16)/3. pyBmodes reads a tower's tip mass as BModes does
for hub_conn 1 (cm_axial as the transverse offset), so these compare with
auxblade's `--bmodes-compat` reading. Bending modes only (the first
`MODES`; the axial and torsion modes of these decks' placeholder EA and GJ
are far above). Prints JSON: versions, every f_k and R (Hz).
"""
import json, os, sys, warnings
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np, pybmodes
from pybmodes.models import Tower, RotatingBlade
from pybmodes.io.sec_props import read_sec_props

MODES = int(os.environ.get("PYB_MODES", "8"))
# The refinement levels (elements per station interval); PYB_LEVELS
# changes them.
STEP = 1e-4
LEVELS = tuple(int(k) for k in os.environ.get("PYB_LEVELS", "8,16,32").split(","))


def refined(path, k):

    m = Tower(path) if _beam_type(path) == 2 else RotatingBlade(path)
    bmi = m._bmi
    st = list(np.asarray(read_sec_props(bmi.resolve_sec_props_path()).span_loc, float))
    sup = bmi.support if getattr(bmi, "tow_support", 0) == 1 else None
    attach = [float(bmi.el_loc[n - 1]) for n in sup.node_attach] if sup is not None and hasattr(sup, "node_attach") else []
    # A platform block's distributed foundation stiffness has kinks at its
    # stations (m from the flexible base): element boundaries there too.
    soil = []
    if sup is not None and len(getattr(sup, "distr_k_z", [])) > 0:
        length = bmi.radius + getattr(sup, "draft", 0.0) - bmi.hub_rad
        soil = [float(z) / length for z in sup.distr_k_z if 0.0 < z / length < 1.0]
    cuts = sorted(set(st + attach + soil + [0.0, 1.0]))
    # A property step written as two stations closer than STEP (the
    # IEA-15 monopile deck's pairs 6e-6 apart) is one element boundary at
    # the pair's midpoint: pyBmodes takes an element's properties at its
    # midpoint, so each side keeps its own, and no micro-element spoils
    # the conditioning.
    merged = [cuts[0]]
    for x in cuts[1:]:
        if x - merged[-1] < STEP and 0.0 < merged[-1] and x < 1.0:
            merged[-1] = 0.5 * (merged[-1] + x)
        else:
            merged.append(x)
    cuts = merged
    el = [cuts[0]]
    for p, q in zip(cuts[:-1], cuts[1:]):
        el.extend(np.linspace(p, q, k + 1)[1:].tolist())
    el = np.array(el)
    if sup is not None:
        sup.node_attach = [int(np.argmin(abs(el - x))) + 1 for x in attach]
    bmi.el_loc, bmi.n_elements = el, len(el) - 1
    r = m.run(n_modes=MODES + 6, check_model=False)
    return np.array(r.frequencies[:MODES])


def _beam_type(path):
    for line in open(path):
        t = line.split()
        if len(t) > 1 and t[1] == "beam_type":
            return int(t[0])
    raise ValueError("no beam_type")


def main():
    out = {"pybmodes": pybmodes.__version__, "numpy": np.__version__,
           "OPENBLAS_NUM_THREADS": os.environ["OPENBLAS_NUM_THREADS"]}
    for path in sys.argv[1:]:
        a, b, c = LEVELS
        f = {k: refined(path, k) for k in LEVELS}
        r = f[c] + (f[c] - f[b]) / 3.0
        r0 = f[b] + (f[b] - f[a]) / 3.0
        out[os.path.basename(path)] = {"f": {k: v.tolist() for k, v in f.items()}, "R": r.tolist(), f"R_{a}_{b}": r0.tolist()}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
