"""Run in a scratch directory: /tmp/pyb/bin/python pybmodes_offsets.py (pyBmodes 1.19.1, numpy, OPENBLAS_NUM_THREADS=1).
pyBmodes on the offsets decks, elements refined within each station interval (k per interval), at 0 and 20 rpm."""
import os, sys, json, pathlib, shutil, warnings
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np, pybmodes
from pybmodes.models import RotatingBlade
from pybmodes.io.sec_props import read_sec_props
NM = 8
def pyb(path, k):
    b = RotatingBlade(str(path))
    sp = read_sec_props(b._bmi.resolve_sec_props_path())
    st = np.asarray(sp.span_loc, float)
    el = [st[0]]
    for a, c in zip(st[:-1], st[1:]):
        el += list(np.linspace(a, c, k + 1)[1:])
    b._bmi.el_loc = np.array(el); b._bmi.n_elements = len(el) - 1
    return b.run(n_modes=NM + 4, check_model=False).frequencies[:NM].tolist()
src = pathlib.Path(__file__).resolve().parent
out = {"pybmodes": pybmodes.__version__, "numpy": np.__version__, "runs": {}}
for name in ["none", "sc", "tc", "cg"]:
    for rpm in [0, 20]:
        d = pathlib.Path(f"{name}_{rpm}"); d.mkdir(exist_ok=True)
        shutil.copy(src / f"offsets_{name}_sec_props.dat", d)
        txt = (src / f"offsets_{name}.bmi").read_text().replace("20.0      rot_rpm", f"{rpm:.1f}      rot_rpm")
        (d / f"offsets_{name}.bmi").write_text(txt)
        f = {k: pyb(d / f"offsets_{name}.bmi", k) for k in (16, 32, 64)}
        out["runs"][f"{name}_{rpm}"] = f
        print(name, rpm, f[64][:6], flush=True)
json.dump(out, open("pyb.json", "w"), indent=1)
