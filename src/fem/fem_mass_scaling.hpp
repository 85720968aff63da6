// Selective mass scaling of Hex8 elements (LS-DYNA *CONTROL_TIMESTEP with a
// negative DT2MS: "mass scaling is done if and only if it is necessary to
// meet the Courant time step size criterion", LS-DYNA Keyword User's Manual
// vol. I, *CONTROL_TIMESTEP). Each element whose stable step dt_e is below
// the target gets its density multiplied by f_e = (dt_target / dt_e)^2, so
// its step, proportional to the square root of its mass (Hex8StableDt),
// becomes the target; the added mass (f_e - 1) m_eI is lumped to its nodes
// as the element's own row sums. Elements at or above the target are left as
// they are. This is plain (isotropic) density scaling of the small elements,
// not the selective scheme of Olovsson, Simonsson & Unosson (2005, IJNME
// 63:1436-1445), which adds mass to the high-frequency modes only.
//
// What the added mass does in rcimpact (docs/VERIFICATION.md, "Mass scaling"):
// it is inertial only. The nodes move with the scaled mass (momentum and
// kinetic energy count it); their weight stays the physical one
// (FemBody::mass_phys), and the mass-form bond tie is sized with the
// physical masses and the unscaled step, so the tie stiffness is that of the
// unscaled run.
#pragma once

#include <petscsys.h>

#include "fem/fem_body.hpp"

// -fem_mass_scaling_dt and -fem_mass_scaling_particles (at most one > 0).
struct FemMassScalingOptions {
  double dt = 0;        // s: target element stable step (no safety factor), as LS-DYNA's |DT2MS|; 0 = off
  // The cage's step (after -cfl) is at least this times the next limit: the
  // particles' step (after -sph_cfl), or an unscaled body's where smaller; 0 = off.
  double particles = 0;
};
PetscErrorCode FemMassScalingFromOptions(FemMassScalingOptions *o);
inline bool FemMassScalingOn(const FemMassScalingOptions &o) { return o.dt > 0 || o.particles > 0; }

struct FemMassScaleResult {
  int scaled = 0;          // elements scaled
  double added_mass = 0;   // kg, sum over the elements of (f_e - 1) rho V_e
  double max_factor = 1;   // largest f_e
  double dt_min_before = 0, dt_min_after = 0; // s, smallest element step (reference geometry) before and after
};

// Scales the elements of `body` whose stable step, on the reference
// coordinates body.X0 with the material density, is below dt_target (s, no
// safety factor): rho_scale[e] = f_e (1 for the others, [ne]) and
// mass[n] += (f_e - 1) m_eI over the elements of node n ([nn], in/out: pass
// the physical lumped masses). dt_target <= 0 leaves everything as it is.
FemMassScaleResult FemMassScale(const FemBody &body, double dt_target, double *rho_scale, double *mass);
