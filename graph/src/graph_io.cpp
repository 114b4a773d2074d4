#include "csgen/graph/graph_io.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <thread>
#include <sstream>
#include <stdexcept>

#include "csgen/kernel/input_error.h"
#include "csgen/kernel/file_text.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/motion/certificate_json.h"
#include "parallel_for.h"

namespace csgen {
namespace {

using json = nlohmann::json;

json cf_json(const ContactFormation& cf) {
  json a = json::array();
  for (const auto& pc : cf) a.push_back(to_string(pc));
  return a;
}

}  // namespace

json assignment_to_json(const ChangeAssignment& a) {
  json changes = json::array();
  for (const auto& c : a.changes) {
    json j = {{"from", to_string(c.from)}};
    switch (c.action) {
      case PcChange::Action::Keep: j["action"] = "keep"; break;
      case PcChange::Action::Remove: j["action"] = "remove"; break;
      case PcChange::Action::Change:
        j["action"] = "change";
        j["to"] = to_string(c.to);
        j["category"] = c.category;
        break;
    }
    changes.push_back(j);
  }
  return changes;
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

namespace {

// A tube's centre, tangent or radius: each the decimal its double stands
// for, or the double itself (Tube's places; none for the radius).
void append_line_numbers(std::string& out, const std::vector<double>& v, const std::vector<signed char>& places) {
  out += '[';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    out += '"';
    if (const int p = places_of(places, i); p >= 0) {
      append_decimal(out, v[i], p);
    } else {
      append_exact_string(out, v[i]);
    }
    out += '"';
  }
  out += ']';
}

// A piece: its s-interval and its tube (centre line and radius). Its
// Krawczyk image (where q(s) - x~(s) lies) and, next to a changing end, its
// enclosure of q'(s) are not written: the checker computes both itself (with
// its own preconditioner, the float inverse of G_q at the centre) and goes
// on with its own; they were 20 % of a file (3.6 KB a transition on the
// paper's example). Written by hand: the pieces are most of a graph file,
// and a JSON tree of them costs more than the search.
void append_piece(std::string& out, const CertifiedPiece& p) {
  out += "{\"s\":[\"";
  append_exact_string(out, p.tube.s_lo);
  out += "\",\"";
  append_exact_string(out, p.tube.s_hi);
  out += "\"],\"centre\":";
  append_line_numbers(out, p.tube.centre, p.tube.centre_places);
  out += ",\"tangent\":";
  append_line_numbers(out, p.tube.tangent, p.tube.tangent_places);
  out += ",\"radius\":";
  append_line_numbers(out, p.tube.radius, {});
  if (p.precision_bits > 53) out += ",\"precision_bits\":" + std::to_string(p.precision_bits);
  out += '}';
}

// The rest of a witness by hand too, in the form nlohmann's dump() gives
// (keys sorted, no blanks): building it as a JSON tree and dumping that was
// half of the witness text's cost (the rows' polynomials), which every
// certified transition pays once (compact_witnesses, or the file's writing).
void append_string(std::string& out, const std::string& text) {
  if (text.find_first_of("\"\\") == std::string::npos &&
      std::none_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; })) {
    out += '"';
    out += text;
    out += '"';
  } else {
    out += json(text).dump();  // (escapes: never in csgen's own labels)
  }
}

template <class List, class Each>
void append_list(std::string& out, const List& list, Each&& each) {
  out += '[';
  bool first = true;
  for (const auto& x : list) {
    if (!first) out += ',';
    first = false;
    each(x);
  }
  out += ']';
}

void append_exact_list(std::string& out, const std::vector<Rational>& v) {
  append_list(out, v, [&](const Rational& x) { append_string(out, to_exact_string(x)); });
}

void append_exact_box(std::string& out, const Box& b) {
  out += '[';
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i) out += ',';
    out += '[';
    append_string(out, to_exact_string(b.lo[i]));
    out += ',';
    append_string(out, to_exact_string(b.hi[i]));
    out += ']';
  }
  out += ']';
}

void append_cf(std::string& out, const ContactFormation& cf) {
  append_list(out, cf, [&](const PrincipalContact& pc) { append_string(out, to_string(pc)); });
}

// polynomial_to_json's form: [["c", "x0", "y1"], ["c", "x2"], ["c"], ...].
void append_polynomial(std::string& out, const QuadraticPolynomial& p) {
  auto var = [&](int v) {
    out += ",\"";
    out += v % 2 == 0 ? 'x' : 'y';
    out += std::to_string(v / 2);
    out += '"';
  };
  append_list(out, p.terms(), [&](const Term& t) {
    out += '[';
    append_string(out, to_exact_string(t.c));
    if (t.i >= 0) var(t.i);
    if (t.j >= 0) var(t.j);
    out += ']';
  });
}

// A link's length equation (ConstraintSystem's "length ek" rows) is given
// by its link alone, {"link": k}, which the checker writes out from the
// scene: three rows of every segment, 7 % of a graph file written out.
// -1: another row.
int length_row_link(const PathRow& r) {
  static constexpr std::string_view kPrefix = "length e";
  if (r.label.size() <= kPrefix.size() || r.label.compare(0, kPrefix.size(), kPrefix) != 0 || !(r.p1 == r.p0)) return -1;
  int k = 0;
  for (std::size_t i = kPrefix.size(); i < r.label.size(); ++i) {
    if (r.label[i] < '0' || r.label[i] > '9') return -1;
    k = 10 * k + (r.label[i] - '0');
  }
  return k;
}

// r when the box is [c - r, c + r] in every coordinate, r > 0.
std::optional<Rational> uniform_radius(const Box& b, const std::vector<Rational>& c) {
  if (c.empty() || c.size() != b.size()) return std::nullopt;
  const Rational r = b.hi[0] - c[0];
  if (!(r > 0)) return std::nullopt;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (b.hi[i] - c[i] != r || c[i] - b.lo[i] != r) return std::nullopt;
  return r;
}

// Whether row w of `seg` starts where row w of `previous` ends (its p0 is
// the previous p1): on a path's junctions most rows do (the CF's equations,
// the slices moving on), and such a row is written without p0.
bool row_continues(const PathSegment& seg, const PathSegment* previous, std::size_t w) {
  return previous && previous->rows.size() == seg.rows.size() && seg.rows[w].p0 == previous->rows[w].p1;
}

// A segment's object without its closing brace (the pieces follow).
// `previous`: the path's segment before it, if any.
void append_segment_head(std::string& out, const CertifiedSegment& cs, const PathSegment* previous) {
  const PathSegment& seg = cs.segment;
  // A tightened end's box centre +- r (Box::short_around's) as its centre
  // and r: 7 % of a file less, written out as a box.
  const std::optional<Rational> radius = cs.end_tightened ? uniform_radius(cs.end_box, cs.end_centre) : std::nullopt;
  out += '{';
  if (!radius) {
    out += "\"end_box\":";
    append_exact_box(out, cs.end_box);
    out += ',';
  }
  if (cs.end_tightened) {
    out += "\"end_centre\":";
    append_exact_list(out, cs.end_centre);
    out += ',';
  }
  out.pop_back();  // (the last comma)
  if (seg.end_cf) {
    out += ",\"end_cf\":";
    append_cf(out, *seg.end_cf);
  }
  if (radius) {
    out += ",\"end_radius\":";
    append_string(out, to_exact_string(*radius));
  }
  if (seg.end_cf) out += seg.end_side > 0 ? ",\"end_side\":\"s=1\"" : ",\"end_side\":\"s=0\"";
  out += cs.end_tightened ? ",\"end_tightened\":true" : ",\"end_tightened\":false";
  out += ",\"holds\":";
  append_cf(out, seg.holds);
  out += ",\"kind\":";
  append_string(out, to_string(seg.kind));
  // Rows that continue the previous segment's give no p0 ("rows_continue":
  // p0 is that segment's p1 at the same place), and a constant one only its
  // label: 8 % of a 4-link file, where joins run through 16 segments.
  bool continues = false;
  for (std::size_t w = 0; w < seg.rows.size() && !continues; ++w)
    continues = length_row_link(seg.rows[w]) < 0 && row_continues(seg, previous, w);
  out += ",\"rows\":";
  std::size_t w = 0;
  append_list(out, seg.rows, [&](const auto& r) {
    const bool from_previous = continues && row_continues(seg, previous, w++);
    if (const int link = length_row_link(r); link >= 0) {  // (its label would only repeat the link)
      out += "{\"link\":" + std::to_string(link) + '}';
      return;
    }
    out += "{\"label\":";
    append_string(out, r.label);
    if (!from_previous) {
      out += ",\"p0\":";
      append_polynomial(out, r.p0);
    }
    if (!(r.p1 == r.p0)) {  // (a row constant in s has p0 only: most rows are)
      out += ",\"p1\":";
      append_polynomial(out, r.p1);
    }
    out += '}';
  });
  if (continues) out += ",\"rows_continue\":true";
}

// The endpoint; its box is left out when it is the last segment's end box
// (a passed point Krawczyk box of G(., 1): where the checker knows the path
// ends), as it nearly always is.
void append_endpoint(std::string& out, const WitnessPath& path) {
  const CertifiedSegment& last = path.segments.back();
  const bool at_end_box = !path.endpoint_tightened && last.end_tightened && path.endpoint.lo == last.end_box.lo &&
                          path.endpoint.hi == last.end_box.hi;
  out += '{';
  if (!at_end_box) {
    out += "\"box\":";
    append_exact_box(out, path.endpoint);
    out += ',';
  }
  if (path.endpoint_tightened) {
    out += "\"centre\":";
    append_exact_list(out, path.endpoint_centre);
    out += ',';
  }
  out += path.endpoint_tightened ? "\"tightened\":true}" : "\"tightened\":false}";
}

// The witness as JSON text: each segment's object with "pieces" appended.
void append_witness(std::string& out, const WitnessPath& path) {
  out += "{\"segments\":[";
  for (std::size_t k = 0; k < path.segments.size(); ++k) {
    if (k) out += ',';
    append_segment_head(out, path.segments[k], k ? &path.segments[k - 1].segment : nullptr);
    out += ",\"pieces\":[";
    const auto& pieces = path.segments[k].pieces;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      if (p) out += ',';
      append_piece(out, pieces[p]);
    }
    out += "]}";
  }
  out += "],\"endpoint\":";
  append_endpoint(out, path);
  out += '}';
}

}  // namespace

void append_witness_text(std::string& out, const WitnessPath& path) { append_witness(out, path); }

json witness_to_json(const WitnessPath& path) {
  std::string text;
  append_witness(text, path);
  return json::parse(text);
}

json stats_to_json(const ContactStateGraph& graph) {
  const GraphStats& st = graph.stats;
  json rules = json::object();
  for (std::size_t r = 0; r < 10; ++r) rules[std::to_string(r + 1)] = st.rule_pruned[r];
  std::map<std::size_t, std::size_t> cardinalities;
  for (const auto& s : graph.states) ++cardinalities[s.cf.cardinality()];
  json by_card = json::object();
  for (const auto& [k, v] : cardinalities) by_card[std::to_string(k)] = v;
  json seeds = json::array();
  for (const auto& s : st.seeds) {
    json sj = {{"cf", s.cf}, {"certified", s.certified}, {"states_contributed", s.states_contributed}, {"automatic", s.automatic}};
    if (!s.reason.empty()) sj["reason"] = s.reason;
    seeds.push_back(sj);
  }
  json variants = json::object();
  for (const auto& [k, v] : st.found_by_variant) variants[k] = v;
  json families = json::object();
  for (const auto& [k, v] : st.search.variants)
    families[k] = {{"tried", v.tried}, {"ended_not_free", v.ended_not_free}, {"failed_before_tracking", v.failed_before_tracking}, {"tracked", v.tracked}, {"valid", v.valid}, {"seconds", v.seconds}};
  return {{"raw_combinations", st.raw_combinations},
          {"candidates", st.candidates},
          {"hypothesized", st.hypothesized},
          {"rule_pruned", rules},
          {"distinct_hypothesized", st.distinct_hypothesized},
          {"geometrically_valid", st.geometrically_valid},
          {"rejected", st.rejected},
          {"mixed", st.mixed},
          {"unrealizable", st.unrealizable},
          {"uncertified", st.uncertified},
          {"state_certificate_failed", st.state_certificate_failed},
          {"states_over_cap", st.states_over_cap},
          {"found_by_reverse_end", st.found_by_reverse_end},
          {"found_from_other_representative", st.found_from_other_representative},
          {"found_by_reversal", st.found_by_reversal},
          {"representatives", st.representatives},
          {"retried", st.retried},
          {"join_attempts", st.join_attempts},
          {"joins", st.joins},
          {"states", graph.states.size()},
          {"transitions", graph.transitions.size()},
          {"states_by_cardinality", by_card},
          {"found_by_variant", variants},
          {"search_variants", families},
          {"seeds", seeds},
          {"krawczyk", {{"double_tests", st.krawczyk.double_tests}, {"double_passes", st.krawczyk.double_passes},
                        {"mpfi_tests", st.krawczyk.mpfi_tests}, {"mpfi_passes", st.krawczyk.mpfi_passes},
                        {"escalations", st.krawczyk.escalations}}},
          {"witness", {{"segments", st.search.segments}, {"pieces", st.search.pieces},
                       {"seconds_search", st.search.seconds_search}, {"seconds_certify", st.search.seconds_certify}}},
          {"seconds", {{"seeds", st.seconds_seeds}, {"hypothesize", st.seconds_hypothesize},
                       {"transitions", st.seconds_transitions}, {"new_states", st.seconds_states},
                       {"joins", st.seconds_joins}, {"total", st.seconds_total}}}};
}

namespace {

// A transition's witness as the file's text, from whichever form it is
// kept in (the structure, or compact: the text compressed); false if none.
bool append_transition_witness(std::string& out, const ContactStateGraph& graph, const Transition& t) {
  if (t.witness) {
    append_witness(out, *t.witness);
    return true;
  }
  if (!t.witness_spooled) return false;
  if (!graph.witness_spool) throw std::logic_error("a spooled witness without the graph's spool");
  out += graph.witness_spool->read(*t.witness_spooled);
  return true;
}

json state_json(const ContactStateGraph& g, const ContactState& s, bool with_witnesses);
json transition_json(const ContactStateGraph& g, const Transition& t, bool with_witnesses);
json graph_head_json(const ContactStateGraph& g);

// Each transition's line: its JSON with the witness spliced in as text.
std::string transition_line(const ContactStateGraph& graph, const json& item_json, std::size_t i) {
  std::string item = item_json.dump();
  std::string witness;
  if (append_transition_witness(witness, graph, graph.transitions[i])) {
    item.pop_back();  // the closing brace
    item += ",\"certificate\":" + witness + '}';
  }
  return item;
}

// Each state's line: its JSON with its joins' witnesses spliced in as text.
std::string state_line(const ContactStateGraph& graph, const json& item_json, std::size_t i) {
  const ContactState& st = graph.states[i];
  if (st.joins.empty()) return item_json.dump();
  json without = item_json;
  without.erase("joins");
  std::string item = without.dump();
  item.pop_back();  // the closing brace
  item += ",\"joins\":[";
  for (std::size_t k = 0; k < st.joins.size(); ++k) {
    if (k) item += ',';
    std::string j = item_json["joins"][k].dump();
    if (st.joins[k].witness) {
      j.pop_back();
      j += ",\"certificate\":";
      append_witness(j, *st.joins[k].witness);
      j += '}';
    }
    item += j;
  }
  item += "]}";
  return item;
}

// The JSON of graph_to_json without the witnesses, which are spliced in as
// text (one transition per line), written to `out` as it is made: the
// states' and transitions' lines in chunks built on several threads, each
// item's JSON made, written and freed within its chunk (the witnesses are
// most of the file, 200 MB for the paper example, and a whole graph's JSON
// tree is several times its transitions' size in memory), so that neither
// the whole text, nor all its lines, nor the whole tree is ever held at once.
void write_graph(std::ostream& out, const ContactStateGraph& graph, int threads) {
  auto write_items = [&](std::size_t count, const std::function<std::string(std::size_t)>& line) {
    out << "[";
    const std::size_t chunk = 256;
    std::vector<std::string> lines(chunk);
    for (std::size_t begin = 0; begin < count; begin += chunk) {
      const std::size_t n = std::min(chunk, count - begin);
      parallel_for(n, std::max(1, threads), [&](std::size_t k) { lines[k] = line(begin + k); });
      for (std::size_t k = 0; k < n; ++k) {
        out << (begin + k ? ",\n  " : "\n  ") << lines[k];
        std::string().swap(lines[k]);
      }
    }
    out << (count == 0 ? "]" : "\n ]");
  };
  // The keys in graph_to_json's (sorted) order, the two lists in their places.
  json g = graph_head_json(graph);
  g["states"] = nullptr;
  g["transitions"] = nullptr;
  out << "{\n";
  bool first_key = true;
  for (auto it = g.begin(); it != g.end(); ++it) {
    if (!first_key) out << ",\n";
    first_key = false;
    out << " " << json(it.key()).dump() << ": ";
    if (it.key() == "transitions") {
      write_items(graph.transitions.size(), [&](std::size_t i) {
        return transition_line(graph, transition_json(graph, graph.transitions[i], /*with_witnesses=*/false), i);
      });
    } else if (it.key() == "states") {
      write_items(graph.states.size(), [&](std::size_t i) {
        return state_line(graph, state_json(graph, graph.states[i], /*with_witnesses=*/false), i);
      });
    } else {
      std::string block = it->dump(1);
      // Indent the nested block by one more space so it sits under its key.
      for (std::size_t p = 0; (p = block.find('\n', p)) != std::string::npos; p += 2) block.insert(p + 1, " ");
      out << block;
    }
  }
  out << "\n}\n";
}

}  // namespace

std::string graph_file_text(const ContactStateGraph& graph, int threads) {
  std::ostringstream out;
  write_graph(out, graph, threads);
  return out.str();
}

void write_graph_file(const std::string& path, const ContactStateGraph& graph, int threads) {
  write_file_atomically(path, [&](std::ostream& out) { write_graph(out, graph, threads); });
}

namespace {
// What pictures draw of a transition: its certified witness's samples
// (inside its tubes; csgen verify checks them there), a transition
// certified as another's reverse the reverse's samples backwards, and a
// float-only one the numeric path's.
std::vector<std::vector<double>> drawn_samples(const ContactStateGraph& g, const Transition& t) {
  if (t.witness || t.witness_spooled) return witness_samples(g, t);
  if (t.reverse_of >= 0) {
    const Transition& r = g.transitions[std::size_t(t.reverse_of)];
    if (r.witness || r.witness_spooled) {
      std::vector<std::vector<double>> s = witness_samples(g, r);
      return {s.rbegin(), s.rend()};
    }
  }
  return t.samples;
}
}  // namespace

namespace {
json state_json(const ContactStateGraph& g, const ContactState& s, bool with_witnesses) {
  json sj = {{"id", s.id}, {"cf", cf_json(s.cf)}, {"dimension", s.dimension}, {"seed", s.seed}, {"vertices", s.vertices}};
  if (s.certificate) {
    // Certified labels, for pictures and reports ("?": the box could not decide it).
    json joints = json::array(), labels = json::array();
    for (const auto& js : s.certificate->joint_states) joints.push_back(js ? std::string(to_string(*js)) : "?");
    for (VertexLabel l : s.certificate->b_labels) labels.push_back(std::string(to_string(l)));
    sj["joint_states"] = joints;
    sj["b_vertex_labels"] = labels;
  }
  std::optional<ConstraintSystem> sys;  // (built once for the state's certificates)
  auto system = [&]() -> const ConstraintSystem& {
    if (!sys) sys.emplace(g.scene, s.cf);
    return *sys;
  };
  if (s.certificate) sj["certificate"] = state_certificate_to_json(*s.certificate, system());
  if (!s.representatives.empty()) {
    // Representatives 1, 2, ... (the state's own certificate is 0).
    json reps = json::array();
    for (const auto& r : s.representatives) {
      json rj = {{"vertices", r.vertices}};
      if (r.certificate) rj["certificate"] = state_certificate_to_json(*r.certificate, system());
      reps.push_back(rj);
    }
    sj["representatives"] = reps;
    // Regions: representatives grouped by certified CF-compliant joins.
    sj["regions"] = s.regions();
    // (Their witnesses spliced in as text by write_graph when streamed.)
    json joins = json::array();
    for (const auto& jn : s.joins) {
      json jj = {{"from", jn.from}, {"to", jn.to}};
      if (jn.witness) {
        jj["samples"] = jn.witness->samples;
        if (with_witnesses) jj["certificate"] = witness_to_json(*jn.witness);
      }
      joins.push_back(jj);
    }
    sj["joins"] = joins;
  }
  return sj;
}

json transition_json(const ContactStateGraph& g, const Transition& t, bool with_witnesses) {
  json tj = {{"id", t.id},         {"from", t.from},         {"to", t.to},
             {"kind", t.kind()},   {"motion", t.motion()},   {"categories", t.categories()},
             {"changes", assignment_to_json(t.assignment)}, {"variant", t.variant},
             {"certified", t.certified}, {"samples", drawn_samples(g, t)}};
  if (t.from_representative != 0) tj["from_representative"] = t.from_representative;
  if (t.reverse_of >= 0) tj["reverse_of"] = t.reverse_of;
  // The regions it leaves and reaches, where certified: a witness leaves
  // its start representative's region; a transition run backwards reaches
  // the region its reverse leaves. (An arrival's end is placed in no
  // region: its configuration is no representative.)
  if (t.from_representative >= 0) tj["from_region"] = g.states[std::size_t(t.from)].region_of(t.from_representative);
  if (t.reverse_of >= 0) {
    const Transition& r = g.transitions[std::size_t(t.reverse_of)];
    tj["to_region"] = g.states[std::size_t(t.to)].region_of(r.from_representative);
  }
  if (std::string text; with_witnesses && append_transition_witness(text, g, t)) tj["certificate"] = json::parse(text);
  return tj;
}
}  // namespace

namespace {
// Everything of the graph's JSON but its states and transitions.
json graph_head_json(const ContactStateGraph& g) {
  json j;
  j["format"] = "csgen-graph/1";
  j["generator"] = {{"name", "csgen"}, {"version", "0.1.0"}, {"mode", g.certified ? "certified" : "float-only"}};
  j["scene"] = scene_to_json(g.scene);
  j["stats"] = stats_to_json(g);
  return j;
}
}  // namespace

json graph_to_json(const ContactStateGraph& g, bool with_witnesses, int threads) {
  json j = graph_head_json(g);
  // Each state's and transition's JSON on its own (in parallel), then in order.
  std::vector<json> states(g.states.size()), transitions(g.transitions.size());
  parallel_for(states.size(), std::max(1, threads),
               [&](std::size_t i) { states[i] = state_json(g, g.states[i], with_witnesses); });
  parallel_for(transitions.size(), std::max(1, threads),
               [&](std::size_t i) { transitions[i] = transition_json(g, g.transitions[i], with_witnesses); });
  j["states"] = json(std::move(states));
  j["transitions"] = json(std::move(transitions));
  return j;
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp-csgen";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path, "", "cannot write file");
    try {
      if (wants_zstd(path)) {  // graph.json.zst: compressed as it is written
        ZstdOStream z(out);
        write(z);
        z.finish();
        if (!z) out.setstate(std::ios::badbit);
      } else {
        write(out);
      }
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    if (!out.flush()) {
      std::remove(tmp.c_str());
      throw InputError(path, "", "cannot write file");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path, "", "cannot write file");
  }
}

void write_text_file(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

namespace {

// "x0,y0 x1,y1 ...": each double in its shortest text that reads back equal
// (csgen validate reads GraphML nodes' vertices so).
std::string vertex_text(const std::vector<std::array<double, 2>>& vertices) {
  std::string out;
  for (const auto& v : vertices) {
    out += (out.empty() ? "" : " ") + json(v[0]).dump() + "," + json(v[1]).dump();
  }
  return out;
}

}  // namespace

std::string graph_to_graphml(const ContactStateGraph& g) {
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<graphml xmlns="http://graphml.graphdrawing.org/xmlns" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:schemaLocation="http://graphml.graphdrawing.org/xmlns http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd">
  <key id="cf" for="node" attr.name="cf" attr.type="string"/>
  <key id="card" for="node" attr.name="cardinality" attr.type="int"/>
  <key id="dim" for="node" attr.name="dimension" attr.type="int"/>
  <key id="seed" for="node" attr.name="seed" attr.type="boolean"/>
  <key id="label" for="node" attr.name="label" attr.type="string"/>
  <key id="vertices" for="node" attr.name="vertices" attr.type="string"/>
  <key id="kind" for="edge" attr.name="kind" attr.type="string"/>
  <key id="category" for="edge" attr.name="category" attr.type="string"/>
  <key id="motion" for="edge" attr.name="motion" attr.type="string"/>
  <key id="certified" for="edge" attr.name="certified" attr.type="boolean"/>
  <graph id="G" edgedefault="directed">
)";
  for (const auto& s : g.states) {
    o << "    <node id=\"s" << s.id << "\"><data key=\"cf\">" << xml_escape(to_string(s.cf)) << "</data><data key=\"card\">"
      << s.cf.cardinality() << "</data><data key=\"dim\">" << s.dimension << "</data><data key=\"seed\">"
      << (s.seed ? "true" : "false") << "</data><data key=\"label\">" << xml_escape(to_string(s.cf))
      << "</data><data key=\"vertices\">" << vertex_text(s.vertices) << "</data></node>\n";
  }
  for (const auto& t : g.transitions) {
    std::string cats;
    for (int c : t.categories()) cats += (cats.empty() ? "" : ",") + std::to_string(c);
    o << "    <edge id=\"t" << t.id << "\" source=\"s" << t.from << "\" target=\"s" << t.to << "\"><data key=\"kind\">"
      << t.kind() << "</data><data key=\"category\">" << cats << "</data><data key=\"motion\">" << xml_escape(t.motion())
      << "</data><data key=\"certified\">" << (t.certified ? "true" : "false") << "</data></edge>\n";
  }
  o << "  </graph>\n</graphml>\n";
  return o.str();
}

std::string graph_to_dot(const ContactStateGraph& g) {
  std::ostringstream o;
  o << "graph csgen {\n  graph [overlap=false, splines=true, rankdir=TB];\n"
       "  node [shape=box, style=\"rounded,filled\", fillcolor=\"#eef3fb\", fontname=\"Helvetica\", fontsize=10];\n"
       "  edge [fontname=\"Helvetica\", fontsize=8];\n";
  std::map<std::size_t, std::vector<int>> by_card;
  for (const auto& s : g.states) by_card[s.cf.cardinality()].push_back(s.id);
  for (const auto& [card, ids] : by_card) {
    o << "  subgraph cluster_card" << card << " {\n    label=\"cardinality " << card << "\"; style=dashed; color=\"#9aa8bd\";\n";
    for (int id : ids) {
      const ContactState& s = g.states[std::size_t(id)];
      o << "    s" << id << " [label=\"" << to_string(s.cf) << "\\ndim " << s.dimension << "\"";
      if (s.seed) o << ", fillcolor=\"#ffe4a8\", penwidth=2";
      o << "];\n";
    }
    o << "  }\n";
  }
  for (const auto& t : g.transitions) {
    std::string cats;
    for (int c : t.categories()) cats += (cats.empty() ? "" : ",") + std::to_string(c);
    o << "  s" << t.from << " -- s" << t.to << " [label=\"" << (cats.empty() ? "remove" : cats) << "\", "
      << (t.kind() == "arrival" ? "color=\"#2b6cb0\"" : "color=\"#c05621\", style=dashed");
    if (!t.certified) o << ", penwidth=0.5";
    o << "];\n";
  }
  o << "}\n";
  return o.str();
}

std::string summary_table(const ContactStateGraph& g) {
  const GraphStats& st = g.stats;
  std::ostringstream o;
  char line[200];
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(line, sizeof line, "  %-34s %s\n", name, value.c_str());
    o << line;
  };
  o << "csgen generate: " << (g.scene.name.empty() ? g.scene.source : g.scene.name) << " ("
    << (g.certified ? "certified" : "float-only, nothing certified") << ")\n";
  std::string by_card;
  for (const auto& [k, v] : st.states_by_cardinality) {
    by_card += (by_card.empty() ? "" : ", ") + std::to_string(v) + " of card " + std::to_string(k);
  }
  row("states", std::to_string(st.states) + "  (" + by_card + ")");
  row("transitions", std::to_string(st.transitions));
  row("raw keep/change/remove assignments", std::to_string(st.raw_combinations));
  row("hypothesized (after the rules)", std::to_string(st.hypothesized) + "  of " + std::to_string(st.candidates) +
                                            " candidate CFs; " + std::to_string(st.distinct_hypothesized) + " distinct");
  std::string rules;
  for (std::size_t r = 0; r < 10; ++r) rules += (r ? " " : "") + std::to_string(st.rule_pruned[r]);
  row("pruned by rule 1..10", rules);
  std::string how;
  auto part = [&](std::uint64_t v, const std::string& what) {
    if (v) how += (how.empty() ? "" : ", ") + std::to_string(v) + " " + what;
  };
  part(st.found_from_other_representative, "from another representative");
  part(st.found_by_reverse_end, "from where the opposite motion ended");
  part(st.found_by_reversal, "as the opposite departure run backwards");
  row(g.certified ? "geometrically valid (certified)" : "geometrically valid (numeric)",
      std::to_string(st.geometrically_valid) + (how.empty() ? "" : "  (" + how + ")"));
  if (st.representatives)
    row("further representatives", std::to_string(st.representatives) + "  (" + std::to_string(st.retried) +
                                       " hypotheses checked again from them)");
  if (st.join_attempts) {
    std::size_t several = 0, regions = 0;
    for (const auto& s : g.states) {
      const std::size_t r = s.regions().size();
      regions += r;
      several += r > 1;
    }
    row("regions", std::to_string(regions) + " in " + std::to_string(g.states.size()) + " states (" +
                       std::to_string(st.joins) + " of " + std::to_string(st.join_attempts) +
                       " pairs of representatives joined" + (g.certified ? ", certified" : "") + "; " +
                       std::to_string(several) + " states with several)");
  }
  row("rejected (no motion found)", std::to_string(st.rejected) + "  (" + std::to_string(st.mixed) + " mixing up/down changes, " +
                                         std::to_string(st.unrealizable) + " into CFs no free configuration has)");
  row("uncertified (numeric motion only)", std::to_string(st.uncertified));
  if (st.state_certificate_failed) row("new state not certified", std::to_string(st.state_certificate_failed));
  if (st.states_over_cap) {
    row("INCOMPLETE", std::to_string(st.states_over_cap) + " motions into new CFs left out: the graph reached " +
                          std::to_string(g.states.size()) + " states, the cap (--max-states)");
  }
  std::string seeds;
  for (const auto& s : st.seeds) {
    seeds += (seeds.empty() ? "" : "; ") + s.cf + " -> " + std::to_string(s.states_contributed) + (s.automatic ? " (auto)" : "");
  }
  row("seeds (states contributed)", seeds);
  std::snprintf(line, sizeof line, "%.3f s (transitions %.3f, new states %.3f, joins %.3f, hypotheses %.3f, seeds %.3f)",
                st.seconds_total, st.seconds_transitions, st.seconds_states, st.seconds_joins, st.seconds_hypothesize,
                st.seconds_seeds);
  row("time", line);
  return o.str();
}

}  // namespace csgen
