#include "csgen/topology/hypotheses.h"

#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "csgen/topology/neighbours.h"

namespace csgen {

std::uint64_t HypothesisReport::pruned() const {
  std::uint64_t t = 0;
  for (auto c : removed_by_rule) t += c;
  return t;
}

namespace {

// Enumerates keep/change/remove assignments depth-first.
class AssignmentWalker {
 public:
  AssignmentWalker(const Scene& scene, const ContactFormation& cf) : cf_(cf) {
    for (const auto& pc : cf) options_.push_back(neighbouring_pcs(scene, pc));
  }

  void run(HypothesisReport& report, std::set<ContactFormation>& distinct) {
    report_ = &report;
    distinct_ = &distinct;
    walk(0, 0, 0);
  }

 private:
  void walk(std::size_t i, std::size_t kept, std::size_t removed) {
    const std::size_t c = cf_.cardinality();
    if (i == c) {
      if (kept == c || removed == c) return;  // all-keep and all-remove are not hypotheses
      ++report_->raw_assignments;
      ContactFormation merged(current_);
      if (!merged.empty() && merged != cf_) distinct_->insert(std::move(merged));
      return;
    }
    const PrincipalContact& pc = cf_.pcs()[i];
    current_.push_back(pc);  // keep
    walk(i + 1, kept + 1, removed);
    current_.pop_back();
    walk(i + 1, kept, removed + 1);  // remove
    for (const auto& changed : options_[i]) {  // change
      current_.push_back(changed);
      walk(i + 1, kept, removed);
      current_.pop_back();
    }
  }

  const ContactFormation& cf_;
  std::vector<std::vector<PrincipalContact>> options_;
  std::vector<PrincipalContact> current_;
  HypothesisReport* report_ = nullptr;
  std::set<ContactFormation>* distinct_ = nullptr;
};

}  // namespace

std::uint64_t hypothesis_assignments(const Scene& scene, const ContactFormation& cf) {
  std::uint64_t product = 1;
  for (const auto& pc : cf) {
    const std::uint64_t options = 2 + neighbouring_pcs(scene, pc).size();
    if (product > std::numeric_limits<std::uint64_t>::max() / options) return std::numeric_limits<std::uint64_t>::max();
    product *= options;
  }
  return product >= 2 ? product - 2 : 0;
}

HypothesisReport hypothesize(const Scene& scene, const ContactFormation& cf) {
  if (const std::uint64_t n = hypothesis_assignments(scene, cf); n > kMaxHypothesisAssignments) {
    throw std::length_error("hypothesize " + to_string(cf) + ": " + std::to_string(n) +
                            " keep/change/remove assignments, more than the " +
                            std::to_string(kMaxHypothesisAssignments) + " csgen walks");
  }
  HypothesisReport report;
  std::set<ContactFormation> distinct;
  AssignmentWalker(scene, cf).run(report, distinct);
  report.candidates = distinct.size();
  RuleContext ctx(scene);
  for (const auto& candidate : distinct) {
    int rule = first_firing_rule(ctx, candidate);
    if (rule == 0) {
      report.hypotheses.push_back(candidate);
    } else {
      ++report.removed_by_rule[static_cast<std::size_t>(rule - 1)];
    }
  }
  return report;
}

}  // namespace csgen
