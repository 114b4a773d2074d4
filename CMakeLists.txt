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

# Sanitizer builds (off by default; the default build needs neither clang nor
# a sanitizer runtime):
#  - CSGEN_SANITIZE (`make sanitize`, any compiler): everything with ASan and
#    UBSan, stopping at the first report (-fno-sanitize-recover=all);
#  - CSGEN_FUZZ (`make fuzz`, clang 16 or later): the libraries instrumented for
#    libFuzzer with ASan and UBSan, and the fuzz targets in fuzz/ linked with
#    libFuzzer (fuzz/README.md).
option(CSGEN_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CSGEN_FUZZ "Build the libFuzzer targets in fuzz/ (clang 16 or later)" OFF)
if(CSGEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CSGEN_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-16; the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(CSGEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(PkgConfig REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# jemalloc for the executables (csgen, tests, benchmarks): the search and the
# certification allocate many small vectors and Eigen matrices on two
# threads, and glibc's malloc/free were 28 % of a paper run's profile;
# measured 15 % less wall time (docs/performance.md). Libraries link no
# allocator: a program using them keeps its own.
# (Not under a sanitizer: ASan brings its own allocator.)
if(NOT CSGEN_SANITIZE AND NOT CSGEN_FUZZ)
  find_library(CSGEN_JEMALLOC NAMES jemalloc)
endif()
if(CSGEN_SANITIZE OR CSGEN_FUZZ)
  message(STATUS "csgen: a sanitizer build, executables use the sanitizer's allocator (no jemalloc)")
  set(CSGEN_JEMALLOC "")
elseif(CSGEN_JEMALLOC)
  message(STATUS "csgen: executables link ${CSGEN_JEMALLOC}")
else()
  message(STATUS "csgen: jemalloc not found (libjemalloc-dev), executables use the system allocator")
  set(CSGEN_JEMALLOC "")
endif()

# Python: Debian's system interpreter (/usr/bin/python3), not another one
# that happens to be first on the PATH (pyenv, conda): the module is built
# against its headers (python3-dev) and tested with its pytest.
# csgen-mpi (generate --mpi over MPI ranks): on when MPI (Open MPI:
# libopenmpi-dev) is found; the plain csgen and `make test` never need it.
find_package(MPI COMPONENTS CXX QUIET)
option(CSGEN_MPI "Build csgen-mpi (generate --mpi over MPI ranks)" ${MPI_CXX_FOUND})
if(CSGEN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_program(CSGEN_MPIEXEC NAMES mpirun mpiexec)
  message(STATUS "csgen: csgen-mpi with MPI ${MPI_CXX_VERSION} (${CSGEN_MPIEXEC})")
else()
  message(STATUS "csgen: MPI not found (libopenmpi-dev) or CSGEN_MPI=OFF: no csgen-mpi")
endif()

option(CSGEN_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(CSGEN_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# GMP, MPFR, MPFI and zstd ship no CMake configuration on Debian: imported
# targets csgen::gmp, csgen::gmpxx, csgen::mpfr, csgen::mpfi, csgen::zstd, made by one snippet
# that the build includes and the installed package config includes again.
set(CSGEN_DEPENDENCIES_FILE ${CMAKE_BINARY_DIR}/csgenDependencies.cmake)
file(WRITE ${CSGEN_DEPENDENCIES_FILE} [=[
# csgen's dependencies without a CMake configuration of their own.
foreach(_csgen_lib IN ITEMS gmp gmpxx mpfr mpfi zstd)
  if(NOT TARGET csgen::${_csgen_lib})
    find_library(CSGEN_${_csgen_lib}_LIBRARY NAMES ${_csgen_lib} REQUIRED)
    add_library(csgen::${_csgen_lib} UNKNOWN IMPORTED)
    set_target_properties(csgen::${_csgen_lib} PROPERTIES IMPORTED_LOCATION "${CSGEN_${_csgen_lib}_LIBRARY}")
  endif()
endforeach()
]=])
include(${CSGEN_DEPENDENCIES_FILE})

# Each module library is installed and exported as csgen::<module>; the
# facade (cli/api, <csgen/csgen.h>) as csgen::csgen.
# (A third argument names another export set: csgen::testing, which needs
# RapidCheck, is csgenTestingTargets, loaded only where RapidCheck is found.)
function(csgen_install_module target export_name)
  set(export_set csgenTargets)
  if(ARGC GREATER 2)
    set(export_set ${ARGV2})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  add_library(csgen::${export_name} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${target} EXPORT ${export_set} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
                                                LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(kernel)
add_subdirectory(proofs)
add_subdirectory(topology)
add_subdirectory(motion)
add_subdirectory(graph)
add_subdirectory(cli)

# The package: find_package(csgen) finds the exported targets and, through
# find_dependency, what they link (CGAL, Eigen, nlohmann-json, threads, and
# the GMP family above).
set(CSGEN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/csgen)
install(EXPORT csgenTargets NAMESPACE csgen:: DESTINATION ${CSGEN_CMAKE_DIR})
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/csgenConfig.cmake CONTENT [=[
# csgen @PROJECT_VERSION@: certified contact state graphs (find_package(csgen)).
# Targets: csgen::csgen (the facade <csgen/csgen.h> and every module),
# csgen::kernel, csgen::topology, csgen::motion, csgen::graph, csgen::proofs,
# and csgen::testing (<csgen/testing/generators.h>) where RapidCheck is found.
include(CMakeFindDependencyMacro)
find_dependency(CGAL)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(nlohmann_json 3)
find_dependency(Threads)
include("${CMAKE_CURRENT_LIST_DIR}/csgenDependencies.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/csgenTargets.cmake")
# csgen::testing (RapidCheck generators for property tests) where RapidCheck is.
find_package(rapidcheck QUIET)
if(rapidcheck_FOUND AND EXISTS "${CMAKE_CURRENT_LIST_DIR}/csgenTestingTargets.cmake")
  include("${CMAKE_CURRENT_LIST_DIR}/csgenTestingTargets.cmake")
endif()
]=] @ONLY)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/csgenConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/csgenConfig.cmake ${CMAKE_BINARY_DIR}/csgenConfigVersion.cmake
              ${CSGEN_DEPENDENCIES_FILE} DESTINATION ${CSGEN_CMAKE_DIR})
install(TARGETS csgen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(CSGEN_MPI)
  install(TARGETS csgen-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

option(CSGEN_BUILD_BENCH "Build the benchmarks (bench/)" ON)
if(CSGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

option(CSGEN_BUILD_TESTS "Build the test suite" ON)
if(CSGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Fuzz targets (CSGEN_FUZZ) and their replay tests (with the tests).
if(CSGEN_FUZZ OR CSGEN_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
