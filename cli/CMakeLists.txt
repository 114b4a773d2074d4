add_subdirectory(api)
if(CSGEN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

set(CSGEN_CLI_SOURCES
  main.cpp
  common.cpp
  cmd_classify.cpp
  cmd_hypothesize.cpp
  cmd_certify.cpp
  cmd_transition.cpp
  cmd_generate.cpp
  cmd_verify.cpp
  cmd_render.cpp
  cmd_report.cpp
  cmd_validate.cpp
)
# The commands are compiled once, for both executables.
add_library(csgen_cli_commands OBJECT ${CSGEN_CLI_SOURCES})
target_link_libraries(csgen_cli_commands PRIVATE csgen_api CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(csgen $<TARGET_OBJECTS:csgen_cli_commands> no_farm.cpp)
target_link_libraries(csgen PRIVATE csgen_api CLI11::CLI11 nlohmann_json::nlohmann_json ${CSGEN_JEMALLOC})
set_target_properties(csgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# csgen-mpi: the same commands, `generate --mpi` over MPI ranks (issue 17).
# The plain csgen never links MPI.
if(CSGEN_MPI)
  add_executable(csgen-mpi $<TARGET_OBJECTS:csgen_cli_commands> mpi_farm.cpp)
  target_link_libraries(csgen-mpi PRIVATE csgen_api CLI11::CLI11 nlohmann_json::nlohmann_json MPI::MPI_CXX ${CSGEN_JEMALLOC})
  set_target_properties(csgen-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
