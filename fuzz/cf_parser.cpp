// Fuzz target `cf`: the PC/CF parser (csgen::parse_cf, over topology's
// parse_contact_formation), against the paper's scene (3 vertices, 3 links)
// and an eight-link gear scene (16 vertices: two-digit indices). The first
// byte picks the scene; the rest is the CF text, as `--cf` takes it.
//
// Checks, beyond "no crash, no leak, no hang, only InputError": an accepted
// CF printed (to_string) parses back to the same CF; its keep/change/remove
// hypotheses (csgen hypothesize) are computed when there are at most 20 000
// assignments (their number grows exponentially with the CF's size).

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "csgen/csgen.h"
#include "csgen/kernel/scene_io.h"
#include "csgen/topology/hypotheses.h"
#include "csgen/topology/neighbours.h"
#include "fuzz_support.h"

namespace {

const char kGear[] = R"({"name": "gear-eight-links", "units": "mm",
 "polygon": {"vertices": [["5","0"],["3.5107","1.4542"],["3.5355","3.5355"],["1.4542","3.5107"],["0","5"],
   ["-1.4542","3.5107"],["-3.5355","3.5355"],["-3.5107","1.4542"],["-5","0"],["-3.5107","-1.4542"],
   ["-3.5355","-3.5355"],["-1.4542","-3.5107"],["0","-5"],["1.4542","-3.5107"],["3.5355","-3.5355"],["3.5107","-1.4542"]]},
 "chain": {"links": ["2.2","2.2","2.2","2.2","2.2","2.2","2.2","2.2"],
   "joint_limits_deg": [[-170,170],[-170,170],[-170,170],[-170,170],[-170,170],[-170,170],[-170,170]]},
 "seeds": [{"cf": ["v0-e1","v2-e3","v4-e5"]}]})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const csgen::Scene paper = csgen::builtin_paper_scene();
  static const csgen::Scene gear = csgen::scene_from_text(kGear, "gear");
  if (size == 0) return 0;
  const csgen::Scene& scene = (data[0] & 1) ? gear : paper;
  const std::string_view text = csgen_fuzz::as_text(data + 1, size - 1);
  std::optional<csgen::ContactFormation> cf;
  csgen_fuzz::expect_input_errors_only([&] { cf = csgen::parse_cf(scene, text); });
  if (!cf) return 0;
  const std::string printed = csgen::to_string(*cf);
  try {
    if (csgen::parse_cf(scene, printed) != *cf) csgen_fuzz::finding("CF " + printed + " does not parse back equal");
  } catch (const csgen::InputError& e) {
    csgen_fuzz::finding("CF " + printed + ", printed, is rejected: " + e.what());
  }
  // hypothesize's limit (kMaxHypothesisAssignments) is what the command
  // line checks; below it, only small walks keep the fuzzer fast.
  const std::uint64_t n = csgen::hypothesis_assignments(scene, *cf);
  if (n > csgen::kMaxHypothesisAssignments) {
    bool refused = false;
    try {
      (void)csgen::hypothesize(scene, *cf);
    } catch (const std::length_error&) {
      refused = true;
    }
    if (!refused) csgen_fuzz::finding("hypothesize walked " + std::to_string(n) + " assignments, beyond its limit");
  } else if (n <= 20000) {
    (void)csgen::hypothesize(scene, *cf);
  }
  return 0;
}
