// Plain structure-of-arrays view of one Hex8 body (a bar cage, a support, the
// impactor) as the element, node and interface kernels see it. Built from the
// body's DMPlex mesh by the model builder; nodes and cells are numbered as in
// the DMPlex (cells first, then vertices, with the vertex offset removed).
#pragma once

#include "material/elastic.hpp"

enum FemMaterialId : int { FEM_MATERIAL_ELASTIC = 0, FEM_MATERIAL_J2 = 1 };

// J2 elastoplasticity with linear isotropic hardening (steel).
struct J2Params {
  ElasticParams elastic;
  double fy; // initial yield stress, Pa
  double Et; // tangent (hardening) modulus after yield, Pa; H = E Et/(E - Et)
  // Cowper-Symonds rate factor 1 + (rate/C)^(1/P) on the yield stress; off when cs_C <= 0.
  double cs_C; // 1/s (mild steel 40.4)
  double cs_P; // exponent (mild steel 5)
};

struct FemMaterial {
  int id; // FemMaterialId
  ElasticParams elastic; // FEM_MATERIAL_ELASTIC bodies (J2 bodies use j2.elastic for everything)
  J2Params j2;
  double hg_coef; // Flanagan-Belytschko hourglass coefficient (stiffness form)
};

// Per-dof fixity mask bits in FemBody::fixed.
enum { FEM_FIX_X = 1, FEM_FIX_Y = 2, FEM_FIX_Z = 4 };

struct FemBody {
  int nn, ne;
  const int *conn;  // [8 ne] node indices, Hex8 ordering: bottom face 0-3 counter-clockwise seen from +z, top 4-7 above them
  double *X0;       // [3 nn] reference coordinates, m
  double *x;        // [3 nn] current coordinates, m
  double *v;        // [3 nn] velocity, m/s
  double *f;        // [3 nn] force accumulator: external + interface - internal, N
  double *mass;     // [nn] lumped mass, kg
  const int *fixed; // [nn] FEM_FIX_* bits
  double *stress;   // [6 ne] Cauchy stress at the element centre, Pa
  double *eps_p;    // [ne] equivalent plastic strain (J2 bodies; may be null for elastic ones)
  double *hg;       // [12 ne] hourglass generalised forces Q_ia (stiffness form), hg[12 e + 3 a + i] for mode a, direction i, N
  double *vol0;     // [ne] reference volume, m^3
  FemMaterial mat;
  // Optional per-cell stress-work accumulator of the regional energy recorder
  // (solver/region_energy.hpp): each force evaluation adds dt times the
  // cell's stress power, J. Null = off.
  double *work = nullptr;
  // Selective mass scaling (fem_mass_scaling.hpp; null = none): the physical
  // lumped masses [nn], which carry the body's weight and size the mass-form
  // penalties, while `mass` above is the inertial (scaled) mass; and each
  // element's density factor [ne] (>= 1), which the stable step uses.
  const double *mass_phys = nullptr;
  const double *rho_scale = nullptr;
};

// A node's physical mass: its weight (gravity) and the mass-form tie (the
// inertial mass is body.mass, larger where elements are mass scaled).
inline double FemNodePhysicalMass(const FemBody &body, int n) { return body.mass_phys ? body.mass_phys[n] : body.mass[n]; }
