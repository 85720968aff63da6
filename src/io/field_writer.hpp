// Field output as HDF5 + XDMF that ParaView opens:
//   DIR/fields/particles_NNNNN.h5  group /particles: coords, x0, velocity,
//       stress (xx,yy,zz,xy,yz,zx), pressure, damage, density, mass, side, id,
//       and in frames written when the fragment finder ran: fragment (the
//       fragment number of each particle, -1 for the main body and every
//       particle not in a fragment; reals holding integers, like id)
//   DIR/fields/bodies_NNNNN.h5     group /<body>: coords, conn (ne x 8, VTK
//       hexahedron order), displacement, velocity, stress, eps_p
//   DIR/fields/particles.xdmf, DIR/fields/bodies.xdmf: temporal collections
// Each .h5 is written aside and renamed into place; the XDMF files are
// rewritten after each frame, so they only ever list complete frames.
#pragma once

#include <string>
#include <vector>

#include "model/model.hpp"

// Current state of one body for output (nullptr: zero / reference).
struct BodyFieldView {
  const Body *body;
  const double *x;      // [3 nn] current coordinates (nullptr: reference)
  const double *v;      // [3 nn]
  const double *stress; // [6 ne]
  const double *eps_p;  // [ne]
};

struct FieldSeries {
  std::string dir; // DIR/fields
  std::vector<double> times;
  std::vector<long long> counts; // particles in each frame
  std::vector<char> has_fragment; // frames with /particles/fragment (not kept across a restart)
};

PetscErrorCode FieldSeriesInit(FieldSeries *fs, const char output_dir[]);
// Writes one frame: the swarm's fields as they are now, and the bodies.
// fragment: per local particle (swarm order), or null.
PetscErrorCode FieldsWriteFrame(FieldSeries *fs, Model *m, const std::vector<BodyFieldView> &bodies, double time,
                                const double *fragment = nullptr);
