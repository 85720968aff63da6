// Fragment finder (SPEC.md section 4 "Damage", issue 8 item 3): pieces of
// concrete that move independently of the beam, at the end of the run and at
// -fragment_times t1,t2,...
//
// Connectivity: two particles are connected when they lie within the kernel
// support 2h of each other (current positions) and neither is broken; a
// particle is broken when it has failed (the compression failure flag) or
// its damage reached -fragment_damage (default the failure damage
// -sph_fail_damage, 0.99). Connected components by union-find; the heaviest
// is the main body (the beam), with mass-weighted mean velocity v_main.
// Another component G is a fragment when
//   |v_G - v_main| > -fragment_velocity_tol           (two or more particles)
//   |v_p - v_main| > tol and (v_p - v_main) . d > 0   (a single particle),
// d pointing from the main body to the particle: from the centroid (y, z) of
// the main body's particles in the same 2h-wide slice of x, or from the main
// body's centroid where that slice holds none. So a crushed particle driven
// into the beam by the impactor is not a fragment, debris flying off is.
//
// Why 0.5 m/s by default: the main body's particles differ from its mean
// velocity by up to the beam's own rebound and vibration velocities (of the
// order of the impact velocity, 2-4 m/s) but a piece still resting on the
// beam moves with its neighbours; 0.5 m/s is a fraction of the impact
// velocity that still separates a piece by one particle spacing (5 mm) in
// 10 ms, well within the 60 ms of a study run. Components are compared by
// their mean velocity, so a piece counts only when the whole of it moves off.
//
// DIR/fragments.csv (rank 0; .part while running, renamed when the run
// completes), one row per fragment per time, fragments numbered 1, 2, ...
// by decreasing mass at each time:
//   time_s,fragment,count,mass_kg,cx_m,cy_m,cz_m,speed_mps,rel_speed_mps
// (c: mass centroid, current positions; speed |v_G|; rel_speed |v_G - v_main|).
// A time with no fragment has no row; run.json "fragments" lists the times
// the finder ran and the fragment count at each. The field frame written at
// the same time (the last one always) holds the per-particle number in
// /particles/fragment (-1: main body or not part of a fragment).
#pragma once

#include <petscsys.h>

#include <vector>

#include "io/history_writer.hpp"
#include "model/case_options.hpp"

struct FragmentSettings {
  std::vector<double> times; // -fragment_times, s (ascending)
  double damage;             // -fragment_damage
  double velocity_tol;       // -fragment_velocity_tol, m/s
};

PetscErrorCode FragmentSettingsFromOptions(const CaseOptions *c, double fail_damage, FragmentSettings *s);

struct FragmentInfo {
  int id;          // 1, 2, ... by decreasing mass
  long long count; // particles
  double mass;     // kg
  double c[3];     // mass centroid, m
  double v[3];     // mass-weighted mean velocity, m/s
  double speed, rel_speed;
};

struct FragmentResult {
  std::vector<int> label; // per particle: fragment id, or -1
  std::vector<FragmentInfo> fragments;
  long long main_count = 0;
  double main_mass = 0, main_v[3] = {0, 0, 0};
  int components = 0;
};

// The finder on one set of particles (every particle of the run, in one
// order): x, v [3n], mass, failed, damage [n]; radius = 2h. Deterministic for
// a given order; the solver passes the particles sorted by id.
void FindFragments(int n, const double *x, const double *v, const double *mass, const double *failed, const double *damage, double radius,
                   double damage_max, double velocity_tol, FragmentResult *out);

struct FragmentRecorder {
  FragmentSettings set{};
  size_t next_index = 0;        // next of set.times to run at
  std::vector<double> ran_t;    // times the finder ran (for run.json)
  std::vector<double> ran_n;    // fragments found at each
  std::vector<double> label;    // per owned particle, as the last run left it (for the field frame)
  double label_t = -1;          // time of label
  HistoryWriter out;
};

struct Solver;
class JsonWriter;

std::vector<std::string> FragmentColumns();
PetscErrorCode FragmentRecorderSetup(Solver *s);
// True when the finder is due at the current time (a listed time reached).
bool FragmentRecorderDue(const Solver *s);
// Runs the finder now (particles gathered to rank 0), appends the rows and
// keeps the labels for a field frame at this time. On the CUDA backend the
// host arrays must be current (CUDA_NEED_FIELDS).
PetscErrorCode FragmentRecorderRun(Solver *s);
void FragmentRecorderDescribeJson(const Solver *s, JsonWriter &w);
