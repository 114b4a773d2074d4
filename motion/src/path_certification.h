#pragma once
// Internal to motion/: path certification, shared by the transition search
// (transition.cpp, path_candidates.cpp) and its re-check. Not installed
// (tests/motion includes it for white-box tests).

#include <string>

#include "transition_search.h"

namespace csgen::transition_detail {

struct CertifyPathResult {
  bool ok = false;
  std::string reason;
  WitnessPath path;
  int pieces = 0, mpfi_pieces = 0;
};

// Pieces are halved down to 2^-depth of s before a segment is given up.
// The search certifies at kSearchDepth; a path left uncertified because a
// predicate stayed undecided (it passes a vertex of A at a small distance)
// is tried once more at kGrazingDepth, whose thinner boxes can see it apart
// (always at kGrazingDepth, that made earlier variants win with paths of
// thousands of pieces: the paper example's file 34 % larger).
constexpr int kSearchDepth = 16, kGrazingDepth = 24;

// An exact certificate's configuration as coordinates x0, y0, x1, ...
std::vector<Rational> exact_coordinates(const StateCertificate& c);

// inner within outer (exact bounds).
bool box_inside(const Box& inner, const Box& outer);

// The step after a failed try of a piece [s_a, min(1, s_a + h)] of span
// `span`: h halved, and halved again while the try would still reach 1
// (the same try again), but not below h_min that way (at h_min a tube too
// fat is tried all the same).
double shorter_step(double h, double span, double h_min);

// Certifies the candidate's tracked segments one after another from state
// i's certified configuration, pieces down to 2^-depth of s, and classifies
// the endpoint (CF_j's certified configuration).
CertifyPathResult certify_path(const Scene& scene, const StateAnchor& from, const ConstraintSystem& sys_j,
                               const PathCandidate& cand, int depth);

}  // namespace csgen::transition_detail
