# Fuzz targets (fuzz/README.md), one per input surface. Each source defines
# LLVMFuzzerTestOneInput and is built twice:
#  - with CSGEN_FUZZ (clang 16 or later; `make fuzz`): fuzz_<name>, linked with
#    libFuzzer (-fsanitize=fuzzer), the libraries built with
#    -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt);
#  - with the tests (any compiler; `make test`): fuzz_replay_<name>, the same
#    function under a small main (replay_main.cpp), run by ctest over the
#    seed corpus corpus/<name>/ and every input the fuzzer found,
#    regressions/<name>/ (files in a subdirectory, such as regressions/<name>/open/,
#    are kept but not replayed: findings not fixed yet).
set(_fuzz_number_sources number_reader.cpp)
set(_fuzz_number_libs csgen_kernel nlohmann_json::nlohmann_json)
set(_fuzz_scene_sources scene_reader.cpp)
set(_fuzz_scene_libs csgen_api nlohmann_json::nlohmann_json)
set(_fuzz_verify_sources graph_verify.cpp)
set(_fuzz_verify_libs csgen_proofs)
set(_fuzz_foreign_sources foreign_graph.cpp)
set(_fuzz_foreign_libs csgen_api)
set(_fuzz_cf_sources cf_parser.cpp)
set(_fuzz_cf_libs csgen_api)

foreach(name IN ITEMS number scene verify foreign cf)
  if(CSGEN_FUZZ)
    add_executable(fuzz_${name} ${_fuzz_${name}_sources})
    target_link_libraries(fuzz_${name} PRIVATE ${_fuzz_${name}_libs})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
  if(CSGEN_BUILD_TESTS)
    add_executable(fuzz_replay_${name} ${_fuzz_${name}_sources} replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${_fuzz_${name}_libs})
    set_target_properties(fuzz_replay_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_test(NAME Fuzz.Replay.${name}
             COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(Fuzz.Replay.${name} PROPERTIES TIMEOUT 120)
  endif()
endforeach()
