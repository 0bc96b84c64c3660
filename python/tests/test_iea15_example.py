"""examples/python/iea15.py, the wind-turbine workflow in Python, run whole
(a short sweep), against the command line; and Model.elastodyn's check and
patch."""

import os
import re
import shutil
import stat

import pytest

import auxblade
import iea15


def coefficient_lines(path):
    """{name(k): value} of an ElastoDyn file's mode-shape lines."""
    out = {}
    for line in open(path):
        m = re.match(r"\s*(\S+)\s+((?:BldFl[12]Sh|BldEdgSh|TwFAM[12]Sh|TwSSM[12]Sh)\(\d\))", line)
        if m:
            out[m.group(2)] = float(m.group(1))
    return out


def test_the_example_runs_and_agrees_with_the_command_line(tmp_path, cli):
    r = iea15.main(str(tmp_path), points=4)
    # The tower's modes are the command line's.
    ref = cli("modes", "--blade", iea15.DECK, "--component", "tower", "--count", "4", "--format", "json", json_out=True)
    assert r["tower_hz"] == [m["frequency_hz"] for m in ref["modes"]]
    # The sweep: 4 speeds from rest to rated, 6 modes each.
    df = r["sweep"].to_pandas()
    assert sorted(set(df["rotor_speed_rpm"])) == pytest.approx([0.0, 7.55 / 3, 2 * 7.55 / 3, 7.55])
    assert len(df) == 4 * 6
    # The fits are the command line's, and the patched copies hold them,
    # every other line of the published file unchanged.
    for fit, model, published in ((r["blade_fit"], iea15.YAML, iea15.ED_BLADE), (r["tower_fit"], iea15.DECK, iea15.ED_TOWER)):
        args = ["elastodyn", "--blade", model, "--format", "json"] + (["--component", "tower"] if model == iea15.DECK else [])
        want = {s["name"]: s["fit"]["coefficients"] for s in cli(*args, json_out=True)["shapes"]}
        got = {s["name"]: s["coefficients"] for s in fit["shapes"]}
        assert got == want
        patched = coefficient_lines(fit["patched"])
        for name, c in got.items():
            assert [patched[f"{name}({k})"] for k in range(2, 7)] == pytest.approx(c, rel=1e-7)
        old, new = open(published).read().splitlines(), open(fit["patched"]).read().splitlines()
        assert len(old) == len(new) and sum(a != b for a, b in zip(old, new)) == 5 * len(got)
        assert all(abs(c["sum"] - 1.0) < 1e-6 for c in fit["check"])
    # The published tower file's second shapes do not fit this tower.
    second = {c["name"]: c for c in r["tower_fit"]["check"]}
    assert second["TwFAM2Sh"]["rms"] > 1.0 and second["TwFAM1Sh"]["rms"] < 0.05


def test_elastodyn_patch_refuses_a_read_only_file_and_a_file_without_the_lines(tmp_path):
    t = iea15.tower()
    copy = tmp_path / "tower.dat"
    shutil.copyfile(iea15.ED_TOWER, copy)
    os.chmod(copy, stat.S_IRUSR)
    before = copy.read_text()
    with pytest.raises(OSError, match="read-only"):
        t.elastodyn(patch=str(copy))
    assert copy.read_text() == before and os.listdir(tmp_path) == ["tower.dat"]
    # A blade file has no tower lines: refused, located, before solving.
    with pytest.raises(auxblade.InputError) as e:
        t.elastodyn(check=iea15.ED_BLADE)
    assert "TwFAM1Sh" in str(e.value)
