#pragma once
// Hypothesising LN CFs by keep / change / remove (paper §V.A).
//
// Every PC of CF_i is kept, changed to one of its neighbouring PCs, or
// removed; an assignment that keeps all or removes all is not considered.
// The resulting PCs are merged into a set (so card <= card(CF_i)); sets equal
// to CF_i are dropped; the distinct sets are pruned by the ten rules.

#include <array>
#include <cstdint>
#include <vector>

#include "csgen/topology/pruning_rules.h"

namespace csgen {

struct HypothesisReport {
  // Keep/change/remove assignments considered: prod over PCs of
  // (2 + #neighbours), minus all-keep and all-remove.
  std::uint64_t raw_assignments = 0;
  // Distinct CFs those assignments produce (CF_i itself excluded).
  std::uint64_t candidates = 0;
  // removed_by_rule[r-1]: candidates whose first firing rule is r.
  std::array<std::uint64_t, 10> removed_by_rule{};
  // Survivors, sorted.
  std::vector<ContactFormation> hypotheses;

  std::uint64_t pruned() const;
};

// The number of keep/change/remove assignments hypothesize would walk, the
// product over PCs of (2 + #neighbours) minus 2, computed without walking
// (saturating at UINT64_MAX). It grows exponentially with the cardinality:
// a CF of 10 PCs on the paper's scene has billions, a CF of a certified
// state (cardinality at most a few) thousands.
std::uint64_t hypothesis_assignments(const Scene& scene, const ContactFormation& cf);

// The most assignments hypothesize walks (about 2 s); beyond it,
// hypothesize throws std::length_error (an exhausted resource, exit 3), and
// commands given a CF by the user reject it first as bad input.
inline constexpr std::uint64_t kMaxHypothesisAssignments = 1'000'000;

HypothesisReport hypothesize(const Scene& scene, const ContactFormation& cf);

}  // namespace csgen
