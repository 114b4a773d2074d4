// csgen transition SCENE --from "{...}" --to "{...}" [--guess "x0,y0 ..."] [--json] [--svg FILE [--filmstrip]]

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/render.h"
#include "csgen/kernel/configuration.h"
#include "csgen/motion/transition.h"

namespace csgen::cli {
namespace {

struct TransitionCliOptions {
  std::string scene, from, to, guess, svg;
  bool json = false;
  bool float_only = false;
  bool filmstrip = false;
};

// The motion found (valid or not), drawn from its float samples.
void write_path_svg(const TransitionCliOptions& o, const Scene& scene, const ContactFormation& from,
                    const ContactFormation& to, const TransitionOutcome& t) {
  if (t.samples.empty()) throw ArgumentError("--svg", "no motion was found, so there is no path to draw (" + t.reason + ")");
  PathPicture p;
  for (const auto& q : t.samples) {
    FloatVertices v;
    for (std::size_t j = 0; j + 1 < q.size(); j += 2) v.push_back({q[j], q[j + 1]});
    p.frames.push_back(std::move(v));
  }
  for (const auto& pc : from.pcs()) p.from_cf.push_back(to_string(pc));
  for (const auto& pc : to.pcs()) p.to_cf.push_back(to_string(pc));
  std::string changes;
  if (t.assignment) {
    for (const auto& c : t.assignment->changes) {
      changes += (changes.empty() ? "" : "; ") + describe(c);
      if (c.action == PcChange::Action::Keep) continue;
      p.changing_from.push_back(to_string(c.from));
      if (c.action == PcChange::Action::Change) p.changing_to.push_back(to_string(c.to));
    }
  }
  p.title = to_string(from) + " → " + to_string(to) + " · " + to_string(t.status);
  p.caption = changes;
  write_text_file(o.svg, o.filmstrip ? path_filmstrip_svg(scene, p) : path_animation_svg(scene, p));
}

int run_transition(const TransitionCliOptions& o) {
  Scene scene = load_scene(o.scene);
  ContactFormation from = parse_contact_formation(o.from, scene, "", "--from");
  ContactFormation to = parse_contact_formation(o.to, scene, "", "--to");
  std::optional<FloatGuess> guess;
  if (!o.guess.empty()) {
    std::vector<ExactPoint> pts;
    try {
      pts = parse_vertex_list(o.guess);
    } catch (const std::invalid_argument& e) {
      throw ArgumentError("--guess", e.what());
    }
    if (pts.size() != scene.chain.vertex_count()) {
      throw ArgumentError("--guess", "expected " + std::to_string(scene.chain.vertex_count()) + " chain vertices, got " +
                                         std::to_string(pts.size()));
    }
    guess.emplace();
    for (const auto& p : pts) guess->push_back({to_double(p.x), to_double(p.y)});
  }
  const TransitionReport report = find_certified_transition(scene, from, to, guess, !o.float_only);
  if (!report.outcome) {
    if (o.json) {
      std::cout << transition_json(from, to, report).dump(2) << "\n";
    } else {
      std::printf("from state   %s not certified: %s\n", to_string(from).c_str(), report.from.reason.c_str());
    }
    return 0;
  }
  const TransitionOutcome& t = *report.outcome;
  if (!o.svg.empty()) write_path_svg(o, scene, from, to, t);
  if (o.json) {
    nlohmann::json j = transition_json(from, to, report);
    j["seconds"] = t.seconds;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::string kind = t.assignment ? to_string(t.assignment->direction) : "-";
  std::string changes;
  if (t.assignment) {
    for (const auto& c : t.assignment->changes) changes += (changes.empty() ? "" : "; ") + describe(c);
  }
  std::printf("from         %s (%s certificate)\n", to_string(from).c_str(),
              report.from.certificate->kind == StateCertificate::Kind::Exact ? "exact" : "box");
  std::printf("to           %s\n", to_string(to).c_str());
  std::printf("motion       %s: %s\n", kind.c_str(), changes.c_str());
  std::printf("outcome      %s\n", to_string(t.status).c_str());
  std::printf("             %s\n", t.reason.c_str());
  if (t.path) {
    std::printf("witness      %zu segment(s), %d certified piece(s)", t.path->segments.size(), t.pieces);
    for (const auto& seg : t.path->segments) std::printf(" [%s: %zu]", to_string(seg.segment.kind).c_str(), seg.pieces.size());
    std::printf("\n");
  }
  if (!t.endpoint_float.empty()) {
    std::printf("endpoint    ");
    for (std::size_t i = 0; i + 1 < t.endpoint_float.size(); i += 2) std::printf(" %.6g,%.6g", t.endpoint_float[i], t.endpoint_float[i + 1]);
    std::printf("\n");
  }
  std::printf("time         %.2f ms\n", t.seconds * 1000);
  return 0;
}

}  // namespace

Runner add_transition(CLI::App& app) {
  auto o = std::make_shared<TransitionCliOptions>();
  app.add_option("scene", o->scene, "scene file (JSON), or 'paper' for the built-in example")->required();
  app.add_option("--from", o->from, "the CF of the certified start state")->required();
  app.add_option("--to", o->to, "the hypothesised LN CF")->required();
  app.add_option("--guess", o->guess, "float guess of the start state's chain vertices (default: the scene's seed guess, else search)");
  app.add_flag("--float-only", o->float_only, "numeric search only, no certificate");
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_option("--svg", o->svg, "draw the motion found into this SVG file (animated)");
  app.add_flag("--filmstrip", o->filmstrip, "with --svg: a row of still frames instead of an animation");
  return [o] { return run_transition(*o); };
}

}  // namespace csgen::cli
