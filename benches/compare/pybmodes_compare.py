#!/usr/bin/env python3
"""auxblade against pyBmodes on the reference blades in tests/data/.

    pip install pybmodes==1.19.1
    OPENBLAS_NUM_THREADS=1 python3 benches/compare/pybmodes_compare.py [--auxblade target/release/auxblade]

For each blade (NREL 5MW, IEA-3.4-130, IEA-15-240; the BModes files pyBmodes
ships, Apache-2.0) at its rated speed and at 0 rpm, with precone set to 0 on
both sides (pyBmodes does not model it; auxblade does, so both read a copy
with precone 0):

* pyBmodes on meshes that put element boundaries on every section station
  and split each station interval into k = 8, 16 and 32 elements. pyBmodes
  samples properties at element midpoints, so it converges as h², and the
  reference is the Richardson extrapolation R = f16 + (f16 − f8)/3. Its
  k = 32 result is printed too: on the NREL 5MW blade it moves the other
  way by up to 3e-5 (round-off of its EA = 1e6·EI, GJ = 100·EI elements), so
  pyBmodes cannot be refined until its own change is below 1e-5 there; the
  in-project FE model (200 elements, tests/it/real_blades.rs) agrees with R
  to 5e-7.
* auxblade `modes` with 60 coordinates per series (its error estimate is
  printed too).

Then a rotor-speed sweep of 0..rated in 41 points on each side, one thread,
and the time ratio. Prints markdown tables; docs/blade.md quotes them, and
tests/it/real_blades.rs records the numbers.
"""
import argparse, functools, json, os, pathlib, re, subprocess, sys, tempfile, time, warnings
print = functools.partial(print, flush=True)

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
warnings.simplefilter("ignore")
import numpy as np
import pybmodes
from pybmodes.models import RotatingBlade
from pybmodes.io.sec_props import read_sec_props

ROOT = pathlib.Path(__file__).resolve().parents[2]
BLADES = [
    ("NREL 5MW", ROOT / "tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"),
    ("IEA-3.4-130", ROOT / "tests/data/iea34/03_iea34_land_blade.bmi"),
    ("IEA-15-240", ROOT / "tests/data/iea15/05_iea15_monopile_blade.bmi"),
]
MODES = 6


def prepared(bmi: pathlib.Path, rpm: float | None, tmp: pathlib.Path) -> pathlib.Path:
    """A copy of the blade with precone 0 (and rot_rpm = rpm if given)."""
    out = tmp / bmi.name
    txt = bmi.read_text()
    txt = re.sub(r"^\S+(\s+precone:)", r"0.0\1", txt, flags=re.M)
    if rpm is not None:
        txt = re.sub(r"^\S+(\s+rot_rpm:)", f"{rpm}\\1", txt, flags=re.M)
    out.write_text(txt)
    sp = re.search(r"'([^']+)'\s+sec_props_file", txt).group(1)
    (tmp / sp).write_text((bmi.parent / sp).read_text())
    return out


def pyb(path: pathlib.Path, k: int) -> np.ndarray:
    b = RotatingBlade(path)
    sp = read_sec_props(b._bmi.resolve_sec_props_path())
    st = np.asarray(sp.span_loc, float)
    el = [st[0]]
    for a, c in zip(st[:-1], st[1:]):
        el += list(np.linspace(a, c, k + 1)[1:])
    b._bmi.el_loc = np.array(el)
    b._bmi.n_elements = len(el) - 1
    return np.array(b.run(n_modes=MODES + 2, check_model=False).frequencies[:MODES])


def aux(exe: str, bmi: pathlib.Path, rpm: float | None):
    cmd = [exe, "modes", "--blade", str(bmi), "--coordinates", "60", "--count", str(MODES), "--format", "json"]
    if rpm is not None:
        cmd += ["--set", f"rotor_speed_rpm={rpm}"]
    d = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    m = d["modes"][:MODES]
    return np.array([x["frequency_hz"] for x in m]), [x["error_estimate"] for x in m], [x["dominant"] for x in m]


def rated(bmi: pathlib.Path) -> float:
    return float(re.search(r"^(\S+)\s+rot_rpm:", bmi.read_text(), flags=re.M).group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--auxblade", default=str(ROOT / "target/release/auxblade"))
    ap.add_argument("--points", type=int, default=41)
    a = ap.parse_args()
    print(f"pyBmodes {pybmodes.__version__}, numpy {np.__version__}, OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}\n")
    for name, bmi in BLADES:
        for rpm in (rated(bmi), 0.0):
            with tempfile.TemporaryDirectory() as t:
                p = prepared(bmi, rpm, pathlib.Path(t))
                f8, f16, f32 = (pyb(p, k) for k in (8, 16, 32))
                got, est, fam = aux(a.auxblade, p, rpm)
            conv = f16 + (f16 - f8) / 3.0
            print(f"### {name} at {rpm:g} rpm\n")
            print("| mode | family | pyBmodes k=8 | k=16 | k=32 | R (Hz) | auxblade N=60 (Hz) | auxblade − R |")
            print("|---:|---|---:|---:|---:|---:|---:|---:|")
            for i in range(MODES):
                print(f"| {i+1} | {fam[i]} | {f8[i]:.7f} | {f16[i]:.7f} | {f32[i]:.7f} | {conv[i]:.7f} | {got[i]:.7f} | {(got[i]-conv[i])/conv[i]:+.1e} |")
            print()
    # Sweep time: rotor speed 0..rated, one thread, on the NREL 5MW blade,
    # at matched accuracy: pyBmodes on k = 4 elements per station interval
    # (192 elements; up to 5.5e-5 from converged over the first eight modes
    # at 12.1 rpm) and on the deck's own 20 elements (1.3e-2 on flap 1, up to
    # 3.0e-2 over the first eight), auxblade with the readers' 20 per series
    # (error estimates ≤ 2e-4).
    name, bmi = BLADES[0]
    r = rated(bmi)
    speeds = np.linspace(0.0, r, a.points)
    times = {}
    with tempfile.TemporaryDirectory() as t:
        p = prepared(bmi, None, pathlib.Path(t))
        for label, k in (("deck mesh, 20 elements", None), ("k = 4, 192 elements", 4)):
            b = RotatingBlade(p)
            if k is not None:
                sp = read_sec_props(b._bmi.resolve_sec_props_path())
                st = np.asarray(sp.span_loc, float)
                el = [st[0]]
                for x0, x1 in zip(st[:-1], st[1:]):
                    el += list(np.linspace(x0, x1, k + 1)[1:])
                b._bmi.el_loc, b._bmi.n_elements = np.array(el), len(el) - 1
            t0 = time.perf_counter()
            for s in speeds:
                b._bmi.rot_rpm = float(s)
                b.run(n_modes=MODES + 2, check_model=False)
            times[label] = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as t:
        out = pathlib.Path(t) / "s.csv"
        p = prepared(bmi, None, pathlib.Path(t))
        t0 = time.perf_counter()
        subprocess.run([a.auxblade, "sweep", "--blade", str(p), "--vary",
                        f"rotor_speed_rpm=lin:0:{r}:{a.points}", "--threads", "1", "--out", str(out)], check=True, capture_output=True)
        t_aux = time.perf_counter() - t0
    print(f"Sweep of {name}, rotor speed 0..{r:g} rpm, {a.points} points, one thread; auxblade (20 per series, whole process) {t_aux:.2f} s")
    for label, tp in times.items():
        print(f"- pyBmodes, {label}: {tp:.2f} s, ratio {tp / t_aux:.1f}")

if __name__ == "__main__":
    main()
