add_subdirectory(api)
if(CSGEN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

add_executable(csgen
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
target_link_libraries(csgen PRIVATE csgen_api CLI11::CLI11 nlohmann_json::nlohmann_json ${CSGEN_JEMALLOC})
set_target_properties(csgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
