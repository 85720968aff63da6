// Selective mass scaling of Hex8 elements (fem/fem_mass_scaling.hpp): the
// scaled element's stable step equals the target, elements above it are
// untouched, the added mass is the hand formula (f - 1) rho V with
// f = (T / dt_e)^2 and, for a box without hourglass stiffness,
// dt_e = a_min sqrt(rho / (3 lambda + 2 mu)) (Hex8StableDt's bound is exact
// there: lambda_max(G) = 1 / (2 a_min^2), m_min = rho V / 8); a free-flying
// scaled bar conserves its momentum (with the scaled mass) and is stable at a
// step its unscaled mesh is not.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fem/fem_host.hpp"
#include "fem/fem_mass_scaling.hpp"
#include "fem/hex8_kern.hpp"
#include "fem/hex8_surface.hpp"

namespace {

struct TestBar {
  std::vector<int> conn, fixed;
  std::vector<double> X0, x, v, f, mass, mass_phys, stress, eps_p, hg, vol0, rho_scale;
  FemBody body{};
  // A bar along x of boxes lengths[k] x wy x wz, one element across.
  TestBar(const std::vector<double> &lengths, double wy, double wz, const FemMaterial &mat)
  {
    const int ne = (int)lengths.size(), nn = 4 * (ne + 1);
    double xs = 0;
    for (int k = 0; k <= ne; ++k) {
      X0.insert(X0.end(), {xs, 0, 0, xs, wy, 0, xs, wy, wz, xs, 0, wz}); // y-z corners (0,0) (wy,0) (wy,wz) (0,wz)
      if (k < ne) xs += lengths[k];
    }
    for (int k = 0; k < ne; ++k) {
      const int a = 4 * k, b = 4 * (k + 1);
      // bottom face z = 0 counter-clockwise from +z: (x_k,0) (x_k+1,0) (x_k+1,wy) (x_k,wy), top above it
      conn.insert(conn.end(), {a + 0, b + 0, b + 1, a + 1, a + 3, b + 3, b + 2, a + 2});
    }
    x = X0;
    v.assign(3 * nn, 0.0), f.assign(3 * nn, 0.0), mass.assign(nn, 0.0), fixed.assign(nn, 0);
    stress.assign(6 * ne, 0.0), eps_p.assign(ne, 0.0), hg.assign(12 * ne, 0.0), vol0.assign(ne, 0.0), rho_scale.assign(ne, 1.0);
    Hex8CellVolumes(ne, conn.data(), X0.data(), vol0.data(), nullptr);
    Hex8LumpedMass(nn, ne, conn.data(), X0.data(), FemMaterialElastic(mat).rho, mass.data());
    mass_phys = mass;
    body = FemBody{nn,          ne,           conn.data(),   X0.data(),    x.data(),  v.data(),    f.data(),
                   mass.data(), fixed.data(), stress.data(), eps_p.data(), hg.data(), vol0.data(), mat};
  }
  void Scaled() { body.mass_phys = mass_phys.data(), body.rho_scale = rho_scale.data(); }
  double ElementDt(int e) const
  {
    double xe[24];
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) xe[3 * I + d] = X0[3 * conn[8 * e + I] + d];
    const double rho = FemMaterialElastic(body.mat).rho * (body.rho_scale ? body.rho_scale[e] : 1.0);
    return Hex8StableDt(body.mat, xe, Hex8MinRowSumMass(xe, rho));
  }
};

FemMaterial Steel(double hg_coef)
{
  FemMaterial m{};
  m.id = FEM_MATERIAL_ELASTIC;
  m.elastic = {200e9, 0.30, 7850.0};
  m.hg_coef = hg_coef;
  return m;
}

// sqrt(rho / (3 lambda + 2 mu)): a box's step per unit of its smallest side.
double BoxDtPerLength(const FemMaterial &m)
{
  const ElasticParams &e = m.elastic;
  const double mu = e.E / (2 * (1 + e.nu)), lam = e.E * e.nu / ((1 + e.nu) * (1 - 2 * e.nu));
  return std::sqrt(e.rho / (3 * lam + 2 * mu));
}

double Rand(unsigned &s)
{
  s = s * 1664525u + 1013904223u;
  return (s >> 8) * (2.0 / 16777216.0) - 1.0;
}

} // namespace

TEST_CASE("mass scaling: one Hex8 scaled to the target, the added mass by hand", "[fem][mass_scaling]")
{
  for (double hg : {0.0, 0.1}) {
    const FemMaterial mat = Steel(hg);
    const double a = 0.005;
    TestBar bar({a}, a, a, mat);
    const double dt0 = FemStableDt(bar.body);
    if (hg == 0.0) CHECK(dt0 == Approx(a * BoxDtPerLength(mat)).epsilon(1e-12));
    const double T = 1.7 * dt0;
    const FemMassScaleResult r = FemMassScale(bar.body, T, bar.rho_scale.data(), bar.mass.data());
    bar.Scaled();
    const double fac = (T / dt0) * (T / dt0), rhoV = mat.elastic.rho * a * a * a;
    CHECK(r.scaled == 1);
    CHECK(bar.rho_scale[0] == Approx(fac).epsilon(1e-14));
    CHECK(std::fabs(FemStableDt(bar.body) / T - 1) < 1e-12);
    CHECK(std::fabs(r.dt_min_after / T - 1) < 1e-12);
    CHECK(r.dt_min_before == dt0);
    CHECK(r.added_mass == Approx((fac - 1) * rhoV).epsilon(1e-12));
    for (int n = 0; n < 8; ++n) {
      CHECK(bar.mass[n] == Approx(fac * rhoV / 8).epsilon(1e-12));
      CHECK(bar.mass_phys[n] == Approx(rhoV / 8).epsilon(1e-12));
      CHECK(FemNodePhysicalMass(bar.body, n) == bar.mass_phys[n]);
    }
    // A target at or below the element's step changes nothing, bit for bit.
    TestBar same({a}, a, a, mat);
    const std::vector<double> m0 = same.mass;
    const FemMassScaleResult r0 = FemMassScale(same.body, dt0, same.rho_scale.data(), same.mass.data());
    CHECK(r0.scaled == 0);
    CHECK(r0.added_mass == 0.0);
    CHECK(same.mass == m0);
    CHECK(same.rho_scale[0] == 1.0);
  }
}

TEST_CASE("mass scaling: a bar of boxes, only the short ones scaled", "[fem][mass_scaling]")
{
  const FemMaterial mat = Steel(0.0); // no hourglass stiffness: the box's step in closed form
  const double w = 0.010;
  const std::vector<double> L = {0.004, 0.008, 0.005, 0.010, 0.006, 0.012, 0.0045};
  TestBar bar(L, w, w, mat);
  const double c = BoxDtPerLength(mat), T = 0.007 * c; // the step of a 7 mm box
  for (size_t k = 0; k < L.size(); ++k) CHECK(bar.ElementDt((int)k) == Approx(std::fmin(L[k], w) * c).epsilon(1e-12));
  const double total0 = [&] {
    double s = 0;
    for (double m : bar.mass) s += m;
    return s;
  }();
  const FemMassScaleResult r = FemMassScale(bar.body, T, bar.rho_scale.data(), bar.mass.data());
  bar.Scaled();
  double added = 0;
  int scaled = 0;
  for (size_t k = 0; k < L.size(); ++k) {
    const double a_min = std::fmin(L[k], w);
    if (a_min < 0.007) {
      const double fac = (0.007 / a_min) * (0.007 / a_min); // (T / dt_e)^2 by hand
      added += (fac - 1) * mat.elastic.rho * L[k] * w * w;
      ++scaled;
      CHECK(bar.rho_scale[k] == Approx(fac).epsilon(1e-12));
      CHECK(std::fabs(bar.ElementDt((int)k) / T - 1) < 1e-12);
    } else {
      CHECK(bar.rho_scale[k] == 1.0); // untouched
      CHECK(bar.ElementDt((int)k) == Approx(a_min * c).epsilon(1e-12));
      CHECK(bar.ElementDt((int)k) > T);
    }
  }
  CHECK(scaled == 4);
  CHECK(r.scaled == 4);
  CHECK(r.added_mass == Approx(added).epsilon(1e-12));
  double total1 = 0;
  for (double m : bar.mass) total1 += m;
  CHECK(total1 - total0 == Approx(added).epsilon(1e-10));
  CHECK(std::fabs(FemStableDt(bar.body) / T - 1) < 1e-12);
  // The two end nodes of the long 12 mm element next to the short last one
  // share its added mass; those between two unscaled elements (8 and 10 mm)
  // keep their physical mass.
  for (int q = 0; q < 4; ++q) CHECK(bar.mass[4 * 2 + q] > bar.mass_phys[4 * 2 + q]); // between 8 and 5 mm
  for (int q = 0; q < 4; ++q) CHECK(bar.mass[4 * 4 + q] > bar.mass_phys[4 * 4 + q]); // between 10 and 6 mm
  (void)total0;
}

TEST_CASE("mass scaling: with hourglass stiffness every scaled element is at the target", "[fem][mass_scaling]")
{
  const FemMaterial mat = Steel(0.1);
  std::vector<double> L;
  for (int k = 0; k < 12; ++k) L.push_back(0.003 + 0.001 * k);
  TestBar bar(L, 0.008, 0.011, mat);
  std::vector<double> dt0(L.size());
  for (size_t k = 0; k < L.size(); ++k) dt0[k] = bar.ElementDt((int)k);
  const double T = dt0[5];
  FemMassScale(bar.body, T, bar.rho_scale.data(), bar.mass.data());
  bar.Scaled();
  for (size_t k = 0; k < L.size(); ++k) {
    if (dt0[k] < T) CHECK(std::fabs(bar.ElementDt((int)k) / T - 1) < 1e-12);
    else CHECK(bar.ElementDt((int)k) == dt0[k]);
  }
  CHECK(std::fabs(FemStableDt(bar.body) / T - 1) < 1e-12);
}

TEST_CASE("mass scaling: free flight conserves momentum and is stable at the scaled step", "[fem][mass_scaling]")
{
  const FemMaterial mat = Steel(0.1);
  std::vector<double> L;
  for (int k = 0; k < 16; ++k) L.push_back(k % 3 == 0 ? 0.004 : 0.010);
  auto run = [&](bool scale, double dt, int steps, double *p0, double *p1, double *ke0, double *ke_max) {
    TestBar bar(L, 0.010, 0.010, mat);
    if (scale) {
      FemMassScale(bar.body, 0.010 * BoxDtPerLength(mat), bar.rho_scale.data(), bar.mass.data());
      bar.Scaled();
    }
    unsigned seed = 12345;
    for (double &vi : bar.v) vi = 0.5 * Rand(seed) + 1.0; // a drift of 1 m/s plus noise in every mode
    auto momentum = [&](double P[3]) {
      P[0] = P[1] = P[2] = 0;
      for (int n = 0; n < bar.body.nn; ++n)
        for (int d = 0; d < 3; ++d) P[d] += bar.mass[n] * bar.v[3 * n + d];
    };
    auto ke = [&] {
      double e = 0;
      for (int n = 0; n < bar.body.nn; ++n)
        for (int d = 0; d < 3; ++d) e += 0.5 * bar.mass[n] * bar.v[3 * n + d] * bar.v[3 * n + d];
      return e;
    };
    momentum(p0);
    *ke0 = *ke_max = ke();
    for (int s = 0; s < steps; ++s) {
      // x^n, v^{n-1/2}: internal forces, then the kick and drift (no external force, no gravity)
      std::fill(bar.f.begin(), bar.f.end(), 0.0);
      if (FemInternalForce(bar.body, dt, nullptr, nullptr) != RC_STATUS_OK) { // inverted: diverged
        *ke_max = HUGE_VAL;
        break;
      }
      for (int n = 0; n < bar.body.nn; ++n) FemNodeLeapfrog(&bar.f[3 * n], 0, 1.0 / bar.mass[n], dt, dt, &bar.x[3 * n], &bar.v[3 * n]);
      *ke_max = std::fmax(*ke_max, ke());
    }
    momentum(p1);
  };
  const double dt_unscaled = [&] {
    TestBar bar(L, 0.010, 0.010, mat);
    return FemStableDt(bar.body);
  }();
  const double T = 0.010 * BoxDtPerLength(mat);
  REQUIRE(T > 1.5 * dt_unscaled);
  const double dt = 0.9 * T; // above the unscaled mesh's limit
  double p0[3], p1[3], ke0, kemax;
  run(true, dt, 3000, p0, p1, &ke0, &kemax);
  const double pn = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  for (int d = 0; d < 3; ++d) CHECK(std::fabs(p1[d] - p0[d]) < 1e-12 * pn);
  CHECK(kemax < 2.0 * ke0); // bounded: stable
  // The same step on the unscaled mesh diverges.
  double q0[3], q1[3], ke0u, kemaxu;
  run(false, dt, 3000, q0, q1, &ke0u, &kemaxu);
  CHECK(!(kemaxu < 1e3 * ke0u));
}
