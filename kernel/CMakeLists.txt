add_library(csgen_kernel
  src/rational.cpp
  src/interval.cpp
  src/mpfi_interval.cpp
  src/scene.cpp
  src/scene_io.cpp
  src/configuration.cpp
  src/exact_signs.cpp
  src/predicate_stats.cpp
  src/file_text.cpp
)
csgen_install_module(csgen_kernel kernel)
# CGAL (interval filter) and zstd (compressed files) are used privately;
# public headers include only GMP/MPFI.
target_link_libraries(csgen_kernel
  PUBLIC csgen::mpfi csgen::mpfr csgen::gmpxx csgen::gmp nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL csgen::zstd)
