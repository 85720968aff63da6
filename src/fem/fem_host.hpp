// Host loops over one Hex8 body (FemBody): internal and hourglass forces with
// the stress update, and the stable time step. They call the per-element
// kernels of hex8_kern.hpp; the CUDA backend launches the same kernels.
#pragma once

#include "fem/fem_body.hpp"

// One central-difference force evaluation of a body. Call with
//   body.x = positions at t^{n+1}, body.v = velocities at t^{n+1/2},
//   dt = t^{n+1} - t^n, and stress / eps_p / hg at t^n;
// after the solver has zeroed body.f and added the interface and external
// forces (the result does not depend on that order). Updates stress, eps_p
// (J2 bodies; eps_p may be null for elastic ones) and hg to t^{n+1} and
// SUBTRACTS the internal + hourglass nodal forces from body.f. body.hg null
// runs without hourglass control; a J2 body needs body.eps_p.
//   *internal_power  sum over elements of V (sigma^n + sigma^{n+1})/2 : D, W;
//   *hourglass_power sum of (Q^n + Q^{n+1})/2 . q_dot, W;
// dt times each is that energy's increment over the step (either pointer may be null);
// when body.work is not null, each cell's dt * internal power is added to body.work[e].
// Returns RcStatus flags OR-ed over the elements; *bad_element (may be null)
// gets the first element that set a flag (inverted: volume <= 0, or NaN), else -1.
int FemInternalForce(FemBody &body, double dt, double *internal_power, double *hourglass_power, int *bad_element = nullptr);
// The same for the elements [e_begin, e_end) only (MPI: each rank its share).
int FemInternalForceRange(FemBody &body, int e_begin, int e_end, double dt, double *internal_power, double *hourglass_power,
                          int *bad_element = nullptr);

// Smallest element stable step over the body at its current coordinates
// (Hex8StableDt: 2/omega_max from an element eigenvalue bound, exact for a
// free cube; about 0.73 x smallest edge / P-wave speed for steel, nu = 0.3),
// no safety factor; *critical_element (may be null) gets its index. The
// element masses come from body.X0 and the material density (times
// body.rho_scale[e] where the body is mass scaled).
double FemStableDt(const FemBody &body, int *critical_element = nullptr);
