// csgen classify SCENE --vertices "x0,y0 x1,y1 ..." [--json] [--stats]

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

#include "commands.h"
#include "csgen/kernel/configuration.h"
#include "csgen/kernel/predicate_stats.h"
#include "csgen/csgen.h"
#include "csgen/kernel/input_error.h"

namespace csgen::cli {
namespace {

struct ClassifyOptions {
  std::string scene;
  std::string vertices;
  bool json = false;
  bool stats = false;
};

nlohmann::json stats_json(const PredicateStats& st) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < PredicateStats::kKinds; ++k) {
    nlohmann::json row = nlohmann::json::object();
    for (int s = 0; s < PredicateStats::kStages; ++s) row[std::string(to_string(FilterStage(s)))] = st.counts[k][s];
    j[std::string(to_string(PredicateKind(k)))] = row;
  }
  return j;
}

int run_classify(const ClassifyOptions& o) {
  Scene scene = load_scene(o.scene);
  std::vector<ExactPoint> pts;
  try {
    pts = parse_vertex_list(o.vertices);
  } catch (const std::invalid_argument& e) {
    throw ArgumentError("--vertices", e.what());
  }
  predicate_stats().reset();
  ClassifyReport c;
  try {
    c = classify_configuration(scene, pts);
  } catch (const InputError& e) {
    throw ArgumentError("--vertices", e.problem());
  }
  const PredicateStats stats = predicate_stats();

  const std::size_t n = scene.chain.links(), m = scene.polygon.size();
  if (o.json) {
    nlohmann::json j = classify_json(scene, pts, c);
    if (o.stats) j["predicate_stats"] = stats_json(stats);
    std::cout << j.dump(2) << "\n";
    return 0;
  }

  std::cout << "scene       " << scene.name << " (A: " << m << " vertices, "
            << (scene.polygon.orientation() > 0 ? "counter-clockwise" : "clockwise") << "; B: " << n << (n == 1 ? " link)\n" : " links)\n");
  std::cout << "CF          " << to_string(c.cf) << "  (cardinality " << c.cf.cardinality() << ")\n";
  std::cout << "touching   ";
  if (c.touching.empty()) std::cout << " none";
  for (std::size_t t = 0; t < c.touching.size(); ++t) {
    std::cout << " " << to_string(c.touching[t]) << (c.principal[t] ? "" : " (covered)");
  }
  std::cout << "\njoints     ";
  if (c.joint_states.empty()) std::cout << " none (one link)";
  for (std::size_t k = 0; k < c.joint_states.size(); ++k) std::cout << " v" << k + 1 << " " << c.joint_states[k];
  std::cout << "\nB vertices ";
  for (std::size_t v = 0; v <= n; ++v) std::cout << " v" << v << " " << c.b_vertex_labels[v] << (v < n ? "," : "");
  std::cout << "\nA vertices ";
  for (std::size_t v = 0; v < m; ++v) std::cout << " v" << v << " " << c.a_vertex_labels[v] << (v + 1 < m ? "," : "");
  std::cout << "\nfree        " << (c.free ? "yes" : "no") << "\n";
  for (const auto& v : c.why_not_free) std::cout << "  not free: " << v << "\n";
  if (o.stats) std::cout << "\npredicate stages (filtered: interval first, exact when undecided)\n" << stats.table();
  return 0;
}

}  // namespace

Runner add_classify(CLI::App& app) {
  auto o = std::make_shared<ClassifyOptions>();
  app.add_option("scene", o->scene, "scene file (JSON), or 'paper' for the built-in example")->required();
  app.add_option("--vertices", o->vertices, "chain vertices \"x0,y0 x1,y1 ...\" (exact decimals or p/q)")->required();
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--stats", o->stats, "print how often each predicate stage ran");
  return [o] { return run_classify(*o); };
}

}  // namespace csgen::cli
