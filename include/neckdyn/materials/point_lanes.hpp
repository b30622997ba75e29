// The lanes of a solid material's elastic point function: kPointLanes material points at once,
// structure of arrays (lane l of every array is one point). The element batches fill C and call
// the material's elastic_lanes(); each lane's result depends on that lane's C only. Unused lanes
// must hold a valid C (e.g. the identity). The material interface: solid_material.hpp.
#pragma once

namespace neckdyn {

inline constexpr int kPointLanes = 8;
struct PointLanes {
  alignas(64) double C[6][kPointLanes];       // input: right Cauchy-Green (Voigt), pos. definite
  alignas(64) double S[6][kPointLanes];       // output: instantaneous elastic isochoric PK2
  alignas(64) double W[kPointLanes];          // isochoric strain energy per reference volume
  alignas(64) double lambda[3][kPointLanes];  // principal stretches, descending
  alignas(64) double shear_tangent[kPointLanes];  // upper estimate of the shear stiffness
  alignas(64) double log_lambda_max[kPointLanes];  // ln lambda[0]
};

}  // namespace neckdyn
