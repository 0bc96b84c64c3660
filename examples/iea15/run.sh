#!/usr/bin/env bash
# The IEA-15-240-RWT from its published files, the wind-turbine workflow end
# to end: the blade read from the WindIO yaml and from its BeamDyn files (6×6
# sections reduced to the beam, docs/blade.md "6×6 sections"); the tower with
# its rotor-nacelle assembly from the monopile ElastoDyn deck; a Campbell
# diagram of the blade to the rated 7.55 rpm with the tower's modes and the
# per-rev lines (1P, 3P …); and the ElastoDyn mode-shape coefficients of the
# blade (from the yaml) and of the tower (from the deck), patched into copies
# of the published ElastoDyn blade and tower files and checked against the
# files' own (docs/elastodyn.md). Files: tests/data/iea15_windio/ and
# tests/data/nrel5mw_ed/ (tests/data/README.md).
# Run from the repository root: bash examples/iea15/run.sh [OUT_DIR]
set -euo pipefail
out=${1:-iea15-out}
mkdir -p "$out"
bin=${AUXBLADE:-target/release/auxblade}
[ -x "$bin" ] || cargo build --release --quiet
data=tests/data/iea15_windio
yaml=$data/IEA-15-240-RWT.yaml
deck=$data/IEA-15-240-RWT-Monopile_ElastoDyn.dat
"$bin" modes --blade "$yaml" --count 8 | tee "$out/blade_windio.txt"
"$bin" modes --blade $data/IEA-15-240-RWT_BeamDyn.dat --ignore mu --count 8 > "$out/blade_beamdyn.txt"
# The tower as ElastoDyn sees it: from its base at 15 m, with the
# rotor-nacelle assembly of the deck on top, and its structural damping.
"$bin" modes --blade "$deck" --component tower --count 4 | tee "$out/tower_elastodyn.txt"
"$bin" modes --blade "$deck" --component tower --count 4 --format json > "$out/tower.json"
"$bin" sweep --blade "$yaml" --vary rotor_speed_rpm=lin:0:7.55:16 --count 6 \
  --out "$out/campbell.csv" --plot "$out/campbell.svg" --levels "$out/tower.json"
# The bare WindIO tower (the yaml has no lumped nacelle), for comparison.
"$bin" modes --blade "$yaml" --component tower --count 6 > "$out/tower_windio.txt"
"$bin" convert "$yaml" --out "$out/iea15_blade.toml"
"$bin" convert "$yaml" --component tower --out "$out/iea15_tower.toml"
# ElastoDyn's coefficients: the published files' own checked against the
# modes, then copies of the files patched with the fitted ones.
cp $data/IEA-15-240-RWT_ElastoDyn_blade.dat "$out/IEA-15-240-RWT_ElastoDyn_blade.dat"
cp $data/IEA-15-240-RWT-Monopile_ElastoDyn_tower.dat "$out/IEA-15-240-RWT-Monopile_ElastoDyn_tower.dat"
chmod u+w "$out"/*.dat
"$bin" elastodyn --blade "$yaml" --check $data/IEA-15-240-RWT_ElastoDyn_blade.dat \
  --patch "$out/IEA-15-240-RWT_ElastoDyn_blade.dat" > "$out/blade_elastodyn.txt"
"$bin" elastodyn --blade "$deck" --component tower --check $data/IEA-15-240-RWT-Monopile_ElastoDyn_tower.dat \
  --patch "$out/IEA-15-240-RWT-Monopile_ElastoDyn_tower.dat" | tee "$out/tower_elastodyn_fit.txt"
"$bin" elastodyn --blade tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat --component tower \
  --check tests/data/nrel5mw_stock/NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat --bmodes-compat > "$out/nrel5mw_tower_check.txt"
echo "wrote $out/: blade_windio.txt, blade_beamdyn.txt, tower_elastodyn.txt, tower.json, campbell.csv/.svg, tower_windio.txt, iea15_blade.toml/.aux, iea15_tower.toml/.aux, blade_elastodyn.txt, tower_elastodyn_fit.txt, the patched IEA-15-240-RWT_ElastoDyn_blade.dat and IEA-15-240-RWT-Monopile_ElastoDyn_tower.dat, nrel5mw_tower_check.txt"
