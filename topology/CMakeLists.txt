add_library(csgen_topology
  src/principal_contact.cpp
  src/contact_formation.cpp
  src/classify.cpp
  src/neighbours.cpp
  src/pruning_rules.cpp
  src/unrealizable.cpp
  src/hypotheses.cpp
)
csgen_install_module(csgen_topology topology)
target_link_libraries(csgen_topology PUBLIC csgen_kernel)
