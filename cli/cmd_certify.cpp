// csgen certify SCENE --cf "{...}" [--guess "x0,y0 ..."] [--seed N] [--json]

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "csgen/kernel/configuration.h"
#include "csgen/motion/certificate_json.h"
#include "csgen/motion/krawczyk.h"

namespace csgen::cli {
namespace {

struct CertifyCliOptions {
  std::string scene;
  std::string cf;
  std::string guess;
  std::uint64_t seed = 1;
  int max_candidates = CertifyOptions{}.max_candidates;
  bool json = false;
  bool no_exact = false;
  bool search = false;
};

std::string precision_text(const StateCertificate& c) {
  if (c.kind == StateCertificate::Kind::Exact) return "exact rationals";
  return c.precision_bits == 53 ? "double intervals" : "MPFI, " + std::to_string(c.precision_bits) + " bits";
}

int run_certify(const CertifyCliOptions& o) {
  Scene scene = load_scene(o.scene);
  ContactFormation cf = parse_contact_formation(o.cf, scene, "", "--cf");
  CertifyOptions opts;
  opts.seed = o.seed;
  opts.max_candidates = o.max_candidates;
  opts.prefer_exact = !o.no_exact;
  if (!o.guess.empty()) {
    std::vector<ExactPoint> pts;
    try {
      pts = parse_vertex_list(o.guess);
    } catch (const std::invalid_argument& e) {
      throw ArgumentError("--guess", e.what());
    }
    if (pts.size() != scene.chain.vertex_count()) {
      throw ArgumentError("--guess", "expected " + std::to_string(scene.chain.vertex_count()) + " chain vertices, got " +
                                         std::to_string(pts.size()));
    }
    std::vector<std::array<double, 2>> g;
    for (const auto& p : pts) g.push_back({to_double(p.x), to_double(p.y)});
    opts.guess = g;
  } else if (!o.search) {
    // A seed of the scene with this CF supplies its guess.
    for (const auto& seed : parse_seeds(scene)) {
      if (seed.cf == cf && seed.spec->guess) opts.guess = *seed.spec->guess;
    }
  }
  krawczyk_stats() = {};
  const auto t0 = std::chrono::steady_clock::now();
  CertifyResult r = certify_state(scene, cf, opts);
  const KrawczykStats ks = krawczyk_stats();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ConstraintSystem sys(scene, cf);

  if (o.json) {
    nlohmann::json j = certify_json(scene, cf, r);
    j["milliseconds"] = ms;
    j["krawczyk"] = {{"double_tests", ks.double_tests}, {"double_passes", ks.double_passes},
                     {"mpfi_tests", ks.mpfi_tests},     {"mpfi_passes", ks.mpfi_passes},
                     {"escalations", ks.escalations}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("CF           %s\n", to_string(cf).c_str());
  std::printf("dimension    %d  (%zu unknowns, %zu independent equations", sys.dimension(), sys.variable_count(),
              sys.equations().size());
  if (!sys.incidences().redundant().empty()) std::printf("; %zu redundant dropped", sys.incidences().redundant().size());
  std::printf(")\n");
  if (!r.certified) {
    std::printf("certified    no\nreason       %s\n", r.reason.c_str());
    std::printf("time         %.2f ms, %d candidate(s)\n", ms, r.candidates_tried);
    return 0;
  }
  const StateCertificate& c = *r.certificate;
  std::printf("certified    yes, %s (%s)\n", c.kind == StateCertificate::Kind::Exact ? "exact configuration" : "Krawczyk box",
              precision_text(c).c_str());
  if (c.kind == StateCertificate::Kind::Exact) {
    std::printf("vertices     %s\n", format_vertex_list(c.exact_vertices).c_str());
  } else {
    std::printf("vertices    ");
    for (const auto& v : c.vertices_float) std::printf(" %.9g,%.9g", v[0], v[1]);
    std::printf("   (box centre)\nbox radius   %.3g\nslices      ", c.box_radius());
    for (const auto& s : c.slices) {
      if (s.variable >= 0) {
        std::printf(" %c%d = %s", s.variable % 2 == 0 ? 'x' : 'y', s.variable / 2, to_decimal_string(s.value, 9).c_str());
      } else {
        std::printf(" %s", s.label.c_str());
      }
    }
    std::printf("\npredicates   %llu certified strict over the box, %llu forced by the equations\n",
                static_cast<unsigned long long>(c.predicates.interval),
                static_cast<unsigned long long>(c.predicates.from_equations));
  }
  std::printf("time         %.2f ms, %d candidate(s)\n", ms, r.candidates_tried);
  return 0;
}

}  // namespace

Runner add_certify(CLI::App& app) {
  auto o = std::make_shared<CertifyCliOptions>();
  app.add_option("scene", o->scene, "scene file (JSON), or 'paper' for the built-in example")->required();
  app.add_option("--cf", o->cf, "the contact formation, e.g. \"{v0-e0, v1-e1, v2-e2}\"")->required();
  app.add_option("--guess", o->guess, "float guess of the chain vertices \"x0,y0 x1,y1 ...\" (default: the scene's seed guess, else search)");
  app.add_option("--seed", o->seed, "random seed of the search without a guess");
  app.add_option("--max-candidates", o->max_candidates, "bound on that search");
  app.add_flag("--search", o->search, "ignore the scene's seed guess and search");
  app.add_flag("--no-exact", o->no_exact, "skip the exact rational configuration, certify a box");
  app.add_flag("--json", o->json, "print one JSON object (with the certificate)");
  return [o] { return run_certify(*o); };
}

}  // namespace csgen::cli
