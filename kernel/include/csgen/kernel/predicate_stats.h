#pragma once
// Per-predicate, per-stage counters (Geogram's habit): every filtered
// predicate goes through the same path and records which stage decided it.
// Counters are per thread; worker threads merge theirs into a total.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace csgen {

enum class PredicateKind : int { Orientation, Dot, RaySide, Coincide, JointAngle, Count };
std::string_view to_string(PredicateKind k);

// How a filtered predicate was decided.
enum class FilterStage : int { Interval, Exact, Mpfi, Undecided, Count };
std::string_view to_string(FilterStage s);

struct PredicateStats {
  static constexpr int kKinds = static_cast<int>(PredicateKind::Count);
  static constexpr int kStages = static_cast<int>(FilterStage::Count);
  std::array<std::array<std::uint64_t, kStages>, kKinds> counts{};

  void record(PredicateKind k, FilterStage s) {
    ++counts[static_cast<int>(k)][static_cast<int>(s)];
  }
  std::uint64_t total(PredicateKind k) const;
  std::uint64_t stage_total(FilterStage s) const;
  void merge(const PredicateStats& other);
  void reset() { counts = {}; }
  std::string table() const;  // human-readable, one line per predicate
};

// This thread's counters.
PredicateStats& predicate_stats();

}  // namespace csgen
