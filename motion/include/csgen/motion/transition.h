#pragma once
// Certified neighbouring transition motions (paper §V.B, DESIGN.md §5).
//
// For a certified state <CF_i, C_i> and a hypothesised LN CF_j, the search
// builds segment systems G(q, s) = 0 from the kept PCs' equations, the
// changing PCs' equations parametrised by s (the change happens exactly at
// the endpoint: progress rows) and slices, tracks them numerically (cheap
// rejection: the first unintended contact, penetration or loss of contact),
// and certifies the path piece by piece with parametric Krawczyk tests:
// consecutive pieces and segments chained, every predicate strict over each
// piece, predicates vanishing at the changing end certified by the mean value
// form. Outcome: valid (certified witness path), rejected (no motion found;
// why) or uncertified (numeric motion found, certification failed; why).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "csgen/motion/box_classification.h"
#include "csgen/motion/parametric_krawczyk.h"
#include "csgen/motion/pc_change.h"
#include "csgen/motion/state_certificate.h"

namespace csgen {

struct CertifiedPiece {
  Tube tube;
  int precision_bits = 53;           // of the passing parametric Krawczyk test
  DoubleBox image;                   // its K (where the zero lies relative to the centre line)
  std::optional<DoubleBox> velocity; // q'(s) enclosure, on pieces next to a changing end
  PredicateTally predicates;
};

struct CertifiedSegment {
  PathSegment segment;
  std::vector<CertifiedPiece> pieces;
  // Where q(1) lies: the last piece's enclosure, or (end_tightened) a small
  // box inside the last tube that passed a point Krawczyk test of G(., 1).
  Box end_box;
  bool end_tightened = false;
  std::vector<Rational> end_centre;  // the point Krawczyk test's centre (end_tightened)
};

// The witness path: its segments (the first starts at state i's
// configuration), the endpoint's enclosure (a certified configuration of
// CF_j), and float samples for drawing.
struct WitnessPath {
  std::vector<CertifiedSegment> segments;
  Box endpoint;
  bool endpoint_tightened = false;  // endpoint from a point Krawczyk test inside the last tube
  std::vector<Rational> endpoint_centre;
  std::vector<std::vector<double>> samples;  // chain vertex coordinates along the path (drawing_samples)
};

// What pictures draw of a witness path: `count` configurations in path
// order, from its start to its end, spread evenly over its certified
// pieces, each on its piece's centre line to within a quarter of the
// tube's radius (so inside that piece's tube, which csgen verify checks):
// each coordinate the double nearest a decimal on a grid of half the
// radius or finer, which a file writes in about half the digits.
std::vector<std::vector<double>> drawing_samples(const WitnessPath& path, std::size_t count = 12);

struct TransitionOptions {
  bool certify = true;           // false: the float-only search (no certificates)
  double departure_step = 2e-3;  // how far a departure moves, as a fraction of the scene's size
  unsigned seed = 1;             // for the random approach walks (deterministic)
  bool try_variants = true;      // wiggles and approaches after the direct attempt
  // The random CF-compliant walks and the wiggle among them (off where
  // another representative of the state stands in for a random start: on
  // the paper example they found 5 % of what the retries found, at half
  // their cost).
  bool random_approaches = true;
  // Known configurations of CF_i to start from, e.g. where a transition from
  // CF_j into CF_i ended (its reverse is the motion sought). When set, only
  // the "reverse-end" variants run: a CF_i-compliant approach from the
  // state's configuration to each hint, then the direct motion.
  std::vector<std::vector<double>> hints;
  // Give up on an arrival's numeric path before building and tracking it
  // when, where it reaches its targets, a box around it penetrates A (the
  // tracker would reject the end of every candidate built on it; counted
  // per variant family as `ended_not_free`). Off: every candidate is built
  // and tracked, as before issue 16 (tests compare the two).
  bool reject_penetrating_ends = true;
  // Reject a hypothesis whose CF no free configuration has, by an exact
  // argument from the CF alone (topology/unrealizable.h), without a search.
  // Off: searched like any other (tests compare the two, and test the
  // search's own rejections on such targets).
  bool reject_unrealizable = true;
  // Check a candidate's far end before tracking all of it: an arrival's
  // end at s = 1 where the tracker's corrector lands from the numeric
  // path's end, a departure's first steps from the numeric approach's end
  // before the approach is tracked. A decided failure there (not free,
  // another CF) fails the candidate with the tracker's reason (counted per
  // variant family as `failed_before_tracking`). Off: tracked whole, as
  // before (tests compare the two).
  bool check_ends_before_tracking = true;
  // The CF_i-compliant random walks from the start that the approach
  // variants begin with (approach_walks()), computed once per state's
  // representative by a caller that checks many hypotheses from it;
  // null: computed here.
  const std::vector<std::vector<double>>* approach_walks = nullptr;
};

struct TransitionOutcome {
  enum class Status { Valid, Rejected, Uncertified };
  Status status = Status::Rejected;
  // Rejected: by what. Mixed: every change assignment mixes gains and
  // losses (the motion passes through another CF); Unrealizable: no free
  // configuration has CF_j (topology/unrealizable.h, no search run);
  // NotFound: searched, no motion found.
  enum class Rejection { None, Mixed, Unrealizable, NotFound };
  Rejection rejection = Rejection::None;
  std::string reason;  // why rejected / uncertified; how found when valid
  std::optional<ChangeAssignment> assignment;
  std::string variant;                 // the search variant that found the motion
  std::optional<WitnessPath> path;     // certified mode, Valid
  std::vector<double> endpoint_float;  // the CF_j configuration reached (float view)
  std::vector<std::vector<double>> samples;
  double seconds = 0;
  int pieces = 0;
  int mpfi_pieces = 0;
};
std::string to_string(TransitionOutcome::Status s);  // "valid", "rejected", "uncertified"

// The certified start of a transition: state i's certificate and system.
struct StateAnchor {
  const StateCertificate* certificate;
  const ConstraintSystem* system;
};

// `to_system`, when given, is CF_j's constraint system built by the caller
// (ConstraintSystem(scene, to_cf), built once per CF and shared by every
// hypothesis into it: the paper's example builds 1165 instead of about
// 10 000); it must be the system of to_cf (std::invalid_argument otherwise).
TransitionOutcome find_transition(const Scene& scene, const StateAnchor& from, const ContactFormation& to_cf,
                                  const TransitionOptions& options = {}, const ConstraintSystem* to_system = nullptr);

// The random walks within CF_i from state i's start that the approach
// variants use (walk k - 1 is the k-th; deterministic in options.seed): a
// caller checking every hypothesis of a state computes them once and passes
// them in TransitionOptions::approach_walks.
std::vector<std::vector<double>> approach_walks(const Scene& scene, const StateAnchor& from,
                                                const TransitionOptions& options);

// A certified CF-compliant path between two certified configurations a and b
// of one CF (DESIGN §6 regions: representatives it joins are one region).
// Every segment holds the CF; G(., 0) is a's system, G(., 1) is b's, and
// the end is b's configuration: b's Krawczyk box lies in the last tube at
// s = 1, or the end enclosure lies in b's box (each holds a unique zero of
// b's system), or b's exact point is a zero of G(., 1) in that tube. Tried
// along up to `routes` numeric routes: the straight one from a to b, else
// through random detour points (two levels of them). With `certify` false
// (float-only generation) the same search, and the first route followed
// numerically joins, without a witness.
struct JoinOutcome {
  bool joined = false;
  std::string reason;               // how joined, or why not
  std::optional<WitnessPath> path;  // joined
};
JoinOutcome join_representatives(const Scene& scene, const StateAnchor& a, const StateAnchor& b, unsigned seed = 1,
                                 int routes = 3, bool certify = true);

// Re-checks a witness path from its data: every piece's parametric Krawczyk
// test (recomputed), the chaining of pieces and segments (the start in state
// i's box or at its exact configuration, each enclosure inside the next
// tube), identical rows at junctions other than into a departure, every
// piece's certified classification, and the endpoint's CF. Not the
// independent checker (proofs/), which shares none of this code; a
// self-check for tests and for the mutation of paths.
struct WitnessCheck {
  bool ok = false;
  std::string failure;  // the first failing item
};
WitnessCheck recheck_witness(const Scene& scene, const StateAnchor& from, const ContactFormation& to_cf,
                             const WitnessPath& path);

// Statistics of the search variants (which variant found each motion, and
// what each family of variants costs: DESIGN's "keep the order that finds
// motions fastest" is decided from these, docs/performance.md).
struct VariantTally {
  long tried = 0;    // candidate paths built (in hypotheses no earlier variant solved)
  long tracked = 0;  // of them, tracked numerically to the end
  long valid = 0;    // of them, certified (or, float-only, accepted)
  long ended_not_free = 0;  // of `tried`, given up before building: the numeric end penetrates
  long failed_before_tracking = 0;  // candidates failed by their far end's check (check_ends_before_tracking)
  double seconds = 0;  // building, tracking and certifying them
};
std::string variant_family(const std::string& variant);  // "approach-walk signs 1" -> "approach-walk"
struct TransitionStats {
  std::map<std::string, int> found_by_variant;
  std::map<std::string, VariantTally> variants;  // by family
  int mixed = 0, rejected = 0, uncertified = 0, valid = 0;
  double seconds_search = 0, seconds_certify = 0;
  long pieces = 0, segments = 0;
  void merge(const TransitionStats& o);
};
TransitionStats& transition_stats();

}  // namespace csgen
