#include "fem/fem_host.hpp"

#include "fem/hex8_kern.hpp"

int FemInternalForce(FemBody &body, double dt, double *internal_power, double *hourglass_power, int *bad_element)
{
  return FemInternalForceRange(body, 0, body.ne, dt, internal_power, hourglass_power, bad_element);
}

int FemInternalForceRange(FemBody &body, int e_begin, int e_end, double dt, double *internal_power, double *hourglass_power,
                          int *bad_element)
{
  int status = RC_STATUS_OK, bad = -1;
  double p_int = 0.0, p_hg = 0.0;
  // Without hourglass storage there is no stiffness-form memory: run without it.
  FemMaterial mat = body.mat;
  double hg_none[12] = {0};
  if (!body.hg) mat.hg_coef = 0.0;
  for (int e = e_begin; e < e_end; ++e) {
    double fe[24], pi, ph;
    const int st = FemElementForce(body, mat, e, dt, hg_none, fe, &pi, &ph); // also the regional recorder's body.work[e]
    if (st != RC_STATUS_OK) {
      status |= st;
      if (bad < 0) bad = e;
    }
    p_int += pi;
    p_hg += ph;
    const int *c = &body.conn[8 * e];
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) body.f[3 * c[I] + d] -= fe[3 * I + d];
  }
  if (internal_power) *internal_power = p_int;
  if (hourglass_power) *hourglass_power = p_hg;
  if (bad_element) *bad_element = bad;
  return status;
}

double FemStableDt(const FemBody &body, int *critical_element)
{
  const double rho = FemMaterialElastic(body.mat).rho;
  double dt_min = 1e300;
  int crit = -1;
  for (int e = 0; e < body.ne; ++e) {
    const int *c = &body.conn[8 * e];
    double xe[24], x0e[24];
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) {
        xe[3 * I + d] = body.x[3 * c[I] + d];
        x0e[3 * I + d] = body.X0[3 * c[I] + d];
      }
    // a mass-scaled element (fem_mass_scaling.hpp) with its scaled density
    const double dt = Hex8StableDt(body.mat, xe, Hex8MinRowSumMass(x0e, body.rho_scale ? rho * body.rho_scale[e] : rho));
    if (dt < dt_min) dt_min = dt, crit = e;
  }
  if (critical_element) *critical_element = crit;
  return dt_min;
}
