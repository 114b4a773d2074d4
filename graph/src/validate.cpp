// csgen validate: the verdicts (validate.h). The report's text is in
// validation_report.cpp.

#include "csgen/graph/validate.h"

#include "parallel_for.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "csgen/kernel/exact_signs.h"
#include "csgen/motion/tracking.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/neighbours.h"
#include "csgen/topology/pruning_rules.h"

namespace csgen {

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::Confirmed: return "confirmed";
    case Verdict::ConfirmedElsewhere: return "confirmed elsewhere";
    case Verdict::Refuted: return "refuted";
    case Verdict::Unconfirmed: return "unconfirmed";
  }
  return "?";
}

std::string to_string(Refutation::Kind k) {
  switch (k) {
    case Refutation::Kind::None: return "none";
    case Refutation::Kind::Rule: return "pruning rule";
    case Refutation::Kind::LinkLength: return "link length";
    case Refutation::Kind::ContactApart: return "contact apart";
    case Refutation::Kind::Crossing: return "crossing";
    case Refutation::Kind::InsideA: return "inside A";
    case Refutation::Kind::Duplicate: return "duplicate state";
    case Refutation::Kind::EndRefuted: return "end refuted";
    case Refutation::Kind::SelfLoop: return "self loop";
    case Refutation::Kind::DuplicateEdge: return "duplicate edge";
    case Refutation::Kind::NotNeighbours: return "not LN neighbours";
  }
  return "?";
}

void ValidationCounts::add(Verdict v) {
  switch (v) {
    case Verdict::Confirmed: ++confirmed; break;
    case Verdict::ConfirmedElsewhere: ++elsewhere; break;
    case Verdict::Refuted: ++refuted; break;
    case Verdict::Unconfirmed: ++unconfirmed; break;
  }
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
std::string number(const Rational& q) { return number(to_double(q)); }

// ---------------------------------------------------------------------------
// Exact geometry of the given configuration (rationals, no filter needed:
// a handful of operations per item).

Rational dot(const ExactPoint& a, const ExactPoint& b) { return a.x * b.x + a.y * b.y; }
ExactPoint minus(const ExactPoint& a, const ExactPoint& b) { return {a.x - b.x, a.y - b.y}; }
Rational cross(const ExactPoint& a, const ExactPoint& b) { return a.x * b.y - a.y * b.x; }
Rational squared_distance(const ExactPoint& a, const ExactPoint& b) { return dot(minus(a, b), minus(a, b)); }

Rational squared_distance_to_segment(const ExactPoint& p, const ExactPoint& a, const ExactPoint& b) {
  const ExactPoint d = minus(b, a);
  const Rational len2 = dot(d, d);
  if (len2 == 0) return squared_distance(p, a);
  Rational t = dot(minus(p, a), d) / len2;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  const ExactPoint c{a.x + t * d.x, a.y + t * d.y};
  return squared_distance(p, c);
}

int sign(const Rational& q) { return sgn(q); }

bool segments_intersect(const ExactPoint& a, const ExactPoint& b, const ExactPoint& c, const ExactPoint& d) {
  const int o1 = sign(cross(minus(b, a), minus(c, a))), o2 = sign(cross(minus(b, a), minus(d, a)));
  const int o3 = sign(cross(minus(d, c), minus(a, c))), o4 = sign(cross(minus(d, c), minus(b, c)));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  auto on = [](const ExactPoint& p, const ExactPoint& q, const ExactPoint& r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

Rational squared_distance_between_segments(const ExactPoint& a, const ExactPoint& b, const ExactPoint& c,
                                           const ExactPoint& d) {
  if (segments_intersect(a, b, c, d)) return 0;
  Rational best = squared_distance_to_segment(a, c, d);
  for (const Rational& r : {squared_distance_to_segment(b, c, d), squared_distance_to_segment(c, a, b),
                            squared_distance_to_segment(d, a, b)}) {
    if (r < best) best = r;
  }
  return best;
}

// Rational intervals over the tolerance box: each chain vertex anywhere in
// [x - t, x + t] x [y - t, y + t] (a superset of the disc of radius t).
struct RInterval {
  Rational lo, hi;
};
RInterval operator-(const RInterval& a, const RInterval& b) { return {a.lo - b.hi, a.hi - b.lo}; }
RInterval operator*(const RInterval& a, const RInterval& b) {
  Rational p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  RInterval r{p[0], p[0]};
  for (const auto& v : p) {
    if (v < r.lo) r.lo = v;
    if (v > r.hi) r.hi = v;
  }
  return r;
}
struct IPoint {
  RInterval x, y;
};
// The sign of orientation(a, b, c) over the boxes, 0 when not certain.
int certain_orientation(const IPoint& a, const IPoint& b, const IPoint& c) {
  const RInterval o = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return o.lo > 0 ? 1 : o.hi < 0 ? -1 : 0;
}
bool certainly_cross(const IPoint& a, const IPoint& b, const IPoint& c, const IPoint& d) {
  const int o1 = certain_orientation(a, b, c), o2 = certain_orientation(a, b, d);
  const int o3 = certain_orientation(c, d, a), o4 = certain_orientation(c, d, b);
  return o1 * o2 < 0 && o3 * o4 < 0;
}

// Point strictly inside the simple polygon (crossing number, exact).
bool inside_polygon(const Polygon& poly, const ExactPoint& p) {
  bool in = false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const ExactPoint& a = poly.vertex(i);
    const ExactPoint& b = poly.vertex(poly.next(i));
    if ((a.y > p.y) != (b.y > p.y)) {
      // x of the edge at height p.y, compared with p.x without dividing.
      const Rational lhs = (p.x - a.x) * (b.y - a.y), rhs = (b.x - a.x) * (p.y - a.y);
      if ((b.y > a.y) ? lhs < rhs : lhs > rhs) in = !in;
    }
  }
  return in;
}

// ---------------------------------------------------------------------------

struct Model {
  const Scene& scene;
  const ForeignGraph& foreign;
  const ValidateOptions& options;
  Rational tol, tol2;
  RuleContext rules;
  std::vector<std::unique_ptr<ConstraintSystem>> systems;  // per foreign state
};

// The points of a PC's two elements in the given configuration, and their
// exact squared distance.
Rational contact_gap2(const Scene& scene, const std::vector<ExactPoint>& v, const PrincipalContact& pc) {
  const Polygon& poly = scene.polygon;
  auto a_segment = [&](int e) { return std::pair{poly.vertex(std::size_t(e)), poly.vertex(poly.next(std::size_t(e)))}; };
  auto b_segment = [&](int k) { return std::pair{v[std::size_t(k)], v[std::size_t(k) + 1]}; };
  switch (pc.type()) {
    case PrincipalContact::Type::VV: return squared_distance(poly.vertex(std::size_t(pc.a.index)), v[std::size_t(pc.b.index)]);
    case PrincipalContact::Type::VE: {
      auto [p, q] = b_segment(pc.b.index);
      return squared_distance_to_segment(poly.vertex(std::size_t(pc.a.index)), p, q);
    }
    case PrincipalContact::Type::EV: {
      auto [p, q] = a_segment(pc.a.index);
      return squared_distance_to_segment(v[std::size_t(pc.b.index)], p, q);
    }
    case PrincipalContact::Type::EE: {
      auto [p, q] = a_segment(pc.a.index);
      auto [r, s] = b_segment(pc.b.index);
      return squared_distance_between_segments(p, q, r, s);
    }
  }
  return 0;
}

// A CF for a reason: "{v0-e0, v1-e1}", or "{} (no contact)".
std::string cf_words(const ContactFormation& cf) { return to_string(cf) + (cf.empty() ? " (no contact)" : ""); }

std::string element_words(const Element& e, bool of_a) {
  if (of_a) return std::string("A's ") + (e.is_vertex() ? "vertex v" : "edge e") + std::to_string(e.index);
  return e.is_vertex() ? "chain vertex v" + std::to_string(e.index) : "link " + std::to_string(e.index);
}

// The refutations that need no search, in the order of validate.h.
void refute_state(const Model& m, const ForeignState& fs, StateValidation& out) {
  const Scene& scene = m.scene;
  const auto& v = fs.vertices;
  auto refute = [&](Refutation r, std::string why) {
    out.verdict = Verdict::Refuted;
    out.refutation = r;
    out.reason = std::move(why);
  };
  if (int rule = first_firing_rule(m.rules, fs.cf)) {
    Refutation r;
    r.kind = Refutation::Kind::Rule;
    r.rule = rule;
    refute(r, "pruning rule " + std::to_string(rule) + " (" + std::string(kPruningRules[std::size_t(rule - 1)].name) +
                  ") excludes this CF (paper §V.A)");
    return;
  }
  const Rational two_tol = 2 * m.tol;
  for (std::size_t k = 0; k < scene.chain.links(); ++k) {
    const Rational d2 = squared_distance(v[k], v[k + 1]);
    const Rational& l = scene.chain.length(k);
    const Rational hi = (l + two_tol) * (l + two_tol), lo = l > two_tol ? (l - two_tol) * (l - two_tol) : Rational(0);
    if (d2 > hi || d2 < lo) {
      Refutation r;
      r.kind = Refutation::Kind::LinkLength;
      r.link = int(k);
      const double d = std::sqrt(to_double(d2));
      refute(r, "link " + std::to_string(k) + " is " + number(d) + " long, the scene says " + to_exact_string(l) +
                    ": off by " + number(std::fabs(d - to_double(l))) + ", more than twice the tolerance " + number(m.tol) +
                    " (moving its ends by at most the tolerance changes its length by at most twice it)");
      return;
    }
  }
  for (const auto& pc : fs.cf.pcs()) {
    const Rational g2 = contact_gap2(scene, v, pc);
    if (g2 > m.tol2) {
      Refutation r;
      r.kind = Refutation::Kind::ContactApart;
      r.pc = to_string(pc);
      refute(r, "PC " + to_string(pc) + " holds at no configuration within the tolerance: " + element_words(pc.a, true) +
                    " is " + number(std::sqrt(to_double(g2))) + " from " + element_words(pc.b, false) + " (tolerance " +
                    number(m.tol) + "); the given configuration's exact CF is " + cf_words(out.given_cf));
      return;
    }
  }
  // Penetration at every configuration within the tolerance.
  const Polygon& poly = scene.polygon;
  std::vector<IPoint> box;
  for (const auto& p : v) box.push_back({{p.x - m.tol, p.x + m.tol}, {p.y - m.tol, p.y + m.tol}});
  auto fixed = [](const ExactPoint& p) { return IPoint{{p.x, p.x}, {p.y, p.y}}; };
  auto crossing = [](int link, int edge_of_a, int other_link) {
    Refutation r;
    r.kind = Refutation::Kind::Crossing;
    r.link = link;
    r.edge_of_a = edge_of_a;
    r.other_link = other_link;
    return r;
  };
  const std::size_t n = scene.chain.links();
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < poly.size(); ++i) {
      if (certainly_cross(box[k], box[k + 1], fixed(poly.vertex(i)), fixed(poly.vertex(poly.next(i))))) {
        refute(crossing(int(k), int(i), -1), "link " + std::to_string(k) + " crosses A's edge e" + std::to_string(i) +
                      " at every configuration within the tolerance: the chain penetrates A");
        return;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t l = k + 2; l < n; ++l) {
      if (certainly_cross(box[k], box[k + 1], box[l], box[l + 1])) {
        refute(crossing(int(k), -1, int(l)), "links " + std::to_string(k) + " and " + std::to_string(l) +
                      " cross at every configuration within the tolerance: the chain penetrates itself");
        return;
      }
    }
  }
  for (std::size_t j = 0; j < v.size(); ++j) {
    if (!inside_polygon(poly, v[j])) continue;
    bool deep = true;
    for (std::size_t i = 0; i < poly.size() && deep; ++i) {
      deep = squared_distance_to_segment(v[j], poly.vertex(i), poly.vertex(poly.next(i))) > m.tol2;
    }
    if (deep) {
      Refutation r;
      r.kind = Refutation::Kind::InsideA;
      r.chain_vertex = int(j);
      refute(r, "chain vertex v" + std::to_string(j) +
                    " lies inside A, farther than the tolerance from its boundary: the chain penetrates A at every "
                    "configuration within the tolerance");
      return;
    }
  }
}

// An upper bound of the distance (validate.h) from the given configuration
// to every configuration in the certificate's box, squared.
Rational certificate_distance2(const StateCertificate& c, const std::vector<ExactPoint>& given) {
  Rational worst = 0;
  for (std::size_t j = 0; j < given.size(); ++j) {
    Rational d2;
    if (c.kind == StateCertificate::Kind::Exact) {
      d2 = squared_distance(c.exact_vertices[j], given[j]);
    } else {
      auto far = [](const Rational& lo, const Rational& hi, const Rational& x) {
        Rational a = abs(lo - x), b = abs(hi - x);
        return a > b ? a : b;
      };
      const Rational dx = far(c.box.lo[2 * j], c.box.hi[2 * j], given[j].x);
      const Rational dy = far(c.box.lo[2 * j + 1], c.box.hi[2 * j + 1], given[j].y);
      d2 = dx * dx + dy * dy;
    }
    if (d2 > worst) worst = d2;
  }
  return worst;
}

void validate_state(const Model& m, std::size_t i, StateValidation& out) {
  const ForeignState& fs = m.foreign.states[i];
  out.index = int(i);
  out.cf = fs.cf;
  {
    ExactSigns signs(m.scene.polygon, m.scene.chain, fs.vertices);
    const Classification c = classify(signs);
    out.given_cf = c.cf;
    out.given_free = c.free;
  }
  refute_state(m, fs, out);
  const bool refuted = out.verdict == Verdict::Refuted;
  if (refuted && out.refutation.kind == Refutation::Kind::Rule) return;

  CertifyOptions co;
  co.guess = fs.float_vertices;
  co.seed = m.options.seed + i;
  // A box around the snapped guess: an exact configuration rounds the
  // links' directions to rational ones, which moves them (up to 1e-3).
  co.prefer_exact = false;
  CertifyResult near = refuted ? CertifyResult{} : certify_state(m.scene, fs.cf, co);
  if (near.certified) {
    const Rational d2 = certificate_distance2(*near.certificate, fs.vertices);
    out.distance = std::sqrt(to_double(d2));
    out.certificate = std::move(near.certificate);
    if (d2 <= m.tol2) {
      out.verdict = Verdict::Confirmed;
      out.reason = "a certified configuration of this CF lies within " + number(*out.distance) +
                   " of the given one (tolerance " + number(m.tol) + ")";
      return;
    }
  }
  if (!out.certificate) {
    // csgen's own search for the CF (no guess): elsewhere, or, for a
    // refuted state, one to draw beside the given configuration.
    CertifyOptions search;
    search.seed = m.options.seed + i;
    if (refuted) search.max_candidates = 300;
    CertifyResult found = certify_state(m.scene, fs.cf, search);
    if (found.certified) {
      out.certificate = std::move(found.certificate);
      out.distance = std::sqrt(to_double(certificate_distance2(*out.certificate, fs.vertices)));
    } else if (!refuted) {
      out.verdict = Verdict::Unconfirmed;
      out.reason = "no certified configuration of this CF found: from the given one (" + near.reason +
                   "), nor by csgen's search (" + found.reason + "); the given configuration's exact CF is " +
                   cf_words(out.given_cf) + (out.given_free ? "" : ", not free");
      return;
    }
  }
  if (refuted) return;
  out.verdict = Verdict::ConfirmedElsewhere;
  out.reason = "the CF is certified, but csgen's configuration is " + number(*out.distance) +
               " from the given one (tolerance " + number(m.tol) + "); the given configuration's exact CF is " +
               cf_words(out.given_cf) + (out.given_free ? "" : ", not free");
}

// Why two CFs are no LN neighbours (paper §IV), in words.
std::string why_not_neighbours(const Scene& scene, const ContactFormation& a, const ContactFormation& b) {
  if (a == b) return "both ends have the CF " + to_string(a) + "; a transition changes the CF";
  const ContactFormation& big = a.cardinality() >= b.cardinality() ? a : b;
  const ContactFormation& small = a.cardinality() >= b.cardinality() ? b : a;
  for (const auto& pc : small.pcs()) {
    if (big.contains(pc)) continue;
    bool neighbour = false;
    for (const auto& q : big.pcs()) neighbour = neighbour || are_neighbouring_pcs(scene, pc, q);
    if (!neighbour) {
      std::string why = "PC " + to_string(pc) + " of " + to_string(small) + " neither belongs to " + to_string(big) +
                        " nor neighbours one of its PCs";
      // A contact neighbouring both: a motion from one to the other passes
      // through such a CF first (e.g. the chain's end sliding over A's corner).
      for (const auto& q : big.pcs()) {
        for (const auto& between : neighbouring_pcs(scene, pc)) {
          if (are_neighbouring_pcs(scene, between, q)) {
            return why + "; a motion between them passes through another contact first, such as " + to_string(between);
          }
        }
      }
      return why;
    }
  }
  return "no PC-by-PC correspondence between " + to_string(a) + " and " + to_string(b);
}

std::string motion_words(const ChangeAssignment& a) {
  std::string s;
  for (const auto& c : a.changes) {
    if (c.action == PcChange::Action::Keep) continue;
    s += (s.empty() ? "" : "; ") + describe(c);
  }
  return s;
}

bool is_refuted_end(const StateValidation& s) {
  return s.verdict == Verdict::Refuted && s.refutation.kind != Refutation::Kind::Duplicate;
}

// A certified witness from state s (its certificate number `which`: 0 its
// own, k its more_certificates[k - 1]) into t's CF; on success `out` holds it.
bool try_direction(const Model& m, const StateValidation& s, const StateValidation& t, int which, bool backwards,
                   std::size_t k, EdgeValidation& out, std::string& tried) {
  const StateCertificate& start = which == 0 ? *s.certificate : s.more_certificates[std::size_t(which - 1)];
  TransitionOptions to;
  to.seed = unsigned(m.options.seed + k);
  const TransitionOutcome o = find_transition(m.scene, StateAnchor{&start, m.systems[std::size_t(s.index)].get()}, t.cf, to);
  if (o.status == TransitionOutcome::Status::Valid && o.path) {
    out.verdict = Verdict::Confirmed;
    out.start = s.index;
    out.start_certificate = which;
    out.assignment = o.assignment;
    out.variant = o.variant;
    out.witness = o.path;
    out.samples = o.samples;
    out.endpoint = o.endpoint_float;
    std::size_t pieces = 0;
    for (const auto& seg : o.path->segments) pieces += seg.pieces.size();
    out.reason = "certified " + to_string(o.assignment->direction) + " from state " + std::to_string(s.index) +
                 (which ? " (from another certified configuration of its CF)" : "") + " to state " +
                 std::to_string(t.index) + (backwards ? " (the edge read backwards)" : "") + ": " +
                 motion_words(*o.assignment) + " (" + std::to_string(o.path->segments.size()) + " segment(s), " +
                 std::to_string(pieces) + " certified pieces)";
    return true;
  }
  tried += std::string(tried.empty() ? "" : "; ") + "from state " + std::to_string(s.index) +
           (which ? " (configuration " + std::to_string(which) + ")" : "") + ": " + to_string(o.status) + ", " + o.reason;
  return false;
}

void validate_edge(const Model& m, const std::vector<StateValidation>& states, std::size_t k,
                   const std::map<std::pair<int, int>, int>& first_edge, EdgeValidation& out) {
  const ForeignEdge& fe = m.foreign.edges[k];
  out.index = int(k);
  out.from = fe.from;
  out.to = fe.to;
  auto refute = [&](Refutation::Kind kind, int other, std::string why) {
    out.verdict = Verdict::Refuted;
    out.refutation.kind = kind;
    out.refutation.other = other;
    out.reason = std::move(why);
  };
  if (fe.from == fe.to) return refute(Refutation::Kind::SelfLoop, -1, "an edge from a state to itself");
  const int first = first_edge.at(std::minmax(fe.from, fe.to));
  if (first != int(k)) {
    return refute(Refutation::Kind::DuplicateEdge, first, "duplicate of edge " + std::to_string(first) + " (edges are undirected)");
  }
  const StateValidation& a = states[std::size_t(fe.from)];
  const StateValidation& b = states[std::size_t(fe.to)];
  for (const StateValidation* end : {&a, &b}) {
    if (is_refuted_end(*end)) {
      return refute(Refutation::Kind::EndRefuted, end->index, "its end state " + std::to_string(end->index) + " is refuted");
    }
  }
  const bool ab = is_ln_neighbour(m.scene, a.cf, b.cf), ba = is_ln_neighbour(m.scene, b.cf, a.cf);
  if (!ab && !ba) {
    return refute(Refutation::Kind::NotNeighbours, -1, "not LN neighbours (paper §IV): " + why_not_neighbours(m.scene, a.cf, b.cf));
  }
  for (const StateValidation* end : {&a, &b}) {
    if (!end->certificate) {
      out.reason = "state " + std::to_string(end->index) + " has no certified configuration to start from";
      return;
    }
  }
  std::string tried;
  for (int dir = 0; dir < 2; ++dir) {
    if (!(dir == 0 ? ab : ba)) continue;
    if (try_direction(m, dir == 0 ? a : b, dir == 0 ? b : a, 0, dir == 1, k, out, tried)) return;
  }
  out.reason = "no certified witness path found (" + tried + ")";
}

// Progress from whichever worker finishes an item, at most twice a second.
class Progress {
 public:
  Progress(const ValidateOptions& o, Clock::time_point t0, std::size_t states, std::size_t edges)
      : options_(o), t0_(t0) {
    p_.states = states;
    p_.edges = edges;
  }
  void phase(const std::string& name) { report(name, true); }
  void state_done() { ++states_done_, report({}, false); }
  void edge_done() { ++edges_done_, report({}, false); }

 private:
  void report(const std::string& phase, bool force) {
    if (!options_.progress) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const double s = seconds_since(t0_);
    if (!force && s - last_ < 0.5) return;
    last_ = s;
    if (!phase.empty()) p_.phase = phase;
    p_.states_done = states_done_;
    p_.edges_done = edges_done_;
    p_.seconds = s;
    options_.progress(p_);
  }
  const ValidateOptions& options_;
  Clock::time_point t0_;
  std::mutex mutex_;
  ValidateProgress p_;
  std::atomic<std::size_t> states_done_{0}, edges_done_{0};
  double last_ = -1;
};

// Edges not confirmed from the given configurations, tried again from
// further certified configurations of the CFs they start from, as csgen's
// own search keeps several representatives per state (most of a float
// graph's transitions that one configuration per state misses start
// elsewhere in the CF): where confirmed witnesses ended in the CF, and float
// samples of it.
void retry_from_other_configurations(const Model& m, Validation& v) {
  const double size = v.scene_size;
  std::vector<char> wanted(v.states.size(), 0);
  std::vector<std::size_t> retry;
  for (const auto& e : v.edges) {
    const StateValidation& a = v.states[std::size_t(e.from)];
    const StateValidation& b = v.states[std::size_t(e.to)];
    if (e.verdict != Verdict::Unconfirmed || !a.certificate || !b.certificate) continue;
    retry.push_back(std::size_t(e.index));
    if (is_ln_neighbour(m.scene, a.cf, b.cf)) wanted[std::size_t(a.index)] = 1;
    if (is_ln_neighbour(m.scene, b.cf, a.cf)) wanted[std::size_t(b.index)] = 1;
  }
  if (retry.empty()) return;
  std::map<ContactFormation, std::vector<std::vector<double>>> ends;
  for (const auto& e : v.edges) {
    if (e.verdict != Verdict::Confirmed || e.endpoint.empty()) continue;
    const int end = e.start == e.from ? e.to : e.from;
    auto& list = ends[v.states[std::size_t(end)].cf];
    if (list.size() < 4) list.push_back(e.endpoint);
  }
  constexpr std::size_t kMore = 4;
  parallel_for(v.states.size(), m.options.threads, [&](std::size_t i) {
    if (!wanted[i]) return;
    StateValidation& s = v.states[i];
    std::vector<std::vector<double>> candidates;
    for (const auto& q : m.foreign.states[i].more_vertices) candidates.push_back(flatten(q));
    if (auto it = ends.find(s.cf); it != ends.end()) candidates.insert(candidates.end(), it->second.begin(), it->second.end());
    for (auto& q : sample_float_states(m.scene, s.cf, 6, 24, m.options.seed * 7919u + i)) candidates.push_back(std::move(q));
    std::vector<std::vector<double>> have{flatten(s.certificate->vertices_float)};
    for (const auto& q : candidates) {
      if (s.more_certificates.size() >= kMore) break;
      bool distinct = true;
      for (const auto& h : have) {
        double d = 0;
        for (std::size_t c = 0; c < q.size(); ++c) d = std::max(d, std::fabs(q[c] - h[c]));
        distinct = distinct && d > 1e-3 * size;
      }
      if (!distinct) continue;
      CertifyResult c = certify_near(m.scene, *m.systems[i], q, false, 256, true);
      if (!c.certified) continue;
      have.push_back(flatten(c.certificate->vertices_float));
      s.more_certificates.push_back(std::move(*c.certificate));
    }
  });
  parallel_for(retry.size(), m.options.threads, [&](std::size_t r) {
    EdgeValidation& e = v.edges[retry[r]];
    const StateValidation& a = v.states[std::size_t(e.from)];
    const StateValidation& b = v.states[std::size_t(e.to)];
    std::string tried;
    std::size_t others = 0;
    for (int dir = 0; dir < 2; ++dir) {
      const StateValidation& s = dir == 0 ? a : b;
      const StateValidation& t = dir == 0 ? b : a;
      if (!is_ln_neighbour(m.scene, s.cf, t.cf)) continue;
      for (std::size_t w = 1; w <= s.more_certificates.size(); ++w, ++others) {
        if (try_direction(m, s, t, int(w), dir == 1, retry[r], e, tried)) return;
      }
    }
    e.reason += "; nor from " + std::to_string(others) + " further certified configuration(s) of the start CF (" + tried + ")";
  });
}

// Duplicates: a later state of an earlier one's CF is refuted when a
// certified CF-compliant path joins their certified configurations.
void judge_duplicates(const Model& m, std::vector<StateValidation>& states) {
  std::map<ContactFormation, int> first;
  std::vector<std::pair<int, int>> pairs;
  for (auto& s : states) {
    auto [it, fresh] = first.emplace(s.cf, s.index);
    if (!fresh) pairs.push_back({it->second, s.index});
  }
  parallel_for(pairs.size(), m.options.threads, [&](std::size_t p) {
    StateValidation& a = states[std::size_t(pairs[p].first)];
    StateValidation& b = states[std::size_t(pairs[p].second)];
    const std::string same = "same CF as state " + std::to_string(a.index);
    if (is_refuted_end(b)) return;
    if (!a.certificate || !b.certificate || is_refuted_end(a)) {
      b.reason += "; " + same;
      return;
    }
    const ConstraintSystem& sys = *m.systems[std::size_t(a.index)];
    JoinOutcome j = join_representatives(m.scene, StateAnchor{&*a.certificate, &sys}, StateAnchor{&*b.certificate, &sys},
                                         unsigned(m.options.seed + std::uint64_t(b.index)));
    if (j.joined && j.path) {
      b.verdict = Verdict::Refuted;
      b.refutation.kind = Refutation::Kind::Duplicate;
      b.refutation.other = a.index;
      b.duplicate_of = a.index;
      b.join = std::move(j.path);
      b.reason = "duplicate of state " + std::to_string(a.index) +
                 ": the same CF, and a certified CF-compliant path joins the two configurations (one region)";
    } else {
      b.reason += "; " + same + ", no CF-compliant path between them found (" + j.reason +
                  "): another region, or a duplicate csgen could not join";
    }
  });
}

// --complete: csgen's graph seeded from the foreign states csgen certified.
void complete(const Model& m, Validation& v, Progress& progress) {
  Scene seeded = m.scene;
  seeded.seeds.clear();
  std::set<ContactFormation> seeded_cfs;
  for (const auto& s : v.states) {
    if (!s.certificate || is_refuted_end(s) || !seeded_cfs.insert(s.cf).second) continue;
    SeedSpec spec;
    for (const auto& pc : s.cf.pcs()) spec.pcs.push_back(to_string(pc));
    spec.place = "foreign " + m.foreign.states[std::size_t(s.index)].place;
    spec.guess = s.certificate->vertices_float;
    seeded.seeds.push_back(std::move(spec));
  }
  if (seeded.seeds.empty()) return;
  progress.phase("generating csgen's own graph from the confirmed states");
  GenerateOptions go;
  go.threads = m.options.threads;
  go.seed = m.options.seed;
  v.generated = generate_graph(seeded, go);
  v.completed = true;
  const ContactStateGraph& g = *v.generated;

  std::map<ContactFormation, std::vector<int>> foreign_by_cf;
  for (const auto& s : v.states) foreign_by_cf[s.cf].push_back(s.index);
  // States csgen certified that the foreign graph could not show.
  for (auto& s : v.states) {
    if (s.verdict != Verdict::Unconfirmed) continue;
    const int id = g.find(s.cf);
    if (id < 0 || !g.states[std::size_t(id)].certificate) continue;
    s.certificate = g.states[std::size_t(id)].certificate;
    s.distance = std::sqrt(to_double(certificate_distance2(*s.certificate, m.foreign.states[std::size_t(s.index)].vertices)));
    s.verdict = Verdict::ConfirmedElsewhere;
    s.reason = "certified by csgen's own graph (state " + std::to_string(id) + "), " + number(*s.distance) +
               " from the given configuration (tolerance " + number(m.tol) + ")";
  }
  // Edges csgen's graph has: confirmed by its witness, which starts at one
  // of csgen's representatives (added to that foreign state's certificates).
  std::map<std::pair<ContactFormation, ContactFormation>, int> by_pair;
  for (const auto& t : g.transitions) {
    if (!t.witness) continue;
    by_pair.emplace(std::pair{g.states[std::size_t(t.from)].cf, g.states[std::size_t(t.to)].cf}, t.id);
  }
  for (auto& e : v.edges) {
    if (e.verdict != Verdict::Unconfirmed) continue;
    StateValidation& a = v.states[std::size_t(e.from)];
    StateValidation& b = v.states[std::size_t(e.to)];
    if (!a.certificate || !b.certificate) continue;
    for (int dir = 0; dir < 2; ++dir) {
      StateValidation& s = dir == 0 ? a : b;
      const StateValidation& t = dir == 0 ? b : a;
      auto it = by_pair.find({s.cf, t.cf});
      if (it == by_pair.end()) continue;
      const Transition& tr = g.transitions[std::size_t(it->second)];
      const ContactState& from = g.states[std::size_t(tr.from)];
      const StateCertificate& start =
          tr.from_representative == 0 ? *from.certificate : *from.representatives[std::size_t(tr.from_representative - 1)].certificate;
      s.more_certificates.push_back(start);
      e.verdict = Verdict::Confirmed;
      e.start = s.index;
      e.start_certificate = int(s.more_certificates.size());
      e.assignment = tr.assignment;
      e.variant = tr.variant;
      e.witness = tr.witness;
      e.samples = tr.samples;
      e.reason = "certified " + tr.kind() + " from state " + std::to_string(s.index) + " to state " + std::to_string(t.index) +
                 (dir ? " (the edge read backwards)" : "") + ", found by csgen's own graph from its representative " +
                 std::to_string(tr.from_representative) + " of the CF: " + motion_words(tr.assignment);
      break;
    }
  }
  // What the foreign graph lacks.
  std::set<std::pair<ContactFormation, ContactFormation>> foreign_pairs;
  for (const auto& e : m.foreign.edges) {
    const ContactFormation& x = m.foreign.states[std::size_t(e.from)].cf;
    const ContactFormation& y = m.foreign.states[std::size_t(e.to)].cf;
    foreign_pairs.insert(x < y ? std::pair{x, y} : std::pair{y, x});
  }
  for (const auto& s : g.states) {
    if (!s.certificate) continue;
    if (!foreign_by_cf.count(s.cf)) v.missing_states.push_back(s.id);
  }
  std::set<std::pair<ContactFormation, ContactFormation>> listed;
  for (const auto& t : g.transitions) {
    const ContactFormation& x = g.states[std::size_t(t.from)].cf;
    const ContactFormation& y = g.states[std::size_t(t.to)].cf;
    auto key = x < y ? std::pair{x, y} : std::pair{y, x};
    if (foreign_pairs.count(key) || !listed.insert(key).second) continue;
    v.missing_transitions.push_back(t.id);
  }
}

}  // namespace

Validation validate_foreign_graph(const Scene& scene, const ForeignGraph& foreign, const ValidateOptions& options) {
  const auto t0 = Clock::now();
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance)) throw std::invalid_argument("tolerance must be positive");
  Validation v{scene, foreign.source, foreign.format, options.tolerance, scene_size(scene), 0, foreign.states, foreign.edges,
               {}, {}, {}, {}, false, std::nullopt, {}, {}, 0, 0, 0, 0};
  v.tolerance = rational_from_double(options.tolerance * v.scene_size);
  Model m{scene, foreign, options, v.tolerance, v.tolerance * v.tolerance, RuleContext(scene), {}};
  for (const auto& s : foreign.states) m.systems.push_back(std::make_unique<ConstraintSystem>(scene, s.cf));

  Progress progress(options, t0, foreign.states.size(), foreign.edges.size());
  progress.phase("states");
  v.states.resize(foreign.states.size());
  parallel_for(foreign.states.size(), options.threads, [&](std::size_t i) {
    validate_state(m, i, v.states[i]);
    progress.state_done();
  });
  judge_duplicates(m, v.states);
  v.seconds_states = seconds_since(t0);

  const auto t1 = Clock::now();
  progress.phase("edges");
  std::map<std::pair<int, int>, int> first_edge;
  for (std::size_t k = 0; k < foreign.edges.size(); ++k) {
    first_edge.emplace(std::minmax(foreign.edges[k].from, foreign.edges[k].to), int(k));
  }
  v.edges.resize(foreign.edges.size());
  parallel_for(foreign.edges.size(), options.threads, [&](std::size_t k) {
    validate_edge(m, v.states, k, first_edge, v.edges[k]);
    progress.edge_done();
  });
  progress.phase("edges, from further configurations");
  retry_from_other_configurations(m, v);
  v.seconds_edges = seconds_since(t1);

  if (options.complete) {
    const auto t2 = Clock::now();
    complete(m, v, progress);
    v.seconds_complete = seconds_since(t2);
  }
  for (const auto& s : v.states) v.state_counts.add(s.verdict);
  for (const auto& e : v.edges) v.edge_counts.add(e.verdict);
  v.seconds = seconds_since(t0);
  return v;
}

}  // namespace csgen
