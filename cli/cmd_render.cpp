// csgen render SCENE --vertices "x0,y0 ..." -o state.svg
// csgen render graph.json (--state ID -o s.svg | --all DIR | --transition ID [--filmstrip] -o t.svg | --graph -o g.svg)
//
// Pictures like the paper's figures. For a scene and a configuration the CF
// and joint states come from the exact classification (as csgen classify);
// for a graph file from its certified states. Nothing is written unless
// every picture asked for could be drawn.

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/graph_view.h"
#include "csgen/graph/render.h"
#include "csgen/kernel/configuration.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/joint_state.h"

namespace csgen::cli {
namespace {

struct RenderOptions {
  std::string input, vertices, output, all_dir, engine = "auto";
  std::optional<int> state, transition;
  bool graph = false, filmstrip = false, dot = false;
  double width = 400;
};

int render_configuration(const RenderOptions& o) {
  if (o.vertices.empty()) throw ArgumentError("--vertices", "a scene needs a configuration to draw (or give a graph file)");
  if (o.output.empty()) throw ArgumentError("-o", "name the SVG file to write");
  Scene scene = load_scene(o.input);
  std::unique_ptr<Configuration> config;
  try {
    config = std::make_unique<Configuration>(Configuration::from_vertices(scene.chain, parse_vertex_list(o.vertices)));
  } catch (const std::invalid_argument& e) {
    throw ArgumentError("--vertices", e.what());
  }
  const ExactSigns signs(scene.polygon, scene.chain, *config);
  const Classification c = classify(signs);
  StatePicture p;
  for (const auto& v : config->vertices()) p.vertices.push_back({to_double(v.x), to_double(v.y)});
  for (const auto& pc : c.cf.pcs()) p.cf.push_back(to_string(pc));
  for (const auto& js : joint_states(signs)) p.joint_states.push_back(js ? std::string(to_string(*js)) : "?");
  p.title = scene.name + (c.free ? "" : " — not free: " + describe(c.violations[0], scene));
  SvgOptions so;
  so.width = o.width;
  write_text_file(o.output, state_svg(scene, p, so));
  std::cout << "wrote " << o.output << ": " << to_string(c.cf) << (c.free ? "" : " (not free)") << "\n";
  return 0;
}

int render_graph(const RenderOptions& o) {
  const int asked = int(o.state.has_value()) + int(o.transition.has_value()) + int(o.graph) + int(!o.all_dir.empty());
  if (asked != 1) throw ArgumentError("render", "a graph file needs exactly one of --state, --transition, --all, --graph");
  if (o.all_dir.empty() && o.output.empty()) throw ArgumentError("-o", "name the SVG file to write");
  const GraphView g = read_graph_view(o.input);
  SvgOptions so;
  so.width = o.width;
  if (o.state) {
    if (*o.state < 0 || *o.state >= int(g.states.size())) {
      throw ArgumentError("--state", "no state " + std::to_string(*o.state) + " (the file has " + std::to_string(g.states.size()) + ")");
    }
    write_text_file(o.output, state_svg(g.scene, state_picture(g.states[std::size_t(*o.state)]), so));
  } else if (o.transition) {
    if (*o.transition < 0 || *o.transition >= int(g.transitions.size())) {
      throw ArgumentError("--transition", "no transition " + std::to_string(*o.transition) + " (the file has " +
                                              std::to_string(g.transitions.size()) + ")");
    }
    const PathPicture p = path_picture(g, g.transitions[std::size_t(*o.transition)]);
    write_text_file(o.output, o.filmstrip ? path_filmstrip_svg(g.scene, p, so) : path_animation_svg(g.scene, p, so));
  } else if (o.graph) {
    const std::string engine = graph_engine(g, o.engine);
    write_text_file(o.output, o.dot ? graph_view_dot(g, engine) : graphviz_svg(graph_view_dot(g, engine), engine));
  } else {
    std::vector<std::pair<std::string, std::string>> files;  // all drawn before any is written
    for (const auto& s : g.states) {
      files.push_back({(std::filesystem::path(o.all_dir) / ("state-" + std::to_string(s.id) + ".svg")).string(),
                       state_svg(g.scene, state_picture(s), so)});
    }
    std::error_code ec;
    std::filesystem::create_directories(o.all_dir, ec);
    if (ec) throw ArgumentError("--all", "cannot create directory " + o.all_dir + ": " + ec.message());
    for (const auto& [path, svg] : files) write_text_file(path, svg);
    std::cout << "wrote " << files.size() << " state pictures to " << o.all_dir << "\n";
    return 0;
  }
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

}  // namespace

Runner add_render(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  app.add_option("input", o->input, "a scene file ('paper' for the built-in example) or a graph file")->required();
  app.add_option("--vertices", o->vertices, "scene: chain vertices \"x0,y0 x1,y1 ...\" (exact decimals or p/q)");
  app.add_option("--state", o->state, "graph: draw this state");
  app.add_option("--transition", o->transition, "graph: draw this transition's witness path (animated SVG)");
  app.add_flag("--filmstrip", o->filmstrip, "with --transition: a row of still frames instead of an animation");
  app.add_option("--all", o->all_dir, "graph: one SVG per state into this directory (state-ID.svg)");
  app.add_flag("--graph", o->graph, "graph: the graph itself, laid out by Graphviz");
  app.add_flag("--dot", o->dot, "with --graph: write the DOT text instead of laying it out");
  app.add_option("--engine", o->engine, "with --graph: Graphviz engine (auto, dot, sfdp, neato, fdp; auto: dot up to 80 states, else sfdp)");
  app.add_option("-o,--output", o->output, "the SVG file to write");
  app.add_option("--width", o->width, "picture width in px (default 400)")->check(CLI::Range(150.0, 4000.0));
  return [o] {
    const bool graph_file = o->input != "paper" && !o->input.empty() && looks_like_graph_file(o->input);
    return graph_file ? render_graph(*o) : render_configuration(*o);
  };
}

}  // namespace csgen::cli
