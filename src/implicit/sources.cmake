neckdyn_area(implicit SOURCES src/implicit/preload.cpp src/implicit/static_solve.cpp DEPENDS model solver)
# CHOLMOD (SuiteSparse) for the sparse direct solves of the implicit statics.
target_include_directories(neckdyn_implicit PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(neckdyn_implicit PUBLIC ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
