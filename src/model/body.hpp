// A Hex8 body of the model (bar cage, impactor, support, hold-down): its mesh
// as a DMPlex (labels "contact_surface" on boundary faces and "fixed" on held
// vertices) plus the plain arrays the FEM kernels work on.
#pragma once

#include <petscdmplex.h>

#include <string>
#include <vector>

#include "fem/fem_body.hpp"
#include "model/hex_mesh.hpp"

enum BodyKind : int { BODY_CAGE = 0, BODY_IMPACTOR = 1, BODY_SUPPORT = 2, BODY_HOLD_DOWN = 3 };

// Options prefix of a body kind's own contact parameters ("support_" reads
// -support_contact_friction, ...; each defaults to the shared -contact_*
// option); the cage has no contact (null).
inline const char *BodyContactPrefix(int kind)
{
  return kind == BODY_IMPACTOR ? "impactor_" : kind == BODY_SUPPORT ? "support_" : kind == BODY_HOLD_DOWN ? "hold_down_" : nullptr;
}
extern const char *const BodyKindNames[];

// Parts of the bar cage (per cell).
enum CagePart : int { CAGE_TENSION_BAR = 0, CAGE_COMPRESSION_BAR = 1, CAGE_STIRRUP = 2 };

struct Body {
  std::string name;
  int kind = BODY_CAGE;
  HexMesh mesh; // reference configuration
  DM plex = nullptr;
  FemMaterial mat{};
  std::vector<int> fixed;       // [nn] FEM_FIX_* bits
  std::vector<double> mass;     // [nn] lumped mass, kg (physical: the solver's inertial copy adds any mass scaling)
  // Mass scaling (fem/fem_mass_scaling.hpp, set when the run starts): each
  // cell's density factor (empty: none), the cells scaled and the mass added, kg.
  std::vector<double> rho_scale;
  int scaled_cells = 0;
  double added_mass = 0;
  std::vector<double> vol0;     // [ne] reference volume, m^3
  std::vector<double> cell_x0;  // [3 ne] reference centroid, m
  std::vector<int> cell_side;   // [ne] -1 left of the impact point, +1 right
  std::vector<int> cell_part;   // [ne] CagePart (cage only)
  std::vector<double> node_tangent;   // [3 nn] bar axis direction (cage only)
  std::vector<double> node_bond_area; // [nn] tributary bar-surface area for bond, m^2 (cage only)
  std::vector<double> node_bar_diameter; // [nn] diameter of the bar the node belongs to (cage only)
  // Prescribed motion (the pulled bar ends of a tie or pull-out specimen):
  // empty, or [nn] with -1 for a free node and g >= 0 for a node that moves
  // at the velocity of pull group g (Model::pull_velocity); such nodes are
  // also fixed (FEM_FIX_X | FEM_FIX_Y | FEM_FIX_Z).
  std::vector<int> pull_group;
  double total_mass = 0, total_volume = 0;
  double min_corner_jacobian = 0; // worst cell quality (ratio, > 0 for a valid mesh)
  double placement_dz = 0;        // m: z shift that closed its initial contact gap to the beam (model.cpp)
};

// Volumes, centroids, side flags, lumped masses (from mat.elastic.rho); errors
// naming the body and cell if a cell is inverted or degenerate.
PetscErrorCode BodyFinalize(Body *b, double x_impact);
// Creates b->plex from b->mesh on rank 0 (bodies are small and replicated in
// the solver's arrays) with the contact_surface and fixed labels.
PetscErrorCode BodyCreatePlex(Body *b);
// Reads a Gmsh mesh of hexahedra into a HexMesh (DMPlexCreateFromFile); errors
// if the file is missing or holds other cells.
PetscErrorCode HexMeshFromGmsh(const char file[], const char option[], HexMesh *m);
// Errors naming `what` (an option and file, or a body) and the first cell that is inverted or degenerate.
PetscErrorCode HexMeshCheck(const HexMesh &m, const char what[]);
PetscErrorCode BodyDestroy(Body *b);
