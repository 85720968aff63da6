#!/usr/bin/env bash
# The same short cases on 1 and 2 MPI ranks give the same histories within
# 1e-8 (relative to each column's largest magnitude; only the order of the
# sums differs), with contact and bond active: the coarse elastic beam and its
# CSCM (C45) variant. A run on 2 ranks stopped at a checkpoint and restarted
# on 2 ranks gives the uninterrupted 2-rank history to the bit.
# OpenMPI refuses root without its allow-root variables: set here, for this test.
set -euo pipefail
bin=$1
py=${2:-/usr/bin/python3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
base=(-options_file tests/case/coarse_elastic.opts -impactor_head flat -impact_velocity 3 -history_interval 2e-6 -field_interval 0)
run() { # name ranks args...
  local name=$1 n=$2; shift 2
  mpiexec -n "$n" "$bin/rcimpact" "$@" -output_dir "$tmp/$name" > "$tmp/$name.log" 2>&1 || { cat "$tmp/$name.log"; exit 1; }
}
compare() { # a b (tests/case/compare_histories.py: within 1e-8, particle count conserved)
  "$py" tests/case/compare_histories.py "$tmp/$1" "$tmp/$2" 1e-8
}
echo "mpi_parity: elastic"
run e1 1 "${base[@]}" -max_steps 500
run e2 2 "${base[@]}" -max_steps 500
compare e1 e2
grep -q "rcimpact: MPI 2 ranks" "$tmp/e2.log"
grep "rcimpact: MPI" "$tmp/e2.log"
echo "mpi_parity: CSCM C45"
cscm=("${base[@]}" -options_file materials/concrete_C45.opts -max_steps 300)
run c1 1 "${cscm[@]}"
run c2 2 "${cscm[@]}"
compare c1 c2
echo "mpi_parity: restart on 2 ranks"
dt=$("$py" -c "import json; print(json.load(open('$tmp/e2/run.json'))['dt_s'])")
tc=$("$py" -c "print(230.5 * $dt)")
run p2 2 "${base[@]}" -max_steps 260 -checkpoint_interval "$tc"
run p2 2 "${base[@]}" -max_steps 500 -restart "$tmp/p2/checkpoint.h5"
grep -q "restarted from" "$tmp/p2.log"
if cmp -s "$tmp/e2/history.csv" "$tmp/p2/history.csv"; then
  echo "  restart on 2 ranks: history identical to the bit"
else
  diff "$tmp/e2/history.csv" "$tmp/p2/history.csv" | head -5
  echo "mpi_parity: the restarted 2-rank history differs"; exit 1
fi
echo "mpi_parity: passed"
