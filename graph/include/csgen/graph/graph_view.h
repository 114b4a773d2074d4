#pragma once
// What pictures and reports need of a graph file, read without its
// witness-path data: the scene (exactly), each state's CF, dimension,
// float view, certified joint states and a certificate summary, each
// transition's endpoints, kind, categories, motion, float samples and
// certificate size, and the file's statistics as label/value rows.
// The pieces are skipped while parsing, so a 100 MB file reads in a
// fraction of its DOM's memory. Nothing is checked here: csgen verify
// checks every field read here against the certified data (proofs/README,
// "What pictures and users read"), except the statistics beyond the counts
// of states and transitions and the search variant, which are the
// generator's account. Malformed files are InputErrors naming the place.

#include <string>
#include <utility>
#include <vector>

#include "csgen/graph/render.h"
#include "csgen/kernel/scene.h"

namespace csgen {

struct StateView {
  int id = 0;
  std::vector<std::string> cf;
  int dimension = 0;
  bool seed = false;
  FloatVertices vertices;
  std::vector<std::string> joint_states;  // certified; empty when the file has none
  std::vector<std::string> b_labels;      // per chain vertex: convex / concave / no contact
  std::string certificate;                // one line: "exact rational configuration" / "box, radius 3e-12, ..."
  int representatives = 1;                // certified configurations of the CF the file holds
  std::vector<std::vector<int>> regions;  // representatives grouped by certified joins (empty: one)
};

struct ChangeView {
  std::string action, from, to;  // keep / change / remove; `to` only for change
  int category = 0;
};

struct TransitionView {
  int id = 0, from = 0, to = 0;
  std::string kind, motion, variant;
  std::vector<int> categories;
  std::vector<ChangeView> changes;
  bool certified = false;
  std::vector<FloatVertices> samples;
  int segments = 0, pieces = 0;  // the witness path's size
};

struct GraphView {
  std::string path;
  Scene scene;
  std::string mode;  // certified / float-only
  std::vector<StateView> states;
  std::vector<TransitionView> transitions;
  std::vector<std::pair<std::string, std::string>> stats;  // label, value (in the summary table's order)
};

GraphView read_graph_view(const std::string& path);
// True when the file's top-level "format" is csgen-graph/1 (cheap: reads
// the beginning only); scenes and graph files share the .json extension.
bool looks_like_graph_file(const std::string& path);

// The path picture of a transition: its samples, with the changing PCs.
PathPicture path_picture(const GraphView& g, const TransitionView& t);
StatePicture state_picture(const StateView& s);

// DOT for the graph picture: states coloured by cardinality (and, for a
// layered engine, grouped in one box per cardinality), the seed drawn
// double, arrivals solid and departures dashed, a transition and its
// opposite drawn as one two-headed edge; nodes link to "#state-ID".
std::string graph_view_dot(const GraphView& g, const std::string& engine);
// "auto" picks dot (layered, clusters) for graphs up to 80 states and sfdp
// (force-directed, overlap removal) beyond, where dot's crossing
// minimisation takes minutes; any other name is returned as it is.
std::string graph_engine(const GraphView& g, const std::string& requested);

}  // namespace csgen
