// Failed concrete particles carry a compressive pressure only, and their state
// must be that pressure alone: no energy may come out of a closed path of one
// failed particle. (The concrete model run on under the pressure-only stress let
// plastic dilatancy raise the pressure under shear that no neighbour did work
// against; whole impact runs released hundreds of joules that way.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "material/cscm_generate.hpp"
#include "sph/sph_pair_kern.hpp"
#include "test_sph_common.hpp"

namespace {

ConcreteParams Cscm45()
{
  ConcreteParams cp;
  std::memset(&cp, 0, sizeof cp);
  cp.model = CONCRETE_MODEL_CSCM;
  REQUIRE(CscmGenerateDefaults(45e6, 0.019, &cp.cscm) == 0);
  cp.cscm.irate = 0; // the rate-independent path, where the energy release was seen
  cp.elastic.E = cp.cscm.E, cp.elastic.nu = cp.cscm.nu, cp.elastic.rho = cp.cscm.rho;
  return cp;
}

// One stress update of particle 0 with velocity gradient L (row major) over dt;
// returns the stress work V sigma_eff : D dt of the step.
double Step(const SphSettings &s, const ConcreteParams &cp, SphTestStore &st, const double L[9], double dt)
{
  for (int k = 0; k < 9; ++k) st.L[k] = L[k];
  double power = 0.0;
  SphParticles p = st.View();
  REQUIRE(SphStressKernel(s, cp, dt, 0.015, p, 0, &power) == RC_STATUS_OK);
  return power * dt;
}

double Pressure(const SphTestStore &st) { return -(st.stress[0] + st.stress[1] + st.stress[2]) / 3.0; }

} // namespace

TEST_CASE("A failed particle stores its pressure elastically and gives back no more work than it took", "[sph][failure]")
{
  const ConcreteParams cp = Cscm45();
  const SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, 0.015);
  SphTestStore st;
  st.Resize(1);
  st.mass[0] = 2350 * 0.015 * 0.015 * 0.015, st.rho[0] = 2350;
  const double dt = 1e-7, rate = 50.0; // 1/s

  // 1. Uniaxial tension until the particle fails (brittle damage -> 1).
  const double Lt[9] = {rate, 0, 0, 0, 0, 0, 0, 0, 0};
  int n = 0;
  while (st.failed[0] == 0.0 && n < 200000) Step(s, cp, st, Lt, dt), ++n;
  REQUIRE(st.failed[0] == 1.0);
  REQUIRE(st.damage[0] >= s.fail_damage);

  // 2. Close the crack and compress: volumetric strain rate -rate for m steps
  //    (all three axes), then shear at fixed volume back and forth, then open
  //    again by the same amount. The pressure path is elastic in the volume
  //    strain only, so the net work of the cycle is zero and shear changes
  //    nothing.
  const double K = ElasticBulk(cp.elastic);
  const double Lc[9] = {-rate / 3, 0, 0, 0, -rate / 3, 0, 0, 0, -rate / 3};
  double W = 0.0, p_max = 0.0;
  // the crack first closes by the strain it opened (pressure stays 0), then compresses
  const int m = 2 * n;
  for (int k = 0; k < m; ++k) {
    W += Step(s, cp, st, Lc, dt);
    REQUIRE(Pressure(st) >= 0.0);
    p_max = std::fmax(p_max, Pressure(st));
  }
  REQUIRE(p_max > 1e6); // a real compressive state (MPa range)
  const double p_before_shear = Pressure(st);
  const double Ls[9] = {0, 4 * rate, 0, 0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 3 * n; ++k) W += Step(s, cp, st, Ls, dt);
  const double Ls_back[9] = {0, -4 * rate, 0, 0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 3 * n; ++k) W += Step(s, cp, st, Ls_back, dt);
  // pure shear of pressure-only material: no pressure change, no work
  REQUIRE(Pressure(st) == Approx(p_before_shear).epsilon(1e-12));
  const double Lo[9] = {rate / 3, 0, 0, 0, rate / 3, 0, 0, 0, rate / 3};
  for (int k = 0; k < m; ++k) {
    W += Step(s, cp, st, Lo, dt);
    REQUIRE(Pressure(st) >= 0.0);
  }
  // Energy scale: the stored energy at the peak, p^2 / 2K times the volume.
  const double V = st.mass[0] / st.rho[0];
  const double scale = p_max * p_max / (2 * K) * V;
  CHECK(std::fabs(W) < 1e-3 * scale);
  CHECK(Pressure(st) == Approx(0.0).margin(1e-6 * p_max));
  // Deviator stays zero.
  for (int k = 3; k < 6; ++k) CHECK(st.stress[k] == 0.0);
}
