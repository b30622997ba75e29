neckdyn_area(output SOURCES src/output/file.cpp src/output/writers.cpp src/output/neck_outputs.cpp src/output/lsdyna_ascii.cpp src/output/d3plot.cpp DEPENDS model solver)
