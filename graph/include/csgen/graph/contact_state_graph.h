#pragma once
// The LN contact state graph (paper §V): states identified by their CF, each
// with a certificate; transitions with their witness paths; statistics
// comparable with the paper's raw / hypothesised / valid counts.
//
// A state is identified by its CF: one node may stand for several
// CF-connected regions of configurations (the paper's contact state is one
// region). A state keeps its own certified configuration (representative 0)
// and further ones the search found but could not join to the others by a
// CF-compliant route (another region, as far as the search can tell); each
// is expanded again with the hypotheses not yet found valid from the state.

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "csgen/graph/work_farm.h"
#include "csgen/kernel/file_text.h"
#include "csgen/motion/transition.h"

namespace csgen {

// A certified configuration of a state's CF.
struct Representative {
  std::optional<StateCertificate> certificate;  // certified mode
  std::vector<std::array<double, 2>> vertices;  // float view
};

struct ContactState {
  int id = 0;
  ContactFormation cf;
  int dimension = 0;
  bool seed = false;
  int found_from_seed = -1;  // index of the seed whose BFS reached it first
  std::optional<StateCertificate> certificate;     // certified mode
  std::vector<std::array<double, 2>> vertices;    // float view of the representative configuration
  // Representatives 1, 2, ... (0 is certificate / vertices above).
  std::vector<Representative> representatives;
  // CF-compliant paths between representatives (DESIGN §6): the
  // representatives they join are one region. Certified mode: each with its
  // witness (starting at `from`'s configuration, ending at `to`'s); float-
  // only: numeric routes, no witness.
  struct Join {
    int from = 0, to = 0;
    std::optional<WitnessPath> witness;
  };
  std::vector<Join> joins;
  std::size_t representative_count() const { return representatives.size() + 1; }
  // The representatives grouped by the joins: regions()[r] lists region r's
  // representatives, ascending; regions ordered by their first one (so
  // region 0 holds representative 0). Representatives no join connects are
  // separate regions as far as csgen has shown, not proven disconnected.
  std::vector<std::vector<int>> regions() const;
  int region_of(int representative) const;
};

struct Transition {
  int id = 0;
  int from = 0, to = 0;
  ChangeAssignment assignment;
  std::string variant;                    // search variant that found it
  std::optional<WitnessPath> witness;     // certified mode
  // GenerateOptions::compact_witnesses: the witness kept only as the graph
  // file's text of it, one zstd frame in the graph's witness spool (on
  // disk: ContactStateGraph::witness_spool), and its drawing samples in
  // another (read by witness_samples()); `witness` is then empty.
  std::optional<TextSpool::Handle> witness_spooled;
  std::optional<TextSpool::Handle> witness_samples_spooled;
  std::vector<std::vector<double>> samples;  // a few configurations along the path, for drawing
  bool certified = false;                 // false: float-only, or kept uncertified on request
  int from_representative = 0;            // the representative of `from` its witness starts at (-1: reverse_of)
  // >= 0: certified as that transition (from `to` to `from`) run backwards:
  // its witness, read from s = 1 to 0, is this motion (an arrival into `to`
  // from wherever that departure ended in `from`'s CF). No witness of its own.
  int reverse_of = -1;
  std::string kind() const { return to_string(assignment.direction); }
  std::string motion() const;             // "v0-e0 -> v0-v0 (category 7); keep v1-e1; ..."
  std::vector<int> categories() const;
};

// Counts, defined precisely in docs/statistics.md.
struct GraphStats {
  std::uint64_t raw_combinations = 0;   // keep/change/remove assignments over all expanded states
  std::uint64_t candidates = 0;         // distinct merged CFs per expanded state, before pruning
  std::array<std::uint64_t, 10> rule_pruned{};
  std::uint64_t hypothesized = 0;       // surviving hypotheses, summed over expanded states
  std::uint64_t distinct_hypothesized = 0;  // distinct CFs among them (over the whole run)
  std::uint64_t geometrically_valid = 0;  // hypotheses with a certified (or, float-only, numeric) motion
  std::uint64_t rejected = 0;           // no motion found
  std::uint64_t mixed = 0;              // of the rejected: up and down changes at once
  std::uint64_t unrealizable = 0;       // of the rejected: no free configuration has the target CF (topology/unrealizable.h), not searched
  std::uint64_t uncertified = 0;        // numeric motion found, certification failed
  std::uint64_t state_certificate_failed = 0;  // valid motion, but the new state's certificate failed
  std::uint64_t states_over_cap = 0;    // valid motions into new CFs left out: the graph had max_states states
  std::uint64_t found_by_reverse_end = 0;  // of the valid: found by the reverse pass (from where the opposite motion ended)
  std::uint64_t retried = 0;            // hypotheses checked again from another representative
  std::uint64_t found_from_other_representative = 0;  // of the valid: found only from a representative other than 0
  std::uint64_t found_by_reversal = 0;  // of the valid: certified as the opposite departure run backwards
  std::uint64_t representatives = 0;    // representatives beyond each state's own
  std::uint64_t join_attempts = 0;      // pairs of representatives (in different regions) a join was sought for
  std::uint64_t joins = 0;              // of them, joined by a certified (float-only: numeric) CF-compliant path
  std::uint64_t states = 0, transitions = 0;
  std::map<std::size_t, std::uint64_t> states_by_cardinality;
  std::map<std::string, std::uint64_t> found_by_variant;
  struct SeedInfo {
    std::string cf;
    std::string place;  // "seeds[k]" in the scene file ("" for automatic seeds)
    bool certified = false;
    std::string reason;
    std::uint64_t states_contributed = 0;
    bool automatic = false;
  };
  std::vector<SeedInfo> seeds;
  double seconds_seeds = 0, seconds_hypothesize = 0, seconds_transitions = 0, seconds_states = 0, seconds_joins = 0,
         seconds_total = 0;
  KrawczykStats krawczyk;
  TransitionStats search;  // time in search vs certification, pieces, segments
};

struct ContactStateGraph {
  Scene scene;
  bool certified = true;  // false: float-only mode
  std::vector<ContactState> states;
  std::vector<Transition> transitions;
  GraphStats stats;
  // Where compact witnesses are kept (Transition::witness_spooled); shared
  // by copies of the graph, and gone with the last of them.
  std::shared_ptr<const TextSpool> witness_spool;

  int find(const ContactFormation& cf) const;  // state id, or -1
  // Undirected adjacency: neighbours of each state.
  std::vector<std::vector<int>> adjacency() const;
};

// The drawing samples of t's own witness (points inside its tubes), from
// memory or from the graph's spool; none when t has no witness of its own.
std::vector<std::vector<double>> witness_samples(const ContactStateGraph& graph, const Transition& t);

struct GenerateProgress {
  std::size_t states = 0, frontier = 0, hypotheses_checked = 0;
  double seconds = 0;
};

struct GenerateOptions {
  bool certify = true;         // false: --float-only (numeric checks only, no certificates)
  int threads = 1;
  bool auto_seeds = false;     // also seed from every realizable max-cardinality CF (see generate_graph)
  int auto_seed_candidates = 40;  // search budget per automatic seed
  bool keep_uncertified = false;  // keep uncertified transitions (marked) instead of leaving them out
  std::uint64_t seed = 1;      // random seed of searches
  std::size_t max_states = 100000;
  int max_representatives = 4;  // per state, its own included
  int samples_per_state = 6;    // float configurations of each new state's CF looked at for other regions
  bool reverse_arrivals = true; // failed arrivals into CFs that are no state: certify the CF, search the opposite departure
  // Keep each transition's witness only as its graph-file text, compressed
  // into a temporary file (Transition::witness_spooled), once its BFS round
  // is merged: memory then holds no witness beyond the round's, about 1.5 KB
  // per transition (its drawing samples) instead of about 25 KB (the
  // paper's example). For callers that write the graph rather than take
  // its witnesses apart.
  bool compact_witnesses = false;
  std::function<void(const GenerateProgress&)> progress;  // called now and then
  // Called for every hypothesis checked, in BFS order (for --log).
  std::function<void(const ContactState& from, const ContactFormation& to, const TransitionOutcome&)> on_outcome;
  // Not null: the BFS rounds' hypotheses are spread over the farm's
  // processes (csgen-mpi), each running this generate_graph; rank 0's graph
  // is the one a single process builds (only rank 0 receives the
  // hypotheses' witnesses; the reverse passes and region joins run on
  // every process). Needs compact_witnesses (witnesses arrive as file text).
  WorkFarm* farm = nullptr;
};

// BFS from each seed (paper §V): certify the seed state, hypothesise its LN
// CFs, check each with the transition search, add each valid one (a new state
// gets its own certificate), continue until no new state appears; subgraphs
// of several seeds merge. Beyond the paper, for completeness: each state
// gathers further representatives (where motions arrived, and float samples
// of its CF) that no CF-compliant route joins to the ones it has, and tries
// its failed hypotheses again from each; a missing reverse is searched from
// where the opposite motion ended; and a failed arrival into a CF that is no
// state is tried the other way: the CF certified near where the search
// ended, the opposite departure searched from there, and the arrival
// recorded as that departure run backwards. With auto_seeds, after the
// scene's seeds every hypothesised CF of the highest cardinality found that
// survives the rules (all CFs of that many PCs, pruned) and is not yet a
// state is certified by search and, if realizable, seeds another BFS.
ContactStateGraph generate_graph(const Scene& scene, const GenerateOptions& options = {});

}  // namespace csgen
