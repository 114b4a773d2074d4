// The csgen-validation/1 report, the printed summary and the HTML page of
// `csgen validate` (validate.h).

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <ostream>
#include <sstream>

#include "csgen/graph/graph_io.h"
#include "csgen/graph/render.h"
#include "csgen/graph/validate.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/certificate_json.h"

namespace csgen {
namespace {

using json = nlohmann::json;

json cf_list(const ContactFormation& cf) {
  json a = json::array();
  for (const auto& pc : cf) a.push_back(to_string(pc));
  return a;
}

json exact_vertices(const std::vector<ExactPoint>& v) {
  json a = json::array();
  for (const auto& p : v) a.push_back({to_exact_string(p.x), to_exact_string(p.y)});
  return a;
}

json refutation_json(const Refutation& r) {
  json j = {{"kind", to_string(r.kind)}};
  if (r.rule) j["rule"] = r.rule;
  if (r.link >= 0) j["link"] = r.link;
  if (r.other_link >= 0) j["other_link"] = r.other_link;
  if (r.edge_of_a >= 0) j["edge_of_a"] = r.edge_of_a;
  if (r.chain_vertex >= 0) j["chain_vertex"] = r.chain_vertex;
  if (!r.pc.empty()) j["pc"] = r.pc;
  if (r.other >= 0) j["other"] = r.other;
  return j;
}

json counts_json(const ValidationCounts& c) {
  return {{"confirmed", c.confirmed},
          {"confirmed elsewhere", c.elsewhere},
          {"refuted", c.refuted},
          {"unconfirmed", c.unconfirmed},
          {"total", c.confirmed + c.elsewhere + c.refuted + c.unconfirmed}};
}

// One state's line: its JSON, with its join's witness spliced in as text.
std::string state_line(const Validation& v, const StateValidation& s) {
  const ForeignState& fs = v.foreign_states[std::size_t(s.index)];
  json j = {{"index", s.index},
            {"place", fs.place},
            {"cf", cf_list(s.cf)},
            {"vertices", exact_vertices(fs.vertices)},
            {"verdict", to_string(s.verdict)},
            {"reason", s.reason},
            {"given_cf", cf_list(s.given_cf)},
            {"given_free", s.given_free}};
  if (s.refutation.kind != Refutation::Kind::None) j["refutation"] = refutation_json(s.refutation);
  if (s.distance) j["distance"] = *s.distance;
  if (s.certificate) {
    const ConstraintSystem sys(v.scene, s.cf);
    j["dimension"] = s.certificate->dimension;
    j["certified_vertices"] = s.certificate->vertices_float;
    j["certificate"] = state_certificate_to_json(*s.certificate, sys);
    if (!s.more_certificates.empty()) {
      json more = json::array();
      for (const auto& c : s.more_certificates) more.push_back(state_certificate_to_json(c, sys));
      j["more_certificates"] = more;
    }
  }
  std::string line = j.dump();
  if (s.join) {
    line.pop_back();
    line += ",\"duplicate_of\":" + std::to_string(s.duplicate_of) + ",\"join\":";
    append_witness_text(line, *s.join);
    line += '}';
  }
  return line;
}

std::string edge_line(const EdgeValidation& e) {
  json j = {{"index", e.index}, {"from", e.from}, {"to", e.to}, {"verdict", to_string(e.verdict)}, {"reason", e.reason}};
  if (e.refutation.kind != Refutation::Kind::None) j["refutation"] = refutation_json(e.refutation);
  if (!e.witness) return j.dump();
  j["start"] = e.start;
  j["start_certificate"] = e.start_certificate;
  j["kind"] = to_string(e.assignment->direction);
  j["changes"] = assignment_to_json(*e.assignment);
  j["variant"] = e.variant;
  j["samples"] = e.samples;
  std::string line = j.dump();
  line.pop_back();
  line += ",\"witness\":";
  append_witness_text(line, *e.witness);
  line += '}';
  return line;
}

json missing_json(const Validation& v) {
  json m = {{"states", json::array()}, {"edges", json::array()}};
  if (!v.generated) return m;
  const ContactStateGraph& g = *v.generated;
  for (int id : v.missing_states) {
    const ContactState& s = g.states[std::size_t(id)];
    json j = {{"cf", cf_list(s.cf)}, {"dimension", s.dimension}, {"vertices", s.vertices}};
    if (s.certificate) j["certificate"] = state_certificate_to_json(*s.certificate, ConstraintSystem(g.scene, s.cf));
    m["states"].push_back(j);
  }
  for (int id : v.missing_transitions) {
    const Transition& t = g.transitions[std::size_t(id)];
    m["edges"].push_back({{"from_cf", cf_list(g.states[std::size_t(t.from)].cf)},
                          {"to_cf", cf_list(g.states[std::size_t(t.to)].cf)},
                          {"kind", t.kind()},
                          {"motion", t.motion()}});
  }
  return m;
}

json summary_json(const Validation& v) {
  json s = {{"states", counts_json(v.state_counts)}, {"edges", counts_json(v.edge_counts)}, {"seconds", v.seconds}};
  if (v.completed) s["missing"] = {{"states", v.missing_states.size()}, {"edges", v.missing_transitions.size()}};
  return s;
}

}  // namespace

void write_validation(std::ostream& out, const Validation& v) {
  json head = {{"format", "csgen-validation/1"},
               {"generator", {{"name", "csgen"}, {"version", "0.1.0"}}},
               {"scene", scene_to_json(v.scene)},
               {"foreign", {{"file", v.foreign_source}, {"format", v.foreign_format}}},
               {"tolerance",
                {{"relative", v.tolerance_relative},
                 {"scene_size", v.scene_size},
                 {"absolute", to_exact_string(v.tolerance)},
                 {"distance", "the largest Euclidean distance between corresponding chain vertices v0..vn"}}},
               {"summary", summary_json(v)}};
  std::string text = head.dump(1);
  text.erase(text.find_last_of('}'));  // reopen the object
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  out << text << ",\n \"states\": [";
  for (std::size_t i = 0; i < v.states.size(); ++i) out << (i ? ",\n  " : "\n  ") << state_line(v, v.states[i]);
  out << (v.states.empty() ? "]" : "\n ]") << ",\n \"edges\": [";
  for (std::size_t k = 0; k < v.edges.size(); ++k) out << (k ? ",\n  " : "\n  ") << edge_line(v.edges[k]);
  out << (v.edges.empty() ? "]" : "\n ]") << ",\n \"missing\": " << missing_json(v).dump() << "\n}\n";
}

void write_validation_file(const std::string& path, const Validation& v) {
  write_file_atomically(path, [&](std::ostream& out) { write_validation(out, v); });
}

std::string validation_summary(const Validation& v) {
  std::ostringstream o;
  char line[240];
  o << "csgen validate: " << v.foreign_source << " (" << v.foreign_format << ") against "
    << (v.scene.name.empty() ? v.scene.source : v.scene.name) << "\n";
  std::snprintf(line, sizeof line, "  tolerance %.3g (%.3g of the scene's size %.4g; distance: largest vertex displacement)\n\n",
                to_double(v.tolerance), v.tolerance_relative, v.scene_size);
  o << line;
  auto row = [&](const char* what, const ValidationCounts& c) {
    std::snprintf(line, sizeof line, "  %-6s %9zu %11zu %9zu %11zu %7zu\n", what, c.confirmed, c.elsewhere, c.refuted,
                  c.unconfirmed, c.confirmed + c.elsewhere + c.refuted + c.unconfirmed);
    o << line;
  };
  o << "         confirmed   elsewhere   refuted unconfirmed   total\n";
  row("states", v.state_counts);
  row("edges", v.edge_counts);
  if (v.completed) {
    std::snprintf(line, sizeof line, "  missing from the foreign graph: %zu state(s), %zu edge(s) of csgen's own graph\n",
                  v.missing_states.size(), v.missing_transitions.size());
    o << line;
  }
  std::snprintf(line, sizeof line, "  %.2f s (states %.2f, edges %.2f%s)\n", v.seconds, v.seconds_states, v.seconds_edges,
                v.completed ? (", own graph " + std::to_string(int(v.seconds_complete + 0.5)) + " s").c_str() : "");
  o << line;
  bool first = true;
  for (const auto& s : v.states) {
    if (s.verdict != Verdict::Refuted) continue;
    if (first) o << "\n";
    first = false;
    o << "  refuted state " << s.index << " " << to_string(s.cf) << ": " << s.reason << "\n";
  }
  for (const auto& e : v.edges) {
    if (e.verdict != Verdict::Refuted) continue;
    if (first) o << "\n";
    first = false;
    o << "  refuted edge " << e.index << " (" << e.from << " -- " << e.to << "): " << e.reason << "\n";
  }
  return o.str();
}

namespace {

std::vector<std::string> pc_names(const ContactFormation& cf) {
  std::vector<std::string> v;
  for (const auto& pc : cf) v.push_back(to_string(pc));
  return v;
}

constexpr const char* kValidationStyle = R"(
body { font-family: Helvetica, Arial, sans-serif; margin: 0 28px 28px 28px; color: #1b2631; background: #f7f9fb; }
h1 { font-size: 22px; } h2 { border-bottom: 2px solid #d5d8dc; padding-bottom: 4px; }
table { border-collapse: collapse; background: white; }
td, th { border: 1px solid #d5d8dc; padding: 4px 10px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
.pair { display: flex; gap: 12px; flex-wrap: wrap; background: white; border: 1px solid #d5d8dc; border-radius: 6px;
        padding: 10px; margin: 10px 0; }
.pair figure { margin: 0; width: 340px; } .pair svg { width: 340px; height: auto; }
.why { flex-basis: 100%; font-size: 13px; }
figcaption { font-size: 12px; line-height: 1.4; } pre { white-space: pre-wrap; font-size: 12.5px; }
.refuted { color: #b03a2e; font-weight: bold; } .confirmed { color: #1e8449; } .unconfirmed { color: #7d6608; }
li { font-size: 13px; margin: 2px 0; } code { font-size: 12.5px; }
)";

std::string verdict_class(Verdict v) {
  return v == Verdict::Refuted ? "refuted" : v == Verdict::Unconfirmed ? "unconfirmed" : "confirmed";
}

}  // namespace

std::string validation_html(const Validation& v) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>csgen validate: " << xml_escape(v.foreign_source)
    << "</title><style>" << kValidationStyle << "</style></head><body>\n";
  o << "<h1>csgen validate: " << xml_escape(v.foreign_source) << "</h1>\n<pre>" << xml_escape(validation_summary(v)) << "</pre>\n";
  SvgOptions opt;
  opt.width = 340;
  opt.css_class = "state-picture";
  o << "<h2>Refuted states</h2>\n";
  std::size_t refuted = 0;
  for (const auto& s : v.states) {
    if (s.verdict != Verdict::Refuted) continue;
    ++refuted;
    const ForeignState& fs = v.foreign_states[std::size_t(s.index)];
    StatePicture given;
    given.vertices = fs.float_vertices;
    given.cf = pc_names(s.given_cf);
    given.title = "given: state " + std::to_string(s.index) + " claims " + to_string(s.cf);
    given.highlight = pc_names(s.cf);
    o << "<div class=\"pair\" id=\"state-" << s.index << "\"><figure>" << state_svg(v.scene, given, opt)
      << "<figcaption>the given configuration; its exact CF is <code>" << xml_escape(to_string(s.given_cf)) << "</code>"
      << (s.given_free ? "" : " (not free)") << "</figcaption></figure>";
    if (s.certificate) {
      StatePicture real;
      real.vertices = s.certificate->vertices_float;
      real.cf = pc_names(s.cf);
      real.title = "certified: a configuration of " + to_string(s.cf);
      o << "<figure>" << state_svg(v.scene, real, opt) << "<figcaption>csgen's certified configuration of the claimed CF"
        << "</figcaption></figure>";
    } else {
      o << "<figure><figcaption>csgen found no certified configuration of <code>" << xml_escape(to_string(s.cf))
        << "</code>; the left picture shows what the given configuration really is</figcaption></figure>";
    }
    o << "<div class=\"why\"><span class=\"refuted\">refuted</span>: " << xml_escape(s.reason) << "</div></div>\n";
  }
  if (refuted == 0) o << "<p>None.</p>\n";
  o << "<h2>Refuted edges</h2>\n<ul>\n";
  std::size_t refuted_edges = 0;
  for (const auto& e : v.edges) {
    if (e.verdict != Verdict::Refuted) continue;
    ++refuted_edges;
    o << "<li>edge " << e.index << " (state " << e.from << " <code>" << xml_escape(to_string(v.states[std::size_t(e.from)].cf))
      << "</code> — state " << e.to << " <code>" << xml_escape(to_string(v.states[std::size_t(e.to)].cf)) << "</code>): "
      << xml_escape(e.reason) << "</li>\n";
  }
  if (refuted_edges == 0) o << "<li>None.</li>\n";
  o << "</ul>\n<h2>Every item</h2>\n<details><summary>" << v.states.size() << " states</summary><ul>\n";
  for (const auto& s : v.states) {
    o << "<li>state " << s.index << " <code>" << xml_escape(to_string(s.cf)) << "</code>: <span class=\""
      << verdict_class(s.verdict) << "\">" << to_string(s.verdict) << "</span> — " << xml_escape(s.reason) << "</li>\n";
  }
  o << "</ul></details>\n<details><summary>" << v.edges.size() << " edges</summary><ul>\n";
  for (const auto& e : v.edges) {
    o << "<li>edge " << e.index << " (" << e.from << " — " << e.to << "): <span class=\"" << verdict_class(e.verdict)
      << "\">" << to_string(e.verdict) << "</span> — " << xml_escape(e.reason) << "</li>\n";
  }
  o << "</ul></details>\n";
  if (v.completed && v.generated) {
    const ContactStateGraph& g = *v.generated;
    o << "<h2>Missing from the foreign graph</h2>\n<ul>\n";
    for (int id : v.missing_states) o << "<li>state <code>" << xml_escape(to_string(g.states[std::size_t(id)].cf)) << "</code></li>\n";
    for (int id : v.missing_transitions) {
      const Transition& t = g.transitions[std::size_t(id)];
      o << "<li>edge <code>" << xml_escape(to_string(g.states[std::size_t(t.from)].cf)) << "</code> — <code>"
        << xml_escape(to_string(g.states[std::size_t(t.to)].cf)) << "</code> (" << t.kind() << ": " << xml_escape(t.motion())
        << ")</li>\n";
    }
    o << "</ul>\n";
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace csgen
