#pragma once
// Certified contact states (DESIGN.md §5, the state half).
//
// A StateCertificate proves that a configuration q* with CF(q*) = CF exists:
//  - kind Exact: rational vertex coordinates, classified exactly; or
//  - kind Box: the CF's constraint system plus rational slices, a rational box
//    X, a passed Krawczyk test (a unique zero q* of the square system in X),
//    and a certified box classification: every predicate strict over X except
//    those the equations force to zero, giving CF(q*) = CF and q* free.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "csgen/motion/box_classification.h"
#include "csgen/motion/constraint_system.h"
#include "csgen/motion/krawczyk.h"

namespace csgen {

struct StateCertificate {
  enum class Kind { Exact, Box };
  Kind kind = Kind::Box;
  ContactFormation cf;
  int dimension = 0;
  std::vector<ExactPoint> exact_vertices;  // Kind::Exact
  std::vector<Slice> slices;               // Kind::Box
  Box box;
  std::vector<Rational> centre;
  RationalMatrix preconditioner;
  int precision_bits = 53;  // 53: double intervals; otherwise MPFI bits
  PredicateTally predicates;
  std::vector<std::array<double, 2>> vertices_float;  // the exact configuration or the box centre
  // What the certified classification found besides the CF (for pictures and
  // reports): each joint's state and each chain vertex's label.
  std::vector<std::optional<JointState>> joint_states;
  std::vector<VertexLabel> b_labels;

  double box_radius() const;  // 0 for Kind::Exact
};

struct CertifyOptions {
  std::optional<std::vector<std::array<double, 2>>> guess;  // chain vertices p0..pn
  std::uint64_t seed = 1;       // for the search without a guess (deterministic)
  int max_candidates = 2000;    // bound on that search (a candidate failing the float check costs microseconds)
  bool prefer_exact = true;     // try an exact rational configuration first
  int max_bits = 512;           // MPFI escalation: 128, 256, 512
};

struct CertifyResult {
  bool certified = false;
  std::optional<StateCertificate> certificate;
  std::string reason;  // why not (or how, when certified by search)
  int candidates_tried = 0;
};

// Snap a guess onto the CF and certify; without a guess, search.
CertifyResult certify_state(const Scene& scene, const ContactFormation& cf, const CertifyOptions& options = {});

// Certify from one float configuration q = (x0, y0, ..., xn, yn), no search.
// When the snapped point is degenerate (undecided predicates) the slices are
// moved a little within the CF's manifold and certification is retried; with
// move_after_refutation also when the snapped point is certified to have
// another CF or to be not free (a guess on the boundary of the free region).
CertifyResult certify_near(const Scene& scene, const ConstraintSystem& system, const std::vector<double>& q,
                           bool prefer_exact = true, int max_bits = 512, bool move_after_refutation = true);

// A rational configuration with exactly this CF near q (free), when rounding
// the links' directions to rational unit vectors and solving the CF's
// incidences exactly for the base position succeeds.
std::optional<Configuration> find_exact_configuration(const Scene& scene, const ContactFormation& cf,
                                                      const std::vector<double>& q);

// Float configurations of the CF (free, with exactly that CF on a tiny
// box), from the search's candidate generator: up to `count` of them from
// at most `attempts` candidates. Other regions of a state's CF are looked
// for among them.
std::vector<std::vector<double>> sample_float_states(const Scene& scene, const ContactFormation& cf, int count, int attempts,
                                                     std::uint64_t seed);

// The float-only counterpart of certify_state (no certificate): a
// configuration with the CF's incidences whose classification (a tiny box
// around it) gives the CF and freedom; from the guess, else by search.
std::optional<std::vector<double>> find_float_state(const Scene& scene, const ContactFormation& cf,
                                                    const CertifyOptions& options = {});

// Best rational approximation with |r - v| <= tolerance (continued fractions).
Rational approximate_rational(double v, double tolerance);

std::vector<double> flatten(const std::vector<std::array<double, 2>>& vertices);

}  // namespace csgen
