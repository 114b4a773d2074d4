# csgen::testing: generators for property tests of code that should agree
# with csgen (configurations built by construction, rational rigid motions,
# polygon families, and RapidCheck generators over them). Used by csgen's
# own tests and installed with the package (when RapidCheck is there).
find_package(rapidcheck REQUIRED)
add_library(csgen_testing src/construct.cpp src/generators.cpp)
csgen_install_module(csgen_testing testing csgenTestingTargets)
target_link_libraries(csgen_testing PUBLIC csgen_topology rapidcheck)
set_target_properties(csgen_testing PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(EXPORT csgenTestingTargets NAMESPACE csgen:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csgen)
