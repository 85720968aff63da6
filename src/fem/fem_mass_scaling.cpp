#include "fem/fem_mass_scaling.hpp"

#include <algorithm>
#include <cstdlib>

#include "fem/hex8_kern.hpp"

namespace
{
// A value that is not a number stops naming its option (PETSc's own message does not).
PetscErrorCode CheckNumber(const char *name)
{
  char buf[256];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof(buf), &set));
  if (!set) PetscFunctionReturn(0);
  char *end = nullptr;
  std::strtod(buf, &end);
  PetscCheck(buf[0] && end && *end == '\0', PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s %s: expected a number (0: off)", name, buf);
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode FemMassScalingFromOptions(FemMassScalingOptions *o)
{
  PetscFunctionBeginUser;
  *o = FemMassScalingOptions();
  PetscCall(CheckNumber("-fem_mass_scaling_dt"));
  PetscCall(CheckNumber("-fem_mass_scaling_particles"));
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Hex8 mass scaling of the bar cage", "rcimpact");
  PetscCall(PetscOptionsReal("-fem_mass_scaling_dt",
                             "Mass-scale the cage's elements whose stable step (before -cfl) is below this (s; 0 = off; LS-DYNA's |DT2MS|)", "",
                             o->dt, &o->dt, nullptr));
  PetscCall(PetscOptionsReal("-fem_mass_scaling_particles",
                             "Mass-scale the cage's elements so that its step is at least this times the particles' (or a smaller unscaled body's) step (0 = off, up to 1)", "",
                             o->particles, &o->particles, nullptr));
  PetscOptionsEnd();
  PetscCheck(o->dt >= 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-fem_mass_scaling_dt %g: expected >= 0 s (0: off; a value > 0 scales only the elements below it, as LS-DYNA's negative DT2MS)",
             o->dt);
  PetscCheck(o->particles >= 0 && o->particles <= 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-fem_mass_scaling_particles %g: expected 0 (off) to 1 (the cage's step equals the next limit, the particles' or a smaller unscaled body's)", o->particles);
  PetscCheck(!(o->dt > 0 && o->particles > 0), PETSC_COMM_WORLD, PETSC_ERR_ARG_INCOMP,
             "-fem_mass_scaling_dt %g and -fem_mass_scaling_particles %g: give one target, not both", o->dt, o->particles);
  PetscFunctionReturn(0);
}

FemMassScaleResult FemMassScale(const FemBody &body, double dt_target, double *rho_scale, double *mass)
{
  FemMassScaleResult r;
  const double rho = FemMaterialElastic(body.mat).rho;
  double dmin0 = 1e300, dmin1 = 1e300;
  for (int e = 0; e < body.ne; ++e) {
    const int *c = &body.conn[8 * e];
    double x0e[24];
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) x0e[3 * I + d] = body.X0[3 * c[I] + d];
    // The element's step as FemStableDt takes it (stiffness and masses on the reference geometry here).
    const double dt_e = Hex8StableDt(body.mat, x0e, Hex8MinRowSumMass(x0e, rho));
    dmin0 = std::min(dmin0, dt_e);
    double f = 1.0;
    if (dt_target > 0 && dt_e < dt_target && dt_e > 0) {
      // dt_e ~ sqrt(m_min): the density factor that brings it to the target
      f = (dt_target / dt_e) * (dt_target / dt_e);
      double mI[8];
      Hex8RowSumMass(x0e, rho, mI);
      for (int I = 0; I < 8; ++I) {
        mass[c[I]] += (f - 1.0) * mI[I];
        r.added_mass += (f - 1.0) * mI[I];
      }
      ++r.scaled;
      r.max_factor = std::max(r.max_factor, f);
    }
    rho_scale[e] = f;
    dmin1 = std::min(dmin1, Hex8StableDt(body.mat, x0e, Hex8MinRowSumMass(x0e, rho * f)));
  }
  r.dt_min_before = dmin0, r.dt_min_after = dmin1;
  return r;
}
