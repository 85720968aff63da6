// Regional energy recorder at the kernel level (SPEC.md section 4): the work
// accumulators of the SPH stress update and the Hex8 force evaluation, and
// the per-interval positive part. Closed forms:
//   a block of elastic concrete compressed in uniaxial strain eps absorbs
//   1/2 M eps^2 V (M = lambda + 2 mu), split evenly about its mid-plane;
//   compressed then released over two intervals, it is credited with the
//   loading work (the positive part of each interval), not the net zero;
//   one Hex8 cell of steel in uniaxial strain: 1/2 sigma^2 / M V.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "fem/fem_host.hpp"
#include "fem/hex8_surface.hpp"
#include "solver/recorder_kern.hpp"
#include "solver/region_energy.hpp"
#include "sph/sph_host.hpp"
#include "test_sph_common.hpp"

namespace
{
// Drives the lattice with the uniform velocity gradient L = diag(rate, 0, 0)
// about x = 0 for n steps (positions and the SPH passes as in SolverStep,
// stress from the rates), adding the stress work to work[].
void Drive(SphTestStore &st, const SphSettings &s, const ConcreteParams &cp, NeighborList &nl, double rate, double dt, int n,
           std::vector<double> &work)
{
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < st.n; ++i) st.v[3 * i] = rate * st.x[3 * i], st.v[3 * i + 1] = st.v[3 * i + 2] = 0.0;
    for (int i = 0; i < st.n; ++i) st.x[3 * i] += dt * st.v[3 * i];
    SphParticles p = st.View();
    p.work = work.data();
    REQUIRE(SphComputeRates(s, NeighborListGetView(nl), p, nullptr) == RC_STATUS_OK);
    for (int i = 0; i < st.n; ++i) st.rho[i] += dt * st.drho[i];
    double pw;
    REQUIRE(SphUpdateStress(s, cp, dt, s.spacing, p, &pw) == RC_STATUS_OK);
  }
}
} // namespace

TEST_CASE("Uniformly compressed elastic block: the recorded positive work is 1/2 sigma eps V", "[regions]")
{
  const double dx = 5e-3, rho0 = 2400.0, E = 30e9, nu = 0.2;
  const int nx = 8, ny = 5, nz = 5;
  SphTestStore st;
  SphTestLattice(st, nx, ny, nz, dx, rho0);
  const SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, dx);
  const ConcreteParams cp = SphTestElastic(E, nu, rho0);
  NeighborList nl;
  REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.3 * dx) == 0); // strains of 1e-4 stay within the skin
  std::vector<double> work(st.n, 0.0);
  const double eps = -1e-4, T = 1e-4, rate = eps / T; // compression
  const int nsteps = 200;
  Drive(st, s, cp, nl, rate, T / nsteps, nsteps, work);
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu)), M = lambda + 2 * mu;
  // The stress is the hypoelastic one of a constant D (uniform; D = rate / (1 + rate dt) from the moved positions).
  for (int i = 0; i < st.n; ++i) REQUIRE(st.stress[6 * i] == Approx(M * eps).epsilon(1e-5));
  const double V0 = nx * ny * nz * dx * dx * dx;
  // 1/2 M eps^2 V0 up to the volume change (the work uses the current volume: factor 1 + 2 eps / 3)
  const double expect = 0.5 * M * eps * eps * V0;
  std::vector<double> x0 = st.x0;
  double dE[2] = {0.0, 0.0};
  const double x_mid = 0.5 * nx * dx; // a lattice cell face: the particles split 4 + 4 columns
  RegionTakeWork(st.n, work.data(), x0.data(), dx, x_mid, dE);
  INFO("E_left " << dE[0] << " J, E_right " << dE[1] << " J, 1/2 M eps^2 V0 = " << expect << " J");
  CHECK((dE[0] + dE[1]) == Approx(expect).epsilon(1e-3));
  CHECK(dE[0] == Approx(dE[1]).epsilon(1e-9));
  for (double w : work) REQUIRE(w == 0.0); // taken
  // Release over the next interval: negative work, nothing credited.
  Drive(st, s, cp, nl, -rate, T / nsteps, nsteps, work);
  double dU[2] = {0.0, 0.0};
  RegionTakeWork(st.n, work.data(), x0.data(), dx, x_mid, dU);
  CHECK(dU[0] == 0.0);
  CHECK(dU[1] == 0.0);
  for (int i = 0; i < st.n; ++i) REQUIRE(std::fabs(st.stress[6 * i]) < 1e-5 * M * std::fabs(eps)); // back to zero (up to the D of moved positions)
  // Load again with x_i in the middle of the fifth column: that column splits
  // half and half, so the left side holds 4.5 of the 8 columns.
  Drive(st, s, cp, nl, rate, T / nsteps, nsteps, work);
  double dS[2] = {0.0, 0.0};
  RegionTakeWork(st.n, work.data(), x0.data(), dx, x_mid + 0.5 * dx, dS);
  CHECK(dS[0] / (dS[0] + dS[1]) == Approx(4.5 / 8).epsilon(1e-9));
}

TEST_CASE("Load and release within one interval nets out; over two intervals the loading work counts", "[regions]")
{
  const double dx = 5e-3, rho0 = 2400.0, E = 30e9, nu = 0.2;
  SphTestStore st;
  SphTestLattice(st, 4, 4, 4, dx, rho0);
  const SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, dx);
  const ConcreteParams cp = SphTestElastic(E, nu, rho0);
  NeighborList nl;
  REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.3 * dx) == 0);
  std::vector<double> work(st.n, 0.0);
  const double eps = -1e-4, T = 1e-4;
  const int n = 100;
  // one interval: load and release
  Drive(st, s, cp, nl, eps / T, T / n, n, work);
  Drive(st, s, cp, nl, -eps / T, T / n, n, work);
  double one[2] = {0.0, 0.0};
  const double V0 = 64 * dx * dx * dx, M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double loading = 0.5 * M * eps * eps * V0;
  RegionTakeWork(st.n, work.data(), st.x0.data(), dx, 1.0, one); // x_i beyond the block: all left
  CHECK(one[1] == 0.0);
  CHECK(one[0] < 1e-3 * loading);
  // two intervals: the loading one counts, the release one (negative) does not
  double two[2] = {0.0, 0.0};
  Drive(st, s, cp, nl, eps / T, T / n, n, work);
  RegionTakeWork(st.n, work.data(), st.x0.data(), dx, 1.0, two);
  Drive(st, s, cp, nl, -eps / T, T / n, n, work);
  RegionTakeWork(st.n, work.data(), st.x0.data(), dx, 1.0, two);
  CHECK(two[0] == Approx(loading).epsilon(1e-3));
}

TEST_CASE("Hex8 cell work accumulator: 1/2 sigma^2 / M V in uniaxial strain, split by the cell's extent", "[regions]")
{
  // one 10 mm cube of elastic steel
  const double a = 0.01;
  std::vector<double> X0 = {0, 0, 0, a, 0, 0, a, a, 0, 0, a, 0, 0, 0, a, a, 0, a, a, a, a, 0, a, a};
  std::vector<int> conn = {0, 1, 2, 3, 4, 5, 6, 7}, fixed(8, 0);
  std::vector<double> x = X0, v(24, 0.0), f(24, 0.0), mass(8), stress(6, 0.0), hg(12, 0.0), vol0(1), work(1, 0.0);
  FemMaterial mat{};
  mat.id = FEM_MATERIAL_ELASTIC;
  mat.elastic = {200e9, 0.3, 7850.0};
  mat.hg_coef = 0.1;
  REQUIRE(Hex8CellVolumes(1, conn.data(), X0.data(), vol0.data(), nullptr) == 0);
  Hex8LumpedMass(8, 1, conn.data(), X0.data(), mat.elastic.rho, mass.data());
  FemBody body{8, 1, conn.data(), X0.data(), x.data(), v.data(), f.data(), mass.data(), fixed.data(), stress.data(), nullptr, hg.data(),
               vol0.data(), mat};
  body.work = work.data();
  const double eps = -2e-4, T = 1e-4, rate = eps / T;
  const int n = 200;
  const double dt = T / n;
  for (int k = 0; k < n; ++k) {
    for (int I = 0; I < 8; ++I) v[3 * I] = rate * x[3 * I];
    for (int I = 0; I < 8; ++I) x[3 * I] += dt * v[3 * I];
    std::fill(f.begin(), f.end(), 0.0);
    double ip, hp;
    REQUIRE(FemInternalForce(body, dt, &ip, &hp) == 0);
  }
  const double E = 200e9, nu = 0.3, M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double expect = 0.5 * stress[0] * stress[0] / M * vol0[0];
  INFO("cell work " << work[0] << " J, 1/2 sigma^2/M V = " << expect << " J, sigma_xx " << stress[0] << " Pa");
  CHECK(stress[0] < 0.0);
  CHECK(work[0] == Approx(expect).epsilon(1e-3));
  // the cell straddles x_i = a/4: a quarter of it is left
  const double left = RegionLeftFraction(0.0, a, 0.25 * a);
  CHECK(left == Approx(0.25).epsilon(1e-14));
  double dE[2] = {0.0, 0.0};
  const double w0 = work[0];
  RegionTakeWorkCells(1, work.data(), &left, dE);
  CHECK(dE[0] == Approx(0.25 * w0).epsilon(1e-14));
  CHECK(dE[1] == Approx(0.75 * w0).epsilon(1e-14));
  CHECK(work[0] == 0.0);
  // without an accumulator nothing is written
  body.work = nullptr;
  double ip, hp;
  REQUIRE(FemInternalForce(body, dt, &ip, &hp) == 0);
}
