"""pyBmodes 1.19.1 on the NREL 5MW onshore ElastoDyn deck with the stock tower
file: its validator's RMS figures on its own mesh, and the same tower model
converged by refining the mesh (`Tower.from_elastodyn(..., n_nodes=N)`), with
the stock polynomials' RMS taken at the deck's 11 HtFract stations.
`tests/it/elastodyn.rs` records the output.

Run: python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install pybmodes==1.19.1
     /tmp/pyb/bin/python tests/data/nrel5mw_stock/pybmodes_validate.py
(from the repository root; a scratch copy of the deck is made in a temporary
directory, nothing in the tree is written).
"""
import pathlib
import shutil
import subprocess
import sys
import tempfile
import warnings

import numpy as np

warnings.simplefilter("ignore")
from pybmodes.elastodyn.params import compute_tower_params_report  # noqa: E402
from pybmodes.models import Tower  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[3]
ED = ROOT / "tests/data/nrel5mw_ed"
STOCK = ROOT / "tests/data/nrel5mw_stock/NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat"

with tempfile.TemporaryDirectory() as t:
    d = pathlib.Path(t)
    for f in ED.iterdir():
        shutil.copy(f, d / f.name)
    shutil.copy(STOCK, d / "NRELOffshrBsline5MW_Tower.dat")
    main = d / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
    print(subprocess.run([sys.executable, "-m", "pybmodes.cli", "validate", str(main)], capture_output=True, text=True).stdout)
    coeffs = {}
    for line in STOCK.read_text().splitlines():
        parts = line.split()
        if len(parts) > 1 and parts[1][:8] in ("TwFAM1Sh", "TwFAM2Sh", "TwSSM1Sh", "TwSSM2Sh"):
            coeffs.setdefault(parts[1][:8], []).append(float(parts[0]))
    for n in [11, 161, 321]:
        r = Tower.from_elastodyn(main, n_nodes=n).run(n_modes=8, check_model=False)
        _, rep = compute_tower_params_report(r)
        shapes = {s.mode_number: s for s in r.shapes}
        picks = {
            "TwFAM1Sh": (rep.selected_fa_modes[0], True),
            "TwFAM2Sh": (rep.selected_fa_modes[1], True),
            "TwSSM1Sh": (rep.selected_ss_modes[0], False),
            "TwSSM2Sh": (rep.selected_ss_modes[1], False),
        }
        row = []
        for name, (m, fa) in picks.items():
            s = shapes[m]
            x = np.asarray(s.span_loc)
            y = np.asarray(s.flap_disp if fa else s.lag_disp)
            y = y / y[-1]
            idx = [int(np.argmin(abs(x - f))) for f in np.linspace(0, 1, 11)]
            c = coeffs[name]
            p = sum(c[k] * x[idx] ** (k + 2) for k in range(5))
            row.append(f"{name} {s.freq_hz:.7f} Hz rms {np.sqrt(np.mean((p - y[idx]) ** 2)):.6f}")
        print(n, "nodes:", "; ".join(row))
