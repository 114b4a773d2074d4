find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(csgen_motion
  src/polynomial.cpp
  src/constraint_system.cpp
  src/newton.cpp
  src/krawczyk.cpp
  src/box_classification.cpp
  src/state_certificate.cpp
  src/certificate_json.cpp
  src/path_system.cpp
  src/pc_change.cpp
  src/tracking.cpp
  src/parametric_krawczyk.cpp
  src/transition.cpp
  src/path_certification.cpp
  src/path_candidates.cpp
  src/compliant_join.cpp
  src/search_variants.cpp
)
csgen_install_module(csgen_motion motion)
# Eigen and CGAL stay private: only newton.cpp/krawczyk.cpp and the interval
# translation units include them.
target_link_libraries(csgen_motion PUBLIC csgen_topology PRIVATE Eigen3::Eigen CGAL::CGAL nlohmann_json::nlohmann_json)
