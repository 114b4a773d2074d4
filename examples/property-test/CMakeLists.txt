# A property test of floating-point code with csgen as the oracle, built
# against the installed package (csgen::csgen, csgen::testing):
#   cmake -S examples/property-test -B /tmp/pt -DCMAKE_PREFIX_PATH=/opt/csgen
#   cmake --build /tmp/pt && /tmp/pt/float_classifier_test
cmake_minimum_required(VERSION 3.20)
project(csgen_property_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # (CGAL's headers are slow unoptimised, and say so)
endif()
find_package(csgen 0.1 REQUIRED)
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
add_executable(float_classifier_test float_classifier_test.cpp)
target_link_libraries(float_classifier_test PRIVATE csgen::csgen csgen::testing rapidcheck_gtest GTest::gtest GTest::gtest_main)
