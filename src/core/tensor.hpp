// Small fixed-size tensor helpers on plain arrays, usable on host and device.
//
// Conventions used everywhere in rcimpact:
//  * vectors are double[3];
//  * symmetric tensors (stress, strain, strain rate) are double[6] in the
//    order  [xx, yy, zz, xy, yz, zx]  with TENSOR components (a strain
//    increment carries eps_xy, not the engineering gamma_xy = 2 eps_xy);
//  * full 3x3 matrices are double[9], row major: a[3*i + j];
//  * spin (antisymmetric W = (L - L^T)/2) is double[3] = [W_xy, W_yz, W_zx];
//  * stress is Cauchy, tension positive, in Pa.
#pragma once

#include <math.h>

#include "core/hostdevice.hpp"

enum { SXX = 0, SYY = 1, SZZ = 2, SXY = 3, SYZ = 4, SZX = 5 };

RC_HDI double Vec3Dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
RC_HDI double Vec3Norm(const double a[3]) { return sqrt(Vec3Dot(a, a)); }
RC_HDI void Vec3Cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
RC_HDI void Vec3Sub(const double a[3], const double b[3], double c[3])
{
  c[0] = a[0] - b[0];
  c[1] = a[1] - b[1];
  c[2] = a[2] - b[2];
}

RC_HDI double Sym6Trace(const double s[6]) { return s[SXX] + s[SYY] + s[SZZ]; }

// Full contraction a:b of two symmetric tensors (shear terms count twice).
RC_HDI double Sym6Ddot(const double a[6], const double b[6])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
}

// Deviator d = s - tr(s)/3 I.
RC_HDI void Sym6Dev(const double s[6], double d[6])
{
  const double m = Sym6Trace(s) / 3.0;
  d[0] = s[0] - m;
  d[1] = s[1] - m;
  d[2] = s[2] - m;
  d[3] = s[3];
  d[4] = s[4];
  d[5] = s[5];
}

// Second invariant of the deviator, J2 = 1/2 s:s.
RC_HDI double Sym6J2(const double s[6])
{
  double d[6];
  Sym6Dev(s, d);
  return 0.5 * Sym6Ddot(d, d);
}

// Determinant of a symmetric tensor (J3 when applied to a deviator).
RC_HDI double Sym6Det(const double s[6])
{
  return s[SXX] * (s[SYY] * s[SZZ] - s[SYZ] * s[SYZ]) - s[SXY] * (s[SXY] * s[SZZ] - s[SYZ] * s[SZX]) +
         s[SZX] * (s[SXY] * s[SYZ] - s[SYY] * s[SZX]);
}

RC_HDI void Sym6ToMat3(const double s[6], double a[9])
{
  a[0] = s[SXX], a[1] = s[SXY], a[2] = s[SZX];
  a[3] = s[SXY], a[4] = s[SYY], a[5] = s[SYZ];
  a[6] = s[SZX], a[7] = s[SYZ], a[8] = s[SZZ];
}

// Symmetric and antisymmetric parts of a velocity gradient L (row major,
// L[3*i+j] = d v_i / d x_j): rate of deformation D and spin W.
RC_HDI void Mat3SymSkew(const double L[9], double D[6], double W[3])
{
  D[SXX] = L[0];
  D[SYY] = L[4];
  D[SZZ] = L[8];
  D[SXY] = 0.5 * (L[1] + L[3]);
  D[SYZ] = 0.5 * (L[5] + L[7]);
  D[SZX] = 0.5 * (L[2] + L[6]);
  W[0] = 0.5 * (L[1] - L[3]); // W_xy
  W[1] = 0.5 * (L[5] - L[7]); // W_yz
  W[2] = 0.5 * (L[6] - L[2]); // W_zx
}

RC_HDI double Mat3Det(const double a[9])
{
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) + a[2] * (a[3] * a[7] - a[4] * a[6]);
}

// Inverse of a 3x3 matrix; returns the determinant (0 means singular, inv set to 0).
RC_HDI double Mat3Inverse(const double a[9], double inv[9])
{
  const double det = Mat3Det(a);
  if (det == 0.0) {
    for (int k = 0; k < 9; ++k) inv[k] = 0.0;
    return 0.0;
  }
  const double r = 1.0 / det;
  inv[0] = (a[4] * a[8] - a[5] * a[7]) * r;
  inv[1] = (a[2] * a[7] - a[1] * a[8]) * r;
  inv[2] = (a[1] * a[5] - a[2] * a[4]) * r;
  inv[3] = (a[5] * a[6] - a[3] * a[8]) * r;
  inv[4] = (a[0] * a[8] - a[2] * a[6]) * r;
  inv[5] = (a[2] * a[3] - a[0] * a[5]) * r;
  inv[6] = (a[3] * a[7] - a[4] * a[6]) * r;
  inv[7] = (a[1] * a[6] - a[0] * a[7]) * r;
  inv[8] = (a[0] * a[4] - a[1] * a[3]) * r;
  return det;
}

RC_HDI void Mat3Mul(const double a[9], const double b[9], double c[9])
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

// Jaumann objective update of a symmetric tensor over dt:
//   s <- s + dt (W s - s W)   with W the spin (W_xy, W_yz, W_zx).
// The same rotation is applied to the stress and to every tensor a material
// keeps in its history, so that a rigid rotation leaves invariants unchanged.
RC_HDI void Sym6JaumannRotate(double s[6], const double W[3], double dt)
{
  // Full skew matrix: W01 = W_xy, W12 = W_yz, W20 = W_zx.
  const double w01 = W[0], w12 = W[1], w20 = W[2];
  const double a[9] = {0.0, w01, -w20, -w01, 0.0, w12, w20, -w12, 0.0};
  double S[9], WS[9];
  Sym6ToMat3(s, S);
  Mat3Mul(a, S, WS);
  // W S - S W = W S + (W S)^T since S W = -(W S)^T for skew W and symmetric S.
  s[SXX] += dt * (2.0 * WS[0]);
  s[SYY] += dt * (2.0 * WS[4]);
  s[SZZ] += dt * (2.0 * WS[8]);
  s[SXY] += dt * (WS[1] + WS[3]);
  s[SYZ] += dt * (WS[5] + WS[7]);
  s[SZX] += dt * (WS[2] + WS[6]);
}

// Eigenvalues of a symmetric tensor, ascending (analytic, trigonometric form).
RC_HDI void Sym6Eigenvalues(const double s[6], double ev[3])
{
  const double p1 = s[SXY] * s[SXY] + s[SYZ] * s[SYZ] + s[SZX] * s[SZX];
  const double q = Sym6Trace(s) / 3.0;
  if (p1 <= 1e-30 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) || p1 == 0.0) {
    double a = s[0], b = s[1], c = s[2], t;
    if (a > b) t = a, a = b, b = t;
    if (b > c) t = b, b = c, c = t;
    if (a > b) t = a, a = b, b = t;
    ev[0] = a, ev[1] = b, ev[2] = c;
    return;
  }
  const double p2 = (s[0] - q) * (s[0] - q) + (s[1] - q) * (s[1] - q) + (s[2] - q) * (s[2] - q) + 2.0 * p1;
  const double p = sqrt(p2 / 6.0), ip = 1.0 / p;
  double B[6] = {(s[0] - q) * ip, (s[1] - q) * ip, (s[2] - q) * ip, s[3] * ip, s[4] * ip, s[5] * ip};
  double r = 0.5 * Sym6Det(B);
  if (r < -1.0) r = -1.0;
  if (r > 1.0) r = 1.0;
  const double phi = acos(r) / 3.0;
  // cos(phi + 2 pi/3) = -cos(phi)/2 - sin(phi) sqrt(3)/2: one sincos instead of two cos
  // (both terms well conditioned for phi in [0, pi/3]; the same to round-off)
  const double cn = cos(phi), sn = sin(phi);
  const double e_max = q + 2.0 * p * cn;
  const double e_min = q - p * (cn + 1.7320508075688772935 * sn);
  ev[2] = e_max;
  ev[0] = e_min;
  ev[1] = 3.0 * q - e_max - e_min;
}

RC_HDI bool IsFinite(double x) { return x - x == 0.0; }
