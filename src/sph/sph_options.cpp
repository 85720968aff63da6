#include "sph/sph_options.hpp"

#include <cmath>
#include <cstring>

static const char *const SphKernelNames[] = {"wendland", "cubic", "SphKernelType", "SPH_KERNEL_", nullptr};
static const char *const SphMomentumNames[] = {"symmetric", "corrected", "SphMomentumForm", "SPH_MOMENTUM_", nullptr};
static const char *const SphAvSwitchNames[] = {"none", "balsara", "SphAvSwitch", "SPH_AV_SWITCH_", nullptr};

PetscErrorCode SphOptionsFromOptions(PetscOptionItems *PetscOptionsObject, SphOptions *o)
{
  PetscInt kernel = SPH_KERNEL_WENDLAND_C2, form = SPH_MOMENTUM_CORRECTED, av_switch = SPH_AV_SWITCH_NONE;
  SphSettings *s = &o->set;
  PetscFunctionBeginUser;
  std::memset(o, 0, sizeof(*o));
  o->spacing = 0.005, o->h_factor = 1.3;
  o->cfl = 0.4; // particles: h/(c+|v|) with a margin for the Wendland kernel's support of 2h
  // Neighbour-list skin: results do not depend on it (listed pairs beyond 2h
  // add exact zeros), only the cost does. The host passes pay for every
  // listed pair at each step and a rebuild takes about three steps, so a thin
  // skin pays (rebuilt every few hundred steps at 2 m/s); the CUDA backend
  // keeps the wider skin (its rebuilds also redo the contact search on the host).
  o->skin = SphSkinFactor(*o, false);
  // Monaghan (1992) artificial viscosity with his standard alpha = 1, beta = 2.
  s->av_alpha = 1.0;
  s->av_beta = 2.0;
  // Artificial stress of Gray, Monaghan & Swift (2001): epsilon = 0.3, n = 4.
  s->as_eps = 0.3;
  s->as_n = 4.0;
  s->fail_damage = 0.99;
  // Crack band of the softening (the length the CSCM regularises its
  // fracture energy over): two spacings, the width SPH cracks are measured to
  // localise into. An RC tie cracks in bands two particle layers wide at 20,
  // 10 and 7.5 mm, and so does the quasi-static beam at 25 mm (layer-mean
  // damage > 0.5; docs/VERIFICATION.md, rungs 2 and 3). With one spacing each
  // crack dissipated about twice G_f, and the beam's tension zone softened as
  // a diffuse fan that carried stress past the bars' yield (rung 3: k_sec and
  // P_y +29 % and +22 %, against +17.5 % and +15.7 % with two).
  s->crack_band = 2.0;
  PetscOptionsHeadBegin(PetscOptionsObject, "SPH concrete particles");
  PetscCall(PetscOptionsReal("-sph_spacing", "SPH particle spacing for the concrete (m)", "", o->spacing, &o->spacing, nullptr));
  PetscCall(PetscOptionsReal("-sph_h_factor", "Smoothing length / particle spacing", "", o->h_factor, &o->h_factor, nullptr));
  PetscCall(PetscOptionsReal("-sph_cfl", "Safety factor on the particle stable step h/(c+|v|)", "", o->cfl, &o->cfl, nullptr));
  PetscCall(PetscOptionsReal("-sph_skin", "Neighbour-list skin / particle spacing (default 0.15 on the host, 0.3 with -backend cuda)", "",
                             o->skin, &o->skin, &o->skin_set));
  PetscCall(PetscOptionsEList("-sph_kernel", "SPH kernel", "", SphKernelNames, 2, SphKernelNames[kernel], &kernel, nullptr));
  PetscCall(PetscOptionsEList("-sph_momentum", "Stress term of the momentum equation", "", SphMomentumNames, 2, SphMomentumNames[form],
                              &form, nullptr));
  PetscCall(PetscOptionsReal("-sph_av_alpha", "Monaghan artificial viscosity, linear coefficient", "", s->av_alpha, &s->av_alpha, nullptr));
  PetscCall(PetscOptionsReal("-sph_av_beta", "Monaghan artificial viscosity, quadratic coefficient", "", s->av_beta, &s->av_beta, nullptr));
  // Balsara (1995, J. Comput. Phys. 121, 357): the viscosity of each pair times
  // (f_i + f_j)/2, f = |div v| / (|div v| + |curl v| + 1e-4 c/h), so that it acts
  // in compression and not in shear or rotation (sph_pair_kern.hpp).
  PetscCall(PetscOptionsEList("-sph_av_switch",
                              "Artificial-viscosity switch: none (Monaghan's Pi everywhere) or balsara (Pi x (f_i + f_j)/2, "
                              "f = |div v|/(|div v| + |curl v| + 1e-4 c/h), Balsara 1995)",
                              "", SphAvSwitchNames, 2, SphAvSwitchNames[av_switch], &av_switch, nullptr));
  PetscCall(PetscOptionsReal("-sph_as_eps", "Artificial stress factor (0: off)", "", s->as_eps, &s->as_eps, nullptr));
  PetscCall(PetscOptionsReal("-sph_as_n", "Artificial stress exponent", "", s->as_n, &s->as_n, nullptr));
  PetscCall(PetscOptionsReal("-sph_fail_damage", "Damage at which a particle is failed (compression only)", "", s->fail_damage,
                             &s->fail_damage, nullptr));
  PetscCall(PetscOptionsReal("-sph_crack_band", "Crack-band width of the concrete's fracture-energy regularisation / particle spacing",
                             "", s->crack_band, &s->crack_band, nullptr));
  PetscOptionsHeadEnd();
  s->kernel = (int)kernel;
  s->momentum_form = (int)form;
  s->av_switch = (int)av_switch;
  s->spacing = o->spacing;
  s->h = o->h_factor * o->spacing;
  PetscCheck(o->spacing > 0 && std::isfinite(o->spacing), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-sph_spacing %g: expected a positive value",
             o->spacing);
  PetscCheck(o->h_factor >= 1.0 && o->h_factor <= 2.0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-sph_h_factor %g: expected 1.0..2.0 (h = factor x spacing)", o->h_factor);
  PetscCheck(o->cfl > 0 && o->cfl <= 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-sph_cfl %g: expected 0 < sph_cfl <= 1", o->cfl);
  PetscCheck(o->skin >= 0 && o->skin <= 2, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-sph_skin %g: expected 0..2", o->skin);
  PetscCheck(s->crack_band > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-sph_crack_band %g: expected > 0", s->crack_band);
  PetscCheck(s->av_alpha >= 0 && s->av_beta >= 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-sph_av_alpha/-sph_av_beta: expected >= 0");
  PetscCheck(s->as_eps >= 0 && s->as_eps < 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-sph_as_eps %g: expected 0 <= eps < 1",
             s->as_eps);
  PetscCheck(s->fail_damage > 0 && s->fail_damage <= 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-sph_fail_damage %g: expected 0 < d <= 1", s->fail_damage);
  PetscFunctionReturn(0);
}

double SphSkinFactor(const SphOptions &o, bool cuda) { return o.skin_set ? o.skin : cuda ? 0.3 : 0.15; }
