"""Compares two runs' history.csv column by column (tests/case/mpi_parity.sh,
cuda_mpi_parity.sh): the same columns and rows, the same particle count and
particle-steps (no particle lost or doubled), and every column within `tol`
of the other relative to its largest magnitude (energies relative to the
system's total energy: a column that is still tiny, such as the artificial-
stress work in the first steps of contact, would otherwise compare its
round-off with itself; energy_error, already a fraction of that energy, in
absolute terms).

usage: compare_histories.py DIR_A DIR_B [TOL]   (exit 1 with the worst column above TOL)
"""
import csv
import json
import sys


def main(a_dir, b_dir, tol):
    a = list(csv.reader(open(f"{a_dir}/history.csv")))
    b = list(csv.reader(open(f"{b_dir}/history.csv")))
    ja, jb = json.load(open(f"{a_dir}/run.json")), json.load(open(f"{b_dir}/run.json"))
    assert a[0] == b[0], "different columns"
    assert len(a) == len(b) and len(a) > 50, f"rows {len(a)} vs {len(b)}"
    na, nb = ja["model"]["concrete"]["particles"], jb["model"]["concrete"]["particles"]
    assert na == nb, f"particles {na} vs {nb}"
    assert ja["particle_steps"] == jb["particle_steps"], "particle-steps differ (particle count not conserved)"
    cols = list(zip(*[[float(v) for v in r] for r in a[1:]])), list(zip(*[[float(v) for v in r] for r in b[1:]]))
    worst, name = 0.0, ""
    e_total = max(abs(float(r[a[0].index("total_energy_J")])) for r in a[1:])
    for k, (ca, cb) in enumerate(zip(*cols)):
        # energy_error is already a fraction of the energy scale: compared as it is
        floor = e_total if a[0][k].endswith("_J") else 1.0 if a[0][k] == "energy_error" else 0.0
        scale = max(max(abs(v) for v in ca), floor, 1e-300)
        d = max(abs(x - y) for x, y in zip(ca, cb)) / scale
        if d > worst:
            worst, name = d, a[0][k]
    print(f"  {len(a) - 1} rows, {na} particles, {ja['backend']} on {ja['mpi_ranks']} vs {jb['backend']} on {jb['mpi_ranks']} ranks: "
          f"largest relative difference {worst:.2e} ({name})")
    assert worst <= tol, f"histories differ by {worst:.3e} in {name}"


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]) if len(sys.argv) > 3 else 1e-8)
