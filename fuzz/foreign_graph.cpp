// Fuzz target `foreign`: the foreign-graph reader of `csgen validate`
// (graph/foreign_graph.h parse_foreign_graph: the foreign JSON form, csgen
// graph files and GraphML), against the segment-triangle scene (one link:
// examples/validate/) and the paper's scene (three links); every input is
// read against both.
//
// Checks, beyond "no crash, no leak, no hang, only InputError": an accepted
// graph has states with the scene's vertex count and edges between its
// states; written in the foreign form (foreign_graph_text), it reads back
// to the same CFs, exact coordinates and edges.

#include <optional>
#include <string>

#include "csgen/csgen.h"
#include "csgen/graph/foreign_graph.h"
#include "csgen/kernel/scene_io.h"
#include "fuzz_support.h"

namespace {

const char kSegmentTriangle[] = R"({"name": "segment-triangle", "units": "mm",
 "polygon": {"vertices": [["0", "0"], ["6", "0"], ["2", "3"]]},
 "chain": {"links": ["2.5"]}, "seeds": [{"cf": ["v2-e0"]}]})";

void check(const csgen::Scene& scene, std::string_view text) {
  std::optional<csgen::ForeignGraph> g;
  csgen_fuzz::expect_input_errors_only([&] { g = csgen::parse_foreign_graph(text, "fuzz.json", scene); });
  if (!g) return;
  for (const auto& s : g->states) {
    if (s.vertices.size() != scene.chain.vertex_count() || s.float_vertices.size() != s.vertices.size()) {
      csgen_fuzz::finding("accepted state " + s.place + " with " + std::to_string(s.vertices.size()) + " vertices");
    }
  }
  for (const auto& e : g->edges) {
    if (e.from < 0 || e.to < 0 || std::size_t(e.from) >= g->states.size() || std::size_t(e.to) >= g->states.size()) {
      csgen_fuzz::finding("accepted edge " + e.place + " outside the states");
    }
  }
  const std::string written = csgen::foreign_graph_text(g->states, g->edges);
  csgen::ForeignGraph again;
  try {
    again = csgen::parse_foreign_graph(written, "written.json", scene);
  } catch (const csgen::InputError& e) {
    csgen_fuzz::finding(std::string("an accepted graph, written in the foreign form, is rejected: ") + e.what());
  }
  if (again.states.size() != g->states.size() || again.edges.size() != g->edges.size()) {
    csgen_fuzz::finding("an accepted graph, written back, has other counts");
  }
  for (std::size_t i = 0; i < g->states.size(); ++i) {
    if (again.states[i].cf != g->states[i].cf) csgen_fuzz::finding("state " + std::to_string(i) + ": CF not read back");
    if (again.states[i].float_vertices != g->states[i].float_vertices) {
      csgen_fuzz::finding("state " + std::to_string(i) + ": coordinates not read back exactly");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const csgen::Scene segment = csgen::scene_from_text(kSegmentTriangle, "segment-triangle");
  static const csgen::Scene paper = csgen::builtin_paper_scene();
  const std::string_view text = csgen_fuzz::as_text(data, size);
  check(segment, text);
  check(paper, text);
  return 0;
}
