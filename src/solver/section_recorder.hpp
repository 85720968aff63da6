// Section recorder (SPEC.md section 4, issue 8 item 1): the shear force V_z
// and bending moment M_y carried by the whole cross-section (concrete
// particles and bar-cage cells) at sections along the beam, every
// -section_interval, written to DIR/sections.h5.
//
// Sections: x_s = x_mid + k * -section_spacing inside the beam (0 < x_s < L),
// plus the impact point and the supports where they are not already among
// them (with the default 50 mm spacing and the study's impact offsets they
// always are).
//
// Resultants averaged over a slab of width w (-section_width) around each
// section: the section integral is the slab integral over w. For a
// continuum, with phi(x) rising linearly from 0 to 1 across the slab,
//   -(1/w) int_slab sigma dV = int phi div(sigma) dV,
// the phi-weighted internal force. Two discrete forms (-section_method):
//   force (default), for the concrete: the phi-weighted SPH internal forces
//     f_i = m_i acc_i (stress, artificial viscosity and artificial stress
//     pair terms; contact and bond forces are not internal to the concrete),
//       V_z = sum_i phi_i f_z,i
//       M_y = sum_i phi_i [(z_i - z_c) f_x,i - (x_i - x_s) f_z,i];
//     this is what the particles on either side of the slab exchange, so a
//     beam in equilibrium gives statics to round-off of the equilibrium.
//   stress, for the concrete (the brief's first form):
//       V_z = -(1/w) sum_q f_q V_q sigma_xz,q
//       M_y = -(1/w) sum_q f_q V_q (z_q - z_c) sigma_xx,q
//     with the particle stresses (failed particles: pressure only). It misses
//     the force the artificial stress carries (tension) and the lever arm of
//     the pair forces near the faces is shorter than the particles' (O(h/H)):
//     measured on the static test at 25 mm (6 particles deep), M 8-15 % and
//     V 3-7 % above statics, where the force form is within 1 %.
// The bar cage always counts by its cell stresses, the second form, with f_q
// the fraction of the cell's current x-extent inside the slab
// (SectionSlabFraction) and V_q its reference volume (for a cell inside the
// ramp this is its nodal internal force weighted by phi; the bond forces
// between the bars and the concrete are left out: their phi-weighted sum
// vanishes to first order, the Shepard stencil centred on each bar node).
// z_c is the centroid of the gross section, the beam's mid-height, moved
// with the section's mean vertical displacement (the mean of z - z0 over the
// slab's particles and cells, weighted by f_q and the reference volume), so
// the moment is taken about the deflected centroid.
//
// Sign convention: V_z is the force in +z that the material on the -x side
// of the section exerts on the +x side, i.e. for a downward load P at the
// midspan of a simply supported beam V_z = +P/2 left of the load and -P/2
// right of it; M_y is positive in sagging (bottom fibre in tension).
//
// Which items: in the force form every concrete particle (by its current
// x); for z_c, the stress form and the cage, the concrete particles and cage
// cells whose REFERENCE position lies within w/2 + (half the item's extent)
// + one particle spacing of a section (fixed lists, the same on the host and
// CUDA backends; an item that moves farther along x than a particle
// spacing, a flying fragment, is not counted there). Impactor, supports and
// hold-downs never count.
//
// Output: DIR/sections.h5 (rank 0) with
//   /time (nt) s, /x (ns) m, /V_z (nt x ns) N, /M_y (nt x ns) N m,
//   root attributes sign_convention, units, z_centroid, section_width,
//   section_spacing, section_interval, x_impact, x_support_left,
//   x_support_right, moment_axis, method, complete.
// While the run goes the rows live in memory (and in checkpoints); the file
// is written atomically at the end of a completed run. At each checkpoint
// and when a run fails, DIR/sections.h5.part holds the rows so far (attribute
// complete = 0): a failed run never leaves a sections.h5 that looks complete.
#pragma once

#include <petscsys.h>

#include <vector>

#include "model/case_options.hpp"

enum SectionMethod : int { SECTION_METHOD_FORCE = 0, SECTION_METHOD_STRESS = 1 };

struct SectionSettings {
  double spacing;  // -section_spacing, m
  double interval; // -section_interval, s (0: recorder off)
  double width;    // -section_width, m
  int method;      // -section_method (SectionMethod)
};

// Reads -section_spacing, -section_interval, -section_width, -section_method
// (defaults from the case: 0.05 m, -history_interval, 2 x -sph_spacing, force).
PetscErrorCode SectionSettingsFromOptions(const CaseOptions *c, SectionSettings *s);

struct SectionRecorder {
  SectionSettings set{};
  bool on = false;
  std::vector<double> xs;    // section positions, m (ascending)
  double z_ref = 0;          // gross-section centroid of the undeformed beam (mid-height), m
  double particle_dx = 0;    // x-extent of a particle's lattice cell, m
  double margin = 0;         // candidate margin (one particle spacing), m
  std::vector<int> particles; // candidate particles (owned, by reference x)
  std::vector<int> cells;     // candidate cage cells (by reference centroid)
  // Rows (rank 0): time [nt], V [nt * ns], M [nt * ns].
  std::vector<double> time, V, M;
  double next = 0;    // time of the next row, s
  double last_t = -1; // time of the last row, s
};

struct Solver;
class JsonWriter;

// Positions, slab and candidate lists (SolverCreate).
PetscErrorCode SectionRecorderSetup(Solver *s);
// Candidate particles among the owned ones (after the owned set changed).
void SectionRecorderMarkParticles(Solver *s);
// V_z and M_y of every section now (reduced over ranks), appended on rank 0.
// Reads x, x0, vol0 and (force form) mass, acc or (stress form) mass, rho,
// stress, failed of the particles, the cage's node x and cell stress: on the
// CUDA backend CUDA_NEED_SECTIONS brings them back.
PetscErrorCode SectionRecorderRecord(Solver *s);
// Writes DIR/sections.h5 (complete = true) or DIR/sections.h5.part, atomically (rank 0).
PetscErrorCode SectionRecorderWrite(Solver *s, bool complete);
// Recorder state as doubles for the checkpoint, and back.
void SectionRecorderPack(const SectionRecorder &r, std::vector<double> *a);
PetscErrorCode SectionRecorderUnpack(SectionRecorder *r, const std::vector<double> &a);
void SectionRecorderDescribeJson(const Solver *s, JsonWriter &w);
