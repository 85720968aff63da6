// Per-item pieces of the section and regional-energy recorders, on plain
// data (host and device).
#pragma once

#include "core/hostdevice.hpp"

// Fraction of an item's extent [lo, hi] along x that lies in the slab
// [xs - w/2, xs + w/2] of a section (0 when it lies outside). With it the
// slab integral of a field is sum_q f_q V_q phi_q: exact for the undeformed
// lattice whatever its alignment with the slab (a particle stands for its
// lattice cell, a Hex8 cell for its x-extent), and continuous as items move
// (no jump when a particle crosses the slab face). When the slab faces fall
// on lattice cell faces (the default sections and width) f is 1 for the
// particles whose position lies in the slab and 0 for the others.
RC_HDI double SectionSlabFraction(double lo, double hi, double xs, double w)
{
  const double a = lo > xs - 0.5 * w ? lo : xs - 0.5 * w;
  const double b = hi < xs + 0.5 * w ? hi : xs + 0.5 * w;
  const double len = hi - lo;
  if (!(b > a) || !(len > 0.0)) return 0.0;
  return (b - a) / len;
}

// Part of an item of x-extent [lo, hi] (reference configuration) on the left
// of the impact point x_i: 1 entirely left, 0 entirely right; in between for
// an item that straddles x_i (a stirrup leg under the impactor).
RC_HDI double RegionLeftFraction(double lo, double hi, double x_i)
{
  if (!(hi > lo)) return lo < x_i ? 1.0 : 0.0;
  const double f = (x_i - lo) / (hi - lo);
  return f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
}

// Regional energy: the positive part of an item's stress work over one
// recorder interval, max(W_q, 0) (SPEC.md section 4); W_q is then reset.
RC_HDI double RegionTakePositiveWork(double *w)
{
  const double v = *w;
  *w = 0.0;
  return v > 0.0 ? v : 0.0;
}
