#pragma once
// Numeric search and tracking in double: the cheap rejection of infeasible
// hypotheses before anything is certified. Every check here is a guide; the
// certified pieces decide.

#include <optional>
#include <string>
#include <vector>

#include "csgen/motion/constraint_system.h"
#include "csgen/motion/path_system.h"

namespace csgen {

// Classification of a float configuration: a tiny box around it, certified
// (so a "yes" is true of every point of that box) with the given structure's
// forced zeros. `expected` empty: just report.
struct FloatCheck {
  bool ok = false;        // decided, CF as expected and free
  bool decided = false;
  ContactFormation cf;
  std::string problem;    // "unintended contact v2-e1", "loss of contact v0-e0", "penetration: ...", "undecided: ..."
};
FloatCheck check_configuration(const Scene& scene, const IncidenceStructure& structure, const ContactFormation& expected,
                               const std::vector<double>& q);

struct TrackResult {
  bool reached = false;  // tracked to s = 1 with the expected CFs throughout
  std::vector<double> s;
  std::vector<std::vector<double>> q;
  std::string stop_reason;
  double stop_s = 0;
  // The stop was a decided check (not free, or another CF), not a singular
  // system, a stall or an undecided predicate.
  bool stopped_decided = false;
};

// Predictor-corrector tracking of a segment from its zero q0 at s = 0. The
// configuration must have `holds` on (0, 1) (and at s = 0 unless the segment is
// a departure), and the end CF at its changing end.
TrackResult track_segment(const Scene& scene, const PathSegment& segment, const std::vector<double>& q0);
// The same with the incidence structures of segment.holds and segment.end_cf
// given (built once per search, not per segment).
TrackResult track_segment(const Scene& scene, const PathSegment& segment, const std::vector<double>& q0,
                          const IncidenceStructure& holds, const IncidenceStructure* end);

// The check the tracker would make at a segment's changing end (s = 1),
// found without tracking to it: the tracker's corrector at s = 1 from `aim`,
// a point near that end (an arrival's numeric path end, where its slices
// take their final values), then check_configuration with the end CF.
// nullopt when the corrector does not converge from `aim` (nothing known).
std::optional<FloatCheck> check_end_near(const Scene& scene, const PathSegment& segment, const std::vector<double>& aim,
                                         const IncidenceStructure& end);

// A numeric arrival path inside CF_i's manifold (DESIGN §7): Gauss-Newton
// steps in the tangent space that reduce the progress residuals phi - target,
// capped at 1 % of the scene's size and projected back onto CF_i;
// a wiggle adds amplitude * sin(2 pi * frequency * progress) along a tangent
// direction orthogonal to the descent. Stops at the first configuration whose
// CF is not CF_i or that is not free.
struct SeekStyle {
  double amplitude = 0;  // wiggle: sideways step, as a fraction of the step cap
  double frequency = 0;  // wiggle: oscillations over the path
  int direction = 0;     // wiggle: which orthogonal tangent direction
  // Go the long way: first keep moving against the descent direction (with
  // momentum, the tangent direction nearest the last step) until descending
  // would continue the motion instead of reversing it, then descend. A
  // rotation blocked on the short way by A itself reaches its target the
  // other way round.
  bool long_way = false;
  // Functions held at their values at q0 all the way (added to CF_i's
  // equations for the steps and the projection): the motion's other
  // freedoms frozen, e.g. a turn about a fixed pivot, or a translation with
  // every link's direction held. The minimum-norm step alone mixes them in
  // and can drive a free end into A on the way.
  std::vector<QuadraticPolynomial> held;
};
struct NumericPath {
  bool ok = false;
  std::vector<std::vector<double>> points;  // from q0 to a configuration where every residual vanishes
  std::string reason;
};
NumericPath seek_targets(const Scene& scene, const ConstraintSystem& system,
                         const std::vector<QuadraticPolynomial>& progress, const std::vector<Rational>& targets,
                         const std::vector<double>& q0, double scene_size, const SeekStyle& style = {},
                         bool check_on_the_way = true);

// A CF-compliant random walk: tangent steps of `step` (fraction of the scene's
// size) projected back onto the CF, kept only while CF and freeness hold.
std::vector<double> random_walk(const Scene& scene, const ConstraintSystem& system, const std::vector<double>& q0,
                                double scene_size, int steps, double step, unsigned seed);

// A CF-compliant route between two configurations of one CF, found
// numerically: points along the straight line between them, at most `step`
// of the scene's size apart, each projected onto the CF's manifold, with the
// CF and freeness at every point and no jump between consecutive ones. The
// route's last point is `to` projected. A guide for the search (two
// representatives it joins are taken as one region; certified joins are
// witness paths); nullopt when this simple route fails.
std::optional<std::vector<std::vector<double>>> compliant_route(const Scene& scene, const ConstraintSystem& system,
                                                                const std::vector<double>& from,
                                                                const std::vector<double>& to, double scene_size,
                                                                double step = 0.02);

// A length scale of the scene: the larger of A's diameter and the chain's length.
double scene_size(const Scene& scene);

}  // namespace csgen
