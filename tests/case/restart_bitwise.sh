#!/usr/bin/env bash
# A run stopped at a checkpoint and restarted gives the same history as the
# uninterrupted run, bit for bit (one rank).
set -euo pipefail
bin=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
common=(-options_file tests/case/coarse_elastic.opts -impact_velocity 3 -history_interval 2e-6 -field_interval 0)
# Uninterrupted: 500 steps.
"$bin/rcimpact" "${common[@]}" -output_dir "$tmp/full" -max_steps 500 > "$tmp/full.log" 2>&1 || { cat "$tmp/full.log"; exit 1; }
dt=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/full/run.json'))['dt_s'])")
tc=$(/usr/bin/python3 -c "print(230.5 * $dt)")
# Interrupted: stop after 260 steps with a checkpoint at ~230 steps, then restart to 500.
"$bin/rcimpact" "${common[@]}" -output_dir "$tmp/part" -max_steps 260 -checkpoint_interval "$tc" > "$tmp/p1.log" 2>&1 || { cat "$tmp/p1.log"; exit 1; }
"$bin/rcimpact" "${common[@]}" -output_dir "$tmp/part" -max_steps 500 -restart "$tmp/part/checkpoint.h5" > "$tmp/p2.log" 2>&1 ||
  { cat "$tmp/p2.log"; exit 1; }
grep -q "restarted from" "$tmp/p2.log"
rows=$(wc -l < "$tmp/full/history.csv")
[ "$rows" -gt 100 ] || { echo "too few history rows: $rows"; exit 1; }
if cmp -s "$tmp/full/history.csv" "$tmp/part/history.csv"; then
  echo "restart_bitwise: $rows history rows identical to the bit"
else
  diff "$tmp/full/history.csv" "$tmp/part/history.csv" | head -5
  echo "restart_bitwise: histories differ"; exit 1
fi
