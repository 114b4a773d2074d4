#pragma once
// Internal to graph/: a hypothesis's outcome and the search counters as bytes,
// for WorkFarm (csgen-mpi). Doubles travel as their bits, so every process
// decides from the same numbers a single process would; the witness itself
// travels as its graph-file text (compressed), never as a path object.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "csgen/motion/krawczyk.h"
#include "csgen/motion/transition.h"

namespace csgen::farm {

class ByteWriter {
 public:
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
  void i64(std::int64_t v) { bytes(&v, sizeof v); }
  void f64(double v) { bytes(&v, sizeof v); }
  void str(std::string_view s) {
    u64(s.size());
    out_.append(s);
  }
  void doubles(const std::vector<double>& v) {
    u64(v.size());
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(double));
  }
  std::string take() { return std::move(out_); }

 private:
  void bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

// Reads what ByteWriter wrote; std::runtime_error on a short or malformed
// buffer (data between our own processes: an internal error, exit 3).
class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  std::uint64_t u64();
  std::int64_t i64() { return std::int64_t(u64()); }
  double f64();
  std::string str();
  std::vector<double> doubles();
  bool done() const { return at_ == in_.size(); }

 private:
  void take(void* p, std::size_t n);
  std::string_view in_;
  std::size_t at_ = 0;
};

// The outcome without its path (status, reason, assignment, variant, end,
// up to 12 samples chosen as GraphBuilder::add_transition chooses them).
std::string encode_outcome(const TransitionOutcome& o);
TransitionOutcome decode_outcome(std::string_view bytes);

// The search counters a worker process accumulated.
std::string encode_counters(const KrawczykStats& k, const TransitionStats& t);
void decode_counters(std::string_view bytes, KrawczykStats& k, TransitionStats& t);

// The 12 drawing samples a transition keeps of an outcome's samples.
std::vector<std::vector<double>> drawing_subset(const std::vector<std::vector<double>>& samples);

}  // namespace csgen::farm
