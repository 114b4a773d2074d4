add_library(csgen_graph
  src/contact_state_graph.cpp
  src/farm_codec.cpp
  src/graph_io.cpp
  src/graph_view.cpp
  src/render_svg.cpp
  src/report_html.cpp
  src/foreign_graph.cpp
  src/validate.cpp
  src/validation_report.cpp
)
csgen_install_module(csgen_graph graph)
find_package(Threads REQUIRED)
target_link_libraries(csgen_graph PUBLIC csgen_motion Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
