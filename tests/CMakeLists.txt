find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# Shared helpers: constructed configurations for property tests
# (csgen::testing, support/).
add_subdirectory(support)

function(csgen_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} rapidcheck_gtest rapidcheck GTest::gtest GTest::gtest_main ${CSGEN_JEMALLOC})
  target_compile_definitions(${name} PRIVATE CSGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CSGEN_BINARY="$<TARGET_FILE:csgen>")
  # RapidCheck: enough cases to matter, a fixed seed so CI is reproducible.
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=300 seed=20261212"
                                DISCOVERY_TIMEOUT 60)
endfunction()

csgen_test(kernel_tests
  SOURCES kernel/rational_test.cpp kernel/number_types_test.cpp kernel/scene_io_test.cpp
          kernel/configuration_test.cpp kernel/predicates_test.cpp kernel/file_text_test.cpp
          kernel/first_order_form_test.cpp
  LIBS csgen_kernel CGAL::CGAL nlohmann_json::nlohmann_json)

csgen_test(topology_tests
  SOURCES topology/pc_test.cpp topology/classify_test.cpp topology/hypotheses_test.cpp
          topology/rules_test.cpp topology/unrealizable_test.cpp topology/properties_test.cpp
  LIBS csgen_testing)

csgen_test(motion_tests
  SOURCES motion/constraint_system_test.cpp motion/state_certificate_test.cpp motion/properties_test.cpp motion/transition_test.cpp
          motion/box_classification_test.cpp motion/transition_properties_test.cpp motion/parametric_krawczyk_test.cpp
  LIBS csgen_motion csgen_testing)

csgen_test(graph_tests
  SOURCES graph/graph_test.cpp graph/render_test.cpp graph/completeness_test.cpp graph/validate_test.cpp graph/farm_test.cpp
  LIBS csgen_graph csgen_proofs csgen_testing nlohmann_json::nlohmann_json)
# farm_test.cpp tests the farm's outcome codec (graph/src/farm_codec.h).
target_include_directories(graph_tests PRIVATE ${PROJECT_SOURCE_DIR}/graph/src)

csgen_test(proofs_tests
  SOURCES proofs/verify_test.cpp proofs/form_test.cpp
  LIBS csgen_proofs csgen_graph nlohmann_json::nlohmann_json)
# form_test.cpp tests the checker's own interval type (proofs/src/ival.h).
target_include_directories(proofs_tests PRIVATE ${PROJECT_SOURCE_DIR}/proofs/src)
add_dependencies(proofs_tests csgen)

# The facade alone (it compiles on its own), and the installed package used
# by a separate CMake project.
csgen_test(api_tests
  SOURCES api/facade_test.cpp
  LIBS csgen::csgen)
add_test(NAME Install.CMakeConsumer
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.CMakeConsumer PROPERTIES TIMEOUT 900)

csgen_test(cli_tests
  SOURCES cli/cli_test.cpp
  LIBS csgen_kernel nlohmann_json::nlohmann_json)
add_dependencies(cli_tests csgen)

# The Python module's own tests and the Hypothesis example (Debian's python3,
# python3-pytest, python3-hypothesis), against the module in build/python.
if(CSGEN_BUILD_PYTHON)
  set(_csgen_python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
                        "CSGEN_BINARY=$<TARGET_FILE:csgen>" "CSGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # Under CSGEN_SANITIZE the module is instrumented but python3 is not: the
  # ASan runtime has to be loaded first (LD_PRELOAD); the interpreter's own
  # allocations still held at its exit are not the module's leaks, so leak
  # detection is off for these two tests (the C++ tests keep it). libstdc++
  # is preloaded too: python3 does not link it, and ASan's __cxa_throw
  # interceptor, resolved when the runtime starts, otherwise finds no real
  # __cxa_throw ("CHECK failed: asan_interceptors.cpp:320") at the module's
  # first exception (make sanitize, 2026-12-20).
  if(CSGEN_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _csgen_libasan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE _csgen_libstdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _csgen_python_env "LD_PRELOAD=${_csgen_libasan}:${_csgen_libstdcxx}"
                                  "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
                                  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
  add_test(NAME Python.Module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/cli/python/tests)
  add_test(NAME Python.Examples COMMAND ${Python3_EXECUTABLE} -m pytest -q -s -p no:cacheprovider ${PROJECT_SOURCE_DIR}/examples/python)
  set_tests_properties(Python.Module Python.Examples PROPERTIES ENVIRONMENT "${_csgen_python_env}" TIMEOUT 900)
endif()

# The HTML report of the paper example in headless Chromium (issue 7): the
# DOM holds every state and transition picture, the screenshot is painted.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME ReportInChromium.PaperExample
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/report_in_browser.py $<TARGET_FILE:csgen>)
set_tests_properties(ReportInChromium.PaperExample PROPERTIES TIMEOUT 1800)

# csgen-mpi (issue 17): 1, 2 and 3 ranks on this machine write the file one
# process writes, apart from timing statistics, and give one process's
# verify report; bad input and a rank that dies end the run with one
# message and no graph file.
if(CSGEN_MPI)
  add_test(NAME Mpi.SameGraphFileForAnyRanks
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/same_graph_any_ranks.sh $<TARGET_FILE:csgen> $<TARGET_FILE:csgen-mpi>
                   ${CSGEN_MPIEXEC} ${PROJECT_SOURCE_DIR})
  add_test(NAME Mpi.FaultsEndTheRunWithoutAFile
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/faults.sh $<TARGET_FILE:csgen> $<TARGET_FILE:csgen-mpi>
                   ${CSGEN_MPIEXEC} ${PROJECT_SOURCE_DIR})
  add_test(NAME Mpi.VerifyGivesTheOneProcessVerdict
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/verify_any_ranks.sh $<TARGET_FILE:csgen> $<TARGET_FILE:csgen-mpi>
                   ${CSGEN_MPIEXEC} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Mpi.SameGraphFileForAnyRanks Mpi.FaultsEndTheRunWithoutAFile Mpi.VerifyGivesTheOneProcessVerdict
                       PROPERTIES TIMEOUT 900 LABELS mpi)
endif()
