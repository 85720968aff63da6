// Regional energy recorder (SPEC.md section 4, issue 8 item 2): the positive
// stress work absorbed on each side of the impact point, written to
// DIR/regions.csv every -region_interval.
//
// Every concrete particle and bar-cage cell belongs to one side for the
// whole run, by its initial position: left is x < x_i. An item whose
// reference x-extent (a particle's lattice cell, a cell's nodes) straddles
// x_i is split between the sides in proportion to that extent: a stirrup
// sits under the impact point in every study case (stirrups every 100 mm
// from midspan, impact offsets multiples of 100 mm), and given whole to one
// side it would make a symmetric impact 1.3 % asymmetric (coarse elastic
// case). Particles never straddle when x_i is on a lattice cell face (every
// study case at 5 mm and 25 mm); then this is the swarm's side field. One double per item (the stress
// update's optional work accumulator, SphParticles::work, FemBody::work)
// sums its stress work over the current interval m,
//   W_q,m = sum over the steps of dt V_q mean(sigma_q) : D_q   (J),
// the same increments that make the internal energy (for particles the
// mid-step effective stress and the current volume m / rho, for cells the
// cell's mid-step stress and volume). At the end of the interval
//   dE_side,m = sum over q on the side of max(W_q,m, 0),  W_q = 0,
// and E_side = sum_m dE_side,m. (SPEC.md writes V_q as the initial volume;
// W_q uses the current one, which makes sum_q W_q the internal energy of the
// concrete and the cage exactly; the two differ by the volume strain.)
//
// n is the shorter-span side, a_n = min(x_i - x_L, x_R - x_i); when both
// spans are equal (e = 0) n is the right side (the side of a positive
// -impact_offset, to which every eccentric case shifts the impact point).
// Ebar = E / a. The clamp counts every loading of an item and none of its
// unloadings: where items vibrate elastically over several intervals (the
// default interval, 10 us, splits the beam's through-depth wave periods) E
// exceeds the stored and dissipated energy (the coarse elastic impact: E
// about three times the net work at 2 ms). run.json "regions" also gives
// the net stress work per side (W_net_left_J, W_net_right_J, no clamp).
//
// DIR/regions.csv (rank 0; .part while running, renamed when the run
// completes; rows up to a checkpoint kept at a restart), one row per interval:
//   time_s,E_left_J,E_right_J,E_n_J,E_f_J,Ebar_n_J_per_m,Ebar_f_J_per_m
// (cumulative, first row at t = 0). run.json "regions" gives x_i, x_L, x_R,
// a_n, a_f (m) and near_side ("left"/"right").
#pragma once

#include <petscsys.h>

#include <string>
#include <vector>

#include "io/history_writer.hpp"
#include "model/case_options.hpp"

struct RegionRecorder {
  double interval = 0; // -region_interval, s (0: recorder off)
  bool on = false;
  double particle_dx = 0;        // x-extent of a particle's lattice cell, m
  std::vector<double> cell_left; // [ne of the cage] part of each cage cell left of x_i
  double x_i = 0, x_L = 0, x_R = 0, a_n = 0, a_f = 0;
  int near = 1;              // 0: the left side is the shorter span, 1: the right
  double E[2] = {0.0, 0.0};     // cumulative positive work, left and right, J (global)
  double W_net[2] = {0.0, 0.0}; // cumulative net stress work (no clamp), J (global)
  double next = 0, last_t = -1;
  HistoryWriter out;
};

// Reads -region_interval (default -history_interval).
PetscErrorCode RegionIntervalFromOptions(const CaseOptions *c, double *interval);

// Sums max(w_q, 0) of particles 0..n-1 into dE[0] (left) and dE[1] (right),
// split by the part of each particle's lattice cell [x0 - dx/2, x0 + dx/2]
// left of x_i, and w_q itself into net (when not null); zeroes w.
void RegionTakeWork(int n, double *w, const double *x0, double dx, double x_i, double dE[2], double net[2] = nullptr);
// The same for cells with their left parts given.
void RegionTakeWorkCells(int n, double *w, const double *left, double dE[2], double net[2] = nullptr);

struct Solver;
class JsonWriter;

std::vector<std::string> RegionColumns();
// Options, sides, n/f (SolverCreate).
PetscErrorCode RegionRecorderSetup(Solver *s);
// One row: takes the work of the interval from every item (MPI-reduced).
PetscErrorCode RegionRecorderRecord(Solver *s);
void RegionRecorderDescribeJson(const Solver *s, JsonWriter &w);
