// Benchmarks of the state-certificate machinery (issue: certified contact states).
// Run: make bench   (or build/bench/csgen_bench --benchmark_repetitions=5)

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "csgen/kernel/scene_io.h"
#include "csgen/motion/box_classification.h"
#include "csgen/motion/state_certificate.h"

namespace csgen {
namespace {

// One certified box state per chain size: 1 link (segment_triangle-like),
// 3 links (the paper's seed), 6 links (a square with two contacts).
struct Case {
  Scene scene;
  ContactFormation cf;
  StateCertificate cert;
};

Scene scene_from_text(const char* text) { return parse_scene_text(text, "<bench>"); }

const Case& case_for(int links) {
  static std::map<int, Case> cases;
  auto it = cases.find(links);
  if (it != cases.end()) return it->second;
  Scene s = links == 3 ? builtin_paper_scene()
            : links == 1
                ? scene_from_text(R"({"polygon": {"vertices": [[0,0],[6,0],[2,3]]}, "chain": {"links": ["2.5"]}})")
                : scene_from_text(R"({"polygon": {"vertices": [[0,0],[4,0],[4,4],[0,4]]},
                                     "chain": {"links": ["1.5","1.5","1.5","1.5","1.5","1.5"]}})");
  const char* cf_text = links == 3 ? "{v0-e0, v1-e1, v2-e2}" : links == 1 ? "{v2-e0}" : "{v2-e1, v3-e4}";
  ContactFormation cf = parse_contact_formation(cf_text, s, "", "");
  CertifyOptions o;
  o.prefer_exact = false;  // a box, so that the Krawczyk test is what we time
  if (links == 3) o.guess = s.seeds[0].guess;
  CertifyResult r = certify_state(s, cf, o);
  if (!r.certified) throw std::runtime_error("bench setup: " + r.reason);
  return cases.emplace(links, Case{std::move(s), cf, *r.certificate}).first->second;
}

void BM_KrawczykDouble(benchmark::State& state) {
  const Case& c = case_for(int(state.range(0)));
  ConstraintSystem sys(c.scene, c.cf);
  SquareSystem sq = make_square(sys, c.cert.slices);
  for (auto _ : state) benchmark::DoNotOptimize(krawczyk_test_double(sq, c.cert.box, c.cert.centre, c.cert.preconditioner));
  state.counters["unknowns"] = double(sq.size());
}
BENCHMARK(BM_KrawczykDouble)->Arg(1)->Arg(3)->Arg(6);

void BM_KrawczykMpfi(benchmark::State& state) {
  const Case& c = case_for(int(state.range(0)));
  ConstraintSystem sys(c.scene, c.cf);
  SquareSystem sq = make_square(sys, c.cert.slices);
  const int bits = int(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(krawczyk_test_mpfi(sq, c.cert.box, c.cert.centre, c.cert.preconditioner, bits));
  state.counters["unknowns"] = double(sq.size());
}
BENCHMARK(BM_KrawczykMpfi)->Args({1, 128})->Args({3, 128})->Args({6, 128})->Args({3, 512});

void BM_BoxClassificationDouble(benchmark::State& state) {
  const Case& c = case_for(int(state.range(0)));
  ConstraintSystem sys(c.scene, c.cf);
  for (auto _ : state) benchmark::DoNotOptimize(classify_box_double(c.scene, sys.incidences(), c.cert.box));
}
BENCHMARK(BM_BoxClassificationDouble)->Arg(1)->Arg(3)->Arg(6);

// The search's check of a float configuration (classify_near_point on a
// 1e-10 box around it, as check_configuration does at every tracking and
// seek step): the certified state's centre, and the same chain moved clear
// of A (every pair apart: the bounding-box filters alone).
void BM_ClassifyNearPoint(benchmark::State& state) {
  const Case& c = case_for(int(state.range(0)));
  ConstraintSystem sys(c.scene, c.cf);
  std::vector<double> q;
  for (std::size_t i = 0; i < c.cert.box.lo.size(); ++i) q.push_back(to_double((c.cert.box.lo[i] + c.cert.box.hi[i]) / 2));
  if (state.range(1) != 0) {
    for (std::size_t i = 0; i < q.size(); i += 2) q[i] += 100;  // (the classification then has no contacts)
  }
  double scale = 1;
  for (double v : q) scale = std::max(scale, std::fabs(v));
  for (auto _ : state) benchmark::DoNotOptimize(classify_near_point(c.scene, sys.incidences(), q, 1e-10 * scale));
}
BENCHMARK(BM_ClassifyNearPoint)->Args({1, 0})->Args({3, 0})->Args({6, 0})->Args({3, 1});

void BM_CertifyPaperSeedFromGuess(benchmark::State& state) {
  const Scene& s = builtin_paper_scene();
  ContactFormation cf = parse_contact_formation("{v0-e0, v1-e1, v2-e2}", s, "", "");
  CertifyOptions o;
  o.guess = s.seeds[0].guess;
  for (auto _ : state) benchmark::DoNotOptimize(certify_state(s, cf, o));
}
BENCHMARK(BM_CertifyPaperSeedFromGuess)->Unit(benchmark::kMicrosecond);

void BM_CertifyPaperSeedBySearch(benchmark::State& state) {
  const Scene& s = builtin_paper_scene();
  ContactFormation cf = parse_contact_formation("{v0-e0, v1-e1, v2-e2}", s, "", "");
  CertifyOptions o;  // no guess: the deterministic search (seed 1)
  for (auto _ : state) benchmark::DoNotOptimize(certify_state(s, cf, o));
}
BENCHMARK(BM_CertifyPaperSeedBySearch)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csgen
