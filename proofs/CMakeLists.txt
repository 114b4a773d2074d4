# proofs/: the independent checker. It depends on kernel/ only (DESIGN.md §2):
# exact numbers, MPFI intervals, scene reading. It must not see topology/,
# motion/ or graph/ headers; the check below fails the configure step if a
# link dependency on them is ever added.
find_package(Threads REQUIRED)
add_library(csgen_proofs
  src/poly.cpp
  src/model.cpp
  src/krawczyk.cpp
  src/graph_file.cpp
  src/verify.cpp
  src/views.cpp
  src/validation_file.cpp
)
csgen_install_module(csgen_proofs proofs)
target_include_directories(csgen_proofs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(csgen_proofs PUBLIC csgen_kernel PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

get_target_property(_proofs_links csgen_proofs LINK_LIBRARIES)
foreach(_forbidden csgen_topology csgen_motion csgen_graph)
  if(_forbidden IN_LIST _proofs_links)
    message(FATAL_ERROR "proofs/ must depend on kernel/ only, not ${_forbidden}")
  endif()
endforeach()
