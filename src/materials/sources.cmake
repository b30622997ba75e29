neckdyn_area(materials SOURCES src/materials/ogden.cpp src/materials/solid_material.cpp src/materials/discrete.cpp src/materials/joint6dof.cpp DEPENDS model)
