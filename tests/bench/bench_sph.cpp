// Host SPH pair passes alone: the gather loops (sph_host.hpp) and the
// cluster SIMD loops (sph_host_cluster.hpp) on a block shaped like the quick-start
// beam (80 x 7 x 10 particles at 15 mm, slightly disordered, random stresses
// and velocities), with the quick-start's SPH settings. Prints the best of
// several repetitions, in ms and ns per particle.
//   build/bench_sph [reps] [skin/spacing]      (cmake target bench_sph; tests/bench/sph.sh)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "sph/neighbor_list.hpp"
#include "sph/sph_host.hpp"
#include "sph/sph_host_cluster.hpp"
#include "sph/sph_pair_kern.hpp"

namespace {
struct Store {
  int n = 0;
  std::vector<double> x, v, x0, mass, rho, stress, hist, damage, failed, L, drho, acc, fext, cs, ainv, vol, srho2, scorr, as_r, pow_int, pow_av;
  SphParticles View()
  {
    SphParticles p;
    p.n_owned = p.n_total = n;
    p.x = x.data(), p.v = v.data(), p.x0 = x0.data(), p.mass = mass.data(), p.rho = rho.data();
    p.stress = stress.data(), p.hist = hist.data(), p.damage = damage.data(), p.failed = failed.data();
    p.L = L.data(), p.drho = drho.data(), p.acc = acc.data(), p.fext = fext.data(), p.cs = cs.data();
    p.ainv = ainv.data(), p.vol = vol.data(), p.srho2 = srho2.data(), p.scorr = scorr.data(), p.as_r = as_r.data();
    p.pow_int = pow_int.data(), p.pow_av = pow_av.data();
    return p;
  }
};

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

template <class F>
double Best(int reps, F f)
{
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const double t0 = Now();
    f();
    best = std::min(best, Now() - t0);
  }
  return best;
}
} // namespace

int main(int argc, char **argv)
{
  const int reps = argc > 1 ? std::atoi(argv[1]) : 50;
  const double skin_factor = argc > 2 ? std::atof(argv[2]) : 0.15; // the host default -sph_skin
  const int nx = 80, ny = 7, nz = 10;
  const double dx = 0.015, rho0 = 2350.0;
  Store st;
  st.n = nx * ny * nz;
  const size_t n = st.n;
  for (auto *a : {&st.x, &st.v, &st.x0, &st.acc, &st.fext}) a->assign(3 * n, 0.0);
  for (auto *a : {&st.mass, &st.rho, &st.damage, &st.failed, &st.drho, &st.cs, &st.vol, &st.pow_int, &st.pow_av}) a->assign(n, 0.0);
  for (auto *a : {&st.stress, &st.ainv, &st.srho2, &st.as_r}) a->assign(6 * n, 0.0);
  st.L.assign(9 * n, 0.0), st.scorr.assign(9 * n, 0.0), st.hist.assign((size_t)CONCRETE_HIST_SIZE * n, 0.0);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int i = 0;
  for (int a = 0; a < nx; ++a) // beam axis slowest, as the lattice builder
    for (int c = 0; c < nz; ++c)
      for (int b = 0; b < ny; ++b, ++i) {
        const double p[3] = {(a + 0.5) * dx, (b + 0.5) * dx, (c + 0.5) * dx};
        for (int d = 0; d < 3; ++d) st.x[3 * i + d] = p[d] + 0.02 * dx * U(gen), st.v[3 * i + d] = 0.5 * U(gen);
        for (int k = 0; k < 6; ++k) st.stress[6 * i + k] = 3e6 * U(gen);
        st.mass[i] = rho0 * dx * dx * dx;
        st.rho[i] = rho0 * (1.0 + 1e-4 * U(gen));
        st.cs[i] = 3600.0;
      }
  st.x0 = st.x;
  SphSettings s;
  s.kernel = SPH_KERNEL_WENDLAND_C2, s.spacing = dx, s.h = 1.3 * dx;
  s.av_alpha = 1.0, s.av_beta = 2.0, s.av_switch = SPH_AV_SWITCH_NONE, s.as_eps = 0.3, s.as_n = 4.0, s.fail_damage = 0.99;
  s.momentum_form = SPH_MOMENTUM_CORRECTED;
  NeighborList nl;
  const double tb = Best(3, [&] { NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, skin_factor * dx); });
  const NeighborView full = NeighborListGetView(nl);
  const SphClusterView clu = NeighborListGetClusterView(nl);
  const double listed = (double)nl.indices.size(), lanes = SPH_CLUSTER_SIZE * (double)nl.cluster_indices.size();
  SphParticles p = st.View();
  SphClusterWork cw;
  double av, as;
  int status = 0;
  const double t_rg = Best(reps, [&] { status |= SphComputeRates(s, full, p, nullptr); });
  const double t_rc = Best(reps, [&] { status |= SphComputeRatesCluster(s, clu, p, nullptr); });
  const double t_mg = Best(reps, [&] { status |= SphComputeAcceleration(s, full, 1e-7, p, &av, &as); });
  const double t_mc = Best(reps, [&] { status |= SphComputeAccelerationCluster(s, clu, 1e-7, p, &cw, &av, &as); });
  const double t_prep = Best(reps, [&] {
    for (int i = 0; i < p.n_total; ++i) SphMomentumPrepKernel(s, p, i);
  });
  if (status) std::printf("status 0x%x\n", status);
  std::printf("%d particles, skin %.2f dx: %.1f listed neighbours per particle; list build %.2f ms\n", st.n, skin_factor, listed / st.n,
              1e3 * tb);
  std::printf("%d clusters (%.2f members each), %.1f neighbours per cluster: %.0f%% of the lanes are listed pairs\n", clu.n_clusters,
              (double)st.n / clu.n_clusters, (double)nl.cluster_indices.size() / clu.n_clusters, 100.0 * listed / lanes);
  std::printf("| pass | gather loop ms | cluster SIMD ms | ns/particle (cluster) | speed-up |\n| --- | --- | --- | --- | --- |\n");
  std::printf("| rates | %.3f | %.3f | %.0f | %.2f |\n", 1e3 * t_rg, 1e3 * t_rc, 1e9 * t_rc / st.n, t_rg / t_rc);
  std::printf("| momentum | %.3f | %.3f | %.0f | %.2f |\n", 1e3 * t_mg, 1e3 * t_mc, 1e9 * t_mc / st.n, t_mg / t_mc);
  std::printf("momentum prepass (in both momentum figures): %.3f ms; cluster loops %.2f ns (rates) and %.2f ns (momentum) per cluster neighbour\n",
              1e3 * t_prep, 1e9 * t_rc / nl.cluster_indices.size(), 1e9 * (t_mc - t_prep) / nl.cluster_indices.size());
  return 0;
}
