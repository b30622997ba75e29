cmake_minimum_required(VERSION 3.25)
project(neckdyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(NECKDYN_BUILD_TESTS "Build the tests" ON)
option(NECKDYN_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
option(NECKDYN_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(NECKDYN_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer build (-O1 -g; build-asan/, docs/testing.md)" OFF)
option(NECKDYN_FUZZ "libFuzzer target fuzz_deck for the deck reader (clang; implies NECKDYN_SANITIZE; build-fuzz/, docs/testing.md)" OFF)

# Sanitizer builds (docs/testing.md): every target of the project is instrumented; -O1 keeps the
# run times of the unit and verification labels practical, -g and frame pointers give stacks with
# lines. A UBSan finding stops the program (no recovery), so that it fails its test.
if(NECKDYN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NECKDYN_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(NECKDYN_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NECKDYN_SANITIZE)
  add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The geometry area (src/geometry): import/export, inside tests and distances, decimation.
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
find_package(meshoptimizer REQUIRED)
# SuiteSparse's CHOLMOD: the sparse Cholesky factorizations of the implicit statics
# (src/implicit). Debian's libsuitesparse-dev installs no CMake package: header and libraries.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

# Release: optimise, keep IEEE semantics (no -ffast-math) so results are reproducible.
set(NECKDYN_WARNINGS -Wall -Wextra -Wno-unused-parameter)
if(NECKDYN_NATIVE)
  set(NECKDYN_ARCH -march=native)
endif()

# One static library per area (src/<area>/sources.cmake lists its sources explicitly and the
# areas it builds on); `neckdyn` is all of them.
function(neckdyn_area name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(neckdyn_${name} STATIC ${A_SOURCES})
  target_include_directories(neckdyn_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(neckdyn_${name} PRIVATE ${NECKDYN_WARNINGS} ${NECKDYN_ARCH})
  target_link_libraries(neckdyn_${name} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
                        nlohmann_json::nlohmann_json)
  foreach(dep ${A_DEPENDS})
    target_link_libraries(neckdyn_${name} PUBLIC neckdyn_${dep})
  endforeach()
  target_compile_definitions(neckdyn_${name} PUBLIC NECKDYN_VERSION="${PROJECT_VERSION}")
endfunction()

set(NECKDYN_AREAS model deck materials rigid elements loads contact solver implicit output analysis run neck geometry)
foreach(area ${NECKDYN_AREAS})
  include(src/${area}/sources.cmake)
endforeach()
add_library(neckdyn INTERFACE)
foreach(area ${NECKDYN_AREAS})
  target_link_libraries(neckdyn INTERFACE neckdyn_${area})
endforeach()

add_executable(neckdyn-cli apps/neckdyn/main.cpp)
set_target_properties(neckdyn-cli PROPERTIES OUTPUT_NAME neckdyn)
target_compile_options(neckdyn-cli PRIVATE ${NECKDYN_WARNINGS} ${NECKDYN_ARCH})
target_link_libraries(neckdyn-cli PRIVATE neckdyn_run neckdyn_neck neckdyn_analysis neckdyn_geometry CLI11::CLI11)

if(NECKDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(NECKDYN_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(NECKDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
