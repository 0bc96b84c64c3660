"""Run in a scratch directory: /tmp/pyb/bin/python pybmodes_elastodyn.py (pyBmodes 1.19.1, numpy, OPENBLAS_NUM_THREADS=1).
pyBmodes' ElastoDyn blade fit (elastodyn.params.compute_blade_params) on the NREL 5MW BModes deck as Jonkman's
recipe has it: structural and inertial twist zeroed, precone 0 (the deck has no offsets and no tip mass).
Elements on every station, each interval split into k; prints the coefficients c2..c6 of each shape."""
import os, json, pathlib, shutil, warnings
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np, pybmodes
from pybmodes.models import RotatingBlade
from pybmodes.io.sec_props import read_sec_props
from pybmodes.elastodyn.params import compute_blade_params
src = pathlib.Path(__file__).resolve().parent
d = pathlib.Path("nrel5mw_recipe"); d.mkdir(exist_ok=True)
lines = (src / "01_nrel5mw_land_blade_sec_props.dat").read_text().splitlines()
out_lines = []
for i, line in enumerate(lines):
    cols = line.split()
    if i >= 5 and len(cols) == 13:
        cols[1] = "0.0"; cols[2] = "0.0"
        line = "  ".join(cols)
    out_lines.append(line)
(d / "01_nrel5mw_land_blade_sec_props.dat").write_text("\n".join(out_lines) + "\n")
bmi = (src / "01_nrel5mw_land_blade.bmi").read_text().replace("-2.5        precone", "0.0         precone")
(d / "01_nrel5mw_land_blade.bmi").write_text(bmi)
def fit(k):
    b = RotatingBlade(str(d / "01_nrel5mw_land_blade.bmi"))
    sp = read_sec_props(b._bmi.resolve_sec_props_path())
    st = np.asarray(sp.span_loc, float)
    el = [st[0]]
    for a, c in zip(st[:-1], st[1:]):
        el += list(np.linspace(a, c, k + 1)[1:])
    b._bmi.el_loc = np.array(el); b._bmi.n_elements = len(el) - 1
    p = compute_blade_params(b.run(n_modes=12, check_model=False))
    return {n: getattr(p, n).coefficients().tolist() for n in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh")}
out = {"pybmodes": pybmodes.__version__, "numpy": np.__version__, "fits": {k: fit(k) for k in (1, 4)}}
print(json.dumps(out, indent=1))
