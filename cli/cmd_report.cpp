// csgen report graph.json -o report.html [--no-graph] [--engine dot]
//
// One self-contained HTML page (inline SVG, no network) with the summary
// table, the graph picture, every state and every transition.

#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/report.h"

namespace csgen::cli {
namespace {

struct ReportCliOptions {
  std::string graph, output, engine = "auto";
  bool no_graph = false, quiet = false;
};

int run_report(const ReportCliOptions& o) {
  if (o.output.empty()) throw ArgumentError("-o", "name the HTML file to write");
  auto say = [&](const std::string& line) {
    if (!o.quiet) std::cerr << "csgen report: " << line << "\n";
  };
  say("reading " + o.graph);
  const GraphView g = read_graph_view(o.graph);
  ReportOptions ro;
  ro.graph_picture = !o.no_graph;
  ro.engine = o.engine;
  ro.progress = say;
  const ReportResult r = report_html(g, ro);
  if (!r.graph_note.empty() && !o.no_graph) std::cerr << "csgen report: warning: no graph picture: " << r.graph_note << "\n";
  write_text_file(o.output, r.html);
  std::cout << "wrote " << std::filesystem::absolute(o.output).string() << " (" << g.states.size() << " states, "
            << g.transitions.size() << " transitions, " << (r.html.size() + 512) / 1024 << " KiB)\n";
  return 0;
}

}  // namespace

Runner add_report(CLI::App& app) {
  auto o = std::make_shared<ReportCliOptions>();
  app.add_option("graph", o->graph, "graph file (csgen-graph/1)")->required();
  app.add_option("-o,--output", o->output, "the HTML file to write")->required();
  app.add_flag("--no-graph", o->no_graph, "leave out the graph picture (no Graphviz needed)");
  app.add_option("--engine", o->engine, "Graphviz engine for the graph picture (auto, dot, sfdp, neato, fdp; auto: dot up to 80 states, else sfdp)");
  app.add_flag("-q,--quiet", o->quiet, "no progress lines");
  return [o] { return run_report(*o); };
}

}  // namespace csgen::cli
