"""PySPH peer of tests/bench/mpi.sh: a free 3-D elastic beam on the same
lattice as the rcimpact run it is compared with (same particle count, spacing,
h/spacing, Wendland C2 kernel, material, time step and number of steps).

PySPH's elastic-solid scheme (pysph.sph.solid_mech.basic.ElasticSolidsScheme,
as in its colliding-rings example rings.py: isothermal EOS, Hooke deviatoric
stress rate, Monaghan artificial stress eps 0.3, Monaghan artificial viscosity
alpha = beta = 1, XSPH eps 0.5), with the 3-D velocity gradient instead of the
scheme's 2-D one, and the PEC integrator (one force evaluation per step, as
rcimpact's leapfrog; the scheme's default EPEC makes two).

The beam starts in its first free bending shape, v_z = -v0 sin(pi x / L)
(no boundary particles needed); the cost per step does not depend on it.

Prints one JSON line: particles, mean neighbours within 2h (at t = 0), steps,
wall time of the stepping only (the Cython build and the set-up excluded),
threads.

Usage: python pysph_beam.py --cells NX NY NZ --dx DX --hdx 1.3 --E E --nu NU
       --rho RHO --dt DT --steps N --threads T --out DIR
"""

import argparse
import json
import os
import sys
import time

import numpy as np

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--cells", type=int, nargs=3, required=True, help="lattice sites along x, y, z")
ap.add_argument("--dx", type=float, required=True, help="particle spacing, m")
ap.add_argument("--hdx", type=float, default=1.3, help="h / spacing")
ap.add_argument("--E", type=float, required=True, help="Young's modulus, Pa")
ap.add_argument("--nu", type=float, required=True, help="Poisson's ratio")
ap.add_argument("--rho", type=float, required=True, help="density, kg/m^3")
ap.add_argument("--v0", type=float, default=2.0, help="peak initial velocity, m/s")
ap.add_argument("--dt", type=float, required=True, help="time step, s")
ap.add_argument("--steps", type=int, required=True, help="number of steps")
ap.add_argument("--threads", type=int, default=1, help="OpenMP threads (1: PySPH's serial build)")
ap.add_argument("--out", required=True, help="PySPH output directory (nothing is dumped but its log)")
args = ap.parse_args()
for name in ("dx", "hdx", "E", "rho", "dt"):
    if not getattr(args, name) > 0:
        sys.exit(f"pysph_beam.py: --{name} {getattr(args, name)}: expected > 0")
if args.steps < 1 or args.threads < 1 or min(args.cells) < 1:
    sys.exit("pysph_beam.py: --steps, --threads and --cells must be >= 1")
os.environ["OMP_NUM_THREADS"] = str(args.threads)
# Threads sleep at barriers rather than spin: on a shared machine a spinning
# thread whose partner is descheduled costs PySPH 2-3x (measured on the dev VM).
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from compyle.config import get_config  # noqa: E402
from pysph.base.kernels import WendlandQuintic  # noqa: E402  (Wendland C2, support 2h)
from pysph.solver.application import Application  # noqa: E402
from pysph.sph.integrator import PECIntegrator  # noqa: E402
from pysph.sph.solid_mech.basic import ElasticSolidsScheme, get_particle_array_elastic_dynamics  # noqa: E402


class ElasticSolidsScheme3D(ElasticSolidsScheme):
    """The scheme's equations with VelocityGradient3D (its own is 2-D only)."""

    def get_equations(self):
        from pysph.sph.basic_equations import VelocityGradient2D, VelocityGradient3D
        eqs = super().get_equations()
        for group in eqs:
            for k, eq in enumerate(group.equations):
                if isinstance(eq, VelocityGradient2D):
                    group.equations[k] = VelocityGradient3D(dest=eq.dest, sources=eq.sources)
        return eqs


class Beam(Application):
    def create_particles(self):
        nx, ny, nz = args.cells
        dx = args.dx
        g = np.mgrid[0:nx, 0:ny, 0:nz].reshape(3, -1).astype(float)
        x, y, z = (g + 0.5) * dx
        L = nx * dx
        h = args.hdx * dx
        kernel = WendlandQuintic(dim=3)
        pa = get_particle_array_elastic_dynamics(
            name="solid", x=x, y=y, z=z, m=args.rho * dx**3, rho=args.rho, h=h,
            constants=dict(wdeltap=kernel.kernel(rij=dx, h=h), n=4, rho_ref=args.rho, E=args.E, nu=args.nu))
        pa.w[:] = -args.v0 * np.sin(np.pi * x / L)
        return [pa]

    def create_scheme(self):
        return ElasticSolidsScheme3D(elastic_solids=["solid"], solids=[], dim=3)

    def configure_scheme(self):
        self.scheme.configure_solver(kernel=WendlandQuintic(dim=3), integrator_cls=PECIntegrator, dt=args.dt,
                                     tf=args.dt * (args.steps + 0.5), pfreq=1 << 30)


def mean_neighbors(pa, radius):
    """Mean number of other particles within radius (brute force, in blocks)."""
    p = np.stack([pa.x, pa.y, pa.z], axis=1)
    n, total = len(p), 0
    for a in range(0, n, 512):
        d2 = ((p[a:a + 512, None, :] - p[None, :, :]) ** 2).sum(axis=2)
        total += int((d2 < radius * radius).sum()) - min(512, n - a)
    return total / n


get_config().use_openmp = args.threads > 1
app = Beam(output_dir=args.out)
app.setup(["--disable-output", "--max-steps", str(args.steps), "-q", "--no-adaptive-timestep"] +
          (["--openmp"] if args.threads > 1 else ["--no-openmp"]))
pa = app.particles[0]
nb = mean_neighbors(pa, 2.0 * args.hdx * args.dx)
t0 = time.perf_counter()
app.solver.solve(show_progress=False)
wall = time.perf_counter() - t0
steps = app.solver.count
assert steps == args.steps, f"PySPH ran {steps} steps, not {args.steps}"
ok = bool(np.all(np.isfinite(pa.w)))
print(json.dumps(dict(code="PySPH", particles=int(pa.get_number_of_particles()), mean_neighbors=nb, steps=steps,
                      wall_s=wall, threads=args.threads, openmp=bool(get_config().use_openmp), finite=ok,
                      max_w=float(np.abs(pa.w).max()))))
