"""The response tables' units and the probes' errors, from the library's one
column list and error tree, against the command line's JSON and messages."""

import json

import pytest

import auxblade
from conftest import aux


def test_respond_units_are_the_cli_json_units(cli):
    m = auxblade.Model(blade="examples/blades/paper_0rpm.toml", aux=aux("tip_force.aux"))
    probes = ["w@x=L", "dot(w')@x=0", "M_eta@x=0"]
    r = m.respond(omega=[0.0, 5.0], probes=probes)
    # The units of docs/response.md, written out by hand.
    assert [r["units"][p] for p in probes] == ["m", "rad/s", "N m"]
    args = ["respond", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/tip_force.aux", "--omega", "list:0,5", "--format", "json"]
    out = json.loads(cli(*args, *[a for p in probes for a in ("--probe", p)]))
    cli_units = {c["name"]: c["unit"] for c in out["columns"]}
    for p in probes:
        assert cli_units[p] == r["units"][p]
    lam = [n for n in cli_units if n.startswith("lambda@")]
    assert lam and all(cli_units[n] == r["units"]["lambda"] == "J per unit of its condition" for n in lam)


def test_simulate_units_are_the_cli_json_units(cli):
    m = auxblade.Model(aux=aux("pitch_input.aux"))
    h = m.simulate(0.01, 1e-3, probes=["phi@x=L", "M_x@x=0"])
    assert (h["units"]["t"], h["units"]["phi@x=L"], h["units"]["M_x@x=0"], h["units"]["q"]) == ("s", "rad", "N m", "generalized")
    out = json.loads(cli("simulate", "--aux", "examples/constraints/pitch_input.aux", "--t-end", "0.01", "--dt", "1e-3", "--probe", "phi@x=L", "--probe", "M_x@x=0", "--format", "json"))
    assert [p["unit"] for p in out["probes"]] == ["rad", "N m"]
    assert out["units"] == {"t": "s", "q": h["units"]["q"], "lambda": h["units"]["lambda"]}


def test_a_probe_given_twice_names_the_keyword_as_the_cli_names_its_flag(cli_fails):
    m = auxblade.Model(aux=aux("tip_force.aux"))
    with pytest.raises(auxblade.InputError, match=r"^probes: probes=\['w@x=L'\] is given twice$"):
        m.respond(omega=[1.0], probes=["w@x=L", "w@x=L"])
    err = cli_fails("respond", "--aux", "examples/constraints/tip_force.aux", "--omega", "list:1", "--probe", "w@x=L", "--probe", "w@x=L")
    assert err.strip() == "error: --probe w@x=L is given twice"


def test_a_malformed_probe_is_located_at_its_column():
    m = auxblade.Model(aux=aux("tip_force.aux"))
    with pytest.raises(auxblade.InputError) as e:
        m.respond(omega=[1.0], probes="phi@y=L")
    assert e.value.diagnostics[0][:3] == ("probes", 1, 4)


def read_csv(text: str):
    lines = text.strip().splitlines()
    head = lines[0].split(",")
    return {h: [float(r.split(",")[i]) for r in lines[1:]] for i, h in enumerate(head)}


def test_shapes_default_points_and_auto_coordinates_are_the_clis(cli):
    m = auxblade.Model(blade="examples/blades/paper_0rpm.toml", aux=aux("table1.aux"))
    s = m.shapes(5)
    ref = read_csv(cli("shapes", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/table1.aux", "--mode", "5"))
    assert len(s["x"]) == len(ref["x_m"]) == 51
    a = m.shapes(5, coordinates="auto")
    out = json.loads(cli("shapes", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/table1.aux", "--mode", "5", "--coordinates", "auto", "--format", "json"))
    # Table 1's torsion mode, published at 114.8 rad/s.
    assert abs(out["mode"]["frequency_rad_s"] - 114.8) < 0.05
    assert a["phi"].real.tolist() == out["columns"]["phi_re_rad"]
    b = m.shapes(5, coordinates=12)
    assert len(b["x"]) == 51 and b["phi"].tolist() != s["phi"].tolist()


def test_simulate_coordinates_are_the_clis(cli):
    m = auxblade.Model(blade="examples/blades/paper_0rpm.toml", aux=aux("tip_force.aux"))
    h = m.simulate(0.01, 1e-4, probes="w@x=L", forcing_omega=200.0)
    assert any("the response reaches 200 rad/s" in w and "coordinates='auto'" in w for w in h["warnings"]), h["warnings"]
    a = m.simulate(0.01, 1e-4, probes="w@x=L", forcing_omega=200.0, coordinates="auto")
    assert not any("not resolved" in w for w in a["warnings"]), a["warnings"]
    args = ["simulate", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/tip_force.aux", "--t-end", "0.01", "--dt", "1e-4", "--omega", "200", "--probe", "w@x=L", "--coordinates", "auto"]
    ref = read_csv(cli(*args))
    assert a["w@x=L"].tolist() == ref["w@x=L"]
    assert a["q"].shape[1] == sum(1 for k in ref if k.startswith("q_")) > 15
    with pytest.raises(auxblade.InputError, match=r"coordinates='auto' cannot start from a given state.*give coordinates="):
        m.simulate(0.01, 1e-4, forcing_omega=200.0, coordinates="auto", q0=[0.0] * 15)


def test_elastodyn_is_the_clis(cli):
    deck = "tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"
    m = auxblade.Model(blade=deck)
    e = m.elastodyn()
    out = json.loads(cli("elastodyn", "--blade", deck, "--format", "json"))
    assert [s["name"] for s in e["shapes"]] == ["BldFl1Sh", "BldFl2Sh", "BldEdgSh"]
    for ours, theirs in zip(e["shapes"], out["shapes"]):
        assert ours["coefficients"] == theirs["fit"]["coefficients"]
        assert ours["mode"] == theirs["mode"] and ours["family"] == theirs["family"]
        assert abs(sum(ours["coefficients"]) - 1.0) < 1e-12
    assert any("Jonkman's recipe" in w for w in e["warnings"])
    # At rest the shapes change (no centrifugal stiffening).
    rest = m.elastodyn(rotor_speed_rpm=0.0)
    assert rest["shapes"][0]["coefficients"] != e["shapes"][0]["coefficients"]


def test_shapes_normalize_and_modal_mass_are_the_clis(cli):
    m = auxblade.Model(blade="examples/blades/paper_0rpm.toml", aux=aux("cantilever.aux"))
    s = m.shapes(1, normalize="tip")
    out = json.loads(cli("shapes", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/cantilever.aux", "--mode", "1", "--normalize", "tip", "--format", "json"))
    assert s["w"].real.tolist() == out["columns"]["w_re_m"]
    assert s["d2w_dx2"].real.tolist() == out["columns"]["d2w_dx2_re_1_per_m"]
    assert s["modal_mass"] == out["modal_mass"]
    assert s["effective_mass"][1] == out["participation"]["effective_mass"]["flap"]
    assert s["participation_factor"][1] == out["participation"]["factor"]["flap"]
    assert abs(s["w"][-1] - 1.0) < 1e-14
    with pytest.raises(auxblade.InputError, match="normalize"):
        m.shapes(1, normalize="bogus")
