# neckdyn_bench: Google Benchmark timings of Simulation::step() and a STREAM-triad bandwidth
# probe. Built when NECKDYN_BUILD_BENCH=ON (the default); run with scripts/bench.sh.
find_package(benchmark REQUIRED)

add_executable(neckdyn_bench bench_cycle.cpp)
target_compile_options(neckdyn_bench PRIVATE ${NECKDYN_WARNINGS} ${NECKDYN_ARCH})
target_link_libraries(neckdyn_bench PRIVATE neckdyn benchmark::benchmark OpenMP::OpenMP_CXX)

# neckdyn_bench_geometry: import + mass properties of the 128 BodyParts3D surfaces, muscle meshing.
add_executable(neckdyn_bench_geometry bench_geometry.cpp)
target_compile_options(neckdyn_bench_geometry PRIVATE ${NECKDYN_WARNINGS} ${NECKDYN_ARCH})
target_compile_definitions(neckdyn_bench_geometry PRIVATE NECKDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(neckdyn_bench_geometry PRIVATE neckdyn_geometry benchmark::benchmark)

# neckdyn_bench_contact: penalty contact per contact node-cycle (search, force), docs/performance.md.
add_executable(neckdyn_bench_contact bench_contact.cpp)
target_compile_options(neckdyn_bench_contact PRIVATE ${NECKDYN_WARNINGS} ${NECKDYN_ARCH})
target_link_libraries(neckdyn_bench_contact PRIVATE neckdyn benchmark::benchmark OpenMP::OpenMP_CXX)
