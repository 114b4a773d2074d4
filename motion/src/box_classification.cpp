#include "csgen/motion/box_classification.h"

#include "box_signs.h"

#include <algorithm>
#include <stdexcept>

namespace csgen {
namespace {

std::string point_name(int id) { return id >= 0 ? "A.v" + std::to_string(id) : "B.v" + std::to_string(-1 - id); }

std::string describe(const detail::ForcedFact& f) {
  switch (f.kind) {
    case 0:
      return "orientation(" + point_name(f.p[0]) + ", " + point_name(f.p[1]) + ", " + point_name(f.p[2]) + ") = 0";
    case 1: return "dot(" + point_name(f.p[0]) + "; " + point_name(f.p[1]) + ", " + point_name(f.p[2]) + ") = 0";
    case 2: return point_name(f.p[0]) + " = " + point_name(f.p[1]);
    default: return "joint B.v" + std::to_string(f.p[0]) + " straight or folded";
  }
}

template <class NT>
BoxClassification run(const Scene& scene, const IncidenceStructure& inc, const Box& box, int bits,
                      const detail::MeanValueEnd<NT>* end = nullptr, bool record_facts = true) {
  detail::BoxSigns<NT> signs(scene, inc, box, bits, end, record_facts);
  BoxClassification out{classify(signs), {}, joint_states(signs)};
  out.tally = signs.tally();
  for (const auto& f : signs.facts()) out.tally.forced.push_back(describe(f));
  return out;
}

}  // namespace

BoxClassification classify_box_double(const Scene& scene, const IncidenceStructure& inc, const Box& box,
                                      bool record_facts) {
  RoundingGuard guard;  // one rounding-mode switch for the whole classification
  return run<Interval>(scene, inc, box, 53, nullptr, record_facts);
}

Classification classify_near_point(const Scene& scene, const IncidenceStructure& inc, const std::vector<double>& q,
                                   double radius) {
  RoundingGuard guard;  // rounding towards +inf: q + r rounds up, -((-q) + r) rounds down
  std::vector<Point2<Interval>> chain;
  chain.reserve(q.size() / 2);
  for (std::size_t j = 0; 2 * j + 1 < q.size(); ++j) {
    chain.push_back({Interval(-((-q[2 * j]) + radius), q[2 * j] + radius),
                     Interval(-((-q[2 * j + 1]) + radius), q[2 * j + 1] + radius)});
  }
  detail::BoxSigns<Interval> signs(scene, inc, std::move(chain), false);
  return classify(signs);
}

namespace {
// A box's chain points (x0, y0, x1, ...) as constants of NT: the box's
// points themselves, or a velocity enclosure's.
template <class NT>
std::vector<Point2<NT>> chain_of(const DoubleBox& b) {
  std::vector<Point2<NT>> chain;
  chain.reserve(b.size() / 2);
  for (std::size_t j = 0; 2 * j + 1 < b.size(); ++j) {
    chain.push_back({detail::NumberOps<NT>::from_interval(Interval(b.lo[2 * j], b.hi[2 * j])),
                     detail::NumberOps<NT>::from_interval(Interval(b.lo[2 * j + 1], b.hi[2 * j + 1]))});
  }
  return chain;
}
// A path piece's changing end for the mean value form.
template <class NT>
detail::MeanValueEnd<NT> mean_value_end(const IncidenceStructure& end, const DoubleBox& velocity, int side,
                                        const std::vector<ExactPoint>* exact_end) {
  detail::MeanValueEnd<NT> mv;
  mv.structure = &end;
  mv.exact = exact_end;
  mv.side = side;
  mv.velocity = chain_of<NT>(velocity);
  return mv;
}
// A path piece's (or part's) chain points classified (no joint states, no facts).
template <class NT>
BoxClassification classify_piece_points(const Scene& scene, const IncidenceStructure& inc, std::vector<Point2<NT>> chain,
                                        const detail::MeanValueEnd<NT>* end) {
  detail::BoxSigns<NT> signs(scene, inc, std::move(chain), false, end);
  BoxClassification out{classify(signs), {}, {}};  // (pieces need no joint states)
  out.tally = signs.tally();
  return out;
}
}  // namespace

BoxClassification classify_piece_box(const Scene& scene, const IncidenceStructure& inc, const DoubleBox& box) {
  RoundingGuard guard;
  return classify_piece_points<Interval>(scene, inc, chain_of<Interval>(box), nullptr);
}

BoxClassification classify_piece_near_end(const Scene& scene, const IncidenceStructure& inc, const DoubleBox& box,
                                          const IncidenceStructure& end, const DoubleBox& velocity, int side,
                                          const std::vector<ExactPoint>* exact_end) {
  RoundingGuard guard;
  const detail::MeanValueEnd<Interval> mv = mean_value_end<Interval>(end, velocity, side, exact_end);
  return classify_piece_points<Interval>(scene, inc, chain_of<Interval>(box), &mv);
}

namespace {
// The part's coordinates as first-order forms c + sigma t +- r.
std::vector<Point2<detail::TubeForm>> tube_points(const Scene& scene, const TubePart& part,
                                                  const FormParameter<Interval>& sigma) {
  using detail::TubeForm;
  const std::size_t n = 2 * scene.chain.vertex_count();
  if (part.centre.size() != n || part.centre.hi.size() != n || part.tangent.size() != n ||
      part.tangent.hi.size() != n || part.radius.size() != n) {
    throw std::invalid_argument("classify_tube_part: the part's sizes do not match the chain's coordinates");
  }
  auto coordinate = [&](std::size_t i) {
    return TubeForm(Interval(part.centre.lo[i], part.centre.hi[i]), Interval(part.tangent.lo[i], part.tangent.hi[i]),
                    Interval(-part.radius[i], part.radius[i]), sigma);
  };
  std::vector<Point2<TubeForm>> chain;
  chain.reserve(n / 2);
  for (std::size_t j = 0; 2 * j + 1 < n; ++j) chain.push_back({coordinate(2 * j), coordinate(2 * j + 1)});
  return chain;
}
FormParameter<Interval> sigma_of(const TubePart& part) {
  const Interval sigma(part.sigma_lo, part.sigma_hi);
  return {sigma, CGAL::square(sigma)};
}
}  // namespace

BoxClassification classify_tube_part(const Scene& scene, const IncidenceStructure& inc, const TubePart& part) {
  RoundingGuard guard;
  const FormParameter<Interval> sigma = sigma_of(part);
  return classify_piece_points<detail::TubeForm>(scene, inc, tube_points(scene, part, sigma), nullptr);
}

BoxClassification classify_tube_part_near_end(const Scene& scene, const IncidenceStructure& inc, const TubePart& part,
                                              const IncidenceStructure& end, const DoubleBox& velocity, int side,
                                              const std::vector<ExactPoint>* exact_end) {
  RoundingGuard guard;
  if (velocity.size() != part.radius.size()) {
    throw std::invalid_argument("classify_tube_part_near_end: the velocity's size does not match the part's");
  }
  const FormParameter<Interval> sigma = sigma_of(part);
  const detail::MeanValueEnd<detail::TubeForm> mv = mean_value_end<detail::TubeForm>(end, velocity, side, exact_end);
  return classify_piece_points<detail::TubeForm>(scene, inc, tube_points(scene, part, sigma), &mv);
}

BoxClassification classify_box_mpfi(const Scene& scene, const IncidenceStructure& inc, const Box& box, int bits) {
  MpfiPrecisionScope scope(bits);
  return run<MpfiInterval>(scene, inc, box, bits);
}

}  // namespace csgen

namespace csgen {
namespace {

bool forces_pc(const Scene& scene, const IncidenceStructure& s, const PrincipalContact& pc) {
  const Polygon& A = scene.polygon;
  const std::size_t a = std::size_t(pc.a.index), b = std::size_t(pc.b.index);
  switch (pc.type()) {
    case PrincipalContact::Type::VV: return s.forces_coincident(PointRef::b(b), PointRef::a(a));
    case PrincipalContact::Type::VE: return s.forces_collinear(PointRef::a(a), PointRef::b(b), PointRef::b(b + 1));
    case PrincipalContact::Type::EV: return s.forces_collinear(PointRef::b(b), PointRef::a(a), PointRef::a(A.next(a)));
    case PrincipalContact::Type::EE:
      return s.forces_collinear(PointRef::b(b), PointRef::a(a), PointRef::a(A.next(a))) &&
             s.forces_collinear(PointRef::b(b + 1), PointRef::a(a), PointRef::a(A.next(a)));
  }
  return false;
}

// Chain vertex j's box excludes the exact point p.
bool apart(const Box& box, std::size_t j, const ExactPoint& p) {
  const std::size_t x = 2 * j, y = x + 1;
  return p.x < box.lo[x] || p.x > box.hi[x] || p.y < box.lo[y] || p.y > box.hi[y];
}

// cross(u1 - u0, p - u0) has one strict sign over chain vertex j's box (it
// is affine in p: its extremes are at the box's corners).
bool off_line(const Box& box, std::size_t j, const ExactPoint& u0, const ExactPoint& u1) {
  const std::size_t x = 2 * j, y = x + 1;
  int signs = 0;
  for (const Rational& px : {box.lo[x], box.hi[x]}) {
    for (const Rational& py : {box.lo[y], box.hi[y]}) {
      const Rational c = (u1.x - u0.x) * (py - u0.y) - (u1.y - u0.y) * (px - u0.x);
      if (c == 0) return false;
      signs |= c > 0 ? 1 : 2;
    }
  }
  return signs != 3;
}

}  // namespace

bool forces_with_strict_facts(const Scene& scene, const ContactFormation& forced, const ContactFormation& cf,
                              const Box& box) {
  const Polygon& A = scene.polygon;
  std::vector<PrincipalContact> pcs = forced.pcs();
  // Each round adds at least one PC of a finite set: at most one round per
  // link and A vertex pair.
  for (std::size_t round = 0; round <= scene.chain.links() * A.size(); ++round) {
    const IncidenceStructure s(scene, ContactFormation(pcs));
    if (!s.contradictions().empty()) return false;
    if (std::all_of(cf.begin(), cf.end(), [&](const PrincipalContact& pc) { return forces_pc(scene, s, pc); })) return true;
    std::vector<PrincipalContact> found;
    for (const auto& ll : s.link_lines()) {
      for (const auto& line : s.lines()) {
        if (std::find(line.a_on.begin(), line.a_on.end(), ll.a_vertex) == line.a_on.end()) continue;
        // An edge of A along the line names the link's new contact.
        int edge = -1;
        for (std::size_t e = 0; e < A.size() && edge < 0; ++e) {
          if (std::find(line.a_on.begin(), line.a_on.end(), e) != line.a_on.end() &&
              std::find(line.a_on.begin(), line.a_on.end(), A.next(e)) != line.a_on.end()) {
            edge = int(e);
          }
        }
        for (std::size_t p : {ll.link, ll.link + 1}) {
          const std::size_t other = p == ll.link ? ll.link + 1 : ll.link;
          if (!s.forces_collinear(PointRef::b(p), PointRef::a(line.a0), PointRef::a(line.a1))) continue;
          if (edge >= 0 && apart(box, p, A.vertex(ll.a_vertex))) {
            found.push_back({Element::edge(edge), Element::edge(int(ll.link))});
          } else if (off_line(box, other, A.vertex(line.a0), A.vertex(line.a1))) {
            found.push_back({Element::vertex(int(ll.a_vertex)), Element::vertex(int(p))});
          }
        }
      }
    }
    const std::size_t before = pcs.size();
    for (const auto& pc : found)
      if (std::find(pcs.begin(), pcs.end(), pc) == pcs.end()) pcs.push_back(pc);
    if (pcs.size() == before) return false;
  }
  return false;
}

}  // namespace csgen
