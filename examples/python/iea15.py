"""The IEA-15-240-RWT from its published files, in Python, cell by cell (run
it whole, or cell by cell in an editor that knows `# %%`): the blade from
the WindIO yaml, the tower with its rotor-nacelle assembly from the
monopile ElastoDyn deck, a Campbell diagram of the blade with the tower's
modes and the 1P and 3P lines, and ElastoDyn's mode-shape coefficients of
blade and tower checked against the published files and patched into
copies of them. The same workflow as examples/iea15/run.sh.

    python examples/python/iea15.py OUT_DIR

OUT_DIR is created; the copies of the ElastoDyn files are patched there
(the files in tests/data are only read). With matplotlib installed the
Campbell diagram is drawn to OUT_DIR/campbell.png.
"""

from __future__ import annotations

import os
import shutil
import sys

import auxblade

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
DATA = os.path.join(ROOT, "tests", "data", "iea15_windio")
YAML = os.path.join(DATA, "IEA-15-240-RWT.yaml")
DECK = os.path.join(DATA, "IEA-15-240-RWT-Monopile_ElastoDyn.dat")
ED_BLADE = os.path.join(DATA, "IEA-15-240-RWT_ElastoDyn_blade.dat")
ED_TOWER = os.path.join(DATA, "IEA-15-240-RWT-Monopile_ElastoDyn_tower.dat")
RATED_RPM = 7.55


# %% The blade from the WindIO yaml: its 6×6 sections reduced to the beam
# (docs/blade.md, "6×6 sections"), cantilevered at the root.
def blade() -> auxblade.Model:
    return auxblade.Model(blade=YAML)


# %% The tower as ElastoDyn sees it: from its base at 15 m above still
# water, with the deck's rotor-nacelle assembly as its top body and its
# structural damping (TwrFADmp, TwrSSDmp).
def tower() -> auxblade.Model:
    return auxblade.Model(blade=DECK, component="tower")


# %% The Campbell diagram: the blade's modes tracked from rest to the rated
# speed, the tower's as horizontal lines, and the 1P and 3P excitations.
def campbell(b: auxblade.Model, t: auxblade.Model, points: int = 16, count: int = 6):
    speeds = [RATED_RPM * i / (points - 1) for i in range(points)]
    sweep = b.sweep({"rotor_speed_rpm": speeds}, count=count)
    tower_hz = [float(f) for f in t.modes().table()["frequency_hz"][:4]]
    return sweep, tower_hz


def draw(sweep, tower_hz, path: str) -> bool:
    """The diagram to `path`, if matplotlib is there (else False)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    df = sweep.to_pandas()
    fig, ax = plt.subplots(figsize=(8, 5))
    for track, g in df.groupby("track"):
        ax.plot(g["rotor_speed_rpm"], g["frequency_hz"], marker=".", label=f"blade track {int(track)} ({g['dominant'].iloc[0]})")
    for f in tower_hz:
        ax.axhline(f, color="saddlebrown", ls="--", lw=1)
    rpm = [0.0, RATED_RPM]
    for n in (1, 3):
        ax.plot(rpm, [n * r / 60 for r in rpm], color="grey", ls=":", label=f"{n}P")
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title("IEA-15-240-RWT: blade Campbell diagram, tower modes dashed")
    ax.legend(fontsize=7)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


# %% ElastoDyn's coefficients: the published files' own shapes against the
# modes (`check`), then copies of the files patched with the fitted ones.
# ElastoDyn's recipe (no twist, no offsets, torsion stiff) is applied, and
# the warnings say what it drops.
def elastodyn(b: auxblade.Model, t: auxblade.Model, out: str):
    blade_copy = os.path.join(out, os.path.basename(ED_BLADE))
    tower_copy = os.path.join(out, os.path.basename(ED_TOWER))
    for src, dst in ((ED_BLADE, blade_copy), (ED_TOWER, tower_copy)):
        shutil.copyfile(src, dst)
    fb = b.elastodyn(check=ED_BLADE, patch=blade_copy)
    ft = t.elastodyn(check=ED_TOWER, patch=tower_copy)
    return fb, ft


def show(fit) -> None:
    for s, c in zip(fit["shapes"], fit["check"]):
        print(
            f"  {s['name']:9s} mode {s['mode']} ({s['family']}, {s['frequency_hz']:.4f} Hz): fit rms {s['rms']:.1e}; "
            f"the file's rms {c['rms']:.1e}, implying {c['implied_hz']:.4f} Hz"
        )
    print(f"  patched {fit['patched']}")


def main(out: str, points: int = 16) -> dict:
    os.makedirs(out, exist_ok=True)
    b, t = blade(), tower()
    print("blade:", [round(float(f), 4) for f in b.modes().table()["frequency_hz"][:6]], "Hz")
    print("tower:", [round(float(f), 4) for f in t.modes().table()["frequency_hz"][:4]], "Hz")
    sweep, tower_hz = campbell(b, t, points)
    sweep.to_pandas().to_csv(os.path.join(out, "campbell.csv"), index=False)
    drawn = draw(sweep, tower_hz, os.path.join(out, "campbell.png"))
    print("campbell.png" if drawn else "matplotlib is not installed: campbell.csv only")
    fb, ft = elastodyn(b, t, out)
    print("ElastoDyn blade:")
    show(fb)
    print("ElastoDyn tower:")
    show(ft)
    return {"sweep": sweep, "tower_hz": tower_hz, "blade_fit": fb, "tower_fit": ft}


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
