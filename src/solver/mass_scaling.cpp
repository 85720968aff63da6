// Mass scaling of the bar cage at the start of a run (mass_scaling.hpp).
#include "solver/mass_scaling.hpp"

#include <algorithm>

#include "fem/fem_mass_scaling.hpp"
#include "io/json_writer.hpp"
#include "solver/solver.hpp"
#include "fem/fem_host.hpp"
#include "sph/sph_host.hpp"

PetscErrorCode SolverMassScalingApply(Solver *s)
{
  const FemMassScalingOptions &o = s->opt.mass_scaling;
  SolverMassScaling &ms = s->mass_scaling;
  PetscFunctionBeginUser;
  ms = SolverMassScaling();
  if (!FemMassScalingOn(o)) PetscFunctionReturn(0);
  ms.on = true;
  ms.dt_unscaled = s->dt_stable, ms.limiter_unscaled = s->dt_limiter;
  // The particles' step as SolverStableDt takes it (at the start: the host arrays, before any CUDA set-up).
  ms.dt_particles = s->set.sph_cfl * SphStableDt(s->sph, s->concrete, s->P);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ms.dt_particles, 1, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD));
  // The next limit above the cage: the particles' step, or an unscaled
  // body's (a support's elements) where that is smaller; mass added beyond it
  // would buy no step.
  ms.dt_next = ms.dt_particles, ms.next_limiter = "concrete particles";
  for (BodyState &b : s->bodies) {
    if (b.body->kind == BODY_CAGE) continue;
    int e = -1;
    const double d = s->set.cfl * FemStableDt(b.fb, &e);
    if (d < ms.dt_next) ms.dt_next = d, ms.next_limiter = b.body->name + " element " + std::to_string(e);
  }
  // The target is an element step before the safety factor, as LS-DYNA's
  // |DT2MS| (the run's step is then -cfl times it, TSSFAC |DT2MS| there).
  ms.target = o.dt > 0 ? o.dt : o.particles * ms.dt_next / s->set.cfl;
  ms.physical_mass = s->model->concrete_mass;
  for (BodyState &b : s->bodies) {
    Body *B = b.body;
    ms.physical_mass += B->total_mass;
    if (B->kind != BODY_CAGE) continue; // the reinforcement only (bars and stirrups)
    B->rho_scale.assign(b.fb.ne, 1.0);
    // b.mass holds the physical masses here (SolverCreate's copy): the inertial mass grows by what is added
    const FemMassScaleResult r = FemMassScale(b.fb, ms.target, B->rho_scale.data(), b.mass.data());
    b.fb.rho_scale = B->rho_scale.data();
    B->scaled_cells = r.scaled, B->added_mass = r.added_mass;
    ms.added_mass += r.added_mass;
    PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                          "rcimpact: mass scaling (%s %g): %s: %d of %d elements below %.4e s scaled (largest density factor %.3f), "
                          "added mass %.4g kg = %.2f %% of its %.4g kg; its smallest element step %.4e s -> %.4e s (before -cfl %g)\n",
                          o.dt > 0 ? "-fem_mass_scaling_dt" : "-fem_mass_scaling_particles", o.dt > 0 ? o.dt : o.particles, B->name.c_str(),
                          r.scaled, b.fb.ne, ms.target, r.max_factor, r.added_mass, 100.0 * r.added_mass / B->total_mass, B->total_mass,
                          r.dt_min_before, r.dt_min_after, s->set.cfl));
  }
  PetscCall(SolverStableDt(s, &s->dt_stable, &s->dt_limiter));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "rcimpact: mass scaling: added %.4g kg = %.3f %% of the model's %.4g kg (concrete %.4g kg and the bodies); "
                        "stable step %.4e s (%s) -> %.4e s (%s); the particles' %.4e s, the next limit %.4e s (%s)\n",
                        ms.added_mass, 100.0 * ms.added_mass / ms.physical_mass, ms.physical_mass, s->model->concrete_mass, ms.dt_unscaled,
                        ms.limiter_unscaled.c_str(), s->dt_stable, s->dt_limiter.c_str(), ms.dt_particles, ms.dt_next, ms.next_limiter.c_str()));
  PetscFunctionReturn(0);
}

double SolverMassScalingTieDt(const Solver *s)
{
  return s->mass_scaling.on ? std::min(s->dt, s->mass_scaling.dt_unscaled) : s->dt;
}

void SolverMassScalingJson(const Solver *s, JsonWriter &w)
{
  const SolverMassScaling &ms = s->mass_scaling;
  const FemMassScalingOptions &o = s->opt.mass_scaling;
  w.BeginObject("mass_scaling");
  w.String("mode", !ms.on ? "off" : o.dt > 0 ? "dt" : "particles");
  if (ms.on) {
    if (o.dt > 0) w.Number("fem_mass_scaling_dt_s", o.dt);
    else w.Number("fem_mass_scaling_particles", o.particles);
    w.Number("target_element_dt_s", ms.target).Number("dt_particles_s", ms.dt_particles);
    w.Number("dt_next_s", ms.dt_next).String("next_limiter", ms.next_limiter);
    w.Number("dt_stable_unscaled_s", ms.dt_unscaled).String("dt_limiter_unscaled", ms.limiter_unscaled);
    w.Number("added_mass_kg", ms.added_mass).Number("physical_mass_kg", ms.physical_mass);
    w.Number("added_share_of_total", ms.physical_mass > 0 ? ms.added_mass / ms.physical_mass : 0.0);
    w.BeginArray("bodies");
    for (const BodyState &b : s->bodies) {
      const Body *B = b.body;
      if (B->rho_scale.empty()) continue;
      w.BeginObject();
      w.String("name", B->name).Integer("elements", b.fb.ne).Integer("scaled_elements", B->scaled_cells);
      w.Number("physical_mass_kg", B->total_mass).Number("added_mass_kg", B->added_mass);
      w.Number("added_share_of_body", B->total_mass > 0 ? B->added_mass / B->total_mass : 0.0);
      w.Number("added_share_of_total", ms.physical_mass > 0 ? B->added_mass / ms.physical_mass : 0.0);
      w.EndObject();
    }
    w.EndArray();
  }
  w.EndObject();
}
