// Migration and ghosts on two ranks (runs under mpiexec -n 2): the coarse
// beam is moved 50 mm along x across the slab boundary; every particle must
// arrive exactly once at the rank owning its new position with its whole
// state, the block keeps its momentum, kinetic energy and centre of mass,
// the ghost set equals the brute-force set, and the bond weights of every
// bar node still sum to one over ranks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/model.hpp"
#include "solver/solver.hpp"

namespace
{
// Velocity and history as functions of the particle id (checked after the move).
double Vel(double id, int d) { return (d + 1) * 0.1 + 1e-4 * id; }
double Hist(double id, int k) { return id + 0.001 * k; }

// Sums over ranks: count, momentum (3), kinetic energy, first mass moment x.
void Totals(const Solver &s, double t[6])
{
  for (int k = 0; k < 6; ++k) t[k] = 0;
  for (int i = 0; i < s.np; ++i) {
    const double *v = &s.v[3 * i];
    t[0] += 1;
    for (int d = 0; d < 3; ++d) t[1 + d] += s.mass[i] * v[d];
    t[4] += 0.5 * s.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    t[5] += s.mass[i] * s.x[3 * i];
  }
  MPI_Allreduce(MPI_IN_PLACE, t, 6, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
}
} // namespace

TEST_CASE("Particles migrate across the slab boundary with their state; ghosts cover 2h + skin", "[mpi]")
{
  int size, rank;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  REQUIRE(size == 2);
  REQUIRE(PetscOptionsClear(nullptr) == 0);
  REQUIRE(PetscOptionsInsertString(nullptr, "-options_file tests/case/coarse_elastic.opts") == 0);
  Model m;
  REQUIRE(CaseOptionsFromOptions(&m.opt) == 0);
  REQUIRE(ModelBuild(&m) == 0);
  Solver s;
  REQUIRE(SolverCreate(&m, &s) == 0);
  s.dt = 1e-7;
  REQUIRE(SolverCreateInterfaces(&s) == 0);
  REQUIRE(s.has_bond);
  // Equal slabs of the beam: the cut at midspan, 576 particles each.
  if (rank == 0) CHECK(s.mpi.slab_lo == -HUGE_VAL);
  else CHECK(s.mpi.slab_lo == Approx(0.6).margin(1e-12));
  CHECK(s.np == 576);

  const int H = CONCRETE_HIST_SIZE;
  for (int i = 0; i < s.np; ++i) {
    for (int d = 0; d < 3; ++d) s.v[3 * i + d] = Vel(s.id[i], d);
    for (int k = 0; k < H; ++k) s.hist[H * i + k] = Hist(s.id[i], k);
    s.damage[i] = 1e-6 * s.id[i];
  }
  // Move the block 50 mm in +x: the particles in [0.55, 0.6) m go to rank 1.
  for (int i = 0; i < s.np; ++i) s.x[3 * i] += 0.05;
  double before[6];
  Totals(s, before);
  REQUIRE(SolverNeighbors(&s) == 0);
  double after[6];
  Totals(s, after);
  CHECK(s.mpi.n_migrations == 1);
  // The particles with x0 in [0.55, 0.6) m: 2 lattice columns of 4 x 6 (25 mm lattice).
  CHECK(s.mpi.n_migrated == 48);
  CHECK(after[0] == before[0]);
  for (int k = 1; k < 6; ++k) CHECK(after[k] == Approx(before[k]).epsilon(1e-13));

  // Every id 0..N-1 exactly once; every owned particle inside its slab; state by id.
  std::vector<double> ids(s.id.begin(), s.id.begin() + s.np);
  int n = s.np, nall = 0;
  std::vector<int> counts(size), displs(size, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, PETSC_COMM_WORLD);
  for (int r = 0; r < size; ++r) displs[r] = nall, nall += counts[r];
  std::vector<double> all(nall);
  MPI_Allgatherv(ids.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, PETSC_COMM_WORLD);
  std::sort(all.begin(), all.end());
  REQUIRE(nall == m.n_particles);
  bool each_once = true;
  for (int k = 0; k < nall; ++k) each_once = each_once && all[k] == k;
  CHECK(each_once);
  int outside = 0, wrong_state = 0;
  for (int i = 0; i < s.np; ++i) {
    const double x = s.x[3 * i];
    if (!(x >= s.mpi.slab_lo && x < s.mpi.slab_hi)) ++outside;
    for (int d = 0; d < 3; ++d) wrong_state += s.v[3 * i + d] != Vel(s.id[i], d);
    for (int k = 0; k < H; ++k) wrong_state += s.hist[H * i + k] != Hist(s.id[i], k);
    wrong_state += s.damage[i] != 1e-6 * s.id[i];
    wrong_state += std::fabs(s.x[3 * i] - 0.05 - s.x0[3 * i]) > 1e-12;
  }
  CHECK(outside == 0);
  CHECK(wrong_state == 0);
  CHECK(counts[1] == 576 + 48);

  // Ghosts: the other rank's particles within 2h + skin of this slab, brute force.
  std::vector<double> xs(3 * (size_t)s.np), xall(3 * (size_t)nall);
  std::copy(s.x.begin(), s.x.begin() + 3 * s.np, xs.begin());
  std::vector<int> c3(size), d3(size);
  for (int r = 0; r < size; ++r) c3[r] = 3 * counts[r], d3[r] = 3 * displs[r];
  MPI_Allgatherv(xs.data(), 3 * n, MPI_DOUBLE, xall.data(), c3.data(), d3.data(), MPI_DOUBLE, PETSC_COMM_WORLD);
  std::vector<double> expect, got;
  const int other = 1 - rank;
  for (int k = displs[other]; k < displs[other] + counts[other]; ++k) {
    const double x = xall[3 * k];
    if (x >= s.mpi.slab_lo - s.mpi.width && x < s.mpi.slab_hi + s.mpi.width) expect.push_back(x * 1e3 + xall[3 * k + 1] + 1e-3 * xall[3 * k + 2]);
  }
  for (int g = s.np; g < s.P.n_total; ++g) got.push_back(s.x[3 * g] * 1e3 + s.x[3 * g + 1] + 1e-3 * s.x[3 * g + 2]);
  std::sort(expect.begin(), expect.end());
  std::sort(got.begin(), got.end());
  CHECK(s.mpi.width == Approx(2 * 1.3 * 0.025 + 0.15 * 0.025)); // 2h + skin (host default 0.15 spacing)
  CHECK(!got.empty());
  CHECK(got == expect);

  // Bond: the Shepard weights of each bar node sum to 1 over ranks after the re-stencil.
  std::vector<double> wsum(s.bond.nb, 0.0);
  for (int a = 0; a < s.bond.nb; ++a)
    for (int k = s.bond.nbr_start[a]; k < s.bond.nbr_start[a + 1]; ++k) wsum[a] += s.bond.w[k];
  MPI_Allreduce(MPI_IN_PLACE, wsum.data(), s.bond.nb, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  double worst = 0;
  for (double w : wsum) worst = std::max(worst, std::fabs(w - 1.0));
  CHECK(worst < 1e-13);
  REQUIRE(SolverDestroy(&s) == 0);
  REQUIRE(ModelDestroy(&m) == 0);
}
