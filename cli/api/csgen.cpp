// The facade (csgen/csgen.h): thin entry points over the modules, shared by
// the command line and by programs linking csgen::csgen.

#include "csgen/csgen.h"

#include <nlohmann/json.hpp>

#include <stdexcept>

#include "csgen/graph/foreign_graph.h"
#include "csgen/graph/graph_io.h"
#include "csgen/kernel/configuration.h"
#include "csgen/kernel/exact_signs.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/certificate_json.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/joint_state.h"

namespace csgen {

namespace {

// Every command validates all of a scene: its seeds' PCs too (a PC of an
// element the scene lacks is bad input wherever the scene is read).
Scene validated(Scene scene) {
  parse_seeds(scene);
  return scene;
}

}  // namespace

Scene load_scene(const std::string& path_or_paper) {
  if (path_or_paper.empty() || path_or_paper == "paper") return builtin_paper_scene();
  return validated(read_scene_file(path_or_paper));
}

Scene scene_from_text(std::string_view json_text, const std::string& name) { return validated(parse_scene_text(json_text, name)); }

Scene make_scene(const std::vector<ExactPoint>& polygon, const std::vector<Rational>& links,
                 const std::vector<JointLimit>& joint_limits, const std::string& name) {
  return Scene{name, "", "", "<code>", Polygon(polygon, "<code>"), Chain(links, joint_limits, "<code>"), {}};
}

ContactFormation parse_cf(const Scene& scene, std::string_view text) { return parse_contact_formation(text, scene, "", "cf"); }

std::vector<ExactPoint> parse_vertices(const std::string& text) {
  try {
    return parse_vertex_list(text);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "vertices", e.what());
  }
}

ClassifyReport classify_configuration(const Scene& scene, const std::vector<ExactPoint>& vertices, bool check_lengths) {
  if (vertices.size() != scene.chain.vertex_count()) {
    throw InputError("", "vertices", "expected " + std::to_string(scene.chain.vertex_count()) + " chain vertices v0..v" +
                                         std::to_string(scene.chain.links()) + ", got " + std::to_string(vertices.size()));
  }
  if (check_lengths) {
    try {
      Configuration::from_vertices(scene.chain, vertices);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "vertices", e.what());
    }
  }
  ExactSigns signs(scene.polygon, scene.chain, vertices);
  const Classification c = classify(signs);
  ClassifyReport r;
  r.cf = c.cf;
  r.touching = c.touching;
  for (bool covered : c.covered) r.principal.push_back(!covered);
  for (const auto& j : joint_states(signs)) r.joint_states.push_back(j ? std::string(to_string(*j)) : "?");
  for (VertexLabel l : c.b_labels) r.b_vertex_labels.push_back(std::string(to_string(l)));
  for (std::size_t v = 0; v < scene.polygon.size(); ++v) r.a_vertex_labels.push_back(scene.polygon.vertex_convex(v) ? "convex" : "reflex");
  r.free = c.free;
  for (const auto& v : c.violations) r.why_not_free.push_back(describe(v, scene));
  return r;
}

nlohmann::json classify_json(const Scene& scene, const std::vector<ExactPoint>& vertices, const ClassifyReport& r) {
  nlohmann::json j;
  j["scene"] = scene.name;
  j["vertices"] = nlohmann::json::array();
  for (const auto& p : vertices) j["vertices"].push_back({to_exact_string(p.x), to_exact_string(p.y)});
  j["cf"] = nlohmann::json::array();
  for (const auto& pc : r.cf) j["cf"].push_back(to_string(pc));
  j["cardinality"] = r.cf.cardinality();
  j["touching"] = nlohmann::json::array();
  for (std::size_t t = 0; t < r.touching.size(); ++t) j["touching"].push_back({{"pair", to_string(r.touching[t])}, {"principal", bool(r.principal[t])}});
  j["joint_states"] = nlohmann::json::object();
  for (std::size_t k = 0; k < r.joint_states.size(); ++k) j["joint_states"]["v" + std::to_string(k + 1)] = r.joint_states[k];
  j["b_vertex_labels"] = nlohmann::json::object();
  for (std::size_t v = 0; v < r.b_vertex_labels.size(); ++v) j["b_vertex_labels"]["v" + std::to_string(v)] = r.b_vertex_labels[v];
  j["a_vertex_labels"] = nlohmann::json::object();
  for (std::size_t v = 0; v < r.a_vertex_labels.size(); ++v) j["a_vertex_labels"]["v" + std::to_string(v)] = r.a_vertex_labels[v];
  j["free"] = r.free;
  j["why_not_free"] = r.why_not_free;
  return j;
}

namespace {

void check_guess(const Scene& scene, const FloatGuess& guess) {
  if (guess.size() != scene.chain.vertex_count()) {
    throw InputError("", "guess", "expected " + std::to_string(scene.chain.vertex_count()) + " chain vertices, got " +
                                      std::to_string(guess.size()));
  }
}

}  // namespace

CertifyResult certify(const Scene& scene, const ContactFormation& cf, const std::optional<FloatGuess>& guess) {
  CertifyOptions o;
  if (guess) {
    check_guess(scene, *guess);
    o.guess = *guess;
  }
  return certify_state(scene, cf, o);
}

nlohmann::json certify_json(const Scene& scene, const ContactFormation& cf, const CertifyResult& r) {
  const ConstraintSystem sys(scene, cf);
  nlohmann::json j;
  j["cf"] = to_string(cf);
  j["certified"] = r.certified;
  j["dimension"] = sys.dimension();
  j["candidates_tried"] = r.candidates_tried;
  if (r.certified) {
    const StateCertificate& c = *r.certificate;
    j["kind"] = c.kind == StateCertificate::Kind::Exact ? "exact" : "box";
    j["precision_bits"] = c.kind == StateCertificate::Kind::Exact ? 0 : c.precision_bits;
    j["box_radius"] = c.box_radius();
    j["vertices"] = c.vertices_float;
    j["certificate"] = state_certificate_to_json(c, sys);
  } else {
    j["reason"] = r.reason;
  }
  return j;
}

nlohmann::json transition_json(const ContactFormation& from, const ContactFormation& to, const TransitionReport& r) {
  if (!r.outcome) return {{"from_certified", false}, {"reason", r.from.reason}};
  const TransitionOutcome& t = *r.outcome;
  std::string changes;
  if (t.assignment) {
    for (const auto& c : t.assignment->changes) changes += (changes.empty() ? "" : "; ") + describe(c);
  }
  nlohmann::json j;
  j["from"] = to_string(from);
  j["to"] = to_string(to);
  j["status"] = to_string(t.status);
  j["kind"] = t.assignment ? to_string(t.assignment->direction) : "-";
  j["changes"] = changes;
  j["reason"] = t.reason;
  j["variant"] = t.variant;
  j["pieces"] = t.pieces;
  j["segments"] = t.path ? t.path->segments.size() : 0;
  j["endpoint"] = t.endpoint_float;
  return j;
}

TransitionReport find_certified_transition(const Scene& scene, const ContactFormation& from, const ContactFormation& to,
                                           const std::optional<FloatGuess>& guess, bool certify_motion) {
  std::optional<FloatGuess> start = guess;
  if (!start) {
    for (const auto& seed : parse_seeds(scene)) {
      if (seed.cf == from && seed.spec->guess) start = *seed.spec->guess;
    }
  }
  TransitionReport r{certify(scene, from, start), std::nullopt};
  if (!r.from.certified) return r;
  const ConstraintSystem system(scene, from);
  TransitionOptions options;
  options.certify = certify_motion;
  r.outcome = find_transition(scene, StateAnchor{&*r.from.certificate, &system}, to, options);
  return r;
}

ContactStateGraph generate(const Scene& scene, const GenerateOptions& options) { return generate_graph(scene, options); }

std::string graph_text(const ContactStateGraph& graph, int threads) { return graph_file_text(graph, threads); }

proofs::VerifyReport verify_file(const std::string& path, int threads, bool all) {
  proofs::VerifyOptions o;
  o.threads = threads;
  o.all = all;
  return proofs::verify_graph_file(path, o);
}

Validation validate(const Scene& scene, const std::string& foreign_path, const ValidateOptions& options) {
  return validate_foreign_graph(scene, read_foreign_graph(foreign_path, scene), options);
}

}  // namespace csgen
