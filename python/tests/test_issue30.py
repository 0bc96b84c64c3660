"""Issue 30: `probes=` as one string, the public namespace, the default
count of `modes`, a one-word `aux` naming no file, and the sweep's `kind`
column, each against the command line where it has an answer."""

import csv
import io

import numpy as np
import pytest

import auxblade
from conftest import aux

NREL = "tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"


def read_csv(text: str):
    rows = list(csv.DictReader(io.StringIO(text)))
    return {k: [r[k] for r in rows] for k in rows[0]}


# --- 1. probes= takes one string or a list of strings ----------------------


def test_respond_takes_one_probe_as_a_string(cli):
    m = auxblade.Model(blade="examples/blades/paper_0rpm.toml", aux=aux("tip_force.aux"))
    one = m.respond(omega=[0.0, 5.0], probes="w@x=L")
    listed = m.respond(omega=[0.0, 5.0], probes=["w@x=L"])
    assert [k for k in one if k.startswith("w@")] == ["w@x=L"]
    assert one["w@x=L"].tolist() == listed["w@x=L"].tolist()
    ref = read_csv(
        cli("respond", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/tip_force.aux", "--omega", "list:0,5", "--probe", "w@x=L")
    )
    assert one["w@x=L"].real.tolist() == [float(x) for x in ref["w@x=L_re"]]


def test_simulate_takes_one_probe_as_a_string_or_a_tuple():
    m = auxblade.Model(aux=aux("pitch_input.aux"))
    one = m.simulate(0.01, 1e-3, probes="phi@x=L")
    listed = m.simulate(0.01, 1e-3, probes=("phi@x=L", "M_x@x=0"))
    assert "phi@x=L" in one and "M_x@x=0" not in one
    assert one["phi@x=L"].tolist() == listed["phi@x=L"].tolist()
    assert len(one["phi@x=L"]) == len(one["t"]) == 11


@pytest.mark.parametrize("bad, got", [(5, "got int"), (b"w@x=L", "got bytes"), (["w@x=L", 3], "got int in the list"), ({"w@x=L": 1}, "got dict")])
def test_probes_of_another_type_are_a_type_error_naming_probes(bad, got):
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    with pytest.raises(TypeError, match=rf'^probes: expected a probe such as "w@x=L" or a list of them, {got}$'):
        m.respond(omega=[1.0], probes=bad)
    with pytest.raises(TypeError, match=rf"^probes: .*{got}$"):
        m.simulate(0.01, 1e-3, probes=bad)


# --- 2. the public namespace is the API ------------------------------------


def test_dir_lists_the_api_and_no_imports():
    names = dir(auxblade)
    for imported in ("np", "os", "json", "functools", "typing", "Any", "Dict", "Optional", "Union", "Mapping", "annotations"):
        assert imported not in names, imported
    public = {n for n in names if not n.startswith("_")}
    assert public == set(auxblade.__all__) - {"__version__"}
    for n in auxblade.__all__:
        assert hasattr(auxblade, n), n


# --- 3. Model.modes() lists as many modes as `auxblade modes` --------------


def test_modes_default_count_equals_the_cli_on_the_nrel_5mw_blade(cli):
    m = auxblade.Model(blade=NREL)
    md = m.modes()
    ref = cli("modes", "--blade", NREL, "--format", "json", json_out=True)["modes"]
    assert len(md) == len(ref) > 12
    assert md.frequency_hz.tolist() == [r["frequency_hz"] for r in ref]


# --- 4. a one-word aux= that names no file ---------------------------------


def test_a_one_word_aux_naming_no_file_says_so(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(auxblade.InputError, match=r"^typo_name: cannot read the conditions: No such file or directory") as e:
        auxblade.Model(aux="typo_name")
    assert "syntax" not in str(e.value)
    assert e.value.diagnostics[0][:3] == ("typo_name", 0, 0)
    # A one-word name of a file that exists is read.
    (tmp_path / "conds").write_text("at x = 0:\n  v = 0\n  v' = 0\n  w = 0\n  w' = 0\n  phi = 0\n")
    assert auxblade.Model(aux="conds").name == "conds"


def test_conditions_text_with_a_statement_is_still_parsed_as_text():
    with pytest.raises(auxblade.InputError, match=r"^<aux>:1:") as e:
        auxblade.Model(aux="flap hinges")
    assert e.value.diagnostics[0][0] == "<aux>"


# --- 5. the sweep's kind column ---------------------------------------------


def test_sweep_kind_column_equals_the_cli_with_show_artefacts(cli):
    m = auxblade.Model(aux=aux("table1.aux"), show_artefacts=True)
    r = m.sweep({"rotor_speed_rpm": [0.0, 200.0]}, count=14)
    ref = read_csv(cli("sweep", "--aux", "examples/constraints/table1.aux", "--show-artefacts", "--vary", "rotor_speed_rpm=list:0,200", "--count", "14"))
    assert list(r) == list(ref) and list(ref)[-1] == "kind"
    assert r["kind"].tolist() == ref["kind"]
    assert "artefact" in ref["kind"]
    assert np.array_equal(r["frequency_hz"], np.array([float(x) for x in ref["frequency_hz"]]))
    assert r.to_pandas()["kind"].tolist() == ref["kind"]


def test_shape_points_are_bounded():
    # As `auxblade shapes --points`: 2 to 100001 (modal::shapes::MAX_POINTS).
    m = auxblade.Model(aux=aux("table1.aux"))
    with pytest.raises(auxblade.InputError, match=r"points = 100000000: from 2 to 100001"):
        m.shapes(1, points=100_000_000)
    with pytest.raises(auxblade.InputError, match=r"points = 1: from 2 to 100001"):
        m.shapes(1, points=1)
    assert len(m.shapes(1, points=3)["x"]) == 3
