cmake_minimum_required(VERSION 3.25)
project(hysim VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Hybrid and non-smooth dynamical systems: simulation and observer design")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HYSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(HYSIM_BUILD_BENCHMARKS "Build the benchmark executables" ON)
option(HYSIM_BUILD_EXAMPLES "Build the examples under examples/ and run them with ctest" ON)
option(HYSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python package (python/): on by default, off under the sanitizers (an instrumented extension
# would need the sanitizer runtime preloaded into the interpreter).
option(HYSIM_BUILD_PYTHON "Build the Python package hysim (pybind11)" ON)
# Unity builds: CMake compiles a target's sources in batches of 8 as one translation unit, so the
# Eigen and fmt templates they share are parsed and instantiated once per batch instead of once
# per file (a from-scratch build takes about a third less CPU time). Names at file scope, in
# anonymous namespaces too, must then be unique within a target. OFF compiles file by file, e.g.
# for quick rebuilds of one file or to check that every file includes what it uses.
option(HYSIM_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
set(CMAKE_UNITY_BUILD ${HYSIM_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(hysimWarnings)
include(hysimLibrary)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED)

if(HYSIM_SANITIZE)
  # -Og -g1: ASan's own advice is to optimize a little (an -O0 Eigen build under ASan runs the
  # suite several times slower), and line tables are all a sanitizer report needs; full -g
  # debug info of the Eigen templates makes the objects and links heavier for nothing.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -Og -g1)
  add_link_options(-fsanitize=address,undefined)
  # Executables linked as position-dependent: an instrumented PIE carries 1.7 million relative
  # relocations (ASan's global descriptors), and applying them was half of each process's start
  # (0.26 s against 0.14 s for `hysim list`), paid by every test process and CLI run of the suite.
  add_link_options($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
  add_compile_definitions(HYSIM_SANITIZED)
endif()

# Dependencies point into core: core <- solvers <- (models, observers, experiments) <- apps.
add_subdirectory(core)
add_subdirectory(solvers)
add_subdirectory(models)
add_subdirectory(observers)
add_subdirectory(experiments)
add_subdirectory(apps)

if(HYSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(HYSIM_BUILD_TESTS OR HYSIM_BUILD_EXAMPLES)
  enable_testing()
endif()
if(HYSIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HYSIM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HYSIM_BUILD_PYTHON AND NOT HYSIM_SANITIZE)
  add_subdirectory(python)
endif()
if(NOT HYSIM_SANITIZE)
  add_subdirectory(docs)
endif()

include(hysimPackage)
