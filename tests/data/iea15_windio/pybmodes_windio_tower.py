#!/usr/bin/env python3
"""Converged pyBmodes frequencies of the IEA-15-240-RWT WindIO tower (tests/it/windio.rs records the output).

    python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install pybmodes==1.19.1 pyyaml
    OPENBLAS_NUM_THREADS=1 /tmp/pyb/bin/python pybmodes_windio_tower.py IEA-15-240-RWT.yaml

pyBmodes reads the tower's tube (outer diameter, wall thickness, steel,
outfitting factor) with `read_windio_tubular` and builds its exact tube
section properties with `Tower.from_geometry`; the tower is bare (the
yaml has no lumped rotor-nacelle block) and clamped at its base. To
converge it, the stations are the yaml's grid with each interval split
into k = 8, 16, 32 (diameter and thickness interpolated linearly, the
tube properties exact at every station), and the elements on those
stations with each of the yaml's wall steps (a pair of stations 1 mm
apart) one element boundary at the pair's midpoint: pyBmodes takes an
element's properties at its midpoint, so each side of a step keeps its
own wall, and no millimetre element spoils the conditioning.
R = f32 + (f32 − f16)/3. Bending modes only (the first `MODES`). Prints
JSON: versions, every f_k and R (Hz).
"""
import json, os, sys, warnings
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np, pybmodes
from pybmodes.models import Tower
from pybmodes.io.windio import read_windio_tubular

MODES = 8


STEP = 1e-4


def refined(g, k):
    grid = np.asarray(g.station_grid, float)
    table, mesh = [grid[0]], [grid[0]]
    for p, q in zip(grid[:-1], grid[1:]):
        if q - p < STEP:
            table.append(q)
            mesh[-1] = 0.5 * (p + q)
            continue
        table.extend(np.linspace(p, q, k + 1)[1:].tolist())
        mesh.extend(np.linspace(p, q, k + 1)[1:].tolist())
    table, mesh = np.array(table), np.array(mesh)
    od = np.interp(table, grid, g.outer_diameter)
    wt = np.interp(table, grid, g.wall_thickness)
    t = Tower.from_geometry(table, od, wt, flexible_length=g.flexible_length, E=g.E, rho=g.rho, nu=g.nu,
                            outfitting_factor=g.outfitting_factor, hub_conn=1)
    t._bmi.el_loc, t._bmi.n_elements = mesh, len(mesh) - 1
    r = t.run(n_modes=MODES + 8, check_model=False)
    return np.array(r.frequencies[:MODES]), r


def main():
    g = read_windio_tubular(sys.argv[1], component="tower")
    out = {"pybmodes": pybmodes.__version__, "numpy": np.__version__,
           "OPENBLAS_NUM_THREADS": os.environ["OPENBLAS_NUM_THREADS"],
           "E": g.E, "rho": g.rho, "nu": g.nu, "outfitting": g.outfitting_factor, "length": g.flexible_length}
    f = {k: refined(g, k)[0] for k in (8, 16, 32)}
    out["f"] = {k: v.tolist() for k, v in f.items()}
    out["R"] = (f[32] + (f[32] - f[16]) / 3.0).tolist()
    out["R16"] = (f[16] + (f[16] - f[8]) / 3.0).tolist()
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
