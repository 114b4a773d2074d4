// csgen hypothesize SCENE --cf "{v0-e0, v1-e1, v2-e2}" [--json]

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>

#include "commands.h"
#include "csgen/topology/hypotheses.h"

namespace csgen::cli {
namespace {

struct HypothesizeOptions {
  std::string scene;
  std::string cf;
  bool json = false;
};

int run_hypothesize(const HypothesizeOptions& o) {
  Scene scene = load_scene(o.scene);
  ContactFormation cf = parse_contact_formation(o.cf, scene, "", "--cf");
  // The walk is exponential in the CF's size: a long CF is refused here,
  // as bad input, rather than left to run for hours.
  if (const std::uint64_t n = hypothesis_assignments(scene, cf); n > kMaxHypothesisAssignments) {
    throw InputError("", "--cf", to_string(cf) + " has " + std::to_string(cf.cardinality()) + " PCs and " +
                                     (n == std::numeric_limits<std::uint64_t>::max() ? std::string("more than 2^64")
                                                                                      : std::to_string(n)) +
                                     " keep/change/remove assignments; csgen hypothesizes at most " +
                                     std::to_string(kMaxHypothesisAssignments));
  }
  HypothesisReport r = hypothesize(scene, cf);
  if (o.json) {
    nlohmann::json j;
    j["cf"] = to_string(cf);
    j["raw_assignments"] = r.raw_assignments;
    j["candidates"] = r.candidates;
    j["pruned"] = r.pruned();
    j["removed_by_rule"] = nlohmann::json::object();
    for (const auto& rule : kPruningRules) {
      j["removed_by_rule"][std::to_string(rule.number)] = r.removed_by_rule[static_cast<std::size_t>(rule.number - 1)];
    }
    j["hypotheses"] = nlohmann::json::array();
    for (const auto& h : r.hypotheses) {
      nlohmann::json pcs = nlohmann::json::array();
      for (const auto& pc : h) pcs.push_back(to_string(pc));
      j["hypotheses"].push_back(pcs);
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("CF                %s\n", to_string(cf).c_str());
  std::printf("raw assignments   %llu  (keep/change/remove; not all-keep, not all-remove)\n",
              static_cast<unsigned long long>(r.raw_assignments));
  std::printf("distinct CFs      %llu  (merged to sets, CF itself excluded)\n", static_cast<unsigned long long>(r.candidates));
  std::printf("pruned by rules   %llu  (each counted under the first rule that fires)\n",
              static_cast<unsigned long long>(r.pruned()));
  for (const auto& rule : kPruningRules) {
    std::printf("  rule %-2d %-52s %llu\n", rule.number, std::string(rule.name).c_str(),
                static_cast<unsigned long long>(r.removed_by_rule[static_cast<std::size_t>(rule.number - 1)]));
  }
  std::printf("hypotheses        %zu\n", r.hypotheses.size());
  for (const auto& h : r.hypotheses) std::printf("  %s\n", to_string(h).c_str());
  return 0;
}

}  // namespace

Runner add_hypothesize(CLI::App& app) {
  auto o = std::make_shared<HypothesizeOptions>();
  app.add_option("scene", o->scene, "scene file (JSON), or 'paper' for the built-in example")->required();
  app.add_option("--cf", o->cf, "the contact formation, e.g. \"{v0-e0, v1-e1, v2-e2}\"")->required();
  app.add_flag("--json", o->json, "print one JSON object");
  return [o] { return run_hypothesize(*o); };
}

}  // namespace csgen::cli
