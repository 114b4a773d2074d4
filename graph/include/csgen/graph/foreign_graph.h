#pragma once
// A contact graph made by another tool, as `csgen validate` reads it
// (DESIGN.md §6): states with a CF and a floating-point configuration,
// undirected edges between them. Three spellings are read:
//  - the foreign form {"states": [{"cf": [...], "vertices": [[x, y], ...]}],
//    "edges": [[i, j], ...]};
//  - csgen's own graph files (csgen-graph/1: the states' float views, the
//    transitions as undirected edges, each pair once);
//  - GraphML whose nodes carry "cf" and "vertices" data (csgen's --graphml
//    writes both; in a directed graph each pair of nodes is one edge).
// Coordinates are binary64 numbers: a number's text is read as the double it
// denotes (correctly rounded), and that double's exact value is used; a
// string "p/q" or decimal is read exactly. Everything is checked as hostile
// input: a bad item is an InputError naming the file and the place.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "csgen/kernel/scene.h"
#include "csgen/topology/contact_formation.h"

namespace csgen {

struct ForeignState {
  ContactFormation cf;
  std::vector<ExactPoint> vertices;                     // exact values of the given numbers
  std::vector<std::array<double, 2>> float_vertices;    // the same as doubles (drawing, guesses)
  std::string place;                                    // "states[3]", "node s3"
  // csgen graph files: the float views of the state's further
  // representatives (other configurations of its CF; starts for edges).
  std::vector<std::vector<std::array<double, 2>>> more_vertices;
};

struct ForeignEdge {
  int from = 0, to = 0;
  std::string place;
};

struct ForeignGraph {
  std::string source;  // the file name
  std::string format;  // "foreign", "csgen-graph/1", "graphml"
  std::vector<ForeignState> states;
  std::vector<ForeignEdge> edges;
};

struct ForeignLimits {
  std::size_t max_states = 100000;
  std::size_t max_edges = 1000000;
};

ForeignGraph read_foreign_graph(const std::string& path, const Scene& scene, const ForeignLimits& limits = {});
ForeignGraph parse_foreign_graph(std::string_view text, const std::string& name, const Scene& scene,
                                 const ForeignLimits& limits = {});

// The foreign form of a list of states and edges (what tests and other
// tools write): coordinates as JSON numbers (shortest round-trip text).
std::string foreign_graph_text(const std::vector<ForeignState>& states, const std::vector<ForeignEdge>& edges);

}  // namespace csgen
