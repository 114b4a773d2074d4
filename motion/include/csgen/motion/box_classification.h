#pragma once
// Certified classification of an interval box of configurations: the
// topology classification run over a box sign source. Every predicate is
// either forced by the CF's equations (decided from the incidence structure,
// never from intervals, which can only prove strict signs), certified strict
// over the whole box, or Uncertain, in which case the classification reports
// itself undecided and names the predicate.

#include <cstdint>
#include <string>
#include <vector>

#include "csgen/motion/krawczyk.h"
#include "csgen/topology/classify.h"
#include "csgen/topology/joint_state.h"

namespace csgen {

// How the predicates of one box classification were decided.
struct PredicateTally {
  std::uint64_t from_equations = 0;  // forced zero (or coincidence) by the CF's equations
  std::uint64_t interval = 0;        // strict sign certified over the box
  std::uint64_t mean_value = 0;      // sign from the mean value form next to a changing end
  std::uint64_t undecided = 0;
  std::vector<std::string> forced;   // the distinct forced facts, e.g. "orientation(A.v0, A.v1, B.v2) = 0"
};

struct BoxClassification {
  Classification classification;
  PredicateTally tally;
  std::vector<std::optional<JointState>> joint_states;  // certified over the box (nullopt: undecided)
};

// In double intervals (one rounding-mode switch) or MPFI at `bits`.
BoxClassification classify_box_double(const Scene& scene, const IncidenceStructure& incidences, const Box& box,
                                      bool record_facts = true);
BoxClassification classify_box_mpfi(const Scene& scene, const IncidenceStructure& incidences, const Box& box, int bits);

// Classification of a float configuration q: the box q +- radius (outward
// rounded) in double intervals, without building rational endpoints and
// without recording forced facts (the numeric search's quick check).
Classification classify_near_point(const Scene& scene, const IncidenceStructure& incidences, const std::vector<double>& q,
                                   double radius);

// The same over a path piece next to a changing end: predicates that vanish
// at that end (forced by `end`, the CF there) are certified by the mean value
// form with `velocity`, an enclosure of q'(s) over the piece (variables in
// the order x0, y0, x1, ...). side = +1: the end is at s = 1 (the piece's
// configurations come before it); side = -1: at s = 0 (they come after it).
// `exact_end`, when given, is the chain's configuration at that end known
// exactly (a departure leaving an exact state at once): predicates that
// vanish there without being forced by `end` get the mean value form too.
BoxClassification classify_piece_near_end(const Scene& scene, const IncidenceStructure& incidences,
                                          const DoubleBox& box, const IncidenceStructure& end, const DoubleBox& velocity,
                                          int side, const std::vector<ExactPoint>* exact_end = nullptr);

// Whether the incidences of `cf` hold at a configuration inside `box`
// wherever the equations of `forced` do (DESIGN §5, changes whose rows are
// dependent: the changes not driving an arrival are implied at its end).
// `forced` is closed under two plane-geometry rules fed by strict facts of
// the box, as the checker closes a changing end's rows: a link through A's
// vertex a with an end p on a line through a lies on that line when p is
// apart from a; when instead its other end is off that line, the link meets
// the line only at a, so p = a. Exact (rational box bounds).
bool forces_with_strict_facts(const Scene& scene, const ContactFormation& forced, const ContactFormation& cf,
                              const Box& box);

// A path piece's box (double bounds) in double intervals, without recording
// forced facts.
BoxClassification classify_piece_box(const Scene& scene, const IncidenceStructure& incidences, const DoubleBox& box);

// A part of a path piece as its tube: coordinate i is centre_i + sigma
// tangent_i +- radius_i for sigma in [sigma_lo, sigma_hi] (sigma = s minus
// the tube's middle; centre and tangent as double enclosures of their exact
// values). Its classification takes every coordinate as a first-order form
// in sigma (kernel/first_order_form.h): a predicate that moves along the
// part keeps its variation tied to sigma, so it is decided where the part's
// hull box, which the same coordinates span, leaves it undecided.
struct TubePart {
  DoubleBox centre, tangent;
  std::vector<double> radius;
  double sigma_lo = 0, sigma_hi = 0;
};
BoxClassification classify_tube_part(const Scene& scene, const IncidenceStructure& incidences, const TubePart& part);
// The same next to a changing end (as classify_piece_near_end).
BoxClassification classify_tube_part_near_end(const Scene& scene, const IncidenceStructure& incidences,
                                              const TubePart& part, const IncidenceStructure& end,
                                              const DoubleBox& velocity, int side,
                                              const std::vector<ExactPoint>* exact_end = nullptr);

}  // namespace csgen
