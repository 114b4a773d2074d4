cmake_minimum_required(VERSION 3.20)
project(csgen VERSION 0.1.0 LANGUAGES CXX)

# csgen: certified contact state graphs between a polygon and a planar chain.
# One library per module; the dependency direction is fixed (DESIGN.md §2):
#   kernel <- topology <- motion <- graph <- cli,   proofs <- kernel only.
# Each module exposes only its own include/ directory, so a module cannot include
# a header of a module it does not link (this is how proofs/ is kept independent).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Interval arithmetic (CGAL::Interval_nt, MPFI) switches the FPU rounding mode;
# -frounding-math stops GCC from folding or reordering across those switches.
add_compile_options(-Wall -Wextra -frounding-math)

find_package(PkgConfig REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# jemalloc for the executables (csgen, tests, benchmarks): the search and the
# certification allocate many small vectors and Eigen matrices on two
# threads, and glibc's malloc/free were 28 % of a paper run's profile;
# measured 15 % less wall time (docs/performance.md). Libraries link no
# allocator: a program using them keeps its own.
find_library(CSGEN_JEMALLOC NAMES jemalloc)
if(CSGEN_JEMALLOC)
  message(STATUS "csgen: executables link ${CSGEN_JEMALLOC}")
else()
  message(STATUS "csgen: jemalloc not found (libjemalloc-dev), executables use the system allocator")
  set(CSGEN_JEMALLOC "")
endif()

find_library(GMP_LIB gmp REQUIRED)
find_library(GMPXX_LIB gmpxx REQUIRED)
find_library(MPFR_LIB mpfr REQUIRED)
find_library(MPFI_LIB mpfi REQUIRED)

add_subdirectory(kernel)
add_subdirectory(proofs)
add_subdirectory(topology)
add_subdirectory(motion)
add_subdirectory(graph)
add_subdirectory(cli)

option(CSGEN_BUILD_BENCH "Build the benchmarks (bench/)" ON)
if(CSGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

option(CSGEN_BUILD_TESTS "Build the test suite" ON)
if(CSGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
