// Benchmarks of the transition search and its certification (issue:
// certified transitions): every hypothesis of the paper's seed state,
// certified and float-only, with per-status times, pieces per witness path
// and the MPFI fallback rate as counters.
// Run: make bench   (or build/bench/csgen_bench --benchmark_filter=Seed)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "csgen/kernel/scene_io.h"
#include "csgen/motion/transition.h"
#include "csgen/topology/hypotheses.h"

namespace csgen {
namespace {

struct Seed {
  StateCertificate cert;
  ConstraintSystem system;
  std::vector<ContactFormation> hypotheses;
};

const Seed& paper_seed() {
  static const Seed seed = [] {
    const Scene& s = builtin_paper_scene();
    const ContactFormation cf = parse_contact_formation("{v0-e0, v1-e1, v2-e2}", s, "", "");
    CertifyOptions o;
    o.guess = s.seeds[0].guess;
    CertifyResult r = certify_state(s, cf, o);
    if (!r.certified) throw std::runtime_error("bench setup: " + r.reason);
    return Seed{*r.certificate, ConstraintSystem(s, cf), hypothesize(s, cf).hypotheses};
  }();
  return seed;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0 : sum / double(v.size());
}

// One iteration: every hypothesis of the seed (22 of them).
void BM_SeedHypotheses(benchmark::State& state) {
  const bool certify = state.range(0) != 0;
  const Seed& seed = paper_seed();
  const Scene& s = builtin_paper_scene();
  TransitionOptions o;
  o.certify = certify;
  std::vector<double> t_valid, t_rejected, t_uncertified, pieces;
  krawczyk_stats() = {};
  for (auto _ : state) {
    for (const auto& to : seed.hypotheses) {
      TransitionOutcome t = find_transition(s, StateAnchor{&seed.cert, &seed.system}, to, o);
      switch (t.status) {
        case TransitionOutcome::Status::Valid:
          t_valid.push_back(t.seconds);
          if (certify) pieces.push_back(double(t.pieces));
          break;
        case TransitionOutcome::Status::Rejected: t_rejected.push_back(t.seconds); break;
        case TransitionOutcome::Status::Uncertified: t_uncertified.push_back(t.seconds); break;
      }
    }
  }
  const double iterations = double(state.iterations());
  state.counters["hypotheses"] = double(seed.hypotheses.size());
  state.counters["valid"] = double(t_valid.size()) / iterations;
  state.counters["rejected"] = double(t_rejected.size()) / iterations;
  state.counters["uncertified"] = double(t_uncertified.size()) / iterations;
  // Means, not medians: most rejections are instant (up and down changes
  // mixed), a few run every search variant.
  state.counters["ms_per_valid"] = 1e3 * mean(t_valid);
  state.counters["ms_per_rejected"] = 1e3 * mean(t_rejected);
  if (certify) {
    state.counters["pieces_per_path"] = median(pieces);
    const KrawczykStats& k = krawczyk_stats();
    state.counters["mpfi_rate"] = k.double_tests ? double(k.mpfi_tests) / double(k.double_tests) : 0.0;
  }
}
BENCHMARK(BM_SeedHypotheses)->Arg(1)->Arg(0)->ArgName("certified")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csgen
