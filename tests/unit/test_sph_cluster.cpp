// Host cluster-SIMD pair passes (sph_host_cluster.hpp) against the gather
// kernels of sph_pair_kern.hpp (SphComputeRates, SphComputeAcceleration) on a
// disordered block with ghosts, isolated particles and failed particles.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <set>

#include "sph/sph_host_cluster.hpp"
#include "test_sph_common.hpp"

namespace {
// Disordered lattice with random velocities, stresses, masses, densities,
// sound speeds; every tenth particle failed; three particles moved far off
// (no neighbours: the uncorrected fallback); the last 20 % act as ghosts.
void Disordered(SphTestStore &st, double dx, unsigned seed)
{
  SphTestDisordered(st, 11, 9, 8, dx, 0.25, seed);
  for (int i : {5, 200, 600}) st.x[3 * i] += 1.0 + 0.1 * i;
}

// max |a - b| / max |b| over an array (0 when both vanish).
double RelDiff(const std::vector<double> &a, const std::vector<double> &b, size_t n)
{
  double d = 0.0, m = 0.0;
  for (size_t k = 0; k < n; ++k) {
    d = std::max(d, std::fabs(a[k] - b[k]));
    m = std::max(m, std::fabs(b[k]));
  }
  return m > 0.0 ? d / m : d;
}
} // namespace

TEST_CASE("Cluster SIMD passes reproduce the gather kernels", "[sph]")
{
  const double dx = 5e-3, tol = 1e-12;
  double worst = 0.0;
  for (double as_eps : {0.0, 0.3})
  for (double as_n : {4.0, 2.5})
  for (int form : {SPH_MOMENTUM_SYMMETRIC, SPH_MOMENTUM_CORRECTED})
  for (int kernel : {SPH_KERNEL_WENDLAND_C2, SPH_KERNEL_CUBIC_SPLINE}) {
    if (as_eps == 0.0 && as_n != 4.0) continue;
    SphTestStore ref, fast;
    Disordered(ref, dx, 11 + kernel + 2 * form);
    fast = ref;
    const int n_owned = ref.n - ref.n / 5;
    SphSettings s = SphTestSettings(kernel, dx, form);
    s.as_eps = as_eps, s.as_n = as_n;
    NeighborList nl;
    REQUIRE(NeighborListBuild(&nl, n_owned, ref.n, ref.x.data(), 2.0 * s.h, 0.3 * dx) == 0);
    SphParticles pr = ref.View(n_owned), pf = fast.View(n_owned);
    SphClusterWork work;
    int unc_r = -1, unc_f = -2;
    REQUIRE(SphComputeRates(s, NeighborListGetView(nl), pr, &unc_r) == RC_STATUS_OK);
    REQUIRE(SphComputeRatesCluster(s, NeighborListGetClusterView(nl), pf, &unc_f) == RC_STATUS_OK);
    CHECK(unc_r >= 3); // the isolated particles
    CHECK(unc_f == unc_r);
    const double dL = RelDiff(fast.L, ref.L, 9 * (size_t)n_owned);
    const double drho = RelDiff(fast.drho, ref.drho, n_owned);
    const double dai = RelDiff(fast.ainv, ref.ainv, 6 * (size_t)n_owned);
    // A^-1 of the ghosts comes from their owner (halo): same values for both
    std::copy(ref.ainv.begin(), ref.ainv.end(), fast.ainv.begin());
    double av_r, as_r, av_f, as_f;
    REQUIRE(SphComputeAcceleration(s, NeighborListGetView(nl), 2e-7, pr, &av_r, &as_r) == RC_STATUS_OK);
    REQUIRE(SphComputeAccelerationCluster(s, NeighborListGetClusterView(nl), 2e-7, pf, &work, &av_f, &as_f) == RC_STATUS_OK);
    const double dacc = RelDiff(fast.acc, ref.acc, 3 * (size_t)n_owned);
    const double dpav = RelDiff(fast.pow_av, ref.pow_av, n_owned);
    const double dav = std::fabs(av_f - av_r) / std::fabs(av_r);
    const double das = as_eps > 0.0 ? std::fabs(as_f - as_r) / std::fabs(as_r) : std::fabs(as_f - as_r);
    INFO("eps " << as_eps << " n " << as_n << " form " << form << " kernel " << kernel << ": L " << dL << ", drho " << drho
                << ", A^-1 " << dai << ", acc " << dacc << ", pow_av " << dpav << ", av power " << dav << ", as power " << das);
    REQUIRE(std::fabs(av_r) > 0.0);
    CHECK(dL <= tol);
    CHECK(drho <= tol);
    CHECK(dai <= tol);
    CHECK(dacc <= tol);
    CHECK(dpav <= tol);
    CHECK(dav <= tol);
    CHECK(das <= tol);
    worst = std::max({worst, dL, drho, dai, dacc, dpav, dav, das});
  }
  // The default build runs the gather loops in order: the passes agree to the bit.
  WARN("largest relative difference, cluster vs gather passes: " << worst);
}

TEST_CASE("Cluster lists: every owned particle once, lists the union of the members' lists", "[sph]")
{
  SphTestStore st;
  Disordered(st, 5e-3, 3);
  for (int n_owned : {st.n - 101, st.n, 1, 0}) {
    NeighborList nl;
    REQUIRE(NeighborListBuild(&nl, n_owned, st.n, st.x.data(), 2.6 * 5e-3, 1.5e-3) == 0);
    const NeighborView full = NeighborListGetView(nl);
    const SphClusterView cl = NeighborListGetClusterView(nl);
    REQUIRE(cl.n_owned == n_owned);
    REQUIRE(cl.n_clusters >= (n_owned + SPH_CLUSTER_SIZE - 1) / SPH_CLUSTER_SIZE);
    REQUIRE(cl.n_clusters <= n_owned);
    std::vector<int> seen(n_owned, 0);
    double span = 0.0; // largest distance between two members of a cluster
    for (int c = 0; c < cl.n_clusters; ++c) {
      REQUIRE(cl.members[SPH_CLUSTER_SIZE * c] >= 0);
      std::set<int> want;
      for (int l = 0; l < SPH_CLUSTER_SIZE; ++l) {
        const int i = cl.members[SPH_CLUSTER_SIZE * c + l];
        if (i < 0) continue;
        REQUIRE(i < n_owned);
        ++seen[i];
        want.insert(full.indices + full.offsets[i], full.indices + full.offsets[i + 1]);
        for (int m = 0; m < l; ++m) {
          const int k = cl.members[SPH_CLUSTER_SIZE * c + m];
          double r2 = 0.0;
          for (int d = 0; d < 3; ++d) r2 += (st.x[3 * i + d] - st.x[3 * k + d]) * (st.x[3 * i + d] - st.x[3 * k + d]);
          if (i != 5 && i != 200 && i != 600 && k != 5 && k != 200 && k != 600) span = std::max(span, std::sqrt(r2));
        }
      }
      const std::vector<int> got(cl.indices + cl.offsets[c], cl.indices + cl.offsets[c + 1]);
      REQUIRE(got == std::vector<int>(want.begin(), want.end())); // sorted, unique, the union
    }
    for (int i = 0; i < n_owned; ++i) REQUIRE(seen[i] == 1);
    INFO("largest member distance in a cluster " << span / 5e-3 << " spacings");
    if (n_owned > 100) REQUIRE(span < 4.0 * 5e-3); // the Morton grouping keeps members together
  }
}
