// Balsara's (1995) switch of the artificial viscosity (-sph_av_switch balsara,
// sph_pair_kern.hpp): f = |div v| / (|div v| + |curl v| + 1e-4 c / h) of each
// particle, from the rates pass's corrected velocity gradient, written by the
// stress update, and Pi_ij times (f_i + f_j) / 2 in the momentum pass.
//
// On a 7^3 cubic lattice under a linear velocity field v = G x the corrected
// gradient is exact at every particle (corners included), so every particle's
// f is the hand value of G, and every pair's factor is that same f: the
// viscous acceleration with the switch is f times the one without, particle by
// particle, in both host loops (gather and cluster).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/sph_host_cluster.hpp"
#include "sph/sph_pair_kern.hpp"
#include "test_sph_common.hpp"

namespace
{
constexpr int N = 7;
constexpr double DX = 0.01, RHO = 2350.0;

// f by hand: div = tr G; curl = (G32 - G23, G13 - G31, G21 - G12) (G_ab = dv_a/dx_b).
double BalsaraByHand(const double G[3][3], double c, double h)
{
  const double div = std::fabs(G[0][0] + G[1][1] + G[2][2]);
  const double w1 = G[2][1] - G[1][2], w2 = G[0][2] - G[2][0], w3 = G[1][0] - G[0][1];
  return div / (div + std::sqrt(w1 * w1 + w2 * w2 + w3 * w3) + 1e-4 * c / h);
}

struct Lattice {
  SphTestStore st;
  std::vector<double> avf;
  SphSettings s;
  ConcreteParams cp;
  NeighborList nl;
  SphParticles p;

  explicit Lattice(const double G[3][3], int av_switch)
  {
    SphTestLattice(st, N, N, N, DX, RHO);
    for (int i = 0; i < st.n; ++i)
      for (int a = 0; a < 3; ++a) {
        double va = 0.0;
        for (int b = 0; b < 3; ++b) va += G[a][b] * (st.x[3 * i + b] - 0.5 * N * DX); // about the block's centre
        st.v[3 * i + a] = va;
      }
    s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, DX);
    s.av_switch = av_switch;
    s.as_eps = 0.0; // the viscosity alone in the momentum pass (the stresses are zeroed below)
    cp = SphTestElastic(30.3e9, 0.2, RHO);
    avf.assign(st.n, -1.0); // poisoned: the stress update must write every owned value
    p = st.View();
    p.avf = avf.data();
    REQUIRE(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, 0.0) == 0);
    int unc = -1;
    REQUIRE(SphComputeRates(s, NeighborListGetView(nl), p, &unc) == RC_STATUS_OK);
    REQUIRE(unc == 0);
    double pw;
    REQUIRE(SphUpdateStress(s, cp, 1e-12, DX, p, &pw) == RC_STATUS_OK); // writes cs and avf
    std::fill(st.stress.begin(), st.stress.end(), 0.0);                 // the momentum pass: viscosity only
  }
  // The viscous acceleration of every particle (stress 0, no artificial stress) and the dissipation power.
  std::vector<double> Viscous(bool cluster, double *pav)
  {
    double pas;
    if (cluster) {
      SphClusterWork w;
      REQUIRE(SphComputeAccelerationCluster(s, NeighborListGetClusterView(nl), 0.0, p, &w, pav, &pas) == RC_STATUS_OK);
    } else {
      REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, pav, &pas) == RC_STATUS_OK);
    }
    return st.acc;
  }
};

double MaxAbs(const std::vector<double> &a)
{
  double m = 0.0;
  for (double x : a) m = std::max(m, std::fabs(x));
  return m;
}
} // namespace

TEST_CASE("Balsara switch: f of the stress update against the hand formula", "[sph][av]")
{
  const double h = 1.3 * DX;
  const double c = ConcreteWaveSpeed(SphTestElastic(30.3e9, 0.2, RHO));
  REQUIRE(1e-4 * c / h > 10.0); // eps c / h = 29 1/s: the rates below are far above it, the mixed field's near it
  struct Field {
    const char *name;
    double G[3][3];
  };
  const double r = 1e4; // 1/s
  const Field rotation{"rigid rotation, omega = (1, -2, 3) r", {{0, -3 * r, -2 * r}, {3 * r, 0, -r}, {2 * r, r, 0}}};
  const Field compression{"uniform compression", {{-r, 0, 0}, {0, -r, 0}, {0, 0, -r}}};
  const Field shear{"simple shear v_x = r y", {{0, r, 0}, {0, 0, 0}, {0, 0, 0}}};
  const Field pure_shear{"pure shear strain v = r (y, x, 0)", {{0, r, 0}, {r, 0, 0}, {0, 0, 0}}};
  // every term of f of the same order: div -25, |curl| = |(-30-10, 5-40, 20-15)| = 53.4, eps c / h = 29 (1/s)
  const Field mixed{"mixed", {{-10, 15, 5}, {20, -30, 10}, {40, -30, 15}}};

  SECTION("the limits")
  {
    struct Case {
      const Field *f;
      double lo, hi;
    };
    for (const Case &k : {Case{&rotation, 0.0, 1e-3}, Case{&compression, 0.99, 1.0}, Case{&shear, 0.0, 0.01}, Case{&pure_shear, 0.0, 0.01}}) {
      INFO(k.f->name);
      Lattice lat(k.f->G, SPH_AV_SWITCH_BALSARA);
      double fmin = HUGE_VAL, fmax = -HUGE_VAL;
      for (double f : lat.avf) fmin = std::min(fmin, f), fmax = std::max(fmax, f);
      CHECK(fmin >= k.lo);
      CHECK(fmax <= k.hi);
      CHECK(std::fabs(fmax - BalsaraByHand(k.f->G, c, h)) < 1e-9);
    }
  }
  SECTION("a mixed field: every particle's f is the closed form to 1e-12")
  {
    Lattice lat(mixed.G, SPH_AV_SWITCH_BALSARA);
    const double f_ref = BalsaraByHand(mixed.G, c, h);
    CHECK(f_ref == Approx(25.0 / (25.0 + std::sqrt(40.0 * 40 + 35 * 35 + 5 * 5) + 1e-4 * c / h)).epsilon(1e-15));
    CHECK(f_ref > 0.2);
    CHECK(f_ref < 0.5);
    double worst = 0.0;
    for (int i = 0; i < lat.st.n; ++i) {
      CHECK(lat.st.cs[i] == c);
      worst = std::max(worst, std::fabs(lat.avf[i] - f_ref) / f_ref);
    }
    CHECK(worst < 1e-12);
  }
  SECTION("-sph_av_switch none writes f = 1")
  {
    Lattice lat(mixed.G, SPH_AV_SWITCH_NONE);
    for (double f : lat.avf) CHECK(f == 1.0);
  }
}

TEST_CASE("Balsara switch: the viscous force is f times Monaghan's, zero in rigid rotation", "[sph][av]")
{
  const double r = 1e4;
  const double rot[3][3] = {{0, -3 * r, -2 * r}, {3 * r, 0, -r}, {2 * r, r, 0}};
  const double comp[3][3] = {{-r, 0, 0}, {0, -r, 0}, {0, 0, -r}};
  const double mixed[3][3] = {{-10, 15, 5}, {20, -30, 10}, {40, -30, 15}};
  for (bool cluster : {false, true}) {
    INFO((cluster ? "cluster loop" : "gather loop"));
    // the scale: the viscous acceleration of a compression with the same rate
    double pav_c;
    Lattice lc(comp, SPH_AV_SWITCH_BALSARA);
    const double a_comp = MaxAbs(lc.Viscous(cluster, &pav_c));
    REQUIRE(a_comp > 0.0);
    REQUIRE(pav_c > 0.0);
    // rigid rotation: v_ij . x_ij = 0 for every pair, and f ~ 0 besides
    double pav_r;
    Lattice lr(rot, SPH_AV_SWITCH_BALSARA);
    CHECK(MaxAbs(lr.Viscous(cluster, &pav_r)) < 1e-12 * a_comp);
    CHECK(std::fabs(pav_r) < 1e-12 * pav_c);
    // mixed field: f is the same at every particle, so the pair factor (f_i + f_j)/2 = f
    double pav_on, pav_off;
    Lattice lon(mixed, SPH_AV_SWITCH_BALSARA), loff(mixed, SPH_AV_SWITCH_NONE);
    const double f = lon.avf[0];
    const std::vector<double> a_on = lon.Viscous(cluster, &pav_on), a_off = loff.Viscous(cluster, &pav_off);
    const double scale = MaxAbs(a_off);
    REQUIRE(scale > 0.0);
    double worst = 0.0;
    for (size_t k = 0; k < a_on.size(); ++k) worst = std::max(worst, std::fabs(a_on[k] - f * a_off[k]));
    CHECK(worst < 1e-12 * scale);
    CHECK(pav_off > 0.0);
    CHECK(pav_on == Approx(f * pav_off).epsilon(1e-12));
    // and the switch changes it by what f says (not by nothing)
    CHECK(f < 0.5);
    CHECK(MaxAbs(a_on) < 0.6 * scale);
  }
}

TEST_CASE("Balsara switch: the pair factor (f_i + f_j)/2, and the cluster loop with f varying by particle", "[sph][av]")
{
  SECTION("two approaching particles: the viscous force scales by (f_i + f_j)/2, and stays equal and opposite")
  {
    SphTestStore st;
    SphTestLattice(st, 2, 1, 1, DX, RHO);
    st.v[0] = 3.0, st.v[3] = -2.0; // approaching along x
    for (int i = 0; i < 2; ++i) st.cs[i] = 3700.0;
    std::vector<double> avf = {0.2, 0.7};
    SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, DX, SPH_MOMENTUM_SYMMETRIC);
    s.as_eps = 0.0;
    NeighborList nl;
    REQUIRE(NeighborListBuild(&nl, 2, 2, st.x.data(), 2.0 * s.h, 0.0) == 0);
    SphParticles p = st.View();
    p.avf = avf.data();
    double a_none[6], a_on[6], pav_none, pav_on, pas;
    REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, &pav_none, &pas) == RC_STATUS_OK);
    std::copy(st.acc.begin(), st.acc.end(), a_none);
    s.av_switch = SPH_AV_SWITCH_BALSARA;
    REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, &pav_on, &pas) == RC_STATUS_OK);
    std::copy(st.acc.begin(), st.acc.end(), a_on);
    REQUIRE(a_none[0] < 0.0); // the viscosity decelerates the particle moving in +x
    CHECK(a_on[0] == Approx(0.45 * a_none[0]).epsilon(1e-14));
    CHECK(a_on[3] == Approx(0.45 * a_none[3]).epsilon(1e-14));
    CHECK(st.mass[0] * a_on[0] + st.mass[1] * a_on[3] == Approx(0.0).margin(1e-14 * st.mass[0] * std::fabs(a_on[0])));
    CHECK(pav_on == Approx(0.45 * pav_none).epsilon(1e-14));
  }
  SECTION("disordered block with ghosts: cluster and gather loops agree with f varying by particle")
  {
    for (int form : {SPH_MOMENTUM_SYMMETRIC, SPH_MOMENTUM_CORRECTED}) {
      SphTestStore ref;
      SphTestDisordered(ref, 9, 8, 7, DX, 0.25, 5 + form);
      SphTestStore fast = ref;
      const int n_owned = ref.n - ref.n / 5;
      std::vector<double> f_ref(ref.n), f_fast;
      for (int i = 0; i < ref.n; ++i) f_ref[i] = 0.5 + 0.5 * std::sin(1.7 * i); // in [0, 1], different in every lane
      f_fast = f_ref;
      SphSettings s = SphTestSettings(SPH_KERNEL_WENDLAND_C2, DX, form);
      s.av_switch = SPH_AV_SWITCH_BALSARA;
      NeighborList nl;
      REQUIRE(NeighborListBuild(&nl, n_owned, ref.n, ref.x.data(), 2.0 * s.h, 0.3 * DX) == 0);
      SphParticles pr = ref.View(n_owned), pf = fast.View(n_owned);
      pr.avf = f_ref.data(), pf.avf = f_fast.data();
      REQUIRE(SphComputeRates(s, NeighborListGetView(nl), pr, nullptr) == RC_STATUS_OK);
      REQUIRE(SphComputeRatesCluster(s, NeighborListGetClusterView(nl), pf, nullptr) == RC_STATUS_OK);
      std::copy(ref.ainv.begin(), ref.ainv.end(), fast.ainv.begin()); // the ghosts' A^-1 (halo)
      double av_r, av_f, as_r, as_f;
      SphClusterWork w;
      REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 2e-7, pr, &av_r, &as_r) == RC_STATUS_OK);
      REQUIRE(SphComputeAccelerationCluster(s, NeighborListGetClusterView(nl), 2e-7, pf, &w, &av_f, &as_f) == RC_STATUS_OK);
      double d = 0.0, m = 0.0;
      for (int k = 0; k < 3 * n_owned; ++k) d = std::max(d, std::fabs(fast.acc[k] - ref.acc[k])), m = std::max(m, std::fabs(ref.acc[k]));
      INFO("form " << form << ": acc " << d / m);
      CHECK(d <= 1e-12 * m);
      CHECK(av_f == Approx(av_r).epsilon(1e-12));
      // and the switch is not a no-op here: the viscous power differs from the unswitched one
      s.av_switch = SPH_AV_SWITCH_NONE;
      double av_n;
      REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 2e-7, pr, &av_n, &as_r) == RC_STATUS_OK);
      CHECK(av_r < 0.9 * av_n);
    }
  }
}
