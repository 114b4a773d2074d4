# The facade <csgen/csgen.h> (csgen::csgen): the stable entry points over
# every module, for the csgen executable and for programs using the
# installed package. Its header includes no CGAL or Eigen header.
add_library(csgen_api csgen.cpp)
csgen_install_module(csgen_api csgen)
target_link_libraries(csgen_api PUBLIC csgen_graph csgen_proofs PRIVATE nlohmann_json::nlohmann_json)
