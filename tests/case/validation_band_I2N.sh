#!/usr/bin/env bash
# Physics regression guard (issue 7; not the validation itself): the I2-N case
# (2 m/s, CSCM C45, cage, bond, contact) at a coarse 20 mm spacing to 8 ms, on
# 2 ranks, through summarize.py. Its first force peak and largest midspan
# displacement must stay in bands around the values this resolution gave when
# the validation runs were made (docs/VALIDATION.md, 2026-12-12):
#   u_max 6.48 mm: band +-10 %. Across nine numerical variants at 10 mm
#     (kernel, h factor, artificial stress, bond condition, rate effects,
#     failure threshold, hold-downs, head shape) u_max moved by at most 7 %;
#     a change beyond 10 % is a change of the physics, not of a setting.
#   F1 161.6 kN: band +-20 %. F1 is the first-contact peak (about 0.25 ms
#     after onset) and moves more with resolution (120 kN at 10 mm and finer).
#   The energy error stays under 1 % and the rules of summarize.py find the peak.
set -euo pipefail
bin=$1; py=${2:-/usr/bin/python3}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpiexec -n 2 "$bin/rcimpact" \
  -options_file options/validation/I2-N.opts -sph_spacing 0.02 -bar_element_size 0.02 -support_element_size 0.01 \
  -impactor_element_size 0.02 -final_time 0.008 -field_interval 1 -history_interval 2e-5 \
  -output_dir "$tmp/run" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
"$py" "$here/../../postprocess/summarize.py" "$tmp/run" > "$tmp/summary.log" 2>&1 || { cat "$tmp/summary.log"; exit 1; }
"$py" - "$tmp/run" <<'PY'
import csv, json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
rows = list(csv.DictReader(open(f"{d}/history.csv")))
err = max(abs(float(r["energy_error"])) for r in rows)
u, f1 = s["u_max_mm"], s["F1_kN"]
print(f"validation_band_I2N: u_max {u:.3f} mm, F1 {f1:.1f} kN, max |energy error| {err:.2e}")
assert err < 0.01, f"energy error {err:.3e} above 1 %"
assert 0.9 * 6.48 <= u <= 1.1 * 6.48, f"u_max {u:.3f} mm outside 6.48 mm +-10 %"
assert 0.8 * 161.6 <= f1 <= 1.2 * 161.6, f"F1 {f1:.1f} kN outside 161.6 kN +-20 %"
PY
