// SPH momentum pass: conservation, uniform stress, power identities,
// artificial stress from the principal stresses, ghosts.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "sph/sph_pair_kern.hpp"
#include "test_sph_common.hpp"

namespace {
// A disordered block with random stresses and velocities (m/s, Pa), a tenth
// of the particles failed.
void RandomState(SphTestStore &st, double dx, unsigned seed)
{
  SphTestDisordered(st, 10, 8, 7, dx, 0.2, seed);
}

double SumMomentumRate(const SphTestStore &st, double out[3], double *scale)
{
  out[0] = out[1] = out[2] = 0.0;
  *scale = 0.0;
  for (int i = 0; i < st.n; ++i)
    for (int d = 0; d < 3; ++d) {
      out[d] += st.mass[i] * st.acc[3 * i + d];
      *scale += std::fabs(st.mass[i] * st.acc[3 * i + d]);
    }
  return std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
}

double SumVDotF(const SphTestStore &st)
{
  double p = 0.0;
  for (int i = 0; i < st.n; ++i)
    for (int d = 0; d < 3; ++d) p += st.mass[i] * st.v[3 * i + d] * st.acc[3 * i + d];
  return p;
}
} // namespace

TEST_CASE("Momentum pass conserves linear momentum to round-off", "[sph]")
{
  const double dx = 5e-3;
  for (double as_n : {4.0, 2.5}) // the usual exponent, and a general one (pow)
  for (int form : {SPH_MOMENTUM_SYMMETRIC, SPH_MOMENTUM_CORRECTED})
  for (int kernel : {SPH_KERNEL_WENDLAND_C2, SPH_KERNEL_CUBIC_SPLINE}) {
    SphTestStore st;
    RandomState(st, dx, 5 + kernel);
    SphSettings s = SphTestSettings(kernel, dx, form); // viscosity and artificial stress on
    s.as_n = as_n;
    NeighborList nl;
    REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.1 * s.h) == 0);
    SphParticles p = st.View();
    double pav, pas;
    REQUIRE(SphComputeRates(s, NeighborListGetView(nl), p, nullptr) == RC_STATUS_OK); // A^-1
    REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, &pav, &pas) == RC_STATUS_OK);
    double sum[3], scale;
    const double res = SumMomentumRate(st, sum, &scale);
    INFO("n " << as_n << " form " << form << " kernel " << kernel << ": |sum m a| = " << res << " N, sum |m a| = " << scale << " N");
    REQUIRE(scale > 0.0);
    REQUIRE(res < 1e-13 * scale);
    REQUIRE(pav > 0.0); // random velocities: some pairs approach
  }
}

TEST_CASE("Corrected momentum form conserves angular momentum to round-off", "[sph]")
{
  // Bonet & Lok (1999): with gradients that reproduce linear fields, the
  // corrected form's pair forces have no net moment; the viscosity is central.
  // The artificial stress (uncorrected, not central) and the symmetric form
  // only conserve it approximately.
  const double dx = 5e-3;
  for (int kernel : {SPH_KERNEL_WENDLAND_C2, SPH_KERNEL_CUBIC_SPLINE}) {
    SphTestStore st;
    RandomState(st, dx, 31 + kernel);
    SphSettings s = SphTestSettings(kernel, dx, SPH_MOMENTUM_CORRECTED);
    s.as_eps = 0.0;
    NeighborList nl;
    REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.1 * s.h) == 0);
    SphParticles p = st.View();
    double pav, pas;
    REQUIRE(SphComputeRates(s, NeighborListGetView(nl), p, nullptr) == RC_STATUS_OK);
    REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, &pav, &pas) == RC_STATUS_OK);
    double moment[3] = {0, 0, 0}, scale = 0.0;
    for (int i = 0; i < st.n; ++i) {
      double f[3], c[3];
      for (int d = 0; d < 3; ++d) f[d] = st.mass[i] * st.acc[3 * i + d];
      Vec3Cross(st.x.data() + 3 * i, f, c);
      for (int d = 0; d < 3; ++d) moment[d] += c[d];
      scale += Vec3Norm(f) * Vec3Norm(st.x.data() + 3 * i);
    }
    INFO("kernel " << kernel << ": |sum x x m a| = " << Vec3Norm(moment) << " N m, scale " << scale << " N m");
    REQUIRE(Vec3Norm(moment) < 1e-13 * scale);
  }
}

TEST_CASE("Uniform stress gives zero acceleration inside a lattice", "[sph]")
{
  // Inside: farther than 4h from the faces, so that the neighbours' supports
  // (and their correction matrices A_j) are complete too.
  const double dx = 5e-3, rho0 = 2400.0;
  const int n = 14;
  for (int form : {SPH_MOMENTUM_SYMMETRIC, SPH_MOMENTUM_CORRECTED})
  for (int kernel : {SPH_KERNEL_WENDLAND_C2, SPH_KERNEL_CUBIC_SPLINE}) {
    SphTestStore st;
    SphTestLattice(st, n, n, n, dx, rho0);
    const double sig[6] = {8e6, -3e6, 5e6, 2e6, -1e6, 1.5e6}; // tensile principal parts: artificial stress active
    for (int i = 0; i < st.n; ++i) {
      for (int k = 0; k < 6; ++k) st.stress[6 * i + k] = sig[k];
      st.cs[i] = 3700.0;
    }
    const SphSettings s = SphTestSettings(kernel, dx, form);
    NeighborList nl;
    REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.1 * s.h) == 0);
    SphParticles p = st.View();
    double pav, pas;
    REQUIRE(SphComputeRates(s, NeighborListGetView(nl), p, nullptr) == RC_STATUS_OK);
    REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, &pav, &pas) == RC_STATUS_OK);
    // scale: sigma / (rho dx), the acceleration of a surface particle
    const double a_ref = 8e6 / (rho0 * dx);
    double worst_in = 0.0, worst_out = 0.0;
    for (int i = 0; i < st.n; ++i) {
      bool inside = true;
      for (int d = 0; d < 3; ++d) inside = inside && st.x[3 * i + d] > 4 * s.h && st.x[3 * i + d] < n * dx - 4 * s.h;
      const double a = std::sqrt(st.acc[3 * i] * st.acc[3 * i] + st.acc[3 * i + 1] * st.acc[3 * i + 1] + st.acc[3 * i + 2] * st.acc[3 * i + 2]);
      (inside ? worst_in : worst_out) = std::max(inside ? worst_in : worst_out, a);
    }
    INFO("form " << form << " kernel " << kernel << ": max |a| inside " << worst_in << ", at the surface " << worst_out << " m/s^2");
    REQUIRE(worst_in < 1e-10 * a_ref);
    REQUIRE(worst_out > 0.1 * a_ref); // the free surface is not in equilibrium under a uniform stress
    REQUIRE(pav == 0.0);              // at rest
  }
}

TEST_CASE("Viscous and artificial-stress powers equal the work rate of their forces", "[sph]")
{
  const double dx = 5e-3;
  SphTestStore st;
  RandomState(st, dx, 21);
  SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, dx);
  NeighborList nl;
  REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.1 * s.h) == 0);
  const NeighborView nb = NeighborListGetView(nl);
  SphParticles p = st.View();
  double pav, pas;
  REQUIRE(SphComputeRates(s, nb, p, nullptr) == RC_STATUS_OK); // A^-1 for the corrected form

  // stress and artificial stress off: sum_i m_i v_i . a_i = -(viscous dissipation)
  SphTestStore st0 = st;
  for (double &c : st0.stress) c = 0.0;
  SphParticles p0 = st0.View();
  s.as_eps = 0.0;
  REQUIRE(SphComputeAcceleration(s, nb, 0.0, p0, &pav, &pas) == RC_STATUS_OK);
  REQUIRE(pav > 0.0);
  REQUIRE(pas == 0.0);
  REQUIRE(SumVDotF(st0) == Approx(-pav).epsilon(1e-11));
  double sum_pp = 0.0;
  for (int i = 0; i < st0.n; ++i) sum_pp += st0.pow_av[i];
  REQUIRE(sum_pp == Approx(pav).epsilon(1e-13));

  // corrected form, viscosity and artificial stress off: the work rate of the
  // stress forces is exactly minus the stress power sum_i V_i sigma_eff,i : L_i
  // (the variational pairing of the corrected gradient and momentum)
  {
    SphSettings sc = s;
    sc.av_alpha = sc.av_beta = 0.0;
    SphTestStore sw = st;
    SphParticles pw = sw.View();
    REQUIRE(SphComputeRates(sc, nb, pw, nullptr) == RC_STATUS_OK);
    REQUIRE(SphComputeAcceleration(sc, nb, 0.0, pw, &pav, &pas) == RC_STATUS_OK);
    double p_stress = 0.0;
    for (int i = 0; i < sw.n; ++i) {
      double se[6], D[6], Wsp[3];
      SphEffectiveStress(sw.stress.data() + 6 * i, sw.failed[i], se);
      Mat3SymSkew(sw.L.data() + 9 * i, D, Wsp);
      p_stress += sw.mass[i] / sw.rho[i] * Sym6Ddot(se, D);
    }
    REQUIRE(std::fabs(p_stress) > 0.0);
    REQUIRE(SumVDotF(sw) == Approx(-p_stress).epsilon(1e-10));
    // the symmetric form is not paired with the corrected gradient: only close
    sc.momentum_form = SPH_MOMENTUM_SYMMETRIC;
    REQUIRE(SphComputeAcceleration(sc, nb, 0.0, pw, &pav, &pas) == RC_STATUS_OK);
    INFO("symmetric form: work rate " << SumVDotF(sw) << " W vs -stress power " << -p_stress << " W");
    REQUIRE(std::fabs(SumVDotF(sw) / -p_stress - 1.0) > 1e-6);
  }

  // artificial stress on minus off: its forces' work rate is -as_power
  s.as_eps = 0.0;
  REQUIRE(SphComputeAcceleration(s, nb, 0.0, p, &pav, &pas) == RC_STATUS_OK);
  const double p_off = SumVDotF(st);
  s.as_eps = 0.3;
  double pav_on;
  REQUIRE(SphComputeAcceleration(s, nb, 0.0, p, &pav_on, &pas) == RC_STATUS_OK);
  REQUIRE(pav_on == pav);
  const double p_on = SumVDotF(st);
  REQUIRE(std::fabs(pas) > 0.0);
  REQUIRE(p_on - p_off == Approx(-pas).epsilon(1e-9));

  // kick term: with dt_kick each power gains -dt_kick/2 sum_i m_i a_X,i . (acc_i + fext_i/m_i)
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < st.n; ++i)
    for (int d = 0; d < 3; ++d) st.fext[3 * i + d] = 1e5 * st.mass[i] * U(gen);
  const double tau = 2e-7;
  double pav0, pas0, pav1, pas1;
  REQUIRE(SphComputeAcceleration(s, nb, 0.0, p, &pav0, &pas0) == RC_STATUS_OK);
  REQUIRE(SphComputeAcceleration(s, nb, tau, p, &pav1, &pas1) == RC_STATUS_OK);
  const std::vector<double> a_all = st.acc;
  SphSettings s_nav = s;
  s_nav.av_alpha = s_nav.av_beta = 0.0;
  REQUIRE(SphComputeAcceleration(s_nav, nb, 0.0, p, &pav, &pas) == RC_STATUS_OK);
  const std::vector<double> a_nav = st.acc;
  s_nav.as_eps = 0.0;
  REQUIRE(SphComputeAcceleration(s_nav, nb, 0.0, p, &pav, &pas) == RC_STATUS_OK);
  double k_av = 0.0, k_as = 0.0;
  for (int i = 0; i < st.n; ++i)
    for (int d = 0; d < 3; ++d) {
      const double a_tot = a_all[3 * i + d] + st.fext[3 * i + d] / st.mass[i];
      k_av -= 0.5 * tau * st.mass[i] * (a_all[3 * i + d] - a_nav[3 * i + d]) * a_tot;
      k_as -= 0.5 * tau * st.mass[i] * (a_nav[3 * i + d] - st.acc[3 * i + d]) * a_tot;
    }
  REQUIRE(std::fabs(k_av) > 1e-3 * std::fabs(pav0));
  REQUIRE(pav1 - pav0 == Approx(k_av).epsilon(1e-6));
  REQUIRE(pas1 - pas0 == Approx(k_as).epsilon(1e-6));
}

TEST_CASE("Artificial stress: tensile principal part of a stress", "[sph]")
{
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    double s[6];
    for (int k = 0; k < 6; ++k) s[k] = 10e6 * U(gen);
    if (t % 4 == 1) s[0] += 30e6, s[1] += 30e6, s[2] += 30e6; // all tensile
    if (t % 4 == 2) s[0] -= 30e6, s[1] -= 30e6, s[2] -= 30e6; // all compressive
    Eigen::Matrix3d S;
    S << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (es.eigenvalues()(k) > 0) P += es.eigenvalues()(k) * es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
    double sp[6];
    SphPositivePart(s, sp);
    const double ref[6] = {P(0, 0), P(1, 1), P(2, 2), P(0, 1), P(1, 2), P(2, 0)};
    for (int k = 0; k < 6; ++k) REQUIRE(sp[k] == Approx(ref[k]).margin(1e-8 * 40e6));
  }
  // uniaxial tension (two equal zero eigenvalues) and a repeated positive eigenvalue
  const double uni[6] = {5e6, 0, 0, 0, 0, 0}, rep[6] = {2e6, 2e6, -1e6, 0, 0, 0};
  double sp[6];
  SphPositivePart(uni, sp);
  for (int k = 0; k < 6; ++k) REQUIRE(sp[k] == Approx(uni[k]).margin(1e-3));
  SphPositivePart(rep, sp);
  REQUIRE(sp[0] == Approx(2e6).epsilon(1e-10));
  REQUIRE(sp[1] == Approx(2e6).epsilon(1e-10));
  REQUIRE(sp[2] == Approx(0.0).margin(1e-3));

  // the prepass: R = -eps sigma_+ / rho^2, none for failed particles
  SphTestStore st;
  SphTestLattice(st, 2, 1, 1, 5e-3, 2000.0);
  for (int k = 0; k < 6; ++k) st.stress[k] = st.stress[6 + k] = rep[k];
  st.failed[1] = 1.0;
  SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, 5e-3, SPH_MOMENTUM_SYMMETRIC);
  SphParticles p = st.View();
  SphMomentumPrepKernel(s, p, 0);
  SphMomentumPrepKernel(s, p, 1);
  REQUIRE(st.as_r[0] == Approx(-0.3 * 2e6 / 4e6).epsilon(1e-10));
  REQUIRE(st.srho2[2] == Approx(-1e6 / 4e6).epsilon(1e-14));
  for (int k = 0; k < 6; ++k) REQUIRE(st.as_r[6 + k] == 0.0);
  // failed, p = -(2 + 2 - 1)/3 MPa < 0: tension, nothing transmitted
  for (int k = 0; k < 6; ++k) REQUIRE(st.srho2[6 + k] == 0.0);
  // corrected form: sigma A^-1 (row major), here with A^-1 = diag(2, 1, 0.5)
  s.momentum_form = SPH_MOMENTUM_CORRECTED;
  const double ai[6] = {2.0, 1.0, 0.5, 0.0, 0.0, 0.0};
  for (int k = 0; k < 6; ++k) st.ainv[k] = ai[k];
  SphMomentumPrepKernel(s, p, 0);
  REQUIRE(st.scorr[0] == Approx(4e6).epsilon(1e-14));
  REQUIRE(st.scorr[4] == Approx(2e6).epsilon(1e-14));
  REQUIRE(st.scorr[8] == Approx(-0.5e6).epsilon(1e-14));
}

TEST_CASE("Owned particles see ghosts: a half-owned block gives the same rates and accelerations", "[sph]")
{
  const double dx = 5e-3;
  SphTestStore st;
  RandomState(st, dx, 9);
  const SphSettings s = SphTestSettings(SPH_KERNEL_CUBIC_SPLINE, dx, SPH_MOMENTUM_CORRECTED);
  NeighborList all, half;
  const int n_owned = st.n / 2;
  REQUIRE(NeighborListBuild(&all, st.n, st.n, st.x.data(), 2.0 * s.h, 0.1 * s.h) == 0);
  REQUIRE(NeighborListBuild(&half, n_owned, st.n, st.x.data(), 2.0 * s.h, 0.1 * s.h) == 0);
  SphTestStore sa = st, sh = st;
  SphParticles pa = sa.View(), ph = sh.View(n_owned);
  double x1, x2;
  REQUIRE(SphComputeRates(s, NeighborListGetView(all), pa, nullptr) == RC_STATUS_OK);
  REQUIRE(SphComputeRates(s, NeighborListGetView(half), ph, nullptr) == RC_STATUS_OK);
  // the halo exchange gives the ghosts their A^-1 (the corrected form reads it)
  for (size_t k = 6 * (size_t)n_owned; k < sh.ainv.size(); ++k) sh.ainv[k] = sa.ainv[k];
  REQUIRE(SphComputeAcceleration(s, NeighborListGetView(all), 0.0, pa, &x1, &x2) == RC_STATUS_OK);
  REQUIRE(SphComputeAcceleration(s, NeighborListGetView(half), 0.0, ph, &x1, &x2) == RC_STATUS_OK);
  for (int i = 0; i < n_owned; ++i) {
    for (int k = 0; k < 9; ++k) REQUIRE(sa.L[9 * i + k] == sh.L[9 * i + k]); // same order of sums: bit for bit
    for (int k = 0; k < 3; ++k) REQUIRE(sa.acc[3 * i + k] == sh.acc[3 * i + k]);
  }
  // lists for other particles are refused
  REQUIRE(SphComputeAcceleration(s, NeighborListGetView(all), 0.0, ph, &x1, &x2) == RC_STATUS_NEIGHBOR_OVERFLOW);
}
