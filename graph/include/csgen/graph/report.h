#pragma once
// One self-contained HTML page about a graph file (issue 7): the summary
// table, the graph picture, a gallery of every state (picture, CF,
// dimension, certificate summary, links to its transitions) and every
// transition (animation, filmstrip on demand, category, motion), linked to
// each other. Inline SVG and CSS only: no network, no external files.

#include <functional>
#include <string>

#include "csgen/graph/graph_view.h"

namespace csgen {

struct ReportOptions {
  bool graph_picture = true;   // needs Graphviz; when missing the page says so
  std::string engine = "auto";  // Graphviz layout engine (see graph_engine)
  std::function<void(const std::string&)> progress;  // one line per stage (may be empty)
};

struct ReportResult {
  std::string html;
  std::string graph_note;  // why the graph picture is missing, when it is
};

ReportResult report_html(const GraphView& graph, const ReportOptions& options = {});

}  // namespace csgen
