"""The bindings against the command line (the same problem must give the
same numbers, to the last digit the text formats keep) and against exact
results that share no code with either."""

import csv
import io
import math
import os
import pickle
import tomllib

import numpy as np
import pytest

import auxblade
from conftest import ROOT, aux, blade


def read_csv(text: str):
    rows = list(csv.DictReader(io.StringIO(text)))
    return {k: [r[k] for r in rows] for k in rows[0]} if rows else {}


def num(col):
    return np.array([float(x) if x != "" else np.nan for x in col])


def same(a, b) -> bool:
    """Equal arrays, NaN equal to NaN for floats."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind in "fc" or b.dtype.kind in "fc":
        return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    return np.array_equal(a, b)


# --- modes -----------------------------------------------------------------


def test_modes_equal_the_cli_json(cli):
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    md = m.modes()
    ref = cli("modes", "--aux", "examples/constraints/delta3_hinge.aux", "--format", "json", json_out=True)
    modes = ref["modes"]
    assert len(md) == len(modes) == 12
    # Shortest round-trip formatting on the CLI side: equal to the bit.
    assert md.frequency_hz.tolist() == [r["frequency_hz"] for r in modes]
    assert md.damping_ratio.tolist() == [r["damping_ratio"] for r in modes]
    assert md.dominant == [r["dominant"] for r in modes]
    assert [[z.real, z.imag] for z in md.eigenvalues] == [r["eigenvalue"] for r in modes]
    np.testing.assert_array_equal(md.fractions, np.array([[r["fractions"][k] for k in ("lag", "flap", "torsion")] for r in modes]))
    assert md.q.shape == (12, m.n_coordinates) and md.reactions.shape == (12, len(m.multiplier_names))
    d = md.to_dict()
    assert d["frequency_hz"] == md.frequency_hz.tolist() and d["dominant"] == md.dominant
    assert isinstance(d["eigenvalues"][0], complex) and isinstance(d["q"][0][0], complex)
    assert d["per_rev"] == [r["per_rev"] for r in modes]
    # q is normalised to a unit largest component.
    np.testing.assert_allclose(np.abs(md.q).max(axis=1), 1.0, rtol=1e-12)


def test_a_zero_offset_flap_hinge_flaps_at_one_per_rev():
    # Exact: a rigid blade on a hinge at the rotor centre flaps at exactly
    # 1/rev, whatever its mass distribution (d3 = 0: a plain flap hinge).
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    for rpm in (100.0, 286.0):
        md = m.modes(d3=0.0, rotor_speed_rpm=rpm)
        flap = [p for p, d in zip(md.per_rev, md.dominant) if d == "flap"]
        assert abs(flap[0] - 1.0) < 5e-5, flap[0]
        assert md.rotor_speed_rpm == rpm


def test_parameters_are_in_their_declared_unit(cli):
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    assert m.parameters == {"d3": 30.0}
    assert m.parameter_units == {"d3": "deg"}
    ref = cli("modes", "--aux", "examples/constraints/delta3_hinge.aux", "--set", "d3=45deg", "--format", "json", json_out=True)
    assert m.modes(d3=45).frequency_hz.tolist() == [r["frequency_hz"] for r in ref["modes"]]
    # The default again, as given, is the model's own solve.
    assert m.modes(d3=30).frequency_hz.tolist() == m.modes().frequency_hz.tolist()


def test_table1_with_the_blade_file_and_dict(cli):
    path = blade("paper_0rpm.toml")
    with open(path, "rb") as f:
        d = tomllib.load(f)
    a = auxblade.Model(blade=path, aux=aux("table1.aux")).modes(c_theta=100)
    b = auxblade.Model(blade=d, aux=aux("table1.aux")).modes(c_theta=100)
    assert a.eigenvalues.tolist() == b.eigenvalues.tolist()
    ref = cli("modes", "--blade", path, "--aux", "examples/constraints/table1.aux", "--set", "c_theta=100", "--format", "json", json_out=True)
    assert a.frequency_hz.tolist() == [r["frequency_hz"] for r in ref["modes"]]
    # Table 1 of the paper, C = 100: the first torsion root is
    # -2.308 ± 115.1i (1/s), to the table's four digits.
    t = [s for s, d in zip(a.eigenvalues, a.dominant) if d == "torsion"][0]
    assert abs(t.imag - 115.1) < 0.05 and abs(t.real + 2.308) < 0.0005, t


def test_error_estimates_match_the_cli(cli):
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    est = m.error_estimates()
    ref = cli("modes", "--aux", "examples/constraints/delta3_hinge.aux", "--format", "json", json_out=True)
    got = [r.get("error_estimate") for r in ref["modes"]]
    assert len(est) == len(got)
    for e, g in zip(est, got):
        assert (g is None and np.isnan(e)) or e == g


# --- shapes ------------------------------------------------------------------


def test_shapes_equal_the_cli_csv(cli):
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    s = m.shapes(3, points=11)
    ref = read_csv(cli("shapes", "--aux", "examples/constraints/delta3_hinge.aux", "--mode", "3", "--points", "11"))
    assert s["x"].tolist() == num(ref["x_m"]).tolist()
    for name, unit in [("v", "m"), ("w", "m"), ("phi", "rad"), ("M_eta", "N_m"), ("M_zeta", "N_m"), ("M_x", "N_m")]:
        assert s[name].real.tolist() == num(ref[f"{name}_re_{unit}"]).tolist(), name
        assert s[name].imag.tolist() == num(ref[f"{name}_im_{unit}"]).tolist(), name
    with pytest.raises(auxblade.InputError, match="there are 12 modes"):
        m.shapes(13)


# --- sweeps ------------------------------------------------------------------


def test_sweep_equals_the_cli_csv(cli):
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    r = m.sweep({"d3": [0, 20, 40, 60], "rotor_speed_rpm": np.linspace(0, 300, 7)}, count=6)
    ref = read_csv(
        cli("sweep", "--aux", "examples/constraints/delta3_hinge.aux", "--vary", "d3=list:0,20,40,60", "--vary", "rotor_speed_rpm=lin:0:300:7", "--count", "6")
    )
    assert list(r) == list(ref) + ["kind"]
    assert r.points == 28 and len(r["point"]) == 28 * 6
    for k in ref:
        if k == "dominant":
            assert r[k].tolist() == ref[k]
        else:
            got = np.asarray(r[k], dtype=float)
            want = num(ref[k])
            assert np.array_equal(got, want, equal_nan=True), k
    assert set(r["kind"]) == {"blade"}


def test_sweep_coordinates_and_accuracy_equal_the_cli(cli):
    m = auxblade.Model(aux=aux("cantilever.aux"))
    grid = {"rotor_speed_rpm": np.linspace(0, 286, 5)}
    r = m.sweep(grid, count=6)
    assert r.coordinates_per_series == 5 and r.worst_estimate > 1e-4
    assert any(w.startswith("warning: ") and "checked at the grid's corners and centre" in w for w in r.warnings), r.warnings
    a = m.sweep(grid, count=6, coordinates="auto", tol=1e-6)
    assert a.coordinates_per_series > 5 and a.worst_estimate <= 1e-6
    assert "coordinates_per_series" not in a and "worst_estimate" not in a
    back = pickle.loads(pickle.dumps(a))
    assert (back.coordinates_per_series, back.worst_estimate, back.warnings) == (a.coordinates_per_series, a.worst_estimate, a.warnings)
    ref = read_csv(
        cli("sweep", "--aux", "examples/constraints/cantilever.aux", "--vary", "rotor_speed_rpm=lin:0:286:5", "--count", "6", "--coordinates", "auto", "--tol", "1e-6")
    )
    assert np.array_equal(np.asarray(a["frequency_hz"], dtype=float), num(ref["frequency_hz"]))
    with pytest.raises(auxblade.InputError, match="tol= is the target of coordinates='auto'"):
        m.sweep(grid, tol=1e-6)
    with pytest.raises(auxblade.InputError, match="give a count per series from 1 to 120, or 'auto'"):
        m.sweep(grid, coordinates=True)


def test_sweep_to_pandas_and_pickle():
    pd = pytest.importorskip("pandas")
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    r = m.sweep({"rotor_speed_rpm": [0, 100, 200]}, count=3)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 9
    back = pickle.loads(pickle.dumps(r))
    assert back.points == 3 and all(same(back[k], r[k]) for k in r)


def test_sweep_without_tracking_and_bad_grids():
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    r = m.sweep({"d3": [10, 20]}, track=False, count=2)
    assert r["track"].tolist() == [-1] * 4
    with pytest.raises(auxblade.InputError, match="did you mean `d3`"):
        m.sweep({"d4": [1, 2]})
    with pytest.raises(auxblade.InputError, match="both give `d3`: drop one"):
        m.sweep({"d3": [1, 2]}, d3=5)
    with pytest.raises(auxblade.InputError, match="≥ 0 rpm"):
        m.sweep({"rotor_speed_rpm": [-1, 2]})


# --- shards ------------------------------------------------------------------


def test_shard_splits_as_the_cli_does(cli, tmp_path):
    grid = {"d3": [0, 10, 20, 30, 40, 50, 60], "rotor_speed_rpm": [0, 150, 300]}
    assert [len(auxblade.shard(grid, i, 3)["d3"]) for i in range(3)] == [3, 2, 2]
    assert auxblade.shard(grid, 1, 3) == {"d3": [30.0, 40.0], "rotor_speed_rpm": [0.0, 150.0, 300.0]}
    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    parts = [m.sweep(grid, count=4, shard=(i, 3)) for i in range(3)]
    whole = m.sweep(grid, count=4)
    merged = auxblade.merge(parts)
    for i in range(3):
        cli(
            "sweep", "--aux", "examples/constraints/delta3_hinge.aux", "--vary", "d3=list:0,10,20,30,40,50,60", "--vary", "rotor_speed_rpm=list:0,150,300",
            "--count", "4", "--shard", f"{i}/3", "--out", str(tmp_path / f"s{i}.csv"),
        )
    cli("merge", *[str(tmp_path / f"s{i}.csv") for i in range(3)], "--out", str(tmp_path / "all.csv"))
    with open(tmp_path / "all.csv") as f:
        ref = read_csv(f.read())
    # The merged shards are the CLI's merged shards, tracks included.
    for k in ref:
        if k == "dominant":
            assert merged[k].tolist() == ref[k]
        else:
            assert np.array_equal(np.asarray(merged[k], dtype=float), num(ref[k]), equal_nan=True), k
    # And the whole sweep point for point, but for the track links cut
    # between shards.
    for k in whole:
        if k != "track":
            assert same(merged[k], whole[k]), k
    assert merged.points == whole.points == 21
    with pytest.raises(auxblade.InputError, match="at most 7 shards"):
        auxblade.shard(grid, 0, 8)


def test_a_model_pickles_with_its_conditions_text(tmp_path):
    path = tmp_path / "d.aux"
    path.write_text(open(aux("delta3_hinge.aux")).read())
    m = auxblade.Model(aux=str(path), coordinates=6)
    data = pickle.dumps(m)
    path.unlink()  # the text travels in the pickle
    back = pickle.loads(data)
    assert back.n_coordinates == m.n_coordinates == 18
    assert back.modes(d3=40).eigenvalues.tolist() == m.modes(d3=40).eigenvalues.tolist()


def test_run_case_is_plain_and_picklable():
    text = open(aux("delta3_hinge.aux")).read()
    spec = {"aux": text, "grid": {"d3": [0, 30, 60], "rotor_speed_rpm": [0, 286]}, "count": 3, "shard": [1, 3]}
    out = auxblade.run_case(pickle.loads(pickle.dumps(spec)))
    assert out["points"] == 2 and out["first_point"] == 2
    assert sorted(set(out["point"].tolist())) == [2, 3]
    back = pickle.loads(pickle.dumps(out))
    assert all(same(back[k], out[k]) for k in out if isinstance(out[k], np.ndarray))
    modes = auxblade.run_case({"aux": text, "params": {"d3": 45}})
    ref = auxblade.Model(aux=text).modes(d3=45)
    assert modes["frequency_hz"].tolist() == ref.frequency_hz.tolist()


# --- errors ------------------------------------------------------------------


def test_input_errors_carry_located_diagnostics(tmp_path):
    with pytest.raises(auxblade.InputError) as e:
        auxblade.Model(aux="at x = 0:\n  v' = 0\n  w' = 0\n  phii = 0\n")
    assert e.value.diagnostics[0][:3] == ("<aux>", 4, 3)
    assert "unknown name `phii`" in e.value.diagnostics[0][3] and "did you mean `phi`" in str(e.value)
    bad = tmp_path / "bad.aux"
    bad.write_text("param k = 1\nat x = 0:\n  w' = 0\n  M_x - k*phi = 0 0\n")
    with pytest.raises(auxblade.InputError) as e:
        auxblade.Model(aux=str(bad))
    f, line, col, msg = e.value.diagnostics[0]
    assert (f, line) == (str(bad), 4), e.value.diagnostics
    blade_file = tmp_path / "b.toml"
    blade_file.write_text("length = 7.0\nrotor_speed_rpm = 100\n\n[section]\nflap_stiffnes = 1.0\n")
    with pytest.raises(auxblade.InputError) as e:
        auxblade.Model(blade=blade_file, aux=aux("cantilever.aux"))
    assert e.value.diagnostics[0][0] == str(blade_file) and e.value.diagnostics[0][1] == 5, e.value.diagnostics
    with pytest.raises(auxblade.InputError, match="cannot read"):
        auxblade.Model(aux="missing.aux")
    with pytest.raises(auxblade.InputError, match="expected a number"):
        auxblade.Model(aux=aux("delta3_hinge.aux")).modes(d3="x")
    assert issubclass(auxblade.InputError, ValueError)


def test_dependent_conditions_name_their_lines():
    with pytest.raises(auxblade.InputError) as e:
        auxblade.Model(aux="at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n  2*phi = 0\n").modes()
    lines = sorted(d[1] for d in e.value.diagnostics)
    assert 4 in lines or 5 in lines, e.value.diagnostics


# --- time and frequency response ---------------------------------------------


def test_simulate_equals_the_cli_csv(cli):
    m = auxblade.Model(aux=aux("pitch_input.aux"))
    h = m.simulate(0.05, 1e-3, probes=["phi@x=L", "M_x@x=0"])
    ref = read_csv(cli("simulate", "--aux", "examples/constraints/pitch_input.aux", "--t-end", "0.05", "--dt", "1e-3", "--probe", "phi@x=L", "--probe", "M_x@x=0"))
    assert h["t"].tolist() == num(ref["t"]).tolist()
    assert h["phi@x=L"].tolist() == num(ref["phi@x=L"]).tolist()
    assert h["M_x@x=0"].tolist() == num(ref["M_x@x=0"]).tolist()
    names = m.coordinate_names
    assert h["q"].shape == (len(h["t"]), len(names))
    assert h["q"][:, 3].tolist() == num(ref[names[3]]).tolist()


def test_respond_equals_the_cli_and_the_static_deflection(cli):
    m5 = auxblade.Model(blade=blade("paper_0rpm.toml"), aux=aux("tip_force.aux"))
    w5 = m5.respond(omega=[0.0, 5.0, 50.0], probes=["w@x=L"])["w@x=L"]
    ref = read_csv(
        cli("respond", "--blade", "examples/blades/paper_0rpm.toml", "--aux", "examples/constraints/tip_force.aux", "--omega", "list:0,5,50", "--probe", "w@x=L")
    )
    assert w5.real.tolist() == num(ref["w@x=L_re"]).tolist()
    assert w5.imag.tolist() == num(ref["w@x=L_im"]).tolist()
    # Exact: a cantilever's static tip deflection under a tip force F is
    # F L^3 / (3 EI) (F0 = 100 N in tip_force.aux); the series converges to
    # it algebraically (5.6e-5 at 10 per series, docs/response.md).
    with open(blade("paper_0rpm.toml"), "rb") as f:
        b = tomllib.load(f)
    exact = 100.0 * b["length"] ** 3 / (3 * b["section"]["flap_stiffness"])
    m = auxblade.Model(blade=blade("paper_0rpm.toml"), aux=aux("tip_force.aux"), coordinates=20)
    w0 = m.respond(omega=[0.0], probes=["w@x=L"])["w@x=L"][0]
    assert abs(w0.imag) < 1e-12 * exact and abs(w0.real - exact) < 5e-5 * exact, (w0, exact)
    with pytest.raises(auxblade.InputError, match="one of them"):
        m.respond(probes=["w@x=L"])


# --- the GIL -----------------------------------------------------------------


def test_a_sweep_releases_the_gil():
    # Not a timing: while one thread sweeps, the other must keep running
    # Python. Were the GIL held, this loop could not count while the
    # sweep runs.
    import threading

    m = auxblade.Model(aux=aux("delta3_hinge.aux"))
    grid = {"d3": np.linspace(0, 60, 40), "rotor_speed_rpm": np.linspace(0, 400, 40)}
    done = threading.Event()
    out = {}

    def work():
        out["r"] = m.sweep(grid, threads=1)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        sum(range(50))
    t.join()
    assert out["r"].points == 1600
    assert ticks > 1000, ticks


def test_the_readme_campbell_example_runs():
    pytest.importorskip("pandas")
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    block = readme.split("## From Python")[1].split("```python")[1].split("```")[0]
    code = "\n".join(l for l in block.splitlines() if ".plot(" not in l)
    env = {}
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        exec(code, env)
    finally:
        os.chdir(cwd)
    df = env["df"]
    # Per track, one row per rotor speed: the pivot of the example is
    # well defined (81 speeds, 6 modes each).
    assert len(df) == 81 * 6 and not df.duplicated(["rotor_speed_rpm", "track"]).any()
