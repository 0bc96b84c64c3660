#!/usr/bin/env bash
# The NREL 5MW blade end to end: modes, a Campbell diagram over 0–15 rpm with
# the 1P–6P lines, and a mode shape. The blade is pyBmodes' BModes file of it
# (tests/data/README.md); its cantilever root comes from hub_conn = 1, and its
# precone (−2.5°) is modelled (docs/blade.md, "Precone").
# Run from the repository root: bash examples/nrel5mw/run.sh [OUT_DIR]
set -euo pipefail
out=${1:-nrel5mw-out}
mkdir -p "$out"
bin=${AUXBLADE:-target/release/auxblade}
[ -x "$bin" ] || cargo build --release --quiet
blade=tests/data/nrel5mw/01_nrel5mw_land_blade.bmi
"$bin" modes --blade "$blade" --count 6 | tee "$out/modes.txt"
"$bin" sweep --blade "$blade" --vary rotor_speed_rpm=lin:0:15:31 --count 8 \
  --out "$out/campbell.csv" --plot "$out/campbell.svg"
"$bin" shapes --blade "$blade" --mode 2 --complex amp-phase --plot "$out/edge1.svg" > "$out/edge1.csv"
"$bin" convert "$blade" --out "$out/nrel5mw.toml"
echo "wrote $out/modes.txt, campbell.csv/.svg, edge1.csv/.svg, nrel5mw.toml/.aux"
