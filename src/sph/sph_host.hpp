// Host (CPU) loops of the SPH passes: each calls one per-particle kernel of
// sph_pair_kern.hpp, so the CUDA launchers compute the same numbers. The
// solver's host step runs the two pair passes in their SIMD form instead
// (sph_host_cluster.hpp: the same per-particle results, 2x faster); the
// loops here are the reference the tests compare with.
//
// One leapfrog step (state x^n, v^{n-1/2}, stress^n, rho^n, acc^n; the solver
// integrates v, x and rho itself):
//   v += dt (acc + fext/m);  x += dt v                               (solver)
//   NeighborListNeedsRebuild / NeighborListBuild                     (neighbor_list.hpp)
//   SphComputeRates        owned: L, drho, ainv      reads x, v, mass, rho on [0, n_total)
//   rho += dt drho                                                   (solver)
//   SphUpdateStress        owned: stress, hist, damage, failed, cs; E_int += dt * power
//   halo: x, v, mass, rho, stress, failed, cs (+ ainv for the corrected form) to the ghosts
//   interface forces into fext                                       (solver)
//   SphComputeAcceleration owned: acc; E_av += dt * av_power, E_as += dt * as_power
// Each returns RcStatus flags OR-ed over the particles (0 = fine); the solver
// turns them into PETSc errors. Work arrays (vol, srho2 or scorr, as_r) are
// filled by the passes' own prepasses over [0, n_total).
#pragma once

#include "material/concrete_model.hpp"
#include "sph/neighbor_view.hpp"
#include "sph/sph_particles.hpp"

// Velocity gradient L, density rate drho and (when p.ainv is not null) the
// inverse correction matrix of the owned particles.
// *n_uncorrected (may be null) gets the number of particles whose correction
// matrix was near-singular (isolated fragments) and that used the uncorrected gradient.
int SphComputeRates(const SphSettings &s, const NeighborView &nb, SphParticles &p, int *n_uncorrected);

// Material update of the owned particles over dt from L (Jaumann rotation,
// ConcreteUpdate, failed = 1 once damage >= s.fail_damage, cs = wave speed).
// size: particle length for the material's fracture-energy regularisation, m.
// *stress_power_sum = sum_i V_i sigma_eff:D_i, W (integrate it over dt for the
// internal energy); per particle in p.pow_int when that is not null.
int SphUpdateStress(const SphSettings &s, const ConcreteParams &cp, double dt, double size, SphParticles &p,
                    double *stress_power_sum);

// SPH acceleration of the owned particles (p.acc; interface forces not
// included). Needs stress, rho, failed, cs, x, v, mass (and ainv for the
// corrected form) valid on [0, n_total).
// *av_power_sum: artificial-viscosity dissipation, W (per particle in p.pow_av
// when not null). *as_power_sum: power the artificial stress takes from the
// kinetic energy, W (0 when s.as_eps = 0). dt_kick: the velocity kick that
// follows, v^{n+3/2} = v^{n+1/2} + dt_kick a (0: powers at the velocities in
// p); with it the powers are the exact work of these forces over the kick at
// the full-step velocity v^{n+1} = v^{n+1/2} + dt/2 (acc + fext/m), using
// p.fext as it is at the call. Energy balance, KE at full steps:
//   KE + int(stress_power + av_power + as_power) dt - W_ext = const.
int SphComputeAcceleration(const SphSettings &s, const NeighborView &nb, double dt_kick, SphParticles &p,
                           double *av_power_sum, double *as_power_sum);

// min over owned particles of h / (c + |v|), c = ConcreteWaveSpeed (before
// the CFL safety factor); HUGE_VAL when there is no owned particle.
double SphStableDt(const SphSettings &s, const ConcreteParams &cp, const SphParticles &p);
