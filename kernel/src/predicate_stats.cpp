#include "csgen/kernel/predicate_stats.h"

#include <cstdio>

namespace csgen {

std::string_view to_string(PredicateKind k) {
  switch (k) {
    case PredicateKind::Orientation: return "orientation";
    case PredicateKind::Dot: return "dot";
    case PredicateKind::RaySide: return "ray_side";
    case PredicateKind::Coincide: return "coincide";
    case PredicateKind::JointAngle: return "joint_angle";
    case PredicateKind::Count: break;
  }
  return "?";
}

std::string_view to_string(FilterStage s) {
  switch (s) {
    case FilterStage::Interval: return "interval";
    case FilterStage::Exact: return "exact";
    case FilterStage::Mpfi: return "mpfi";
    case FilterStage::Undecided: return "undecided";
    case FilterStage::Count: break;
  }
  return "?";
}

std::uint64_t PredicateStats::total(PredicateKind k) const {
  std::uint64_t t = 0;
  for (auto c : counts[static_cast<int>(k)]) t += c;
  return t;
}

std::uint64_t PredicateStats::stage_total(FilterStage s) const {
  std::uint64_t t = 0;
  for (const auto& row : counts) t += row[static_cast<int>(s)];
  return t;
}

void PredicateStats::merge(const PredicateStats& other) {
  for (int k = 0; k < kKinds; ++k)
    for (int s = 0; s < kStages; ++s) counts[k][s] += other.counts[k][s];
}

std::string PredicateStats::table() const {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%-12s %10s %10s %10s %10s %10s\n", "predicate", "calls", "interval",
                "exact", "mpfi", "undecided");
  out += line;
  for (int k = 0; k < kKinds; ++k) {
    const auto& row = counts[k];
    std::snprintf(line, sizeof line, "%-12s %10llu %10llu %10llu %10llu %10llu\n",
                  std::string(to_string(static_cast<PredicateKind>(k))).c_str(),
                  static_cast<unsigned long long>(total(static_cast<PredicateKind>(k))),
                  static_cast<unsigned long long>(row[0]), static_cast<unsigned long long>(row[1]),
                  static_cast<unsigned long long>(row[2]), static_cast<unsigned long long>(row[3]));
    out += line;
  }
  return out;
}

PredicateStats& predicate_stats() {
  thread_local PredicateStats stats;
  return stats;
}

}  // namespace csgen
