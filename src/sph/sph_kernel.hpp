// SPH smoothing kernels in 3D, both with support radius 2h and unit integral.
//
//   Wendland C2 (Wendland 1995; 3D normalisation for support 2h as in
//   Dehnen & Aly 2012, MNRAS 425):
//     W = 21/(16 pi h^3) (1 - q/2)^4 (2q + 1),              q = r/h in [0, 2]
//   Cubic B-spline (Monaghan & Lattanzio 1985):
//     W = 1/(pi h^3) (1 - 3/2 q^2 + 3/4 q^3)   for q < 1
//     W = 1/(pi h^3) 1/4 (2 - q)^3             for 1 <= q < 2
//
// Gradients are returned through F(r) = (1/r) dW/dr, so that
//   grad_i W(|x_i - x_j|) = F * (x_i - x_j);
// F is finite at r = 0 for both kernels (no division by r), F <= 0.
#pragma once

#include <math.h>

#include "core/hostdevice.hpp"
#include "sph/sph_particles.hpp"

constexpr double SPH_PI = 3.14159265358979323846;

RC_HDI double SphKernelSupport(double h) { return 2.0 * h; }

// Constants of one kernel at one h, computed once per particle loop so that
// the pair loops do no division: W = cw w(q), F = cf f(q).
struct SphKernelConsts {
  int kernel;
  double hinv; // 1/h
  double cw;   // W normalisation, 1/m^3
  double cf;   // F factor, 1/m^5
};

RC_HDI SphKernelConsts SphKernelSetup(int kernel, double h)
{
  SphKernelConsts k;
  k.kernel = kernel;
  k.hinv = 1.0 / h;
  const double h3inv = k.hinv * k.hinv * k.hinv;
  if (kernel == SPH_KERNEL_CUBIC_SPLINE) {
    k.cw = h3inv / SPH_PI;
    k.cf = k.cw * k.hinv * k.hinv;
  } else {
    k.cw = 21.0 / (16.0 * SPH_PI) * h3inv;
    k.cf = -5.0 * k.cw * k.hinv * k.hinv; // dW/dr = -5 cw q t^3 / h, divided by r = q h
  }
  return k;
}

// W scaled by a constant, f = c W (c = 1 / W(spacing) in the
// artificial stress), c folded into the normalisation: cwc = c cw. Fewer
// multiplies than W * c (Wendland: t^4 (2 cwc q + cwc)); the same to round-off.
template <int KERNEL, class T>
RC_HDI void SphKernelEvalScaledV(const SphKernelConsts &k, double cwc, T r, T *f, T *F)
{
  const T q = r * k.hinv;
  if (KERNEL == SPH_KERNEL_CUBIC_SPLINE) {
    // W = cw ((2-q)_+^3 / 4 - (1-q)_+^3), the two pieces in one formula; F by
    // selects between expressions that are safe everywhere (no division by q < 1)
    const T a = 2.0 - q, b = 1.0 - q;
    const T t2 = a > 0.0 ? a : 0.0, t1 = b > 0.0 ? b : 0.0;
    *f = cwc * (0.25 * t2 * t2 * t2 - t1 * t1 * t1);
    const T qs = q > 1.0 ? q : 1.0;
    *F = q < 1.0 ? k.cf * (-3.0 + 2.25 * q) : -k.cf * 0.75 * t2 * t2 / qs;
    return;
  }
  // Wendland: 1 - q/2 and 2 cwc q + cwc straight from r (no q)
  const double hh = 0.5 * k.hinv;
  const T t0 = 1.0 - hh * r;
  const T t = t0 > 0.0 ? t0 : 0.0;
  const T t3 = t * t * t;
  *f = (t3 * t) * (r * (4.0 * cwc * hh) + cwc);
  *F = k.cf * t3;
}

// W and F together (the pair loops need both and share the powers), for a
// kernel known at compile time (the pair loops are instantiated per kernel).
// No branches (selects only): (.)_+ clamps make W = F = 0 beyond 2h, so pairs
// of the list skin cost no misprediction and the loops can be vectorised.
// T is double here and on the device; the host SIMD loops
// (sph_host_cluster.cpp) pass GCC vectors of doubles and get, lane by lane,
// the same arithmetic.
template <int KERNEL, class T>
RC_HDI void SphKernelEvalV(const SphKernelConsts &k, T r, T *W, T *F)
{
  if (KERNEL == SPH_KERNEL_CUBIC_SPLINE) {
    // SphKernelEvalScaledV's cubic branch with the kernel's own normalisation:
    // the same arithmetic
    SphKernelEvalScaledV<KERNEL, T>(k, k.cw, r, W, F);
    return;
  }
  const T q = r * k.hinv;
  const T t0 = 1.0 - 0.5 * q;
  const T t = t0 > 0.0 ? t0 : 0.0; // not fmax: gcc calls libm for it (NaN rules), spilling every register
  const T t3 = t * t * t;
  *W = k.cw * t3 * t * (2.0 * q + 1.0);
  *F = k.cf * t3;
}

template <int KERNEL>
RC_HDI void SphKernelEvalT(const SphKernelConsts &k, double r, double *W, double *F)
{
  SphKernelEvalV<KERNEL, double>(k, r, W, F);
}

RC_HDI void SphKernelEval(const SphKernelConsts &k, double r, double *W, double *F)
{
  if (k.kernel == SPH_KERNEL_CUBIC_SPLINE)
    SphKernelEvalT<SPH_KERNEL_CUBIC_SPLINE>(k, r, W, F);
  else
    SphKernelEvalT<SPH_KERNEL_WENDLAND_C2>(k, r, W, F);
}

RC_HDI void SphKernelWF(int kernel, double r, double h, double *W, double *F)
{
  const SphKernelConsts k = SphKernelSetup(kernel, h);
  SphKernelEval(k, r, W, F);
}

RC_HDI double SphKernelW(int kernel, double r, double h)
{
  double W, F;
  SphKernelWF(kernel, r, h, &W, &F);
  return W;
}

RC_HDI double SphKernelF(int kernel, double r, double h)
{
  double W, F;
  SphKernelWF(kernel, r, h, &W, &F);
  return F;
}

// grad_i W for dx = x_i - x_j.
RC_HDI void SphKernelGradW(int kernel, const double dx[3], double h, double g[3])
{
  const double F = SphKernelF(kernel, sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]), h);
  g[0] = F * dx[0];
  g[1] = F * dx[1];
  g[2] = F * dx[2];
}
