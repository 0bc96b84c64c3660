"""WindIO yaml from Python: the IEA-15-240-RWT blade (its 6×6 sections)
and, with component="tower", its tower, against converged pyBmodes 1.19.1
(tests/it/windio.rs records the numbers and how they were made)."""

import pytest

import auxblade

YAML = "tests/data/iea15_windio/IEA-15-240-RWT.yaml"
BEAMDYN = "tests/data/iea15_windio/IEA-15-240-RWT_BeamDyn.dat"
# Converged pyBmodes 1.19.1 on its own reading of the yaml's tower, Hz.
PYBMODES_TOWER = [0.7741861, 0.7741861, 3.2527801, 3.2527802]


def test_the_windio_tower_matches_converged_pybmodes():
    m = auxblade.Model(blade=YAML, component="tower", coordinates=60)
    t = {k: list(v)[:4] for k, v in m.modes().table().items()}
    for got, want in zip(t["frequency_hz"], PYBMODES_TOWER):
        assert abs(got - want) < 1.5e-4 * want
    assert sorted(t["dominant"][:2]) == ["fore-aft", "side-side"]


def test_the_blade_is_the_default_and_matches_its_beamdyn_files():
    w = auxblade.Model(blade=YAML).modes().table()
    b = auxblade.Model(blade=BEAMDYN, ignore=["mu"]).modes().table()
    for x, y in zip(list(w["frequency_hz"])[:6], list(b["frequency_hz"])[:6]):
        assert abs(x - y) < 1e-4 * x
    assert list(w["dominant"])[:2] == ["flap", "lag"]


def test_a_component_is_blade_or_tower():
    with pytest.raises(auxblade.InputError, match="one of blade, tower"):
        auxblade.Model(blade=YAML, component="nacelle")
    with pytest.raises(auxblade.InputError, match="holds a blade only"):
        auxblade.Model(blade="tests/data/nrel5mw/01_nrel5mw_land_blade.bmi", component="tower")
