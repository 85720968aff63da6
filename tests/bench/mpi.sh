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
# Every run is repeated REPEAT times (default 2), the repeats interleaved, and
# the fastest kept: on a shared machine a burst of other work then spoils one
# repeat, not the figure. About 4 minutes on the 2-core dev VM (REPEAT=2).
# Usage: tests/bench/mpi.sh [BUILD_DIR] [STEPS] [RANKS...]   (defaults: build 400 1 2)
set -euo pipefail
build=${1:-build}; steps=${2:-400}; shift $(( $# > 2 ? 2 : $# )) || true
ranks=("$@"); [ ${#ranks[@]} -eq 0 ] && ranks=(1 2)
peers=${PEERS:-1}; repeat=${REPEAT:-2}
[[ $repeat =~ ^[1-9][0-9]*$ ]] || { echo "mpi.sh: REPEAT=$repeat: expected a positive integer"; exit 1; }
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

# ---- installs first (not timed)
pysph_ok=0; lammps_ok=0
if [ "$peers" != 0 ]; then
  ensure_pysph && pysph_ok=1
  ensure_lammps && lammps_ok=1
fi

rc() { # tag ranks repeat args...
  local tag=$1 n=$2 k=$3; shift 3
  mpiexec -n "$n" --bind-to core "$build/rcimpact" -options_file options/quickstart.opts -output_dir "$tmp/$tag$n.$k" -max_steps "$steps" \
    -field_interval 0 "$@" > "$tmp/$tag$n.$k.log" 2>&1 || { cat "$tmp/$tag$n.$k.log"; exit 1; }
}
for k in $(seq "$repeat"); do
  # rcimpact: the quick-start case as configured, and with elastic concrete for the peers
  for n in "${ranks[@]}"; do rc r "$n" "$k"; done
  [ "$peers" = 0 ] && continue
  for n in "${ranks[@]}"; do rc e "$n" "$k" -concrete_model elastic; done
  # PySPH on rcimpact's lattice: nx ny nz dx h/dx E nu rho dt of the elastic run
  if [ $pysph_ok = 1 ]; then
    set -- $(/usr/bin/python3 -c "
import json; r = json.load(open('$tmp/e${ranks[0]}.1/run.json')); c = r['model']['concrete']
print(*c['lattice_cells'], c['spacing_m'], c['smoothing_length_m'] / c['spacing_m'], c['E_Pa'], c['nu'], c['density_kgpm3'], r['dt_s'])")
    for n in "${ranks[@]}"; do
      "$venv/bin/python" "$here/peers/pysph_beam.py" --cells "$1" "$2" "$3" --dx "$4" --hdx "$5" --E "$6" --nu "$7" --rho "$8" --dt "$9" \
        --steps "$steps" --threads "$n" --out "$tmp/pysph$n.$k" > "$tmp/pysph$n.$k.log" 2>&1 ||
        { tail -20 "$tmp/pysph$n.$k.log"; echo "mpi.sh: PySPH run failed"; }
    done
  fi
  # LAMMPS peri/pmb
  if [ $lammps_ok = 1 ]; then
    for n in "${ranks[@]}"; do
      (cd "$tmp" && mpiexec -n "$n" --bind-to core lmp -in "$here/peers/in.peri-pmb" -var steps "$steps" -log none -echo none) \
        > "$tmp/lmp$n.$k.log" 2>&1 || { tail -20 "$tmp/lmp$n.$k.log"; echo "mpi.sh: LAMMPS run failed"; }
    done
  fi
done

/usr/bin/python3 - "$tmp" "$repeat" "$peers" "${ranks[@]}" <<'PY'
import json, os, re, sys
d, repeat, peers, ranks = sys.argv[1], int(sys.argv[2]), sys.argv[3] != "0", sys.argv[4:]
reps = range(1, repeat + 1)

def fastest(items, key):
    items = [x for x in items if x is not None]
    return min(items, key=key) if items else None

print(f"best of {repeat}")
print("| case | ranks | particles | steps | wall s | particle-steps/s | speed-up | efficiency |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
base, best = None, {}
for n in ranks:
    k, r = fastest([(k, json.load(open(f"{d}/r{n}.{k}/run.json"))) for k in reps], key=lambda x: x[1]["wall_time_s"])
    best[n] = k
    ps = r["particle_steps_per_s"]
    base = base or ps
    print(f"| quickstart | {n} | {r['model']['concrete']['particles']} | {r['steps']} | {r['wall_time_s']:.2f} | {ps:.3e} | "
          f"{ps / base:.2f} | {ps / base / int(n):.2f} |")
print()
for n in ranks:
    for line in open(f"{d}/r{n}.{best[n]}.log"):
        if line.startswith("rcimpact: MPI"):
            print(line.strip())
if not peers:
    sys.exit(0)

rows, notes, rc = [], [], {}
for n in ranks:
    r = fastest([json.load(open(f"{d}/e{n}.{k}/run.json")) for k in reps], key=lambda r: r["step_loop_wall_s"])
    p, s, w, nb = r["model"]["concrete"]["particles"], r["steps"], r["step_loop_wall_s"], r["sph_mean_neighbors"]
    rc[n] = dict(ps=p * s / w, ia=p * nb * s / w)
    rows.append(("rcimpact", "quick-start beam, elastic concrete (+ FEM cage, impactor, contact, bond)", p, nb, s, n, w, None))
    notes.append(f"rcimpact {n} rank(s): {r['sph_mean_list_neighbors']:.1f} list neighbours/particle (2h + skin)")

def pysph(n, k):
    f = f"{d}/pysph{n}.{k}.log"
    line = [l for l in open(f) if l.startswith("{")] if os.path.exists(f) else []
    if not line:
        return None
    j = json.loads(line[-1])
    assert j["finite"], f"{f}: PySPH state not finite"
    return j

def lammps(n, k):
    f = f"{d}/lmp{n}.{k}.log"
    t = open(f).read() if os.path.exists(f) else ""
    m = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", t)
    if not m:
        return None
    a = re.search(r"Ave neighs/atom = (\S+)", t)
    return dict(wall=float(m.group(1)), procs=m.group(2), steps=int(m.group(3)), atoms=int(m.group(4)),
                bonds=float(re.search(r"bonds/atom = (\S+)", t).group(1)), list=float(a.group(1)) if a else None)

for n in ranks:
    j = fastest([pysph(n, k) for k in reps], key=lambda j: j["wall_s"])
    if j is None:
        rows.append(("PySPH", "skipped (not installed or failed)", None, None, None, n, None, "ps")); continue
    kind = f"OpenMP x{n}" if j["openmp"] else "serial"
    rows.append((f"PySPH ({kind})", "free elastic beam, ElasticSolidsScheme 3-D, same lattice/kernel/h/dt, PEC", j["particles"],
                 j["mean_neighbors"], j["steps"], n, j["wall_s"], "ps"))
for n in ranks:
    j = fastest([lammps(n, k) for k in reps], key=lambda j: j["wall"])
    if j is None:
        rows.append(("LAMMPS peri/pmb", "skipped (not installed or failed)", None, None, None, n, None, "ia")); continue
    rows.append(("LAMMPS peri/pmb", "projectile impact on a disk (examples/peri, scaled)", j["atoms"], j["bonds"], j["steps"],
                 j["procs"], j["wall"], "ia"))
    if j["list"] is not None:
        notes.append(f"LAMMPS {n} rank(s): {j['list']:.1f} list neighbours/atom (\"Total # of neighbors\" / atoms, horizon + 1 mm skin)")
print()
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
