add_library(csgen_topology
  src/principal_contact.cpp
  src/contact_formation.cpp
  src/classify.cpp
  src/neighbours.cpp
  src/pruning_rules.cpp
  src/hypotheses.cpp
)
target_include_directories(csgen_topology PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(csgen_topology PUBLIC csgen_kernel)
