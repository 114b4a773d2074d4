#include "validation_file.h"

#include <map>
#include <set>

#include "reader.h"

namespace csgen::proofs {
namespace {

using Point = Point2<Rational>;

const std::set<std::string> kVerdicts = {"confirmed", "confirmed elsewhere", "refuted", "unconfirmed"};

struct ReportState {
  std::set<Pc> cf;
  std::string verdict, refutation;
  std::vector<Point> vertices;
  int synthetic = -1, representative = -1;  // where its certificate 0 went
  std::vector<int> more;                     // representatives of its further certificates
  const json* refutation_json = nullptr;
};

struct ReportEdge {
  int from = 0, to = 0;
  std::string verdict, refutation;
  const json* refutation_json = nullptr;
};

// ---- exact geometry of the report's numbers (the checker's own) ----

Rational dot(const Point& a, const Point& b) { return a.x * b.x + a.y * b.y; }
Point sub(const Point& a, const Point& b) { return {a.x - b.x, a.y - b.y}; }
Rational dist2(const Point& a, const Point& b) { return dot(sub(a, b), sub(a, b)); }
Rational cross(const Point& a, const Point& b) { return a.x * b.y - a.y * b.x; }

Rational dist2_to_segment(const Point& p, const Point& a, const Point& b) {
  const Point d = sub(b, a);
  const Rational l2 = dot(d, d);
  if (l2 == 0) return dist2(p, a);
  Rational t = dot(sub(p, a), d) / l2;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  return dist2(p, Point{a.x + t * d.x, a.y + t * d.y});
}

bool touch(const Point& a, const Point& b, const Point& c, const Point& d) {
  auto side = [](const Point& p, const Point& q, const Point& r) { return sgn(cross(sub(q, p), sub(r, p))); };
  const int o1 = side(a, b, c), o2 = side(a, b, d), o3 = side(c, d, a), o4 = side(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return dist2_to_segment(c, a, b) == 0 || dist2_to_segment(d, a, b) == 0 || dist2_to_segment(a, c, d) == 0 ||
         dist2_to_segment(b, c, d) == 0;
}

Rational dist2_segments(const Point& a, const Point& b, const Point& c, const Point& d) {
  if (touch(a, b, c, d)) return 0;
  Rational m = dist2_to_segment(a, c, d);
  for (const Rational& x : {dist2_to_segment(b, c, d), dist2_to_segment(c, a, b), dist2_to_segment(d, a, b)})
    if (x < m) m = x;
  return m;
}

// The squared distance between the two elements of a PC at the report's configuration.
Rational pc_gap2(const Scene& scene, const std::vector<Point>& v, const Pc& pc) {
  const Polygon& poly = scene.polygon;
  auto av = [&](int i) { return poly.vertex(std::size_t(i)); };
  auto ae = [&](int i) { return std::pair{av(i), poly.vertex(poly.next(std::size_t(i)))}; };
  auto be = [&](int k) { return std::pair{v[std::size_t(k)], v[std::size_t(k) + 1]}; };
  if (pc.kind_a == 'v' && pc.kind_b == 'v') return dist2(av(pc.a), v[std::size_t(pc.b)]);
  if (pc.kind_a == 'v') return dist2_to_segment(av(pc.a), be(pc.b).first, be(pc.b).second);
  if (pc.kind_b == 'v') return dist2_to_segment(v[std::size_t(pc.b)], ae(pc.a).first, ae(pc.a).second);
  return dist2_segments(ae(pc.a).first, ae(pc.a).second, be(pc.b).first, be(pc.b).second);
}

// CF_j is an LN neighbour of CF_i (paper §IV).
bool ln_neighbour(const Scene& scene, const std::set<Pc>& i, const std::set<Pc>& j) {
  if (i == j || j.size() > i.size()) return false;
  for (const Pc& q : j) {
    bool ok = i.count(q) > 0;
    for (const Pc& p : i) ok = ok || neighbouring(p, q, scene);
    if (!ok) return false;
  }
  return true;
}

// Regions of a state's representatives from its joins (union-find; regions
// ordered by their first representative, each ascending).
json regions_of(int representatives, const json& joins) {
  std::vector<int> parent(static_cast<std::size_t>(representatives));
  for (int r = 0; r < representatives; ++r) parent[std::size_t(r)] = r;
  auto root = [&](int r) {
    while (parent[std::size_t(r)] != r) r = parent[std::size_t(r)];
    return r;
  };
  for (const json& j : joins) {
    const int a = root(j["from"].get<int>()), b = root(j["to"].get<int>());
    parent[std::size_t(std::max(a, b))] = std::min(a, b);
  }
  std::map<int, std::size_t> index;
  json out = json::array();
  for (int r = 0; r < representatives; ++r) {
    auto [it, fresh] = index.emplace(root(r), out.size());
    if (fresh) out.push_back(json::array());
    out[it->second].push_back(r);
  }
  return out;
}

}  // namespace

VerifyReport verify_validation_report(json root, const std::string& path, const VerifyOptions& options) {
  const Limits limits;
  Reader r{path, limits, 0};
  const Scene scene = scene_from_json(r.member(root, "scene", ""), path, "scene");
  const std::size_t n = scene.chain.links();
  r.variables = 2 * (n + 1);
  const Rational tol = r.number(r.member(r.member(root, "tolerance", ""), "absolute", "tolerance"), "tolerance.absolute");
  if (tol <= 0) r.fail("tolerance.absolute", "must be positive");
  std::vector<VerifyFailure> claims;
  auto claim = [&](std::string item, std::string why) { claims.push_back({std::move(item), std::move(why)}); };

  // States: each certificate into the state of its CF.
  json& states = root["states"];
  r.array(states, "states", limits.max_states);
  std::vector<ReportState> rs(states.size());
  std::map<std::set<Pc>, int> synthetic_of;
  json synth_states = json::array();
  ItemNames names;
  auto add_representative = [&](int syn, json&& certificate) {
    json& st = synth_states[std::size_t(syn)];
    if (!st.contains("certificate")) {
      st["certificate"] = std::move(certificate);
      return 0;
    }
    st["representatives"].push_back({{"certificate", std::move(certificate)}});
    return int(st["representatives"].size());
  };
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string place = "states[" + std::to_string(i) + "]";
    json& sj = states[i];
    ReportState& s = rs[i];
    if (r.integer(r.member(sj, "index", place), place + ".index", 0, long(states.size())) != long(i))
      r.fail(place + ".index", "is not the state's position");
    s.verdict = r.string(r.member(sj, "verdict", place), place + ".verdict");
    if (!kVerdicts.count(s.verdict)) r.fail(place + ".verdict", "unknown verdict \"" + s.verdict.substr(0, 40) + "\"");
    s.cf = r.cf(r.member(sj, "cf", place), place + ".cf", scene);
    const json& vs = r.array(r.member(sj, "vertices", place), place + ".vertices", n + 1);
    if (vs.size() != n + 1) r.fail(place + ".vertices", "expected " + std::to_string(n + 1) + " chain vertices");
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const auto xy = r.numbers(vs[k], place + ".vertices[" + std::to_string(k) + "]", 2);
      s.vertices.push_back({xy[0], xy[1]});
    }
    if (const json* ref = r.optional_member(sj, "refutation")) {
      s.refutation = r.string(r.member(*ref, "kind", place + ".refutation"), place + ".refutation.kind");
      s.refutation_json = ref;
    }
    const std::string item = "state " + std::to_string(i) + " " + to_string(s.cf);
    if (json* cert = sj.contains("certificate") ? &sj["certificate"] : nullptr) {
      auto [it, fresh] = synthetic_of.emplace(s.cf, int(synth_states.size()));
      if (fresh) {
        synth_states.push_back({{"id", it->second},
                                {"cf", sj["cf"]},
                                {"dimension", r.member(sj, "dimension", place)},
                                {"representatives", json::array()}});
        names.states.push_back(item);
      } else {
        names.states[std::size_t(it->second)] += ", " + item;
      }
      s.synthetic = it->second;
      s.representative = add_representative(s.synthetic, std::move(*cert));
      if (json* more = sj.contains("more_certificates") ? &sj["more_certificates"] : nullptr) {
        r.array(*more, place + ".more_certificates", limits.max_representatives);
        for (json& c : *more) s.more.push_back(add_representative(s.synthetic, std::move(c)));
      }
    } else if (s.verdict == "confirmed" || s.verdict == "confirmed elsewhere") {
      claim(item, s.verdict + " without a certificate");
    }
    if (s.refutation == "duplicate state") {
      const long other = r.integer(r.member(sj, "duplicate_of", place), place + ".duplicate_of", 0, long(i) - 1);
      const ReportState& d = rs[std::size_t(other)];
      if (s.verdict != "refuted") claim(item, "a duplicate that is not refuted");
      if (d.cf != s.cf) claim(item, "duplicate of state " + std::to_string(other) + ", which has another CF");
      else if (s.synthetic < 0 || d.synthetic < 0) claim(item, "a duplicate without the two certificates its join connects");
      else if (!sj.contains("join")) claim(item, "a duplicate without the join that shows it");
      else {
        json& st = synth_states[std::size_t(s.synthetic)];
        st["joins"].push_back({{"from", d.representative}, {"to", s.representative}, {"certificate", std::move(sj["join"])}});
      }
    }
  }
  for (json& st : synth_states) {
    if (st["representatives"].empty()) st.erase("representatives");
    if (st.contains("joins")) st["regions"] = regions_of(int(st.value("representatives", json::array()).size()) + 1, st["joins"]);
  }

  // Edges: each witness a transition of the graph.
  json& edges = root["edges"];
  r.array(edges, "edges", limits.max_transitions);
  std::vector<ReportEdge> re(edges.size());
  json synth_transitions = json::array();
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string place = "edges[" + std::to_string(k) + "]";
    json& ej = edges[k];
    ReportEdge& e = re[k];
    if (r.integer(r.member(ej, "index", place), place + ".index", 0, long(edges.size())) != long(k))
      r.fail(place + ".index", "is not the edge's position");
    e.from = int(r.integer(r.member(ej, "from", place), place + ".from", 0, long(rs.size()) - 1));
    e.to = int(r.integer(r.member(ej, "to", place), place + ".to", 0, long(rs.size()) - 1));
    e.verdict = r.string(r.member(ej, "verdict", place), place + ".verdict");
    if (!kVerdicts.count(e.verdict) || e.verdict == "confirmed elsewhere")
      r.fail(place + ".verdict", "not an edge verdict: \"" + e.verdict.substr(0, 40) + "\"");
    if (const json* ref = r.optional_member(ej, "refutation")) {
      e.refutation = r.string(r.member(*ref, "kind", place + ".refutation"), place + ".refutation.kind");
      e.refutation_json = ref;
    }
    const std::string item = "edge " + std::to_string(k) + " (" + std::to_string(e.from) + " -- " + std::to_string(e.to) + ")";
    if (e.verdict != "confirmed") continue;
    if (!ej.contains("witness")) {
      claim(item, "confirmed without a witness");
      continue;
    }
    const int start = int(r.integer(r.member(ej, "start", place), place + ".start", 0, long(rs.size()) - 1));
    if (start != e.from && start != e.to) {
      claim(item, "its witness starts at state " + std::to_string(start) + ", not at an end of the edge");
      continue;
    }
    const ReportState& a = rs[std::size_t(start)];
    const ReportState& b = rs[std::size_t(start == e.from ? e.to : e.from)];
    const long which = r.integer(r.member(ej, "start_certificate", place), place + ".start_certificate", 0, long(a.more.size()));
    if (a.synthetic < 0 || b.synthetic < 0) {
      claim(item, "confirmed, but an end has no certificate");
      continue;
    }
    json t = {{"id", synth_transitions.size()},
              {"from", a.synthetic},
              {"to", b.synthetic},
              {"kind", r.member(ej, "kind", place)},
              {"changes", r.member(ej, "changes", place)},
              {"certified", true},
              {"from_representative", which == 0 ? a.representative : a.more[std::size_t(which - 1)]},
              {"certificate", std::move(ej["witness"])}};
    synth_transitions.push_back(std::move(t));
    names.transitions.push_back(item);
  }

  json graph = {{"format", "csgen-graph/1"},
                {"scene", root["scene"]},
                {"states", std::move(synth_states)},
                {"transitions", std::move(synth_transitions)}};
  GraphFile file(std::move(graph), path, limits);
  VerifyReport out = verify_graph(file, options, &names);
  out.format = "csgen-validation/1";
  ValidationCheck& vc = out.validation;
  vc.states = rs.size();
  vc.edges = re.size();

  // "confirmed": the certificate within the tolerance of the given configuration.
  const Rational tol2 = tol * tol;
  std::map<std::string, std::size_t> state_counts, edge_counts;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const ReportState& s = rs[i];
    ++state_counts[s.verdict];
    if (s.verdict == "confirmed elsewhere" && s.synthetic >= 0) ++vc.elsewhere_states;
    if (s.verdict != "confirmed" || s.synthetic < 0) continue;
    ++vc.confirmed_states;
    const FileState& c = file.state(std::size_t(s.synthetic)).representative(s.representative);
    Rational worst = 0;
    for (std::size_t j = 0; j <= n; ++j) {
      Rational d2;
      if (c.exact) {
        d2 = dist2(Point{c.vertices[2 * j], c.vertices[2 * j + 1]}, s.vertices[j]);
      } else {
        auto far = [](const Rational& lo, const Rational& hi, const Rational& x) {
          const Rational a = abs(lo - x), b = abs(hi - x);
          return a > b ? a : b;
        };
        const Rational dx = far(c.box.lo[2 * j], c.box.hi[2 * j], s.vertices[j].x);
        const Rational dy = far(c.box.lo[2 * j + 1], c.box.hi[2 * j + 1], s.vertices[j].y);
        d2 = dx * dx + dy * dy;
      }
      if (d2 > worst) worst = d2;
    }
    if (worst > tol2) claim("state " + std::to_string(i) + " " + to_string(s.cf), "confirmed, but its certificate is not within the tolerance of the given configuration");
  }
  for (const ReportEdge& e : re) {
    ++edge_counts[e.verdict];
    if (e.verdict == "confirmed") ++vc.confirmed_edges;
  }

  // Refutations that exact arithmetic of the report's numbers decides.
  const Rational two_tol = 2 * tol;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const ReportState& s = rs[i];
    const std::string item = "state " + std::to_string(i) + " " + to_string(s.cf);
    if (s.verdict != "refuted") continue;
    const std::string place = "states[" + std::to_string(i) + "].refutation";
    if (!s.refutation_json) {
      claim(item, "refuted without a refutation");
      continue;
    }
    if (s.refutation == "link length") {
      const long k = r.integer(r.member(*s.refutation_json, "link", place), place + ".link", 0, long(n) - 1);
      const Rational d2 = dist2(s.vertices[std::size_t(k)], s.vertices[std::size_t(k) + 1]);
      const Rational& l = scene.chain.length(std::size_t(k));
      const bool off = d2 > (l + two_tol) * (l + two_tol) || (l > two_tol && d2 < (l - two_tol) * (l - two_tol));
      if (!off) claim(item, "link " + std::to_string(k) + " is within twice the tolerance of its length");
      ++vc.refutations_checked;
    } else if (s.refutation == "contact apart") {
      const std::string text = r.string(r.member(*s.refutation_json, "pc", place), place + ".pc");
      const std::optional<Pc> pc = parse_pc(text, scene);
      if (!pc || !s.cf.count(*pc)) claim(item, "the contact \"" + text.substr(0, 40) + "\" is not a PC of its CF");
      else if (pc_gap2(scene, s.vertices, *pc) <= tol2) claim(item, to_string(*pc) + " is within the tolerance of touching");
      ++vc.refutations_checked;
    } else if (s.refutation == "duplicate state") {
      ++vc.refutations_checked;  // its join is a checked certificate
    } else {
      ++vc.refutations_not_checked;
    }
  }
  for (std::size_t k = 0; k < re.size(); ++k) {
    const ReportEdge& e = re[k];
    const std::string item = "edge " + std::to_string(k) + " (" + std::to_string(e.from) + " -- " + std::to_string(e.to) + ")";
    if (e.verdict != "refuted") continue;
    const std::string place = "edges[" + std::to_string(k) + "].refutation";
    if (!e.refutation_json) {
      claim(item, "refuted without a refutation");
      continue;
    }
    ++vc.refutations_checked;
    if (e.refutation == "self loop") {
      if (e.from != e.to) claim(item, "not a self loop");
    } else if (e.refutation == "duplicate edge") {
      const long other = r.integer(r.member(*e.refutation_json, "other", place), place + ".other", 0, long(k) - 1);
      const ReportEdge& o = re[std::size_t(other)];
      if (std::minmax(o.from, o.to) != std::minmax(e.from, e.to)) claim(item, "edge " + std::to_string(other) + " joins other states");
    } else if (e.refutation == "end refuted") {
      const long other = r.integer(r.member(*e.refutation_json, "other", place), place + ".other", 0, long(rs.size()) - 1);
      if (other != e.from && other != e.to) claim(item, "state " + std::to_string(other) + " is not an end of it");
      else if (rs[std::size_t(other)].verdict != "refuted" || rs[std::size_t(other)].refutation == "duplicate state")
        claim(item, "its end state " + std::to_string(other) + " is not refuted (other than as a duplicate)");
    } else if (e.refutation == "not LN neighbours") {
      const auto& a = rs[std::size_t(e.from)].cf;
      const auto& b = rs[std::size_t(e.to)].cf;
      if (ln_neighbour(scene, a, b) || ln_neighbour(scene, b, a)) claim(item, "its CFs are LN neighbours");
    } else {
      --vc.refutations_checked;
      ++vc.refutations_not_checked;
    }
  }

  // The summary counts the verdicts.
  const json& summary = r.member(root, "summary", "");
  for (const auto& [key, counts] : {std::pair{"states", &state_counts}, std::pair{"edges", &edge_counts}}) {
    const json& c = r.member(summary, key, "summary");
    for (const std::string& v : kVerdicts) {
      if (!c.contains(v)) continue;
      const long claimed = r.integer(c[v], std::string("summary.") + key + "." + v, 0, long(limits.max_transitions));
      if (std::size_t(claimed) != (*counts)[v]) {
        claim(std::string("summary.") + key, std::to_string(claimed) + " " + v + " claimed, " + std::to_string((*counts)[v]) + " listed");
      }
    }
  }

  for (auto& c : claims) {
    if (options.all || out.failures.empty()) out.failures.push_back(std::move(c));
  }
  out.ok = out.failures.empty();
  return out;
}

}  // namespace csgen::proofs
