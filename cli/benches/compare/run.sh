#!/usr/bin/env bash
# One run, one machine: auxblade's per-point benchmarks and scipy on the same
# pencils. Needs python3 with numpy and scipy (pip install numpy scipy).
set -euo pipefail
cd "$(dirname "$0")/../../.."
cargo bench -p auxblade --bench solve -- --warm-up-time 2 --measurement-time 5 2>&1 | grep -E "^[a-z_]+/|time:"
for case in undamped damped; do
  cargo run -q --release --example export_pencil -- "$case" > "/tmp/auxblade-pencil-$case.json"
  python3 cli/benches/compare/scipy_pencil.py "/tmp/auxblade-pencil-$case.json"
done
