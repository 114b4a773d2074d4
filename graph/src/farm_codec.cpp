#include "farm_codec.h"

#include <stdexcept>

namespace csgen::farm {

namespace {

void put(ByteWriter& w, const PrincipalContact& pc) {
  w.u64((std::uint64_t(pc.a.kind) << 1) | std::uint64_t(pc.b.kind));
  w.i64(pc.a.index);
  w.i64(pc.b.index);
}
PrincipalContact get_pc(ByteReader& r) {
  const std::uint64_t kinds = r.u64();
  PrincipalContact pc;
  pc.a.kind = ElementKind((kinds >> 1) & 1);
  pc.b.kind = ElementKind(kinds & 1);
  pc.a.index = int(r.i64());
  pc.b.index = int(r.i64());
  return pc;
}

}  // namespace

std::vector<std::vector<double>> drawing_subset(const std::vector<std::vector<double>>& samples) {
  std::vector<std::vector<double>> out;
  const std::size_t count = samples.size();
  for (std::size_t k = 0; k < 12 && count > 0; ++k) out.push_back(samples[k * (count - 1) / 11]);
  return out;
}

std::string encode_samples(const std::vector<std::vector<double>>& samples) {
  ByteWriter w;
  w.u64(samples.size());
  for (const auto& q : samples) w.doubles(q);
  return w.take();
}

std::vector<std::vector<double>> decode_samples(std::string_view bytes, const char* what) {
  ByteReader r(bytes, what);
  std::vector<std::vector<double>> out;
  for (std::uint64_t n = r.u64(); n > 0; --n) out.push_back(r.doubles());
  return out;
}

std::string encode_outcome(const TransitionOutcome& o) {
  ByteWriter w;
  w.u64(std::uint64_t(o.status));
  w.u64(std::uint64_t(o.rejection));
  w.str(o.reason);
  w.u64(o.assignment ? 1 : 0);
  if (o.assignment) {
    w.u64(std::uint64_t(o.assignment->direction));
    w.u64(o.assignment->changes.size());
    for (const PcChange& c : o.assignment->changes) {
      w.u64(std::uint64_t(c.action));
      put(w, c.from);
      put(w, c.to);
      w.i64(c.category);
    }
  }
  w.str(o.variant);
  w.doubles(o.endpoint_float);
  const auto subset = drawing_subset(o.samples);
  w.u64(subset.size());
  for (const auto& q : subset) w.doubles(q);
  w.f64(o.seconds);
  w.i64(o.pieces);
  w.i64(o.mpfi_pieces);
  return w.take();
}

TransitionOutcome decode_outcome(std::string_view bytes) {
  ByteReader r(bytes, "farm message");
  TransitionOutcome o;
  o.status = TransitionOutcome::Status(r.u64());
  o.rejection = TransitionOutcome::Rejection(r.u64());
  o.reason = r.str();
  if (r.u64()) {
    ChangeAssignment a;
    a.direction = ChangeAssignment::Direction(r.u64());
    const std::uint64_t n = r.u64();
    for (std::uint64_t k = 0; k < n; ++k) {
      PcChange c;
      c.action = PcChange::Action(r.u64());
      c.from = get_pc(r);
      c.to = get_pc(r);
      c.category = int(r.i64());
      a.changes.push_back(c);
    }
    o.assignment = std::move(a);
  }
  o.variant = r.str();
  o.endpoint_float = r.doubles();
  const std::uint64_t samples = r.u64();
  for (std::uint64_t k = 0; k < samples; ++k) o.samples.push_back(r.doubles());
  o.seconds = r.f64();
  o.pieces = int(r.i64());
  o.mpfi_pieces = int(r.i64());
  if (!r.done()) throw std::runtime_error("farm message: trailing bytes after an outcome");
  return o;
}

std::string encode_counters(const KrawczykStats& k, const TransitionStats& t) {
  ByteWriter w;
  for (std::uint64_t v : {k.double_tests, k.double_passes, k.mpfi_tests, k.mpfi_passes, k.escalations}) w.u64(v);
  w.u64(t.found_by_variant.size());
  for (const auto& [name, n] : t.found_by_variant) {
    w.str(name);
    w.i64(n);
  }
  w.u64(t.variants.size());
  for (const auto& [name, v] : t.variants) {
    w.str(name);
    for (long n : {v.tried, v.tracked, v.valid, v.ended_not_free, v.failed_before_tracking}) w.i64(n);
    w.f64(v.seconds);
  }
  for (int n : {t.mixed, t.rejected, t.uncertified, t.valid}) w.i64(n);
  w.f64(t.seconds_search);
  w.f64(t.seconds_certify);
  w.i64(t.pieces);
  w.i64(t.segments);
  return w.take();
}

void decode_counters(std::string_view bytes, KrawczykStats& k, TransitionStats& t) {
  ByteReader r(bytes, "farm message");
  KrawczykStats kk;
  kk.double_tests = r.u64();
  kk.double_passes = r.u64();
  kk.mpfi_tests = r.u64();
  kk.mpfi_passes = r.u64();
  kk.escalations = r.u64();
  TransitionStats tt;
  for (std::uint64_t n = r.u64(); n > 0; --n) {
    std::string name = r.str();
    tt.found_by_variant[name] = int(r.i64());
  }
  for (std::uint64_t n = r.u64(); n > 0; --n) {
    std::string name = r.str();
    VariantTally& v = tt.variants[name];
    v.tried = long(r.i64());
    v.tracked = long(r.i64());
    v.valid = long(r.i64());
    v.ended_not_free = long(r.i64());
    v.failed_before_tracking = long(r.i64());
    v.seconds = r.f64();
  }
  tt.mixed = int(r.i64());
  tt.rejected = int(r.i64());
  tt.uncertified = int(r.i64());
  tt.valid = int(r.i64());
  tt.seconds_search = r.f64();
  tt.seconds_certify = r.f64();
  tt.pieces = long(r.i64());
  tt.segments = long(r.i64());
  if (!r.done()) throw std::runtime_error("farm message: trailing bytes after the counters");
  k.merge(kk);
  t.merge(tt);
}

}  // namespace csgen::farm
