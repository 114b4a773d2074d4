// Property tests of transitions: what a certified motion means does not
// depend on where the scene stands.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "csgen/testing/construct.h"
#include "csgen/motion/transition.h"
#include "csgen/topology/hypotheses.h"

namespace csgen {
namespace {

// The segment-against-triangle scene (A = (0,0) (6,0) (2,3), one link of 2.5)
// moved by an exact rigid motion, optionally mirrored (A's orientation then
// reverses, which scenes allow).
Scene moved_segment_triangle(const Rational& half_tangent, const ExactPoint& shift, bool mirrored) {
  std::vector<ExactPoint> a{{Rational(0), Rational(0)}, {Rational(6), Rational(0)}, {Rational(2), Rational(3)}};
  if (mirrored)
    for (auto& p : a) p.y = -p.y;
  return testing::make_scene(testing::apply(testing::RigidMotion{half_tangent, shift}, a), {ratio(5, 2)});
}

RC_GTEST_PROP(TransitionProperties, EveryNeighbourStaysReachableUnderRigidMotions, ()) {
  // tests/motion/transition_test.cpp derives that in this scene every single
  // PC's neighbouring PCs are all reachable (60 directed transitions); a
  // rotation by an angle with rational half-tangent, a rational shift and a
  // mirror keep every distance and incidence, so from any of the 18 states
  // every hypothesis must still have a certified witness path, and the path
  // must re-check from its data.
  const int num = *rc::gen::inRange(-6, 7), den = *rc::gen::inRange(1, 5);
  const Rational shift_x(*rc::gen::inRange(-20, 21), 4), shift_y(*rc::gen::inRange(-20, 21), 4);
  const bool mirrored = *rc::gen::arbitrary<bool>();
  const Scene s = moved_segment_triangle(Rational(num, den), {shift_x, shift_y}, mirrored);
  const int pick = *rc::gen::inRange(0, 18);
  const char* kinds[] = {"v%d-e0", "v%d-v0", "v%d-v1", "e%d-v0", "e%d-v1", "e%d-e0"};
  char text[16];
  std::snprintf(text, sizeof text, kinds[pick % 6], pick / 6);
  const ContactFormation from = parse_contact_formation(text, s, "", "");
  const CertifyResult cert = certify_state(s, from, {});
  RC_ASSERT(cert.certified);
  const ConstraintSystem sys(s, from);
  const StateAnchor anchor{&*cert.certificate, &sys};
  const HypothesisReport h = hypothesize(s, from);
  RC_ASSERT(!h.hypotheses.empty());
  for (const auto& to : h.hypotheses) {
    const TransitionOutcome t = find_transition(s, anchor, to);
    RC_ASSERT(t.status == TransitionOutcome::Status::Valid);
    RC_ASSERT(recheck_witness(s, anchor, to, *t.path).ok);
  }
}

RC_GTEST_PROP(TransitionProperties, AWitnessWithAPieceMovedOffThePathIsRejected, ()) {
  // Certificate soundness under mutation: take a certified witness of the
  // segment-against-triangle scene and move one piece's centre line in one
  // coordinate by k = 3..20 tube radii. That piece's tube is then disjoint
  // from the original one there, which holds the path; the previous
  // piece's enclosure (or the start) cannot chain into it, so the re-check
  // must fail, whichever transition, piece and coordinate was hit.
  const Scene s = moved_segment_triangle(Rational(0), {Rational(0), Rational(0)}, false);
  const char* pcs[] = {"v0-e0", "v1-v0", "e2-v1", "e1-e0", "v2-v1", "e0-v0"};
  const ContactFormation from = parse_contact_formation(pcs[*rc::gen::inRange(0, 6)], s, "", "");
  const CertifyResult cert = certify_state(s, from, {});
  RC_ASSERT(cert.certified);
  const ConstraintSystem sys(s, from);
  const StateAnchor anchor{&*cert.certificate, &sys};
  const HypothesisReport h = hypothesize(s, from);
  const ContactFormation& to = h.hypotheses[std::size_t(*rc::gen::inRange<int>(0, int(h.hypotheses.size())))];
  const TransitionOutcome t = find_transition(s, anchor, to);
  RC_ASSERT(t.status == TransitionOutcome::Status::Valid);
  WitnessPath w = *t.path;
  auto& segment = w.segments[std::size_t(*rc::gen::inRange<int>(0, int(w.segments.size())))];
  auto& tube = segment.pieces[std::size_t(*rc::gen::inRange<int>(0, int(segment.pieces.size())))].tube;
  const std::size_t i = std::size_t(*rc::gen::inRange<int>(0, int(tube.centre.size())));
  RC_PRE(tube.radius[i] > 0);  // (a coordinate the equations fix exactly has no width to leave)
  const double k = *rc::gen::inRange(3, 21) * (*rc::gen::arbitrary<bool>() ? 1.0 : -1.0);
  tube.centre[i] += k * tube.radius[i];
  RC_ASSERT(!recheck_witness(s, anchor, to, w).ok);
}

}  // namespace
}  // namespace csgen
