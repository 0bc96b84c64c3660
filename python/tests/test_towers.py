"""Towers from Python: the BModes tower deck, its two readings of the top
body, and the tower's columns, against converged pyBmodes 1.19.1
(tests/it/tower.rs records the numbers and how they were made) and the
command line."""

import csv
import io

import auxblade

TOWER = "tests/data/towers/01_nrel5mw_land_tower.bmi"
# Converged pyBmodes 1.19.1 (tests/data/towers/pybmodes_towers.py), Hz.
PYBMODES = [0.3305194, 0.3335543, 1.8777717, 2.2460881]


def test_the_bmodes_reading_matches_converged_pybmodes():
    m = auxblade.Model(blade=TOWER, bmodes_compat=True, coordinates=30)
    r = m.modes()
    t = {k: list(v)[:4] for k, v in r.table().items()}
    for got, want in zip(t["frequency_hz"], PYBMODES):
        assert abs(got - want) < 1e-4 * want
    assert list(t["dominant"]) == ["side-side", "fore-aft", "side-side", "fore-aft"]
    assert "fraction_fore_aft" in t and "fraction_side_side" in t and "fraction_lag" not in t
    assert any("read as BModes reads them" in w for w in r.warnings)


def test_the_labelled_reading_is_the_default_and_agrees_with_the_command_line(cli):
    m = auxblade.Model(blade=TOWER)
    t = {k: list(v) for k, v in m.modes().table().items()}
    assert t["frequency_hz"][0] < 0.97 * PYBMODES[0]
    rows = list(csv.DictReader(io.StringIO(cli("modes", "--blade", TOWER, "--format", "csv"))))
    assert [float(r["frequency_hz"]) for r in rows] == t["frequency_hz"]
    assert [r["dominant"] for r in rows] == t["dominant"]


def test_shapes_at_a_joint_name_the_side_of_each_row():
    from conftest import aux

    m = auxblade.Model(aux=aux("outboard_hinge.aux"))
    s = m.shapes(2, points=5, k_h=1000.0)
    assert list(s["side"]) == ["", "", "inboard", "outboard", "", "", ""]
    assert s["x"][2] == s["x"][3]
    assert "side" not in auxblade.Model(aux=aux("cantilever.aux")).shapes(1, points=3)


def test_elastodyn_fits_a_towers_four_shapes_with_their_names():
    r = auxblade.Model(blade=TOWER, bmodes_compat=True).elastodyn()
    names = [(s["name"], s["family"]) for s in r["shapes"]]
    assert names == [("TwFAM1Sh", "fore-aft"), ("TwFAM2Sh", "fore-aft"), ("TwSSM1Sh", "side-side"), ("TwSSM2Sh", "side-side")]
    for s in r["shapes"]:
        assert abs(sum(s["coefficients"]) - 1.0) < 1e-12


def test_pybmodes_reading_of_an_elastodyn_tower_checks_the_stock_file_as_its_validator():
    # The NREL 5MW deck's tower read as pyBmodes builds it (bmodes_compat),
    # checked against OpenFAST's stock tower file: the RMS at the stations
    # is pyBmodes' converged figure (tests/it/elastodyn.rs records them).
    deck = "tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
    stock = "tests/data/nrel5mw_stock/NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat"
    r = auxblade.Model(blade=deck, component="tower", bmodes_compat=True).elastodyn(check=stock)
    got = {c["name"]: c["rms_stations"] for c in r["check"]}
    for name, want in {"TwFAM1Sh": 0.007729, "TwFAM2Sh": 5.075312, "TwSSM1Sh": 0.007273, "TwSSM2Sh": 5.893578}.items():
        assert abs(got[name] - want) < 1e-6 + 5e-6 * want, (name, got[name], want)
