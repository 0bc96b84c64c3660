"""The command line and Python show the same warnings and notes: both take
them from the library's front-end layer (`auxblade::front`), and only the
names of options differ (``--coordinates 60`` on the command line,
``coordinates=60`` in Python). Each case runs the real binary and compares
its stderr, line for line, with ``Modes.warnings`` for the same inputs."""

import os
import re
import shutil
import subprocess

import pytest

import auxblade
from conftest import ROOT, aux, blade

NREL = os.path.join(ROOT, "tests", "data", "nrel5mw", "01_nrel5mw_land_blade.bmi")


def cli_stderr(*args: str) -> list:
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    p = subprocess.run([exe, "modes", *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stderr.splitlines()


# Python's names for options, as the command line writes them.
_BOOL = {"show_artefacts=True": "--show-artefacts", "linearize=True": "--linearize"}


def as_cli(line: str) -> str:
    for py, flag in _BOOL.items():
        line = line.replace(py, flag)
    # `ignore=["A", "B"]` → `--ignore A --ignore B`
    names = lambda m: " ".join("--ignore " + k.strip(' "') for k in m[1].split(","))  # noqa: E731
    line = re.sub(r"ignore=\[([^\]]*)\]", names, line)
    # `coordinates=60`, `coordinates='auto'`, `count=N`, `aux=` → `--name value`
    names = "coordinates|tol|count|mode|aux|ignore|t_end|dt|every|omega|harmonics"
    return re.sub(rf"\b({names})=('?)([^\s',;:)]*)\2", lambda m: f"--{m[1].replace('_', '-')} {m[3]}".rstrip(), line)


def compare(cli_lines, py_lines):
    assert len(py_lines) == len(cli_lines), (cli_lines, py_lines)
    for c, p in zip(cli_lines, py_lines):
        assert as_cli(p) == c


def test_nrel5mw_blade_file_notes():
    # The reader's note on axial stiffness and the implied cantilever root.
    cli = cli_stderr("--blade", NREL)
    assert len(cli) == 2 and cli[0].startswith("note: ") and "hub_conn" in cli[1]
    compare(cli, auxblade.Model(NREL).modes().warnings)


def test_damped_table1_hidden_artefact():
    # The damped natural condition's artefact root, named and not listed.
    cli = cli_stderr("--aux", aux("table1.aux"), "--blade", blade("paper_0rpm.toml"), "--set", "c_theta=100")
    assert any("not blade modes" in line for line in cli)
    m = auxblade.Model(blade("paper_0rpm.toml"), aux("table1.aux"))
    compare(cli, m.modes(c_theta=100).warnings)


def test_negative_joint_spring():
    # A negative spring on a joint's jump: the warning names the joint.
    cli = cli_stderr("--aux", aux("outboard_hinge.aux"), "--set", "k_h=-50")
    assert any("on a joint" in line for line in cli), cli
    compare(cli, auxblade.Model(aux=aux("outboard_hinge.aux")).modes(k_h=-50).warnings)


def test_lints_tip_inertia_and_free_root(tmp_path):
    # A spring only in its natural condition, a rotary inertia at the free
    # tip (whose hint names an option), and free lag and flap hinges.
    f = tmp_path / "lints.aux"
    f.write_text("param k = 1e4\nat x = 0:\n  phi' = 0\n  M_x - k*phi = 0\nat x = L:\n  mass 0.5 on phi\n")
    cli = cli_stderr("--aux", str(f))
    kinds = [("holds a spring term", "warning"), ("rotary inertia at the free tip", "warning"), ("nothing restrains", "warning")]
    for text, level in kinds:
        assert any(line.startswith(level) and text in line for line in cli), (text, cli)
    py = auxblade.Model(aux=str(f)).modes().warnings
    assert any("coordinates=60" in line for line in py)
    compare(cli, py)


def test_model_warnings_are_the_loading_notices():
    # Model.warnings: the notices of loading, at the defaults.
    m = auxblade.Model(NREL)
    assert m.warnings == m.modes().warnings[: len(m.warnings)]
    assert len(m.warnings) == 2


def cli_sweep_stderr(*args: str) -> list:
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    p = subprocess.run([exe, "sweep", *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stderr.splitlines()


def test_sweep_note_on_joints():
    # A joint at a coarse series: sweeps carry no error estimate.
    cli = cli_sweep_stderr("--aux", aux("outboard_hinge.aux"), "--vary", "a=list:0.2,0.4")
    assert any("joints converge slowly" in line for line in cli), cli
    compare(cli, auxblade.Model(aux=aux("outboard_hinge.aux")).sweep({"a": [0.2, 0.4]}).warnings)


def test_sweep_note_on_the_default_count():
    # The NREL 5MW deck has more modes than a sweep keeps by default.
    cli = cli_sweep_stderr("--blade", NREL, "--vary", "rotor_speed_rpm=list:0,12.1")
    assert any("keeping the lowest 12" in line for line in cli), cli
    compare(cli, auxblade.Model(NREL).sweep({"rotor_speed_rpm": [0, 12.1]}).warnings)


def cli_run_stderr(*args: str) -> list:
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    p = subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stderr.splitlines()


def test_simulate_default_step_and_start_mode():
    # The default time step, and the artefact root not counted in `mode=1`.
    cli = cli_run_stderr(
        "simulate", "--aux", aux("table1.aux"), "--blade", blade("paper_0rpm.toml"), "--set", "c_theta=100",
        "--t-end", "0.05", "--initial", "mode=1", "--out", os.devnull,
    )
    assert any(line.startswith("note: time step") for line in cli) and any("not blade modes" in line for line in cli), cli
    m = auxblade.Model(blade("paper_0rpm.toml"), aux("table1.aux"))
    h = m.simulate(0.05, mode=1, c_theta=100)
    # The reading and study notices are Model.warnings; the run's are its own.
    compare(cli, m.warnings + h["warnings"])
    assert h["dt"] == pytest.approx(0.05 / int(h["t"].size - 1))


def test_respond_note_on_constant_loads():
    # Loads that do not depend on t or omega give no response at ω > 0.
    cli = cli_run_stderr("respond", "--aux", aux("table1.aux"), "--blade", blade("paper_0rpm.toml"), "--omega", "list:1,2")
    assert any("no load or right-hand side depends on t or omega" in line for line in cli), cli
    m = auxblade.Model(blade("paper_0rpm.toml"), aux("table1.aux"))
    compare(cli, m.warnings + m.respond(omega=[1.0, 2.0])["warnings"])


ED = os.path.join(ROOT, "tests", "data", "nrel5mw", "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat")


def test_elastodyn_notes_and_a_name_that_matches_none():
    # A name that drops nothing, the damping the reader takes in, the
    # torsion it invents, and the implied cantilever root.
    cli = cli_stderr("--blade", ED, "--ignore", "Foo")
    assert any("--ignore Foo` matched no refused field" in line for line in cli), cli
    assert any("structural damping 0.477465 %" in line for line in cli), cli
    compare(cli, auxblade.Model(ED, ignore=["Foo"]).modes().warnings)


def test_refused_fields_hint_in_each_front_ends_terms(tmp_path):
    # The refusal's hint names the option the way each front end takes it:
    # the NREL 5MW BModes deck with two products of inertia of its tip body.
    src = os.path.join(ROOT, "tests", "data", "nrel5mw")
    bmi = open(os.path.join(src, "01_nrel5mw_land_blade.bmi")).read()
    bmi = bmi.replace("0.        ixy_tip", "0.3       ixy_tip", 1).replace("0.        izx_tip", "0.2       izx_tip", 1)
    (tmp_path / "b.bmi").write_text(bmi)
    shutil.copy(os.path.join(src, "01_nrel5mw_land_blade_sec_props.dat"), tmp_path)
    with pytest.raises(auxblade.InputError) as e:
        auxblade.Model(str(tmp_path / "b.bmi"))
    assert 'ignore=["ixy_tip", "izx_tip"]` goes on without all of them' in str(e.value)
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    p = subprocess.run([exe, "modes", "--blade", str(tmp_path / "b.bmi")], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 1 and "`--ignore ixy_tip --ignore izx_tip` goes on without all of them" in p.stderr


def test_modes_table_is_the_cli_csv():
    # One definition of the modes table: Modes.table() has the CSV's columns,
    # and every number reads back bit for bit (the CSV is shortest round-trip).
    import csv
    import io
    import math

    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    args = ["modes", "--aux", aux("table1.aux"), "--blade", blade("paper_0rpm.toml"), "--set", "c_theta=100", "--format", "csv"]
    p = subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    t = auxblade.Model(blade("paper_0rpm.toml"), aux("table1.aux")).modes(c_theta=100).table()
    assert list(t) == list(rows[0])
    assert len(t["mode"]) == len(rows) > 5
    for name, col in t.items():
        for got, row in zip(col, rows):
            text = row[name]
            if name == "error_estimate":
                assert math.isnan(got)  # Model.error_estimates gives them
            elif name in ("dominant", "kind"):
                assert got == text
            elif name == "stable":
                assert bool(got) == (text == "true")
            elif text == "":
                assert math.isnan(got)
            else:
                assert float(got) == float(text), (name, got, text)
    df = auxblade.Model(blade("paper_0rpm.toml"), aux("table1.aux")).modes(c_theta=100).to_pandas()
    assert list(df.columns) == list(t)


def test_a_failed_sweep_point_is_labelled_alike():
    # The library labels a failed point with its axis values
    # (`front::sweep::point_error`); both front ends show that label.
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    args = ["sweep", "--aux", aux("outboard_hinge.aux"), "--vary", "a=list:0.2,50"]
    p = subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 1
    label = "point 1 (a = 50): the joint `flap hinge, spring k_h, damper c_h` at x = 373.38 is not inside the blade (0, 7.4676)"
    assert label in p.stderr, p.stderr
    with pytest.raises(auxblade.InputError) as e:
        auxblade.Model(aux=aux("outboard_hinge.aux")).sweep({"a": [0.2, 50]})
    assert e.value.diagnostics[0][1:] == (12, 3, label)


def test_respond_band_warning_and_auto_coordinates():
    # The README's tip receptance at 5 per series lacks the fifth flap mode
    # (273 rad/s): both front ends warn alike; coordinates="auto" grows the
    # series as `--coordinates auto` does, to the same numbers.
    args = ["respond", "--aux", aux("tip_force.aux"), "--blade", blade("paper_0rpm.toml"), "--omega", "list:100,201,300", "--probe", "w@x=L"]
    cli = cli_run_stderr(*args)
    assert any("is not resolved to 1e-4 at 5 coordinates per series" in line for line in cli), cli
    m = auxblade.Model(blade("paper_0rpm.toml"), aux("tip_force.aux"))
    compare(cli, m.warnings + m.respond(omega=[100.0, 201.0, 300.0], probes="w@x=L")["warnings"])
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    # (To 2e-4: at 201 rad/s, beside the antiresonance, the response's
    # estimate reaches the cap at 1e-4.)
    p = subprocess.run([exe, *args, "--coordinates", "auto", "--tol", "2e-4"], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0 and p.stderr == "", p.stderr
    r = m.respond(omega=[100.0, 201.0, 300.0], probes="w@x=L", coordinates="auto", tol=2e-4)
    assert r["warnings"] == []
    rows = [line.split(",") for line in p.stdout.splitlines()[1:]]
    head = p.stdout.splitlines()[0].split(",")
    re_col, im_col = head.index("w@x=L_re"), head.index("w@x=L_im")
    for row, z in zip(rows, r["w@x=L"]):
        assert float(row[re_col]) == z.real and float(row[im_col]) == z.imag
    with pytest.raises(auxblade.InputError, match="coordinates: give a count per series from 1 to 120, or 'auto'"):
        m.respond(omega=[1.0], coordinates="fine")
