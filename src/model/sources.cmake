neckdyn_area(model SOURCES src/model/model.cpp src/model/rigid_groups.cpp)
