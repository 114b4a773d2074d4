#pragma once
// `csgen validate` (DESIGN.md §6, issue 13): a floating-point contact graph
// made by another tool, checked item by item against what csgen can prove.
//
// Distance between two configurations: the largest Euclidean distance
// between corresponding chain vertices v0..vn. Within it every point of the
// chain moves at most that far (a link's points are convex combinations of
// its ends). The tolerance is `tolerance` times the scene's size (the larger
// of A's bounding-box diagonal and the chain's length), taken as an exact
// rational; every comparison with it is exact.
//
// Per state (first verdict that applies):
//  - refuted: a pruning rule excludes the CF; or a link of the given
//    configuration is off its length by more than twice the tolerance (no
//    configuration within the tolerance has the right lengths: moving both
//    ends by t changes a length by at most 2t); or a PC of the CF is farther
//    than the tolerance apart (no configuration within it has that contact);
//    or the chain penetrates A or itself at every configuration within the
//    tolerance (a link crosses an edge of A, or another link, over the whole
//    tolerance box, decided in exact interval arithmetic; or a chain vertex
//    lies inside A farther than the tolerance from its boundary);
//  - confirmed: csgen certifies a configuration of the CF (snapped from the
//    given one) whose box lies within the tolerance of it;
//  - confirmed elsewhere: csgen certifies the CF, not within the tolerance;
//  - unconfirmed: none of these could be shown.
// A state with the CF of an earlier one is refuted as a duplicate when a
// certified CF-compliant path joins their certified configurations (one
// region); otherwise it keeps its verdict and the reason says so.
//
// Per edge: refuted when an end is refuted (other than as a duplicate), when
// it joins a state to itself, duplicates an earlier edge, or its CFs are no
// LN neighbours (paper §IV); confirmed by a certified witness path in either
// direction, from the states' certified configurations, else (with
// `complete`) by a transition of csgen's own graph between the two CFs;
// unconfirmed otherwise.
//
// With `complete`, csgen generates its own certified graph from the foreign
// states' certified configurations as seeds and lists what the foreign graph
// lacks.

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "csgen/graph/contact_state_graph.h"
#include "csgen/graph/foreign_graph.h"

namespace csgen {

enum class Verdict { Confirmed, ConfirmedElsewhere, Refuted, Unconfirmed };
std::string to_string(Verdict v);  // "confirmed", "confirmed elsewhere", "refuted", "unconfirmed"

// What a refutation rests on, in a form the checker can recompute.
struct Refutation {
  enum class Kind { None, Rule, LinkLength, ContactApart, Crossing, InsideA, Duplicate, EndRefuted, SelfLoop,
                    DuplicateEdge, NotNeighbours };
  Kind kind = Kind::None;
  int rule = 0;              // Rule
  int link = -1;             // LinkLength, Crossing (the link)
  int other_link = -1;       // Crossing of two links
  int edge_of_a = -1;        // Crossing of a link and an edge of A
  int chain_vertex = -1;     // InsideA
  std::string pc;            // ContactApart
  int other = -1;            // Duplicate: the earlier state; EndRefuted: the end; DuplicateEdge: the earlier edge
};
std::string to_string(Refutation::Kind k);

struct StateValidation {
  int index = 0;
  ContactFormation cf;
  Verdict verdict = Verdict::Unconfirmed;
  std::string reason;
  Refutation refutation;
  // csgen's certified configuration of the CF: within the tolerance of the
  // given one (confirmed), elsewhere, or (refuted) one to draw beside it.
  std::optional<StateCertificate> certificate;
  std::optional<double> distance;  // from the given configuration to the certificate (an upper bound)
  // The given configuration's exact CF and freedom (its own classification).
  ContactFormation given_cf;
  bool given_free = false;
  // Further certified configurations of the CF the edges' witnesses start
  // at (csgen's own representatives, with `complete`): 1, 2, ...
  std::vector<StateCertificate> more_certificates;
  // Duplicate: the earlier state of the same CF, and the certified
  // CF-compliant path from its certificate to this one's.
  int duplicate_of = -1;
  std::optional<WitnessPath> join;
};

struct EdgeValidation {
  int index = 0, from = 0, to = 0;
  Verdict verdict = Verdict::Unconfirmed;
  std::string reason;
  Refutation refutation;
  // Confirmed: the witness runs from `start` (from or to) to the other end,
  // starting at that state's certificate number `start_certificate` (0: its
  // certificate, k: more_certificates[k - 1]).
  int start = -1;
  int start_certificate = 0;
  std::optional<ChangeAssignment> assignment;
  std::string variant;
  std::optional<WitnessPath> witness;
  std::vector<std::vector<double>> samples;
  std::vector<double> endpoint;  // where the witness ends (float view): a configuration of the other end's CF
};

struct ValidationCounts {
  std::size_t confirmed = 0, elsewhere = 0, refuted = 0, unconfirmed = 0;
  void add(Verdict v);
};

struct ValidateProgress {
  std::size_t states_done = 0, states = 0, edges_done = 0, edges = 0;
  std::string phase;
  double seconds = 0;
};

struct ValidateOptions {
  double tolerance = 1e-6;  // relative to the scene's size
  int threads = 1;
  bool complete = false;    // generate csgen's own graph and list what is missing
  std::uint64_t seed = 1;
  std::function<void(const ValidateProgress&)> progress;  // called now and then (from one thread)
};

struct Validation {
  Scene scene;
  std::string foreign_source, foreign_format;
  double tolerance_relative = 0, scene_size = 0;
  Rational tolerance;  // absolute, exact
  std::vector<ForeignState> foreign_states;
  std::vector<ForeignEdge> foreign_edges;
  std::vector<StateValidation> states;
  std::vector<EdgeValidation> edges;
  ValidationCounts state_counts, edge_counts;
  // With `complete`: csgen's own graph, and its states and transitions
  // whose CFs (CF pairs) the foreign graph lacks.
  bool completed = false;
  std::optional<ContactStateGraph> generated;
  std::vector<int> missing_states, missing_transitions;
  double seconds = 0, seconds_states = 0, seconds_edges = 0, seconds_complete = 0;
  bool refuted() const { return state_counts.refuted + edge_counts.refuted > 0; }
};

Validation validate_foreign_graph(const Scene& scene, const ForeignGraph& foreign, const ValidateOptions& options = {});

// The report (csgen-validation/1), streamed; witnesses and certificates in
// csgen's own graph-file form so that `csgen verify` re-checks them.
void write_validation(std::ostream& out, const Validation& v);
void write_validation_file(const std::string& path, const Validation& v);
// The printed summary (one table) and the refuted items, one line each.
std::string validation_summary(const Validation& v);
// One self-contained HTML page: the table, then every refuted state drawn
// (the given configuration beside csgen's certified one of that CF, or
// beside its own exact classification), then the other items listed.
std::string validation_html(const Validation& v);

}  // namespace csgen
