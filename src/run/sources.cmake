neckdyn_area(run SOURCES src/run/run.cpp DEPENDS model deck solver implicit output analysis)
