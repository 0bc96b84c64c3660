"""Rotors from Python (docs/rotor.md): `Model.modes`, `Model.sweep` and
`Model.simulate` of a conditions file that declares `rotor: N blades` are
the command line's, number for number; the requests that solve one blade
refuse a rotor. The teeter of a zero-offset teetering pair swings at
exactly Ω, the exact solution a run is checked against."""

import csv
import io
import math
import os

import numpy as np
import pytest

import auxblade
from conftest import ROOT

ROTOR = os.path.join(ROOT, "examples", "rotor")
TEETER = os.path.join(ROTOR, "teetering.aux")
HAMMOND = (os.path.join(ROTOR, "hammond_blade.toml"), os.path.join(ROTOR, "hammond.aux"))


def test_a_rotors_modes_are_the_cli_csv(cli):
    rows = list(csv.DictReader(io.StringIO(cli("modes", "--aux", TEETER, "--set", "rotor_speed_rpm=286", "--format", "csv"))))
    m = auxblade.Model(aux=TEETER)
    assert m.blades == 2
    modes = m.modes(rotor_speed_rpm=286)
    t = modes.table()
    assert list(t) == list(rows[0])
    assert len(t["mode"]) == len(rows)
    for got, row in zip(t["frequency_rad_s"], rows):
        assert float(got) == float(row["frequency_rad_s"])
    assert [str(p) for p in t["pattern"]] == [r["pattern"] for r in rows]
    assert modes.q.shape == (len(rows), m.n_coordinates)
    assert len(m.coordinate_names) == m.n_coordinates
    assert modes.reactions.shape[1] == len(m.multiplier_names)


def test_a_rotor_sweep_is_the_cli_sweep(cli):
    blade, aux = HAMMOND
    rows = list(csv.DictReader(io.StringIO(cli("sweep", "--blade", blade, "--aux", aux, "--vary", "rotor_speed_rpm=list:100,250", "--count", "6"))))
    r = auxblade.Model(blade, aux).sweep({"rotor_speed_rpm": [100, 250]}, count=6)
    assert len(r["frequency_rad_s"]) == len(rows) == 12
    for name in ("frequency_rad_s", "eigenvalue_re", "fraction_hub"):
        for f, row in zip(r["frequency_rad_s" if name == "frequency_rad_s" else name], rows):
            assert float(f) == float(row[name]), name
    # The rotor's columns, as the CLI's.
    for name in ("pattern", "whirl"):
        assert [str(v) for v in r[name]] == [row[name] for row in rows], name


def test_a_rotor_simulates_its_teeter_at_one_per_rev():
    om = 286 * math.pi / 30
    m = auxblade.Model(aux=TEETER)
    h = m.simulate(0.5, dt=1e-4, probes=["teeter", "w'@x=0"], mode=3, amplitude=0.01, every=10, rotor_speed_rpm=286)
    t, teeter = h["t"], h["teeter"]
    assert len(t) == 501
    a0 = teeter[0]
    assert abs(a0) > 1e-4
    assert np.max(np.abs(teeter - a0 * np.cos(om * t))) <= 1e-4 * abs(a0)
    assert np.max(np.abs(h["w'[1]@x=0"] - teeter)) <= 1e-9 * abs(a0)
    assert np.max(np.abs(h["w'[2]@x=0"] + teeter)) <= 1e-9 * abs(a0)
    assert h["q"].shape == (501, m.n_coordinates)
    assert h["coordinates"] == m.coordinate_names


def test_a_rotor_is_refused_where_one_blade_is_solved():
    m = auxblade.Model(aux=TEETER)
    for call in (lambda: m.respond(omega=[1.0]), lambda: m.error_estimates()):
        with pytest.raises(auxblade.InputError, match="declare a rotor"):
            call()
    with pytest.raises(auxblade.InputError, match="has no station"):
        m.simulate(0.1, probes="teeter@x=0")


def test_a_rotor_modes_shapes_are_the_cli_json(cli):
    """Every blade's fields and the hub's values of a rotor mode, as
    `auxblade shapes --format json` gives them; the differential flap
    modes move the two blades opposite, the teeter their root slope."""
    import json

    m = auxblade.Model(aux=TEETER)
    for mode in (3, 6):
        args = ("shapes", "--aux", TEETER, "--set", "rotor_speed_rpm=286", "--mode", str(mode), "--points", "11", "--normalize", "tip", "--format", "json")
        want = json.loads(cli(*args))
        got = m.shapes(mode, points=11, normalize="tip", rotor_speed_rpm=286)
        assert len(got["blades"]) == len(want["blades"]) == 2
        assert got["reference_blade"] == want["reference_blade"]
        assert got["modal_mass"] == want["modal_mass"]
        for b, wb in zip(got["blades"], want["blades"]):
            assert list(b["w"].real) == wb["columns"]["w_re_m"]
            assert list(b["phi"].imag) == wb["columns"]["phi_im_rad"]
        assert got["hub"]["teeter"] == complex(*want["hub"]["teeter"])
    with pytest.raises(auxblade.InputError, match="take its blade's count"):
        m.shapes(1, coordinates="auto")
