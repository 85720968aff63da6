// Mass scaling of the bar cage at the start of a run (fem/fem_mass_scaling.hpp:
// the per-element density scaling; -fem_mass_scaling_dt,
// -fem_mass_scaling_particles): its target, what it added, and the step the
// run would have taken without it.
#pragma once

#include <petscsys.h>

#include <string>

class JsonWriter;
struct Solver;

struct SolverMassScaling {
  bool on = false;
  double target = 0;           // s: element stable step (before -cfl) the cage's elements are scaled to
  double dt_particles = 0;     // s: the particles' step at the start (after -sph_cfl)
  double dt_next = 0;          // s: the smallest step of the particles and the unscaled bodies (after the safety factors)
  std::string next_limiter;    // what sets dt_next
  double dt_unscaled = 0;      // s: the stable step without mass scaling (elements and particles, after the safety factors)
  std::string limiter_unscaled; // what set it
  double added_mass = 0;       // kg, all bodies
  double physical_mass = 0;    // kg: the model's total physical mass (concrete and every body)
};

// Called by SolverRun after the first SolverStableDt (s->dt_stable, s->dt_limiter)
// and before the interfaces: with -fem_mass_scaling_* it scales the cage's
// elements, adds the mass to its nodes' inertial mass (BodyState::mass),
// prints what it added and takes the stable step again. Collective. A no-op
// when the options are off.
PetscErrorCode SolverMassScalingApply(Solver *s);
// The step the mass-form bond tie is sized for: the run's step, but not above
// the unscaled stable step (so the tie is the unscaled run's).
double SolverMassScalingTieDt(const Solver *s);
// run.json "mass_scaling".
void SolverMassScalingJson(const Solver *s, JsonWriter &w);
