# A separate project using an installed csgen:
#   cmake --install build --prefix /opt/csgen
#   cmake -S examples/cmake-consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/opt/csgen
#   cmake --build /tmp/consumer && /tmp/consumer/consumer
cmake_minimum_required(VERSION 3.20)
project(csgen_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # (CGAL's headers are slow unoptimised, and say so)
endif()
find_package(csgen 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE csgen::csgen)
