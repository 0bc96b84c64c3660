#!/usr/bin/env python3
"""auxblade's tip body against pyBmodes' tip-mass block, at 0 rpm.

    pip install pybmodes==1.19.1
    OPENBLAS_NUM_THREADS=1 python3 benches/compare/pybmodes_tip_body.py [--auxblade target/release/auxblade]

The NREL 5MW blade of tests/data/ with precone 0, rot_rpm 0 and a tip body:
2000 kg, its centre 0.5 m off the elastic axis along the chord, lag, flap
and torsion inertias 3000, 2500 and 800 kg m^2. BModes adds no centrifugal
terms for its tip mass, so only 0 rpm compares.

BModes (as ported by pyBmodes 1.19.1, `nondim_tip_mass`) takes a blade's
`cm_axial` line as the transverse lever arm and ignores `cm_loc`; auxblade
reads both as labelled. So pyBmodes gets the 0.5 m in `cm_axial` and
auxblade in `cm_loc`: the same body. pyBmodes on k = 8 and 16 elements per
station interval and the Richardson value R = f16 + (f16 - f8)/3 (as in
pybmodes_compare.py); auxblade `modes` at 60 coordinates per series.
Prints a markdown table; tests/it/tip_body.rs records R.
"""
import argparse, functools, json, os, pathlib, re, subprocess, sys, tempfile, warnings

print = functools.partial(print, flush=True)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from pybmodes_compare import MODES, ROOT, pyb  # noqa: E402

BMI = ROOT / "tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"
TIP = {"tip_mass": 2000.0, "ixx_tip": 3000.0, "iyy_tip": 2500.0, "izz_tip": 800.0}
OFFSET = 0.5


def copy(tmp: pathlib.Path, name: str, transverse_key: str) -> pathlib.Path:
    txt = BMI.read_text()
    txt = re.sub(r"^\S+(\s+precone:)", r"0.0\1", txt, flags=re.M)
    txt = re.sub(r"^\S+(\s+rot_rpm:)", r"0.0\1", txt, flags=re.M)
    for k, v in {**TIP, transverse_key: OFFSET}.items():
        txt = re.sub(rf"^\S+(\s+{k}\s)", f"{v}\\1", txt, count=1, flags=re.M)
    out = tmp / name
    out.write_text(txt)
    sp = re.search(r"'([^']+)'\s+sec_props_file", txt).group(1)
    (tmp / sp).write_text((BMI.parent / sp).read_text())
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--auxblade", default=str(ROOT / "target/release/auxblade"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as t:
        tmp = pathlib.Path(t)
        theirs = copy(tmp, "pyb.bmi", "cm_axial")
        ours = copy(tmp, "aux.bmi", "cm_loc")
        f8, f16 = pyb(theirs, 8), pyb(theirs, 16)
        r = f16 + (f16 - f8) / 3
        cmd = [a.auxblade, "modes", "--blade", str(ours), "--coordinates", "60", "--count", str(MODES), "--format", "json"]
        d = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        got = np.array([m["frequency_hz"] for m in d["modes"][:MODES]])
        print("| mode | pyBmodes k=8 | k=16 | R (Hz) | auxblade N=60 (Hz) | auxblade − R |")
        print("|---|---|---|---|---|---|")
        for i in range(MODES):
            print(f"| {i + 1} | {f8[i]:.7f} | {f16[i]:.7f} | {r[i]:.7f} | {got[i]:.7f} | {(got[i] - r[i]) / r[i]:+.1e} |")
        print("R =", "[" + ", ".join(f"{x:.7f}" for x in r) + "]")


if __name__ == "__main__":
    main()
