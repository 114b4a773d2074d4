#pragma once
// csgen's facade: the small, stable API a downstream program needs, in one
// header that includes no CGAL and no Eigen header (DESIGN.md §6, Library).
//
//   #include <csgen/csgen.h>
//   const csgen::Scene scene = csgen::load_scene("paper");
//   const csgen::ClassifyReport c = csgen::classify_configuration(scene, csgen::parse_vertices("1,2 3,4 ..."));
//   const csgen::CertifyResult s = csgen::certify(scene, csgen::parse_cf(scene, "{v0-e0, v1-e1, v2-e2}"));
//
// Link csgen::csgen (find_package(csgen)). Bad input throws
// csgen::InputError, whose what() is the command line's one-line message
// (file or option, place, problem). Every answer called certified carries
// its certificate; nothing here decides anything in floating point.
//
// The types are the modules' own (Scene, ContactFormation,
// StateCertificate, WitnessPath, ContactStateGraph, ...), documented in
// their headers; the functions below are the entry points that stay put.

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csgen/graph/contact_state_graph.h"
#include "csgen/graph/validate.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene.h"
#include "csgen/proofs/verify.h"
#include "csgen/topology/contact_formation.h"

namespace csgen {

inline constexpr const char* kVersion = "0.1.0";

// ---- scenes

// A scene file (JSON, DESIGN §6), or the built-in paper example for "paper".
Scene load_scene(const std::string& path_or_paper);
// A scene from its JSON text; `name` names it in errors.
Scene scene_from_text(std::string_view json_text, const std::string& name = "<text>");
// A scene built in code: A's vertices in order, the chain's link lengths,
// optionally joint limits in degrees (one pair per joint), all exact.
Scene make_scene(const std::vector<ExactPoint>& polygon, const std::vector<Rational>& links,
                 const std::vector<JointLimit>& joint_limits = {}, const std::string& name = "");

// "{v0-e0, v1-e1}" or "v0-e0 v1-e1", checked against the scene.
ContactFormation parse_cf(const Scene& scene, std::string_view text);
// "x0,y0 x1,y1 ..." with exact decimals or p/q.
std::vector<ExactPoint> parse_vertices(const std::string& text);

// ---- exact classification of one configuration

struct ClassifyReport {
  ContactFormation cf;                     // the principal contacts
  std::vector<PrincipalContact> touching;  // every touching pair
  std::vector<bool> principal;             // per touching pair: not covered by a line contact
  std::vector<std::string> joint_states;   // joints v1..v(n-1): "--", "-", "0", "+", "++", "fold"
  std::vector<std::string> b_vertex_labels;  // chain vertices: "no contact", "convex", "concave"
  std::vector<std::string> a_vertex_labels;  // A's vertices: "convex", "reflex"
  bool free = false;
  std::vector<std::string> why_not_free;
};
// The chain's vertices v0..vn, exact; throws InputError ("vertices") when
// their number is wrong, or (check_lengths) a link's length is. Without the
// length check the points are classified as drawn (another tool's float
// configuration, whose lengths are never exact).
ClassifyReport classify_configuration(const Scene& scene, const std::vector<ExactPoint>& vertices,
                                      bool check_lengths = true);
// The object `csgen classify --json` prints.
nlohmann::json classify_json(const Scene& scene, const std::vector<ExactPoint>& vertices, const ClassifyReport& report);

// ---- certified states and transitions

using FloatGuess = std::vector<std::array<double, 2>>;  // chain vertices p0..pn (a guess guides, never decides)

// A certified configuration with exactly this CF: snapped from the guess,
// else (no guess) by csgen's deterministic search.
CertifyResult certify(const Scene& scene, const ContactFormation& cf, const std::optional<FloatGuess>& guess = std::nullopt);

// The object `csgen certify --json` prints (without its timing): cf,
// certified, dimension, candidates_tried, and kind, precision_bits,
// box_radius, vertices, certificate, or reason.
nlohmann::json certify_json(const Scene& scene, const ContactFormation& cf, const CertifyResult& result);

struct TransitionReport {
  CertifyResult from;                        // the from-state's certificate
  std::optional<TransitionOutcome> outcome;  // when the from-state certified
};
// The from-state certified (from the guess, else the scene's seed guess for
// that CF, else by search), then a certified neighbouring transition into
// `to` searched from it (paper §IV-V.B, DESIGN §5). With certify false,
// the float-only search (a motion found numerically, not certified).
TransitionReport find_certified_transition(const Scene& scene, const ContactFormation& from, const ContactFormation& to,
                                           const std::optional<FloatGuess>& guess = std::nullopt, bool certify = true);

// The object `csgen transition --json` prints (without its timing): from,
// to, status, kind, changes, reason, variant, pieces, segments, endpoint;
// or from_certified false and the reason.
nlohmann::json transition_json(const ContactFormation& from, const ContactFormation& to, const TransitionReport& report);

// ---- graphs, the checker, validation

// The LN graph by BFS from the scene's seeds (csgen generate).
ContactStateGraph generate(const Scene& scene, const GenerateOptions& options = {});
// Its csgen-graph/1 text (what csgen generate -o writes).
std::string graph_text(const ContactStateGraph& graph, int threads = 1);

// The independent checker on a graph file or a validation report (csgen
// verify); throws InputError when the file cannot be read.
proofs::VerifyReport verify_file(const std::string& path, int threads = 1, bool all = false);

// Another tool's float graph (a file: the foreign form, a csgen graph file,
// or GraphML), checked item by item (csgen validate).
Validation validate(const Scene& scene, const std::string& foreign_path, const ValidateOptions& options = {});

}  // namespace csgen
