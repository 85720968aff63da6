#!/usr/bin/env bash
# MPI throughput on the quick-start case: the same fixed number of steps on 1
# and 2 ranks (host backend), particle-steps per second and the speed-up
# (target: 2 ranks >= 1.7 x one rank), with the cost of the ghost exchange and
# of the body-force allreduce that the 2-rank run reports.
#
# Then the peers (issue 6), on the same cores and for the same number of steps:
# - rcimpact on the quick-start case with -concrete_model elastic;
# - PySPH, its elastic-solid scheme on a free 3-D elastic beam with the same
#   lattice, particle count, Wendland C2 kernel, h/spacing, material and time
#   step (tests/bench/peers/pysph_beam.py), serial and with OpenMP threads =
#   ranks; target: rcimpact >= 2 x PySPH in particle-steps/s;
# - LAMMPS peri/pmb, its projectile-impact example scaled to ~5,600 particles
#   (tests/bench/peers/in.peri-pmb) on the same rank counts; target: rcimpact
#   >= LAMMPS in neighbour interactions/s = particles x neighbours x steps / s.
# Neighbours are those that carry a force: within the kernel support 2h for
# SPH (run.json's sph_mean_neighbors; PySPH counted on its lattice), the bond
# family within the horizon for peridynamics (LAMMPS's "bonds/atom"). The
# neighbour-list sizes (with their skins) are printed below the table.
# Wall times are the stepping alone: rcimpact's step_loop_wall_s, PySPH's
# solve() (its Cython build and set-up excluded), LAMMPS's "Loop time".
#
# What is missing is installed: PySPH into a venv (RCIMPACT_PEERS_VENV, default
# BUILD_DIR/peers-venv; about 3 minutes the first time, and the first PySPH
# run of each kind compiles its kernels, cached under ~/.pysph), LAMMPS from
# Debian's lammps package (apt-get, as root). PEERS=0 skips the peers.
# Usage: tests/bench/mpi.sh [BUILD_DIR] [STEPS] [RANKS...]   (defaults: build 400 1 2)
set -euo pipefail
build=${1:-build}; steps=${2:-400}; shift $(( $# > 2 ? 2 : $# )) || true
ranks=("$@"); [ ${#ranks[@]} -eq 0 ] && ranks=(1 2)
peers=${PEERS:-1}
venv=${RCIMPACT_PEERS_VENV:-$build/peers-venv}
here=$(cd "$(dirname "$0")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# ---- installs (each prints why it failed; the bench then skips that peer)
ensure_pysph() {
  if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c "import pysph" 2> /dev/null; then return 0; fi
  echo "mpi.sh: installing PySPH into $venv (pip install pysph: Cython, Mako, compyle come with it)"
  /usr/bin/python3 -m venv "$venv" && "$venv/bin/pip" install -q pysph==1.0b2 > "$tmp/pip.log" 2>&1 ||
    { tail -20 "$tmp/pip.log"; echo "mpi.sh: PySPH install failed"; return 1; }
}
ensure_lammps() {
  if ! command -v lmp > /dev/null; then
    [ "$(id -u)" = 0 ] || { echo "mpi.sh: no lmp and not root: apt-get install lammps first"; return 1; }
    echo "mpi.sh: installing LAMMPS (apt-get install lammps)"
    { apt-get install -y --no-install-recommends lammps || { apt-get update && apt-get install -y --no-install-recommends lammps; }; } \
      > "$tmp/apt.log" 2>&1 || { tail -20 "$tmp/apt.log"; echo "mpi.sh: LAMMPS install failed"; return 1; }
  fi
  lmp -h > "$tmp/lmp-h.txt" 2>&1 || true # (not piped into grep -q: pipefail would see lmp's SIGPIPE)
  grep -q "peri/pmb" "$tmp/lmp-h.txt" || { echo "mpi.sh: this lmp has no PERI package (pair peri/pmb)"; return 1; }
}

# ---- rcimpact: the quick-start case as configured, and with elastic concrete for the peers
rc() { # tag ranks args...
  local tag=$1 n=$2; shift 2
  mpiexec -n "$n" --bind-to core "$build/rcimpact" -options_file options/quickstart.opts -output_dir "$tmp/$tag$n" -max_steps "$steps" \
    -field_interval 0 "$@" > "$tmp/$tag$n.log" 2>&1 || { cat "$tmp/$tag$n.log"; exit 1; }
}
for n in "${ranks[@]}"; do rc r "$n"; done
[ "$peers" = 0 ] || for n in "${ranks[@]}"; do rc e "$n" -concrete_model elastic; done

/usr/bin/python3 - "$tmp" "${ranks[@]}" <<'PY'
import json, sys
d, ranks = sys.argv[1], sys.argv[2:]
base = None
print("| case | ranks | particles | steps | wall s | particle-steps/s | speed-up | efficiency |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for n in ranks:
    r = json.load(open(f"{d}/r{n}/run.json"))
    ps = r["particle_steps_per_s"]
    base = base or ps
    print(f"| quickstart | {n} | {r['model']['concrete']['particles']} | {r['steps']} | {r['wall_time_s']:.2f} | {ps:.3e} | "
          f"{ps / base:.2f} | {ps / base / int(n):.2f} |")
print()
for n in ranks:
    for line in open(f"{d}/r{n}.log"):
        if line.startswith("rcimpact: MPI"):
            print(line.strip())
PY
[ "$peers" = 0 ] && exit 0

# ---- PySPH on rcimpact's lattice (from the elastic run's run.json)
echo
pysph_ok=1; ensure_pysph || pysph_ok=0
if [ $pysph_ok = 1 ]; then
  # nx ny nz dx h/dx E nu rho dt of the rcimpact run
  set -- $(/usr/bin/python3 -c "
import json; r = json.load(open('$tmp/e${ranks[0]}/run.json')); c = r['model']['concrete']
print(*c['lattice_cells'], c['spacing_m'], c['smoothing_length_m'] / c['spacing_m'], c['E_Pa'], c['nu'], c['density_kgpm3'], r['dt_s'])")
  for n in "${ranks[@]}"; do
    "$venv/bin/python" "$here/peers/pysph_beam.py" --cells "$1" "$2" "$3" --dx "$4" --hdx "$5" --E "$6" --nu "$7" --rho "$8" --dt "$9" \
      --steps "$steps" --threads "$n" --out "$tmp/pysph$n" > "$tmp/pysph$n.log" 2>&1 || { tail -20 "$tmp/pysph$n.log"; echo "mpi.sh: PySPH run failed"; }
  done
fi

# ---- LAMMPS peri/pmb
lammps_ok=1; ensure_lammps || lammps_ok=0
if [ $lammps_ok = 1 ]; then
  for n in "${ranks[@]}"; do
    (cd "$tmp" && mpiexec -n "$n" --bind-to core lmp -in "$here/peers/in.peri-pmb" -var steps "$steps" -log none -echo none) > "$tmp/lmp$n.log" 2>&1 ||
      { tail -20 "$tmp/lmp$n.log"; echo "mpi.sh: LAMMPS run failed"; }
  done
fi

/usr/bin/python3 - "$tmp" "${ranks[@]}" <<'PY'
import json, os, re, sys
d, ranks = sys.argv[1], sys.argv[2:]
rows, notes = [], []
rc = {}
for n in ranks:
    r = json.load(open(f"{d}/e{n}/run.json"))
    p, s, w = r["model"]["concrete"]["particles"], r["steps"], r["step_loop_wall_s"]
    nb = r["sph_mean_neighbors"]
    rc[n] = dict(ps=p * s / w, ia=p * nb * s / w)
    rows.append(("rcimpact", "quick-start beam, elastic concrete (+ FEM cage, impactor, contact, bond)", p, nb, s, n, w, None))
    notes.append(f"rcimpact {n} rank(s): {r['sph_mean_list_neighbors']:.1f} list neighbours/particle (2h + skin)")
for n in ranks:
    f = f"{d}/pysph{n}.log"
    line = [l for l in open(f) if l.startswith("{")] if os.path.exists(f) else []
    if not line:
        rows.append(("PySPH", "skipped (not installed or failed)", None, None, None, n, None, "ps")); continue
    j = json.loads(line[-1])
    assert j["finite"], "PySPH state not finite"
    kind = f"OpenMP x{n}" if j["openmp"] else "serial"
    rows.append((f"PySPH ({kind})", "free elastic beam, ElasticSolidsScheme 3-D, same lattice/kernel/h/dt, PEC", j["particles"],
                 j["mean_neighbors"], j["steps"], n, j["wall_s"], "ps"))
for n in ranks:
    f = f"{d}/lmp{n}.log"
    t = open(f).read() if os.path.exists(f) else ""
    m = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", t)
    if not m:
        rows.append(("LAMMPS peri/pmb", "skipped (not installed or failed)", None, None, None, n, None, "ia")); continue
    b = float(re.search(r"bonds/atom = (\S+)", t).group(1))
    rows.append(("LAMMPS peri/pmb", "projectile impact on a disk (examples/peri, scaled)", int(m.group(4)), b, int(m.group(3)),
                 m.group(2), float(m.group(1)), "ia"))
    a = re.search(r"Ave neighs/atom = (\S+)", t)
    if a:
        notes.append(f"LAMMPS {n} rank(s): {float(a.group(1)):.1f} list neighbours/atom (\"Total # of neighbors\" / atoms, horizon + 1 mm skin)")
print("| code | problem | particles | neighbours/particle | steps | ranks | wall s | particle-steps/s | interactions/s | rcimpact / this |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for code, prob, p, nb, s, n, w, metric in rows:
    if w is None:
        print(f"| {code} | {prob} | | | | {n} | | | | |"); continue
    ps, ia = p * s / w, p * nb * s / w
    ratio = "1 (reference)" if metric is None else \
        f"{rc[str(n)]['ps'] / ps:.2f} (particle-steps)" if metric == "ps" else f"{rc[str(n)]['ia'] / ia:.2f} (interactions)"
    print(f"| {code} | {prob} | {p} | {nb:.1f} | {s} | {n} | {w:.2f} | {ps:.3e} | {ia:.3e} | {ratio} |")
print()
print("Targets: rcimpact / PySPH >= 2 in particle-steps/s; rcimpact / LAMMPS >= 1 in interactions/s (same ranks or threads).")
for l in notes:
    print(l)
PY
