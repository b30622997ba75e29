// Solid materials as values: each owns its whole point response, and every element formulation
// (one-point hexa, selective hexa, wedge; src/elements) calls it without knowing its formula.
// A solid material type M provides (docs/architecture.md, "Solid materials"):
//
//   begin_pass(dt)              per-pass factors (e.g. exp(-beta dt)), once per pass for all points
//   history_size()              doubles of history per integration point (zero-initialised)
//   kMaxHistory                 an upper bound of history_size(), for register arrays
//   elastic_lanes(PointLanes&)  instantaneous elastic isochoric PK2, energy, stretches and shear
//                               tangent on kPointLanes points
//   stress(dE, S_el, h, S)      on V = double or simd::f64x4 lanes: advances the history h of the
//                               points over the pass's step (dE: Green-strain increment, S_el:
//                               the elastic_lanes() PK2) and writes the isochoric + viscous PK2 S
//   pressure(J)                 dU/dJ (the volumetric PK2 is J pressure C^-1), on V lanes
//   wave_speed(G_t)             dilatational wave speed for the stable step, on V lanes
//   density(), bulk_modulus(), initial_shear_modulus()
//
// All of it inline (the element kernels are templates on the material, so the compiler sees one
// sequence of operations per formulation x material). The work done on a point is the
// trapezoidal integral of the returned stress over the strain increments, in the elements.
#pragma once

#include <optional>
#include <variant>

#include "neckdyn/materials/ogden.hpp"
#include "neckdyn/materials/point_lanes.hpp"
#include "neckdyn/materials/qlv.hpp"
#include "neckdyn/model/model.hpp"

namespace neckdyn {

// Every solid material the element batches can run; adding one is adding it here.
using SolidMaterial = std::variant<OgdenMaterial, QlvMaterial>;

// The solid material of a deck's material data: the alternative that has a
// make_solid_material() overload for it; empty where there is none (not a solid material).
std::optional<SolidMaterial> solid_material_of(const MaterialData& data);

// The shear tangent of the elastic response at one point C (lane 0; the other lanes identity).
template <class M>
double point_shear_tangent(const M& m, const Sym6& C) {
  PointLanes L;
  for (int l = 0; l < kPointLanes; ++l)
    for (int c = 0; c < 6; ++c) L.C[c][l] = c < 3 ? 1.0 : 0.0;
  for (int c = 0; c < 6; ++c) L.C[c][0] = C[c];
  m.elastic_lanes(L);
  return L.shear_tangent[0];
}

}  // namespace neckdyn
