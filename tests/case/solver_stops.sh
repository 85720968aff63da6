#!/usr/bin/env bash
# The solver refuses a time step above the stable limit before writing
# anything, and stops a diverging run with a message naming step and time,
# leaving the last fields for inspection and no history.csv presented as a result;
# bad solver options (unknown value, out of range) stop before any output.
set -uo pipefail
bin=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
"$bin/rcimpact" -options_file tests/case/coarse_elastic.opts -output_dir "$tmp/dt" -dt 1e-4 > "$tmp/dt.log" 2>&1
rc=$?
msg=$(grep -m1 "rcimpact: error:" "$tmp/dt.log")
if [ $rc -ne 0 ] && grep -q -- "-dt 0.0001 s exceeds the stable limit" <<< "$msg" && [ ! -e "$tmp/dt" ]; then
  echo "ok   -dt above the limit: $msg"
else
  echo "FAIL -dt above the limit (rc $rc): $msg"; fails=$((fails + 1))
fi
# An energy-error bound far below what the impact produces: the safety stop
# must trip, as it would on a run going unstable.
"$bin/rcimpact" -options_file tests/case/coarse_elastic.opts -output_dir "$tmp/blow" -energy_error_max 1e-7 > "$tmp/blow.log" 2>&1
rc=$?
msg=$(grep -m1 "rcimpact: error:" "$tmp/blow.log")
status=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/blow/run.json'))['status'])" 2>/dev/null)
if [ $rc -ne 0 ] && grep -qE "step [0-9]+, t = .* (energy error|NaN|inverted)" <<< "$msg" && [ ! -e "$tmp/blow/history.csv" ] &&
   [ -e "$tmp/blow/history.csv.part" ] && [ "$status" = failed ] && [ -e "$tmp/blow/fields/particles.xdmf" ]; then
  echo "ok   diverging run stopped: $msg"
else
  echo "FAIL diverging run (rc $rc, status $status): $msg"; ls "$tmp/blow"; fails=$((fails + 1))
fi
# Bad solver options stop before any output, with one line naming the option.
bad_option() { # bad_option "pattern" options...
  local pattern=$1; shift
  rm -rf "$tmp/opt"
  "$bin/rcimpact" -options_file tests/case/coarse_elastic.opts -output_dir "$tmp/opt" -max_steps 1 "$@" > "$tmp/opt.log" 2>&1
  local rc=$?
  local msg; msg=$(grep -m1 "rcimpact: error:" "$tmp/opt.log")
  if [ $rc -ne 0 ] && grep -qF -- "$pattern" <<< "$msg" && [ ! -e "$tmp/opt" ]; then
    echo "ok   $*: $msg"
  else
    echo "FAIL $* (rc $rc): '$msg' lacks '$pattern' or output was written"; fails=$((fails + 1))
  fi
}
bad_option "-backend" -backend gpu
bad_option "-sph_kernel" -sph_kernel foo
bad_option "-sph_crack_band" -sph_crack_band 0
bad_option "-sph_h_factor" -sph_h_factor -1
bad_option "-cfl" -cfl 0
bad_option "-section_spacing" -section_spacing -0.05
bad_option "-midspan_window" -midspan_window -0.01
bad_option "-fem_mass_scaling_dt" -fem_mass_scaling_dt -1e-6
bad_option "-fem_mass_scaling_particles" -fem_mass_scaling_particles 1.5
bad_option "-fem_mass_scaling_particles foo: expected a number" -fem_mass_scaling_particles foo
bad_option "give one target" -fem_mass_scaling_dt 1e-6 -fem_mass_scaling_particles 1
[ $fails -eq 0 ]
