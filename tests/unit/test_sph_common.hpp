// Shared fixtures of the SPH unit tests: particle storage behind a
// SphParticles view, lattice blocks, and a small leapfrog over the SPH passes.
#pragma once

#include <petscsys.h>

#include <cmath>
#include <random>
#include <vector>

#include "material/concrete_model.hpp"
#include "sph/neighbor_list.hpp"
#include "sph/sph_host.hpp"
#include "sph/sph_particles.hpp"

struct SphTestStore {
  int n = 0;
  std::vector<double> x, v, x0, mass, rho, stress, hist, damage, failed, L, drho, acc, fext, cs, ainv, vol, srho2, scorr, as_r, pow_int, pow_av;

  void Resize(int n_)
  {
    n = n_;
    for (auto *a : {&x, &v, &x0, &acc, &fext}) a->assign(3 * (size_t)n, 0.0);
    for (auto *a : {&mass, &rho, &damage, &failed, &drho, &cs, &vol, &pow_int, &pow_av}) a->assign(n, 0.0);
    for (auto *a : {&stress, &ainv, &srho2, &as_r}) a->assign(6 * (size_t)n, 0.0);
    L.assign(9 * (size_t)n, 0.0);
    scorr.assign(9 * (size_t)n, 0.0);
    hist.assign((size_t)CONCRETE_HIST_SIZE * n, 0.0);
  }
  // All particles owned unless n_owned is given (the rest act as ghosts).
  SphParticles View(int n_owned = -1)
  {
    SphParticles p;
    p.n_owned = n_owned < 0 ? n : n_owned;
    p.n_total = n;
    p.x = x.data(), p.v = v.data(), p.x0 = x0.data(), p.mass = mass.data(), p.rho = rho.data();
    p.stress = stress.data(), p.hist = hist.data(), p.damage = damage.data(), p.failed = failed.data();
    p.L = L.data(), p.drho = drho.data(), p.acc = acc.data(), p.fext = fext.data(), p.cs = cs.data();
    p.ainv = ainv.data(), p.vol = vol.data(), p.srho2 = srho2.data(), p.scorr = scorr.data(), p.as_r = as_r.data(), p.pow_int = pow_int.data(), p.pow_av = pow_av.data();
    return p;
  }
};

// nx x ny x nz cubic lattice of spacing dx, cell-centred in [0, n dx], density rho0.
inline void SphTestLattice(SphTestStore &st, int nx, int ny, int nz, double dx, double rho0)
{
  st.Resize(nx * ny * nz);
  int i = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int l = 0; l < nx; ++l, ++i) {
        st.x[3 * i] = (l + 0.5) * dx, st.x[3 * i + 1] = (j + 0.5) * dx, st.x[3 * i + 2] = (k + 0.5) * dx;
        st.mass[i] = rho0 * dx * dx * dx;
        st.rho[i] = rho0;
      }
  st.x0 = st.x;
}

inline SphSettings SphTestSettings(int kernel, double dx, int form = SPH_MOMENTUM_CORRECTED)
{
  SphSettings s;
  s.kernel = kernel;
  s.spacing = dx;
  s.h = 1.3 * dx;
  s.av_alpha = 1.0; // Monaghan (1992) values for solids
  s.av_beta = 2.0;
  s.av_switch = SPH_AV_SWITCH_NONE;
  s.as_eps = 0.3; // Gray, Monaghan & Swift (2001)
  s.as_n = 4.0;
  s.fail_damage = 0.99;
  s.momentum_form = form;
  return s;
}

inline ConcreteParams SphTestElastic(double E, double nu, double rho)
{
  ConcreteParams cp{}; // zero for every other model's block
  cp.model = CONCRETE_MODEL_ELASTIC;
  cp.elastic.E = E, cp.elastic.nu = nu, cp.elastic.rho = rho;
  return cp;
}

// Leapfrog over the SPH passes (the order of sph_host.hpp), all particles owned.
// State at step n: x^n, v^{n-1/2}, stress^n, rho^n, acc^n.
struct SphTestLeapfrog {
  SphTestStore st;
  SphSettings s;
  ConcreteParams cp;
  NeighborList nl;
  double skin = 0.0;
  std::vector<int> driven;     // particles with a prescribed velocity
  double v_driven[3] = {0, 0, 0};
  double e_int = 0.0, e_av = 0.0, e_as = 0.0; // integrated powers, J
  int status = 0, rebuilds = 0;

  PetscErrorCode Lists()
  {
    PetscFunctionBeginUser;
    if (NeighborListNeedsRebuild(nl, st.n, st.n, st.x.data())) {
      PetscCall(NeighborListBuild(&nl, st.n, st.n, st.x.data(), 2.0 * s.h, skin));
      ++rebuilds;
    }
    PetscFunctionReturn(0);
  }
  // acc^0 from the initial state; v given at t = 0 becomes v^{-1/2}.
  PetscErrorCode Start(double dt)
  {
    PetscFunctionBeginUser;
    SphParticles p = st.View();
    for (int i = 0; i < st.n; ++i) st.cs[i] = ConcreteWaveSpeed(cp);
    PetscCall(Lists());
    double pav, pas;
    status |= SphComputeRates(s, NeighborListGetView(nl), p, nullptr); // A^-1 for the corrected form
    status |= SphComputeAcceleration(s, NeighborListGetView(nl), 0.0, p, &pav, &pas);
    for (size_t k = 0; k < st.v.size(); ++k) st.v[k] -= 0.5 * dt * st.acc[k];
    PetscFunctionReturn(0);
  }
  PetscErrorCode Step(double dt)
  {
    PetscFunctionBeginUser;
    SphParticles p = st.View();
    for (size_t k = 0; k < st.v.size(); ++k) st.v[k] += dt * st.acc[k];
    for (int i : driven)
      for (int d = 0; d < 3; ++d) st.v[3 * i + d] = v_driven[d];
    for (size_t k = 0; k < st.x.size(); ++k) st.x[k] += dt * st.v[k];
    PetscCall(Lists());
    const NeighborView nb = NeighborListGetView(nl);
    status |= SphComputeRates(s, nb, p, nullptr);
    for (int i = 0; i < st.n; ++i) st.rho[i] += dt * st.drho[i];
    double pint, pav, pas;
    status |= SphUpdateStress(s, cp, dt, s.spacing, p, &pint);
    status |= SphComputeAcceleration(s, nb, dt, p, &pav, &pas);
    e_int += dt * pint;
    e_av += dt * pav;
    e_as += dt * pas;
    PetscFunctionReturn(0);
  }
};

// Elastic strain energy density 1/2 sigma : C^-1 : sigma.
inline double SphTestElasticEnergyDensity(const ElasticParams &e, const double s[6])
{
  const double tr = s[0] + s[1] + s[2];
  const double ss = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  return 0.5 * ((1.0 + e.nu) / e.E * ss - e.nu / e.E * tr * tr);
}

// nx x ny x nz lattice jittered by +-jitter dx, with random velocities (+-5 m/s),
// stresses (+-20 MPa), masses (+-30 %), densities (+-5 %) and sound speeds
// (3700 m/s +-10 %); every tenth particle failed. The draws come in that order.
inline void SphTestDisordered(SphTestStore &st, int nx, int ny, int nz, double dx, double jitter, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  SphTestLattice(st, nx, ny, nz, dx, 2400.0);
  for (int i = 0; i < st.n; ++i) {
    for (int d = 0; d < 3; ++d) st.x[3 * i + d] += jitter * dx * U(gen);
    for (int d = 0; d < 3; ++d) st.v[3 * i + d] = 5.0 * U(gen);
    for (int k = 0; k < 6; ++k) st.stress[6 * i + k] = 20e6 * U(gen);
    st.mass[i] *= 1.0 + 0.3 * U(gen);
    st.rho[i] *= 1.0 + 0.05 * U(gen);
    st.cs[i] = 3700.0 * (1.0 + 0.1 * U(gen));
    st.failed[i] = (i % 10 == 3) ? 1.0 : 0.0;
  }
}
