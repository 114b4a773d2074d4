// csgen validate SCENE FOREIGN [-o report.json] [--html report.html] [--threads N] [--tol T] [--complete] [--quiet]
//
// Cross-checks a floating-point contact graph made by another tool (DESIGN
// §6): every state and edge gets a verdict and the reason. Exit 0 when
// nothing is refuted, 1 when something is, 2 on bad input (nothing written).

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/validate.h"

namespace csgen::cli {
namespace {

struct ValidateCliOptions {
  std::string scene, foreign, output, html;
  int threads = 1;
  double tolerance = 1e-6;
  bool complete = false, quiet = false;
  std::uint64_t seed = 1;
};


int run_validate(const ValidateCliOptions& o) {
  if (o.threads < 1 || o.threads > 256) throw ArgumentError("--threads", "must be between 1 and 256");
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance) || o.tolerance >= 1) {
    throw ArgumentError("--tol", "must be a positive fraction of the scene's size below 1");
  }
  Scene scene = load_scene(o.scene);
  const ForeignGraph foreign = read_foreign_graph(o.foreign, scene);
  check_writable(o.output, "-o");
  check_writable(o.html, "--html");
  ValidateOptions vo;
  vo.tolerance = o.tolerance;
  vo.threads = o.threads;
  vo.complete = o.complete;
  vo.seed = o.seed;
  const bool tty = isatty(STDERR_FILENO) && !o.quiet;
  if (tty) {
    vo.progress = [](const ValidateProgress& p) {
      std::fprintf(stderr, "\r  %s: states %zu/%zu, edges %zu/%zu, %.0f s   ", p.phase.c_str(), p.states_done, p.states,
                   p.edges_done, p.edges, p.seconds);
      std::fflush(stderr);
    };
  }
  const Validation v = validate_foreign_graph(scene, foreign, vo);
  if (tty) std::fprintf(stderr, "\r%90s\r", "");
  if (!o.output.empty()) write_validation_file(o.output, v);
  if (!o.html.empty()) write_text_file(o.html, validation_html(v));
  if (!o.quiet) {
    std::cout << validation_summary(v);
    if (!o.output.empty()) std::cout << "  report  " << o.output << " (csgen verify re-checks its confirmations)\n";
    if (!o.html.empty()) std::cout << "  page    " << o.html << "\n";
  }
  return v.refuted() ? 1 : 0;
}

}  // namespace

Runner add_validate(CLI::App& app) {
  auto o = std::make_shared<ValidateCliOptions>();
  app.add_option("scene", o->scene, "scene file (JSON), or 'paper' for the built-in example")->required();
  app.add_option("foreign", o->foreign,
                 "the other tool's graph: {\"states\": [{\"cf\", \"vertices\"}], \"edges\": [[i, j]]}, a csgen graph file, or GraphML")
      ->required();
  app.add_option("-o,--output", o->output, "write the report (csgen-validation/1, with csgen's certificates; zstd-compressed when the name ends in .zst)");
  app.add_option("--html", o->html, "write a page drawing every refuted state beside a certified one");
  app.add_option("--threads", o->threads, "worker threads (default 1)");
  app.add_option("--tol", o->tolerance,
                 "tolerance as a fraction of the scene's size (default 1e-6); distance: the largest chain-vertex displacement");
  app.add_flag("--complete", o->complete, "also generate csgen's own graph from the foreign states and list what is missing");
  app.add_option("--seed", o->seed, "random seed of the searches (deterministic)");
  app.add_flag("-q,--quiet", o->quiet, "print nothing");
  return [o] { return run_validate(*o); };
}

}  // namespace csgen::cli
