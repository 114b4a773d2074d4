#pragma once
// Graph files (DESIGN.md §6, "csgen-graph/1") and exports: GraphML (NetworkX,
// yEd, Gephi) and DOT (Graphviz).

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <iosfwd>
#include <string>

#include "csgen/graph/contact_state_graph.h"

namespace csgen {

nlohmann::json graph_to_json(const ContactStateGraph& graph, bool with_witnesses = true, int threads = 1);
nlohmann::json witness_to_json(const WitnessPath& path);
// The same JSON appended as text (no DOM: witnesses are most of a file).
void append_witness_text(std::string& out, const WitnessPath& path);
// A transition's keep/change/remove list, as the graph file writes it.
nlohmann::json assignment_to_json(const ChangeAssignment& a);
// The graph file's `stats`: the search's counters, and the counts of what
// the graph holds, from its own lists (csgen verify recounts them).
nlohmann::json stats_to_json(const ContactStateGraph& graph);
// The graph file's text: the JSON of graph_to_json laid out for people and
// line tools: scene and stats indented, one state or transition per line
// (certificates hold tens of thousands of numbers; indenting them would
// double the file). The transitions' lines are built on `threads` threads
// (the text does not depend on it).
std::string graph_file_text(const ContactStateGraph& graph, int threads = 1);

// Writes atomically (a temporary file renamed into place), so a failure
// leaves no partial output. Throws InputError naming the file.
void write_text_file(const std::string& path, const std::string& text);
// The same with the text written by `write` as it is made.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);
// graph_file_text streamed into `path` (atomically): the paper example's
// 200 MB never held as one string.
void write_graph_file(const std::string& path, const ContactStateGraph& graph, int threads = 1);

std::string graph_to_graphml(const ContactStateGraph& graph);
std::string graph_to_dot(const ContactStateGraph& graph);

// The summary table printed by csgen generate.
std::string summary_table(const ContactStateGraph& graph);

}  // namespace csgen
