# The Python module `csgen` (pybind11, Debian's python3 and pybind11-dev):
# built into build/python/, installed with the package. Its tests (pytest)
# and the Hypothesis example in examples/python run through ctest.
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(csgen_python MODULE csgen_module.cpp)
target_link_libraries(csgen_python PRIVATE csgen_api nlohmann_json::nlohmann_json)
set_target_properties(csgen_python PROPERTIES OUTPUT_NAME csgen LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# The module is a shared object linking static libraries: they need
# position-independent code.
foreach(_lib csgen_api csgen_graph csgen_proofs csgen_motion csgen_topology csgen_kernel)
  set_target_properties(${_lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
# Debian's layout: PREFIX/lib/python3/dist-packages (on PYTHONPATH for another prefix).
install(TARGETS csgen_python LIBRARY DESTINATION lib/python3/dist-packages)
