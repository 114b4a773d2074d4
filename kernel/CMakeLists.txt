add_library(csgen_kernel
  src/rational.cpp
  src/interval.cpp
  src/mpfi_interval.cpp
  src/scene.cpp
  src/scene_io.cpp
  src/configuration.cpp
  src/exact_signs.cpp
  src/predicate_stats.cpp
)
target_include_directories(csgen_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# CGAL is used privately (interval filter); public headers include only GMP/MPFI.
target_link_libraries(csgen_kernel
  PUBLIC ${MPFI_LIB} ${MPFR_LIB} ${GMPXX_LIB} ${GMP_LIB}
  PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json)
