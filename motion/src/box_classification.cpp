#include "csgen/motion/box_classification.h"

#include "box_signs.h"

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
  for (std::size_t j = 0; 2 * j + 1 < q.size(); ++j) {
    chain.push_back({Interval(-((-q[2 * j]) + radius), q[2 * j] + radius),
                     Interval(-((-q[2 * j + 1]) + radius), q[2 * j + 1] + radius)});
  }
  detail::BoxSigns<Interval> signs(scene, inc, std::move(chain), false);
  return classify(signs);
}

namespace {
std::vector<Point2<Interval>> chain_of(const DoubleBox& b) {
  std::vector<Point2<Interval>> chain;
  for (std::size_t j = 0; 2 * j + 1 < b.size(); ++j) {
    chain.push_back({Interval(b.lo[2 * j], b.hi[2 * j]), Interval(b.lo[2 * j + 1], b.hi[2 * j + 1])});
  }
  return chain;
}
BoxClassification run_piece(const Scene& scene, const IncidenceStructure& inc, const DoubleBox& box,
                            const detail::MeanValueEnd<Interval>* end) {
  detail::BoxSigns<Interval> signs(scene, inc, chain_of(box), false, end);
  BoxClassification out{classify(signs), {}, {}};  // (pieces need no joint states)
  out.tally = signs.tally();
  return out;
}
}  // namespace

BoxClassification classify_piece_box(const Scene& scene, const IncidenceStructure& inc, const DoubleBox& box) {
  RoundingGuard guard;
  return run_piece(scene, inc, box, nullptr);
}

BoxClassification classify_piece_near_end(const Scene& scene, const IncidenceStructure& inc, const DoubleBox& box,
                                          const IncidenceStructure& end, const DoubleBox& velocity, int side) {
  RoundingGuard guard;
  detail::MeanValueEnd<Interval> mv;
  mv.structure = &end;
  mv.side = side;
  mv.velocity = chain_of(velocity);
  return run_piece(scene, inc, box, &mv);
}

BoxClassification classify_box_mpfi(const Scene& scene, const IncidenceStructure& inc, const Box& box, int bits) {
  MpfiPrecisionScope scope(bits);
  return run<MpfiInterval>(scene, inc, box, bits);
}

}  // namespace csgen
