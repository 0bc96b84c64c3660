"""Write IEA-15-240-RWT_timoschenko_hawc.yaml: the IEA-15-240-RWT blade of
the HAWC2 model beside this script (set 1 of the st file, the c2_def of body
blade1) in windIO 1's per-quantity form, `elastic_properties_mb.timoschenko_hawc`.

Each st column is one `{grid, values}` table on the st stations' grid
r / r_tip; `dm` is the st file's m; the pitch goes to radians, as windIO 1
gives angles. The twist (`outer_shape_bem.twist`, radians, towards feather)
is minus c2_def's twist, on c2_def's grid z / z_tip. The reference axis is
c2_def's z at the st stations; x and y (c2_def's half-chord offsets and
prebend) are left 0, as the reader does not model them. The hub diameter is
the windIO yaml's. Standard library only:

    python3 tests/data/iea15_hawc2/make_timoschenko_hawc.py
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
COLS = "r m x_cg y_cg ri_x ri_y x_sh y_sh E G I_x I_y I_p k_x k_y A pitch x_e y_e".split()
NAMES = {"m": "dm", "I_p": "K"}


def st_set1(path):
    text = open(path).read()
    block = text.split("$1", 1)[1].split("#2", 1)[0].strip().splitlines()
    n = int(block[0].split()[0])
    return [[float(v) for v in line.split()] for line in block[1 : n + 1]]


def c2_def(path):
    text = open(path).read()
    body = text[text.index("name        blade1") :]
    body = body[body.index("begin c2_def") : body.index("end c2_def")]
    rows = []
    for line in body.splitlines():
        parts = line.replace(";", " ").split()
        if parts and parts[0] == "sec":
            rows.append([float(v) for v in parts[2:6]])
    return rows


def interp(x, xs, ys):
    for i in range(1, len(xs)):
        if x <= xs[i] or i == len(xs) - 1:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + t * (ys[i] - ys[i - 1])


def table(grid, values, indent):
    pad = " " * indent
    g = ", ".join(repr(round(v, 12)) for v in grid)
    v = ", ".join(repr(v) for v in values)
    return f"{pad}grid: [{g}]\n{pad}values: [{v}]\n"


def main():
    st = st_set1(os.path.join(HERE, "IEA_15MW_RWT_Blade_st_noFPM.st"))
    c2 = c2_def(os.path.join(HERE, "IEA_15MW_RWT_WTG_bodies_noFPM.htc"))
    r = [row[0] for row in st]
    grid = [v / r[-1] for v in r]
    # Arc length along c2_def, to place the st stations (r is arc length) on z.
    arc = [0.0]
    for a, b in zip(c2, c2[1:]):
        arc.append(arc[-1] + math.dist(a[:3], b[:3]))
    z = [interp(v / r[-1] * arc[-1], arc, [row[2] for row in c2]) for v in r]
    zc = [row[2] for row in c2]
    out = [
        "# The IEA-15-240-RWT blade of its HAWC2 model (IEA_15MW_RWT_Blade_st_noFPM.st,\n",
        "# set 1, and blade1's c2_def in IEA_15MW_RWT_WTG_bodies_noFPM.htc, beside this\n",
        "# file) in windIO 1's per-quantity form; written by make_timoschenko_hawc.py.\n",
        "# Apache-2.0, as the IEA-15-240-RWT files it is made from.\n",
        "components:\n  blade:\n    outer_shape_bem:\n      twist:\n",
        table([v / zc[-1] for v in zc], [-math.radians(row[3]) for row in c2], 8),
        "    elastic_properties_mb:\n      timoschenko_hawc:\n        reference_axis:\n",
    ]
    for axis, vals in (("x", [0.0] * len(r)), ("y", [0.0] * len(r)), ("z", z)):
        out += [f"          {axis}:\n", table(grid, vals, 12)]
    for i, col in enumerate(COLS[1:], start=1):
        vals = [row[i] for row in st]
        if col == "pitch":
            vals = [math.radians(v) for v in vals]
        out += [f"        {NAMES.get(col, col)}:\n", table(grid, vals, 10)]
    out.append("  hub:\n    diameter: 7.94\n")
    with open(os.path.join(HERE, "IEA-15-240-RWT_timoschenko_hawc.yaml"), "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    main()
