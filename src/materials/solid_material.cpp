// The deck's material data to the solid material values the element batches run.
#include "neckdyn/materials/solid_material.hpp"

namespace neckdyn {

std::optional<SolidMaterial> solid_material_of(const MaterialData& data) {
  return std::visit(
      [](const auto& m) -> std::optional<SolidMaterial> {
        if constexpr (requires { make_solid_material(m); })
          return SolidMaterial(make_solid_material(m));
        else
          return std::nullopt;
      },
      data);
}

}  // namespace neckdyn
