#include "views.h"

#include <algorithm>

namespace csgen::proofs {
namespace {

// |x - c| <= slack
bool near(const Rational& x, const Rational& c, const Rational& slack) { return abs(Rational(x - c)) <= slack; }
// x within the slack of [lo, hi]
bool near_interval(const Rational& x, const Rational& lo, const Rational& hi, const Rational& slack) {
  return x >= lo - slack && x <= hi + slack;
}
bool near_box(const std::vector<Rational>& q, const RBox& box, const Rational& slack) {
  if (q.size() != box.size()) return false;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!near_interval(q[i], box.lo[i], box.hi[i], slack)) return false;
  return true;
}
std::string coordinate(std::size_t i) { return std::string(i % 2 ? "y" : "x") + std::to_string(i / 2); }

// The generator's description of one change (pc_change.cpp's describe()).
std::string describe(const FileChange& c) {
  if (c.action == "change") return to_string(c.from) + " -> " + to_string(c.to) + " (category " + std::to_string(c.category) + ")";
  return c.action + " " + to_string(c.from);
}

}  // namespace

Rational float_view_slack(const Scene& scene) {
  Rational size(0);
  for (std::size_t v = 0; v < scene.polygon.size(); ++v) {
    const ExactPoint& p = scene.polygon.vertex(v);
    size = std::max({size, Rational(abs(p.x)), Rational(abs(p.y))});
  }
  for (const Rational& l : scene.chain.lengths()) size += l;
  mpq_class scale(1);
  mpq_div_2exp(scale.get_mpq_t(), scale.get_mpq_t(), 48);
  return size * scale;
}

std::optional<std::string> state_view_problem(const FileState& s, const Rational& slack) {
  const StateViews& v = s.views;
  if (v.certificate_cf && *v.certificate_cf != s.cf) return "its certificate names the CF " + to_string(*v.certificate_cf) + ", not its own";
  if (v.certificate_dimension && *v.certificate_dimension != s.dimension) {
    return "its certificate gives dimension " + std::to_string(*v.certificate_dimension) + ", the state " + std::to_string(s.dimension);
  }
  if (!v.vertices) return std::nullopt;
  const std::vector<Rational>& q = *v.vertices;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const bool ok = s.exact ? near(q[i], s.vertices[i], slack) : near_interval(q[i], s.box.lo[i], s.box.hi[i], slack);
    if (!ok) {
      return "its float view (\"vertices\") has " + coordinate(i) + " = " + to_exact_string(q[i]) + ", not within 2^-48 S of the certified " +
             (s.exact ? "point" : "box");
    }
  }
  return std::nullopt;
}

std::optional<std::string> label_problem(const StateViews& file, const ViewLabels& found) {
  auto compare = [](const std::vector<std::string>& given, const std::vector<std::string>& own, const char* what, const char* vertex_of,
                    int first, const char* unknown) -> std::optional<std::string> {
    for (std::size_t k = 0; k < given.size() && k < own.size(); ++k) {
      if (given[k] == own[k] || given[k] == unknown) continue;
      return std::string(what) + " of " + vertex_of + std::to_string(k + std::size_t(first)) + " is \"" + given[k].substr(0, 20) +
             "\", the certified configuration's is \"" + own[k] + "\"";
    }
    return std::nullopt;
  };
  if (file.joint_states) {
    if (auto why = compare(*file.joint_states, found.joint_states, "joint_states", "joint v", 1, "?")) return why;
  }
  if (file.b_labels) {
    if (auto why = compare(*file.b_labels, found.b_labels, "b_vertex_labels", "chain vertex v", 0, "undecided")) return why;
  }
  return std::nullopt;
}

std::optional<std::string> samples_problem(const std::vector<FileSegment>& path, const std::vector<std::vector<Rational>>& samples,
                                           const Rational& slack) {
  std::vector<const Tube*> tubes;
  for (const FileSegment& seg : path)
    for (const FilePiece& p : seg.pieces) tubes.push_back(&p.tube);
  std::size_t at = 0;
  std::optional<RBox> hull;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    while (at < tubes.size()) {
      if (!hull) hull = tube_hull(*tubes[at]);
      if (near_box(samples[k], *hull, slack)) break;
      ++at;
      hull.reset();
    }
    if (at == tubes.size()) {
      return "sample " + std::to_string(k) + " (drawn) lies in no certified piece of the path" +
             (k > 0 ? " after the one sample " + std::to_string(k - 1) + " lies in" : std::string());
    }
  }
  return std::nullopt;
}

std::optional<std::string> transition_view_problem(const FileTransition& t) {
  if (t.categories) {
    std::vector<int> own;
    for (const FileChange& c : t.changes)
      if (c.action == "change") own.push_back(c.category);
    if (*t.categories != own) return "its categories are not those of its changes";
  }
  if (t.motion) {
    std::string own;
    for (const FileChange& c : t.changes) own += (own.empty() ? "" : "; ") + describe(c);
    if (*t.motion != own) return "its motion reads \"" + t.motion->substr(0, 80) + "\", its changes \"" + own + "\"";
  }
  return std::nullopt;
}

std::optional<std::string> seed_problem(const GraphFile& file, const FileState& s) {
  if (!s.views.seed) return std::nullopt;
  bool seed = file.stats().automatic_seeds.count(s.cf) > 0;
  for (const SeedSpec& spec : file.scene().seeds) {
    std::set<Pc> cf;
    for (const std::string& text : spec.pcs)
      if (std::optional<Pc> pc = parse_pc(text, file.scene())) cf.insert(*pc);
    seed = seed || cf == s.cf;
  }
  if (*s.views.seed == seed) return std::nullopt;
  return seed ? "is a seed's CF, but not flagged a seed" : "is flagged a seed, but its CF is no seed of the scene and no certified automatic seed";
}

std::optional<std::string> stats_problem(const GraphFile& file) {
  const FileStats& st = file.stats();
  if (st.states && std::size_t(*st.states) != file.state_count()) {
    return "stats.states is " + std::to_string(*st.states) + ", the file has " + std::to_string(file.state_count());
  }
  if (st.transitions && std::size_t(*st.transitions) != file.transition_count()) {
    return "stats.transitions is " + std::to_string(*st.transitions) + ", the file has " + std::to_string(file.transition_count());
  }
  if (st.states_by_cardinality) {
    std::map<int, long> own;
    for (std::size_t i = 0; i < file.state_count(); ++i) ++own[int(file.state(i).cf.size())];
    if (own != *st.states_by_cardinality) return "stats.states_by_cardinality does not count the file's states";
  }
  return std::nullopt;
}

}  // namespace csgen::proofs
