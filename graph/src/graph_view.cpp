#include "csgen/graph/graph_view.h"

#include "csgen/kernel/rational.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "csgen/kernel/file_text.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"

namespace csgen {
namespace {

using json = nlohmann::json;

// A reader that names the place of every problem.
struct ViewReader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& place, const std::string& problem) const { throw InputError(file, place, problem); }
  const json& member(const json& j, const char* key, const std::string& place) const {
    if (!j.is_object()) fail(place, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) fail(place, std::string("missing \"") + key + "\"");
    return *it;
  }
  const json& array(const json& j, const std::string& place) const {
    if (!j.is_array()) fail(place, "expected an array");
    return j;
  }
  int integer(const json& j, const std::string& place) const {
    if (!j.is_number_integer()) fail(place, "expected an integer");
    return j.get<int>();
  }
  std::string string(const json& j, const std::string& place) const {
    if (!j.is_string()) fail(place, "expected a string");
    return j.get<std::string>();
  }
  // A float view: the exact reader keeps float literals as their text.
  double real(const json& j, const std::string& place) const {
    if (j.is_number()) return j.get<double>();
    if (!j.is_string()) fail(place, "expected a number");
    const std::string& s = j.get_ref<const std::string&>();
    if (s.find('/') != std::string::npos) {
      // A fraction (exact numbers are decimals or fractions, "p/q"): read
      // exactly, then rounded to the nearest double.
      const ParsedNumber p = parse_exact_number(s);
      if (!p.value) fail(place, "not a finite number: \"" + s.substr(0, 40) + "\"");
      const double v = to_double(*p.value);
      if (!std::isfinite(v)) fail(place, "not a finite number: \"" + s.substr(0, 40) + "\"");
      return v;
    }
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) fail(place, "not a finite number: \"" + s.substr(0, 40) + "\"");
    return v;
  }
  std::vector<std::string> strings(const json& j, const std::string& place) const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < array(j, place).size(); ++i) out.push_back(string(j[i], place + "[" + std::to_string(i) + "]"));
    return out;
  }
  FloatVertices points(const json& j, const std::string& place) const {
    FloatVertices out;
    for (std::size_t i = 0; i < array(j, place).size(); ++i) {
      const std::string p = place + "[" + std::to_string(i) + "]";
      if (!j[i].is_array() || j[i].size() != 2) fail(p, "expected a point [x, y]");
      out.push_back({real(j[i][0], p + "[0]"), real(j[i][1], p + "[1]")});
    }
    return out;
  }
};

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string certificate_summary(const ViewReader& r, const json& c, const std::string& place) {
  const std::string kind = r.string(r.member(c, "kind", place), place + ".kind");
  if (kind == "exact") return "exact rational configuration";
  std::string out = kind;
  if (kind == "box") {
    double radius = 0;
    const json& box = r.array(r.member(c, "box", place), place + ".box");
    for (std::size_t i = 0; i < box.size(); ++i) {
      const std::string p = place + ".box[" + std::to_string(i) + "]";
      if (!box[i].is_array() || box[i].size() != 2) r.fail(p, "expected an interval [lo, hi]");
      radius = std::max(radius, (r.real(box[i][1], p) - r.real(box[i][0], p)) / 2);
    }
    out += ", Krawczyk radius " + short_number(radius);
    if (auto s = c.find("slices"); s != c.end() && s->is_array()) out += ", " + std::to_string(s->size()) + " slice(s)";
  }
  // (Only what csgen verify checks: the box and its slices. The generator's
  // precision and its list of redundant incidences are its own account.)
  return out;
}

std::string value_text(const json& v) {
  if (v.is_string()) {
    // Seconds are float literals kept as text: show three significant digits.
    char* end = nullptr;
    const std::string& s = v.get_ref<const std::string&>();
    const double d = std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0' ? short_number(d) : s;
  }
  return v.dump();
}

std::vector<std::pair<std::string, std::string>> stats_rows(const json& st) {
  std::vector<std::pair<std::string, std::string>> rows;
  if (!st.is_object()) return rows;
  auto add = [&](const char* key, const char* label) {
    if (auto it = st.find(key); it != st.end() && (it->is_number() || it->is_string())) rows.push_back({label, value_text(*it)});
  };
  add("states", "states");
  if (auto it = st.find("states_by_cardinality"); it != st.end() && it->is_object()) {
    std::string by;
    for (const auto& [k, v] : it->items()) by += (by.empty() ? "" : ", ") + value_text(v) + " of card " + k;
    rows.push_back({"states by cardinality", by});
  }
  add("transitions", "transitions");
  add("raw_combinations", "raw keep/change/remove assignments");
  add("hypothesized", "hypothesized (after the rules)");
  add("distinct_hypothesized", "distinct hypothesized CFs");
  if (auto it = st.find("rule_pruned"); it != st.end() && it->is_object()) {
    std::string by;
    for (int k = 1; k <= 10; ++k) {
      auto r = it->find(std::to_string(k));
      by += (k > 1 ? " " : "") + (r == it->end() ? std::string("-") : value_text(*r));
    }
    rows.push_back({"pruned by rule 1..10", by});
  }
  add("geometrically_valid", "geometrically valid (certified)");
  add("rejected", "rejected (no motion found)");
  add("mixed", "rejected as mixing up/down changes");
  add("unrealizable", "rejected: no free configuration has the target CF");
  add("uncertified", "uncertified (numeric motion only)");
  add("found_by_reverse_end", "found from where the opposite motion ended");
  if (auto it = st.find("search_variants"); it != st.end() && it->is_object()) {
    // Which search variants found the motions (the families in
    // docs/performance.md), most first.
    std::vector<std::pair<long, std::string>> found;
    for (const auto& [name, v] : it->items())
      if (auto n = v.find("valid"); v.is_object() && n != v.end() && n->is_number_integer() && n->get<long>() > 0)
        found.push_back({n->get<long>(), name});
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
    std::string by;
    for (const auto& [n, name] : found) by += (by.empty() ? "" : ", ") + name + " " + std::to_string(n);
    if (!by.empty()) rows.push_back({"motions found, by search variant", by});
  }
  if (auto s = st.find("seconds"); s != st.end() && s->is_object()) {
    if (auto t = s->find("total"); t != s->end()) rows.push_back({"generation time (s)", value_text(*t)});
  }
  return rows;
}

std::string dot_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

// One state and one transition of the file, read with the place named in every error.
StateView read_state_view(const ViewReader& r, const json& sj, std::size_t i, std::size_t n_vertices) {
  const std::string place = "states[" + std::to_string(i) + "]";
  StateView s;
  s.id = r.integer(r.member(sj, "id", place), place + ".id");
  if (s.id != int(i)) r.fail(place + ".id", "ids must be the states' positions");
  s.cf = r.strings(r.member(sj, "cf", place), place + ".cf");
  s.dimension = r.integer(r.member(sj, "dimension", place), place + ".dimension");
  s.seed = sj.value("seed", false);
  s.vertices = r.points(r.member(sj, "vertices", place), place + ".vertices");
  if (s.vertices.size() != n_vertices) r.fail(place + ".vertices", "expected " + std::to_string(n_vertices) + " chain vertices");
  if (auto js = sj.find("joint_states"); js != sj.end()) s.joint_states = r.strings(*js, place + ".joint_states");
  if (auto bl = sj.find("b_vertex_labels"); bl != sj.end()) s.b_labels = r.strings(*bl, place + ".b_vertex_labels");
  if (auto c = sj.find("certificate"); c != sj.end()) s.certificate = certificate_summary(r, *c, place + ".certificate");
  else s.certificate = "none (float-only)";
  if (auto reps = sj.find("representatives"); reps != sj.end()) {
    if (!reps->is_array()) r.fail(place + ".representatives", "expected an array");
    s.representatives = int(reps->size()) + 1;
  }
  if (auto rg = sj.find("regions"); rg != sj.end()) {
    const std::string rp = place + ".regions";
    if (!rg->is_array()) r.fail(rp, "expected an array");
    for (std::size_t g = 0; g < rg->size(); ++g) {
      const json& group = (*rg)[g];
      if (!group.is_array()) r.fail(rp + "[" + std::to_string(g) + "]", "expected an array");
      std::vector<int> members;
      for (std::size_t m = 0; m < group.size(); ++m)
        members.push_back(r.integer(group[m], rp + "[" + std::to_string(g) + "][" + std::to_string(m) + "]"));
      s.regions.push_back(std::move(members));
    }
  }
  return s;
}

TransitionView read_transition_view(const ViewReader& r, const json& tj, std::size_t i, std::size_t n_vertices,
                                    std::size_t state_count) {
  const std::string place = "transitions[" + std::to_string(i) + "]";
  TransitionView t;
  t.id = r.integer(r.member(tj, "id", place), place + ".id");
  t.from = r.integer(r.member(tj, "from", place), place + ".from");
  t.to = r.integer(r.member(tj, "to", place), place + ".to");
  for (int end : {t.from, t.to}) {
    if (end < 0 || end >= int(state_count)) r.fail(place, "names state " + std::to_string(end) + ", which does not exist");
  }
  t.kind = r.string(r.member(tj, "kind", place), place + ".kind");
  t.motion = tj.contains("motion") ? r.string(tj["motion"], place + ".motion") : "";
  t.variant = tj.contains("variant") ? r.string(tj["variant"], place + ".variant") : "";
  t.certified = tj.value("certified", false);
  if (auto c = tj.find("categories"); c != tj.end() && c->is_array()) {
    for (const auto& x : *c) t.categories.push_back(r.integer(x, place + ".categories"));
  }
  if (auto ch = tj.find("changes"); ch != tj.end() && ch->is_array()) {
    for (std::size_t k = 0; k < ch->size(); ++k) {
      const std::string cp = place + ".changes[" + std::to_string(k) + "]";
      const json& cj = (*ch)[k];
      ChangeView c;
      c.action = r.string(r.member(cj, "action", cp), cp + ".action");
      c.from = r.string(r.member(cj, "from", cp), cp + ".from");
      if (c.action == "change") {
        c.to = r.string(r.member(cj, "to", cp), cp + ".to");
        c.category = r.integer(r.member(cj, "category", cp), cp + ".category");
      }
      t.changes.push_back(std::move(c));
    }
  }
  const json& samples = r.array(r.member(tj, "samples", place), place + ".samples");
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::string sp = place + ".samples[" + std::to_string(k) + "]";
    const json& q = r.array(samples[k], sp);
    if (q.size() != 2 * n_vertices) r.fail(sp, "expected " + std::to_string(2 * n_vertices) + " coordinates");
    FloatVertices v;
    for (std::size_t j = 0; j < n_vertices; ++j) v.push_back({r.real(q[2 * j], sp), r.real(q[2 * j + 1], sp)});
    t.samples.push_back(std::move(v));
  }
  if (auto c = tj.find("certificate"); c != tj.end() && c->is_object()) {
    if (auto segs = c->find("segments"); segs != c->end() && segs->is_array()) {
      t.segments = int(segs->size());
      for (const auto& seg : *segs)
        if (seg.is_object() && seg.contains("pieces") && seg["pieces"].is_number_integer()) t.pieces += seg["pieces"].get<int>();
    }
  }
  return t;
}

}  // namespace

bool looks_like_graph_file(const std::string& path) {
  const std::string head = read_file_head(path, 4096);  // zstd-compressed or not
  return head.find("\"csgen-graph/1\"") != std::string::npos;
}

GraphView read_graph_view(const std::string& path) {
  // Witness-path data is counted, not stored.
  const json root = read_json_file_exact(path, {}, {"pieces", "rows", "system", "preconditioner"});
  const ViewReader r{path};
  if (!root.is_object()) r.fail("", "expected a JSON object");
  if (auto f = root.find("format"); f == root.end() || *f != "csgen-graph/1") r.fail("format", "not a csgen-graph/1 file");
  GraphView g{path, scene_from_json(r.member(root, "scene", ""), path, "scene"), {}, {}, {}, {}};
  if (auto gen = root.find("generator"); gen != root.end() && gen->is_object() && gen->contains("mode")) {
    g.mode = value_text((*gen)["mode"]);
  }
  const std::size_t n_vertices = g.scene.chain.links() + 1;
  const json& states = r.array(r.member(root, "states", ""), "states");
  for (std::size_t i = 0; i < states.size(); ++i) g.states.push_back(read_state_view(r, states[i], i, n_vertices));
  const json& transitions = r.array(r.member(root, "transitions", ""), "transitions");
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    g.transitions.push_back(read_transition_view(r, transitions[i], i, n_vertices, g.states.size()));
  }
  if (auto st = root.find("stats"); st != root.end()) g.stats = stats_rows(*st);
  // The witness data actually in the file (stats.witness also counts the
  // pieces of attempts whose certification failed).
  long segments = 0, pieces = 0;
  for (const auto& t : g.transitions) {
    segments += t.segments;
    pieces += t.pieces;
  }
  g.stats.push_back({"witness segments in the file", std::to_string(segments)});
  g.stats.push_back({"witness pieces in the file (each a parametric Krawczyk proof)", std::to_string(pieces)});
  return g;
}

StatePicture state_picture(const StateView& s) {
  StatePicture p;
  p.vertices = s.vertices;
  p.cf = s.cf;
  p.joint_states = s.joint_states;
  p.title = "state " + std::to_string(s.id) + (s.seed ? " (seed)" : "") + " · dimension " + std::to_string(s.dimension);
  return p;
}

PathPicture path_picture(const GraphView& g, const TransitionView& t) {
  PathPicture p;
  const StateView &from = g.states[std::size_t(t.from)], &to = g.states[std::size_t(t.to)];
  p.frames = t.samples;
  if (p.frames.empty()) p.frames = {from.vertices, to.vertices};
  p.from_cf = from.cf;
  p.to_cf = to.cf;
  for (const ChangeView& c : t.changes) {
    if (c.action == "keep") continue;
    p.changing_from.push_back(c.from);
    if (c.action == "change") p.changing_to.push_back(c.to);
  }
  std::string cats;
  for (int c : t.categories) cats += (cats.empty() ? "" : ", ") + std::to_string(c);
  p.title = "transition " + std::to_string(t.id) + ": state " + std::to_string(t.from) + " → " + std::to_string(t.to) +
            " · " + t.kind + (cats.empty() ? "" : " · category " + cats);
  p.caption = t.motion.empty() ? cf_text(from.cf) + " → " + cf_text(to.cf) : t.motion;
  return p;
}

std::string graph_engine(const GraphView& g, const std::string& requested) {
  if (requested != "auto") return requested;
  return g.states.size() <= 80 ? "dot" : "sfdp";
}

std::string graph_view_dot(const GraphView& g, const std::string& engine) {
  std::ostringstream o;
  const bool small = g.states.size() <= 40;  // small graphs show CFs in the nodes, large ones ids
  const bool layered = engine == "dot";
  std::map<std::size_t, std::vector<int>> by_card;
  for (const auto& s : g.states) by_card[s.cf.size()].push_back(s.id);
  const char* fills[] = {"#d6eaf8", "#d5f5e3", "#fdebd0", "#e8daef", "#fadbd8"};
  std::string legend;
  for (const auto& [card, ids] : by_card) {
    legend += std::string(legend.empty() ? "" : ", ") + std::to_string(ids.size()) + " with " + std::to_string(card) +
              " PC" + (card == 1 ? "" : "s");
  }
  o << "digraph csgen {\n  graph [fontname=\"Helvetica\", bgcolor=\"white\", labelloc=t, fontsize=14, label=\""
    << dot_escape(g.scene.name) << ": " << g.states.size() << " states (" << legend << "), " << g.transitions.size()
    << " transitions\"";
  if (layered) o << ", rankdir=TB, ranksep=0.6, nodesep=0.15";
  else o << ", overlap=prism, overlap_scaling=-4, sep=\"+4\", splines=false, outputorder=edgesfirst";
  o << "];\n  node [shape=box, style=\"rounded,filled\", color=\"#5d6d7e\", fontname=\"Helvetica\", fontsize=10, "
       "margin=\"0.06,0.03\", height=0.25];\n  edge [arrowsize=0.5, penwidth=0.7];\n";
  for (const auto& [card, ids] : by_card) {
    if (layered) {
      o << "  subgraph cluster_card" << card << " {\n    label=\"" << card << " PC" << (card == 1 ? "" : "s")
        << "\"; style=\"rounded,dashed\"; color=\"#aab7c4\"; fontsize=12;\n";
    }
    for (int id : ids) {
      const StateView& s = g.states[std::size_t(id)];
      o << "    s" << id << " [label=\"" << (small ? cf_text(s.cf) : std::to_string(id)) << "\", tooltip=\"state " << id
        << " " << cf_text(s.cf) << ", dimension " << s.dimension << "\", URL=\"#state-" << id << "\", fillcolor=\""
        << fills[std::min<std::size_t>(card, 5) - 1] << "\"";
      if (s.seed) o << ", peripheries=2, penwidth=1.6, color=\"#b9770e\"";
      o << "];\n";
    }
    if (layered) o << "  }\n";
  }
  // A transition and its opposite are drawn as one two-headed edge; the
  // arrowheads tell the kinds (filled: arrival, open: departure) and a
  // one-way edge is solid for an arrival, dashed for a departure.
  std::set<std::pair<int, int>> drawn;
  std::map<std::pair<int, int>, const TransitionView*> by_ends;
  for (const auto& t : g.transitions) by_ends[{t.from, t.to}] = &t;
  auto head = [](const TransitionView& t) { return t.kind == "arrival" ? "normal" : "onormal"; };
  for (const auto& t : g.transitions) {
    if (drawn.count({t.from, t.to})) continue;
    drawn.insert({t.from, t.to});
    auto back = by_ends.find({t.to, t.from});
    const bool both = back != by_ends.end();
    if (both) drawn.insert({t.to, t.from});
    o << "  s" << t.from << " -> s" << t.to << " [arrowhead=" << head(t);
    if (both) {
      o << ", dir=both, arrowtail=" << head(*back->second) << ", color=\"#6c3483\", tooltip=\"transitions " << t.id
        << " and " << back->second->id << "\"";
    } else {
      o << (t.kind == "arrival" ? ", color=\"#2e86c1\"" : ", color=\"#ca6f1e\", style=dashed") << ", tooltip=\"transition "
        << t.id << ": " << t.kind << "\"";
    }
    o << ", URL=\"#transition-" << t.id << "\"";
    if (!t.certified) o << ", penwidth=0.4";
    o << "];\n";
  }
  o << "}\n";
  return o.str();
}

}  // namespace csgen
