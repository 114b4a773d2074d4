#pragma once
// Bytes between csgen's own processes (csgen-mpi: graph/'s work farm,
// proofs/' distributed verify, cli/'s MPI messages): unsigned integers,
// doubles as their bits (so every process decides from the same numbers)
// and length-prefixed strings, in this machine's byte order (one build on
// every node). Not a file format: never read from a file.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace csgen {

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
  std::string& text() { return out_; }  // (appended to in place by the caller's writes)
  std::string take() { return std::move(out_); }

 private:
  void bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

// Reads what ByteWriter wrote; std::runtime_error naming `what` on a short
// buffer (data between our own processes: an internal error, exit 3).
class ByteReader {
 public:
  explicit ByteReader(std::string_view in, const char* what = "message") : in_(in), what_(what) {}
  std::uint64_t u64() {
    std::uint64_t v;
    take(&v, sizeof v);
    return v;
  }
  std::int64_t i64() { return std::int64_t(u64()); }
  double f64() {
    double v;
    take(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (n > in_.size() - at_) truncated();
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  std::vector<double> doubles() {
    const std::uint64_t n = u64();
    if (n > (in_.size() - at_) / sizeof(double)) truncated();
    std::vector<double> v(n);
    if (n) take(v.data(), n * sizeof(double));
    return v;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  [[noreturn]] void truncated() const { throw std::runtime_error(std::string("a truncated ") + what_); }
  void take(void* p, std::size_t n) {
    if (n > in_.size() - at_) truncated();
    std::memcpy(p, in_.data() + at_, n);
    at_ += n;
  }
  std::string_view in_;
  std::size_t at_ = 0;
  const char* what_;
};

}  // namespace csgen
