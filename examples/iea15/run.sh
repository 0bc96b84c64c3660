#!/usr/bin/env bash
# The IEA-15-240-RWT from its published files, the wind-turbine workflow end
# to end: the blade read from the WindIO yaml and from its BeamDyn files (6×6
# sections reduced to the beam, docs/blade.md "6×6 sections"), its Campbell
# diagram to the rated 7.55 rpm, the tower read from the yaml, and the
# ElastoDyn mode-shape coefficients of the blade and of the NREL 5MW tower
# with its rotor-nacelle assembly from its ElastoDyn deck, checked against the
# deck's own, and the IEA-15 ElastoDyn blade file's against the yaml's modes
# (docs/elastodyn.md). Files: tests/data/iea15_windio/ and
# tests/data/nrel5mw_ed/ (tests/data/README.md).
# Run from the repository root: bash examples/iea15/run.sh [OUT_DIR]
set -euo pipefail
out=${1:-iea15-out}
mkdir -p "$out"
bin=${AUXBLADE:-target/release/auxblade}
[ -x "$bin" ] || cargo build --release --quiet
yaml=tests/data/iea15_windio/IEA-15-240-RWT.yaml
"$bin" modes --blade "$yaml" --count 8 | tee "$out/blade_windio.txt"
"$bin" modes --blade tests/data/iea15_windio/IEA-15-240-RWT_BeamDyn.dat --ignore mu --count 8 > "$out/blade_beamdyn.txt"
"$bin" sweep --blade "$yaml" --vary rotor_speed_rpm=lin:0:7.55:16 --count 8 \
  --out "$out/campbell.csv" --plot "$out/campbell.svg"
"$bin" modes --blade "$yaml" --component tower --count 6 | tee "$out/tower_windio.txt"
"$bin" convert "$yaml" --out "$out/iea15_blade.toml"
"$bin" convert "$yaml" --component tower --out "$out/iea15_tower.toml"
"$bin" elastodyn --blade "$yaml" \
  --check tests/data/iea15_windio/IEA-15-240-RWT_ElastoDyn_blade.dat > "$out/blade_elastodyn.txt"
deck=tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat
"$bin" elastodyn --blade "$deck" --component tower \
  --check tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Tower.dat | tee "$out/nrel5mw_tower_check.txt"
echo "wrote $out/: blade_windio.txt, blade_beamdyn.txt, campbell.csv/.svg, tower_windio.txt, iea15_blade.toml/.aux, iea15_tower.toml/.aux, blade_elastodyn.txt, nrel5mw_tower_check.txt"
