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
