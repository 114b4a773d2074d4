add_library(csgen_graph
  src/contact_state_graph.cpp
  src/graph_io.cpp
  src/graph_view.cpp
  src/render_svg.cpp
  src/report_html.cpp
  src/foreign_graph.cpp
  src/validate.cpp
  src/validation_report.cpp
)
target_include_directories(csgen_graph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(csgen_graph PUBLIC csgen_motion Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
