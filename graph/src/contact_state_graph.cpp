#include "csgen/graph/contact_state_graph.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "csgen/graph/graph_io.h"
#include "csgen/kernel/file_text.h"
#include "csgen/kernel/predicate_stats.h"
#include "csgen/motion/newton.h"
#include "csgen/motion/tracking.h"
#include "farm_codec.h"
#include "parallel_for.h"
#include "csgen/topology/hypotheses.h"

namespace csgen {

std::vector<std::vector<int>> ContactState::regions() const {
  const int k = int(representative_count());
  std::vector<int> parent(static_cast<std::size_t>(k));
  for (int r = 0; r < k; ++r) parent[std::size_t(r)] = r;
  auto root = [&](int r) {
    while (parent[std::size_t(r)] != r) r = parent[std::size_t(r)];
    return r;
  };
  for (const auto& j : joins) {
    const int a = root(j.from), b = root(j.to);
    parent[std::size_t(std::max(a, b))] = std::min(a, b);  // (the smaller index is each group's root)
  }
  std::vector<std::vector<int>> out;
  std::map<int, std::size_t> index;
  for (int r = 0; r < k; ++r) {
    auto [it, fresh] = index.emplace(root(r), out.size());
    if (fresh) out.emplace_back();
    out[it->second].push_back(r);
  }
  return out;
}

int ContactState::region_of(int representative) const {
  const std::vector<std::vector<int>> rs = regions();
  for (std::size_t g = 0; g < rs.size(); ++g)
    if (std::find(rs[g].begin(), rs[g].end(), representative) != rs[g].end()) return int(g);
  return -1;
}

std::string Transition::motion() const {
  std::string s;
  for (const auto& c : assignment.changes) s += (s.empty() ? "" : "; ") + describe(c);
  return s;
}

std::vector<int> Transition::categories() const {
  std::vector<int> out;
  for (const auto& c : assignment.changes)
    if (c.category > 0) out.push_back(c.category);
  return out;
}

std::vector<std::vector<double>> witness_samples(const ContactStateGraph& graph, const Transition& t) {
  if (t.witness) return t.witness->samples;
  if (!t.witness_samples_spooled) return {};
  if (!graph.witness_spool) throw std::logic_error("spooled witness samples without the graph's spool");
  return farm::decode_samples(graph.witness_spool->read(*t.witness_samples_spooled), "witness samples");
}

int ContactStateGraph::find(const ContactFormation& cf) const {
  for (const auto& s : states)
    if (s.cf == cf) return s.id;
  return -1;
}

std::vector<std::vector<int>> ContactStateGraph::adjacency() const {
  std::vector<std::vector<int>> adj(states.size());
  for (const auto& t : transitions) {
    adj[std::size_t(t.from)].push_back(t.to);
    adj[std::size_t(t.to)].push_back(t.from);
  }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return adj;
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<std::array<double, 2>> pairs(const std::vector<double>& q) {
  std::vector<std::array<double, 2>> v;
  for (std::size_t i = 0; i + 1 < q.size(); i += 2) v.push_back({q[i], q[i + 1]});
  return v;
}

std::vector<double> flat(const std::vector<std::array<double, 2>>& v) {
  std::vector<double> q;
  for (const auto& p : v) {
    q.push_back(p[0]);
    q.push_back(p[1]);
  }
  return q;
}

// The LN graph under construction (see generate_graph). Nodes are states by
// CF; each keeps its representatives. Work items are (state, representative)
// pairs: a state's hypotheses are checked from its first representative,
// and those not yet found valid again from each further one.
class GraphBuilder {
 public:
  GraphBuilder(const Scene& scene, const GenerateOptions& options)
      : scene_(scene), options_(options), size_(scene_size(scene)), graph_{scene, options.certify, {}, {}, {}, {}} {}

  ContactStateGraph run();

 private:
  struct Rep {
    std::optional<StateCertificate> certificate;  // certified mode
    std::vector<double> q;                        // float view
  };
  struct Node {
    ContactState state;  // (its certificate and vertices are rep 0's; set at the end)
    std::shared_ptr<const ConstraintSystem> system;  // (shared with systems_)
    std::vector<Rep> reps;
    std::optional<HypothesisReport> hypotheses;   // from the first expansion on
    std::set<ContactFormation> reached;           // CFs a transition from here reaches
  };
  // A hypothesis that failed (not as mixed) from some representative.
  struct Failure {
    TransitionOutcome::Status status;
    int rep = 0;
    bool arrival = false;
    std::vector<double> endpoint;  // where an uncertified motion ended
    bool unrealizable = false;     // rejected since no free configuration has the CF
  };
  struct WorkItem {
    int node, rep;
  };
  // A witness as its graph-file text (one zstd frame) and drawing samples:
  // held until the merge writes them to the witness spool (a farm's process
  // sends them to rank 0), or written there where they were found
  // (to_disk: then only the handles are held).
  struct SpooledWitness {
    std::string frame;
    std::vector<std::vector<double>> samples;
    std::optional<TextSpool::Handle> on_disk, samples_on_disk;
  };
  static void to_disk(SpooledWitness& w, TextSpool& spool) {
    if (!w.on_disk) w.on_disk = spool.append_frame(w.frame);
    if (!w.samples_on_disk) w.samples_on_disk = spool.append(farm::encode_samples(w.samples));
    std::string().swap(w.frame);  // (assigning an empty string would keep the memory)
    std::vector<std::vector<double>>().swap(w.samples);
  }
  // A witness turned into its spooled form where it was found: on the
  // thread (or process) that certified it, while the others search.
  static SpooledWitness spool_form(const WitnessPath& path) {
    std::string text;
    append_witness_text(text, path);
    return SpooledWitness{zstd_compress(text), path.samples, std::nullopt, std::nullopt};
  }
  static std::unique_ptr<Rep> on_heap(std::optional<Rep> rep) {
    return rep ? std::make_unique<Rep>(std::move(*rep)) : nullptr;
  }
  // The result of checking one hypothesis (possibly on a worker thread).
  struct HypothesisResult {
    ContactFormation to;
    TransitionOutcome outcome;
    std::optional<SpooledWitness> witness;  // (farm: the outcome has no path, rank 0 this)
    // The reached CF's first representative, when it is no state yet (on
    // the heap: a batch holds a result for each of its hypotheses, and
    // most have none).
    std::unique_ptr<Rep> new_state;
    std::string new_state_failure;
    std::vector<double> typical;        // where the motion ended, walked into the CF
    bool joined = false;                // typical joins a representative the reached state had ...
    std::size_t reps_seen = 0;          // ... among its first reps_seen (0: it was no state yet)
    double seconds_states = 0;
  };
  // A configuration that may stand for another region of a state.
  struct Candidate {
    int node;
    std::vector<double> q;
    std::size_t checked_reps;  // representatives it is known not to join
  };

  // --- helpers
  int find_node(const ContactFormation& cf) const {
    auto it = index_.find(cf);
    return it == index_.end() ? -1 : it->second;
  }
  StateAnchor anchor(const Node& n, int rep, StateCertificate& float_cert) const;
  template <class F>
  void parallel_for(std::size_t count, F&& f);
  std::shared_ptr<const ConstraintSystem> system_for(const ContactFormation& cf);
  void prepare_systems(std::vector<ContactFormation> cfs);
  // A system prepare_systems built, read on any thread (logic_error when it did not).
  const std::shared_ptr<const ConstraintSystem>& prepared_system(const ContactFormation& cf) const;
  int add_node(const ContactFormation& cf, Rep rep, int seed_index, bool is_seed);
  bool add_representative(int id, const std::vector<double>& q);
  bool joins_any(const Node& n, const std::vector<double>& q, std::size_t from_rep) const;
  std::optional<Rep> certified_rep(const ConstraintSystem& sys, const std::vector<double>& q,
                                   const std::vector<double>* fallback, std::string* failure) const;
  void add_transition(int from, int to, int from_rep, TransitionOutcome&& o,
                      std::optional<SpooledWitness> spooled = std::nullopt);
  TextSpool& spool();
  void compact_witnesses();
  // The hypothesis tasks of a batch on the farm's processes.
  template <class Task, class Search>
  void search_on_farm(const std::vector<Task>& tasks, std::vector<HypothesisResult>& results,
                      std::vector<std::vector<std::vector<double>>>& samples, Search&& search);

  // --- phases
  void try_seed(const ContactFormation& cf, std::optional<std::vector<std::array<double, 2>>> guess, bool automatic,
                int budget, const std::string& place = "");
  void expand_batch(const std::vector<WorkItem>& batch);
  void run_bfs();
  void auto_seeds();
  void join_regions();
  void reverse_pass();
  bool reverse_arrivals();
  ContactStateGraph finish();

  const Scene& scene_;
  const GenerateOptions& options_;
  const double size_;
  ContactStateGraph graph_;
  GraphStats& st_ = graph_.stats;
  const Clock::time_point t_total_ = Clock::now();
  std::deque<Node> nodes_;  // (stable references while it grows)
  std::map<ContactFormation, int> index_;
  // Every CF's constraint system, built once (serially, or in parallel by
  // prepare_systems before a parallel phase reads it) and shared by the
  // states and every hypothesis into the CF: immutable once built. (Kept for
  // the whole run: a failed hypothesis is retried from a state's further
  // representatives rounds later, and the reverse pass retries them all.)
  std::map<ContactFormation, std::shared_ptr<const ConstraintSystem>> systems_;
  std::deque<WorkItem> frontier_;
  std::mutex stats_mutex_;
  std::size_t checked_ = 0;
  std::shared_ptr<TextSpool> spool_;  // graph_.witness_spool, writable
  std::size_t compacted_ = 0;  // transitions before this one have compact witnesses (options_.compact_witnesses)
  std::set<ContactFormation> hypothesized_cfs_;
  std::map<std::pair<int, ContactFormation>, Failure> failed_;
};

StateAnchor GraphBuilder::anchor(const Node& n, int rep, StateCertificate& float_cert) const {
  const Rep& r = n.reps[std::size_t(rep)];
  if (r.certificate) return StateAnchor{&*r.certificate, n.system.get()};
  // Float-only: a stand-in holding the float configuration (never
  // certified; the search only tracks numerically from it).
  float_cert.kind = StateCertificate::Kind::Exact;
  float_cert.cf = n.state.cf;
  for (std::size_t i = 0; i + 1 < r.q.size(); i += 2)
    float_cert.exact_vertices.push_back({rational_from_double(r.q[i]), rational_from_double(r.q[i + 1])});
  return StateAnchor{&float_cert, n.system.get()};
}

// f(0) .. f(count - 1) on the generator's threads; each worker counts in
// its own thread-local statistics, merged at the end.
template <class F>
void GraphBuilder::parallel_for(std::size_t count, F&& f) {
  csgen::parallel_for(
      count, std::max(1, options_.threads), f,
      [] {
        krawczyk_stats() = {};
        transition_stats() = {};
      },
      [this] {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        st_.krawczyk.merge(krawczyk_stats());
        st_.search.merge(transition_stats());
      });
}

std::shared_ptr<const ConstraintSystem> GraphBuilder::system_for(const ContactFormation& cf) {
  auto it = systems_.find(cf);
  if (it == systems_.end()) it = systems_.emplace(cf, std::make_shared<const ConstraintSystem>(scene_, cf)).first;
  return it->second;
}

const std::shared_ptr<const ConstraintSystem>& GraphBuilder::prepared_system(const ContactFormation& cf) const {
  auto it = systems_.find(cf);
  if (it == systems_.end()) throw std::logic_error("no system prepared for " + to_string(cf));
  return it->second;
}

// The systems of `cfs` that are not built yet, built on the generator's threads.
void GraphBuilder::prepare_systems(std::vector<ContactFormation> cfs) {
  std::sort(cfs.begin(), cfs.end());
  cfs.erase(std::unique(cfs.begin(), cfs.end()), cfs.end());
  cfs.erase(std::remove_if(cfs.begin(), cfs.end(), [this](const ContactFormation& cf) { return systems_.count(cf) > 0; }),
            cfs.end());
  std::vector<std::shared_ptr<const ConstraintSystem>> built(cfs.size());
  parallel_for(cfs.size(), [&](std::size_t k) { built[k] = std::make_shared<const ConstraintSystem>(scene_, cfs[k]); });
  for (std::size_t k = 0; k < cfs.size(); ++k) systems_.emplace(cfs[k], std::move(built[k]));
}

int GraphBuilder::add_node(const ContactFormation& cf, Rep rep, int seed_index, bool is_seed) {
  const int id = int(nodes_.size());
  nodes_.push_back(Node{ContactState{}, system_for(cf), {}, std::nullopt, {}});
  Node& n = nodes_.back();
  n.state.id = id;
  n.state.cf = cf;
  n.state.dimension = n.system->dimension();
  n.state.seed = is_seed;
  n.state.found_from_seed = seed_index;
  n.reps.push_back(std::move(rep));
  index_[cf] = id;
  frontier_.push_back({id, 0});
  if (seed_index >= 0) ++st_.seeds[std::size_t(seed_index)].states_contributed;
  return id;
}

// A configuration of the state's CF joins one of its representatives from
// `from_rep` on by a CF-compliant route (numerically: a guide).
bool GraphBuilder::joins_any(const Node& n, const std::vector<double>& q, std::size_t from_rep) const {
  for (std::size_t r = from_rep; r < n.reps.size(); ++r)
    if (compliant_route(scene_, *n.system, n.reps[r].q, q, size_)) return true;
  return false;
}

// A representative at q (certified mode: certified near q, else near the
// fallback configuration); nullopt with the reason when that fails.
std::optional<GraphBuilder::Rep> GraphBuilder::certified_rep(const ConstraintSystem& sys, const std::vector<double>& q,
                                                             const std::vector<double>* fallback,
                                                             std::string* failure) const {
  if (!options_.certify) return Rep{std::nullopt, q};
  CertifyResult c = certify_near(scene_, sys, q, true, 256, true);
  if (!c.certified && fallback) c = certify_near(scene_, sys, *fallback, true, 256, true);
  if (!c.certified) {
    if (failure) *failure = c.reason;
    return std::nullopt;
  }
  std::vector<double> view = flat(c.certificate->vertices_float);
  return Rep{std::move(c.certificate), std::move(view)};
}

// Another representative of state `id` at q, when there is room for one and
// it is certified; then its failed hypotheses are checked from it too.
bool GraphBuilder::add_representative(int id, const std::vector<double>& q) {
  Node& n = nodes_[std::size_t(id)];
  if (int(n.reps.size()) >= options_.max_representatives) return false;
  std::optional<Rep> rep = certified_rep(*n.system, q, nullptr, nullptr);
  if (!rep) return false;
  n.reps.push_back(std::move(*rep));
  ++st_.representatives;
  frontier_.push_back({id, int(n.reps.size()) - 1});
  return true;
}

void GraphBuilder::add_transition(int from, int to, int from_rep, TransitionOutcome&& o,
                                  std::optional<SpooledWitness> spooled) {
  if (o.status == TransitionOutcome::Status::Valid) {
    ++st_.geometrically_valid;
    ++st_.found_by_variant[o.variant];
  }
  Transition t;
  t.id = int(graph_.transitions.size());
  t.from = from;
  t.to = to;
  t.assignment = *o.assignment;
  t.variant = o.variant;
  t.witness = std::move(o.path);
  t.from_representative = from_rep;
  t.certified = options_.certify && o.status == TransitionOutcome::Status::Valid;
  // A handful of configurations along the path for drawing (the last is
  // the path's end). The subset of 12 samples is themselves, so the
  // batch's subsets (expand_batch) move in.
  t.samples = o.samples.empty() || o.samples.size() == 12 ? std::move(o.samples) : farm::drawing_subset(o.samples);
  if (spooled) {
    to_disk(*spooled, spool());
    t.witness_spooled = spooled->on_disk;
    t.witness_samples_spooled = spooled->samples_on_disk;
  }
  graph_.transitions.push_back(std::move(t));
  nodes_[std::size_t(from)].reached.insert(nodes_[std::size_t(to)].state.cf);
}

TextSpool& GraphBuilder::spool() {
  if (!spool_) {
    spool_ = std::make_shared<TextSpool>();
    graph_.witness_spool = spool_;
  }
  return *spool_;
}

void GraphBuilder::compact_witnesses() {
  auto& ts = graph_.transitions;
  if (!options_.compact_witnesses || compacted_ >= ts.size()) return;
  TextSpool& out = spool();
  parallel_for(ts.size() - compacted_, [&](std::size_t k) {
    Transition& t = ts[compacted_ + k];
    if (!t.witness) return;
    SpooledWitness w = spool_form(*t.witness);
    to_disk(w, out);
    t.witness_spooled = w.on_disk;
    t.witness_samples_spooled = w.samples_on_disk;
    t.witness.reset();
  });
  compacted_ = ts.size();
}

void GraphBuilder::try_seed(const ContactFormation& cf, std::optional<std::vector<std::array<double, 2>>> guess,
                            bool automatic, int budget, const std::string& place) {
  GraphStats::SeedInfo info;
  info.cf = to_string(cf);
  info.place = place;
  info.automatic = automatic;
  const int existing = find_node(cf);
  if (existing >= 0) {
    nodes_[std::size_t(existing)].state.seed = true;
    info.certified = true;
    info.reason = "already a state";
    st_.seeds.push_back(info);
    return;
  }
  CertifyOptions co;
  co.guess = std::move(guess);
  co.seed = options_.seed;
  co.max_candidates = budget;
  const int seed_index = int(st_.seeds.size());
  if (options_.certify) {
    CertifyResult r = certify_state(scene_, cf, co);
    info.certified = r.certified;
    info.reason = r.certified ? "" : r.reason;
    st_.seeds.push_back(info);
    if (r.certified) {
      std::vector<double> view = flat(r.certificate->vertices_float);
      add_node(cf, Rep{std::move(r.certificate), std::move(view)}, seed_index, true);
    }
  } else {
    std::optional<std::vector<double>> q = find_float_state(scene_, cf, co);
    info.certified = q.has_value();
    info.reason = q ? "" : "no configuration found";
    st_.seeds.push_back(info);
    if (q) add_node(cf, Rep{std::nullopt, *q}, seed_index, true);
  }
}

// Each task computed once, on some process of the farm; every process gets
// every outcome (without its path) and sampling task's configurations, rank 0
// the witnesses as their file text. The search counters of the other
// processes are added to rank 0's.
template <class Task, class Search>
void GraphBuilder::search_on_farm(const std::vector<Task>& tasks, std::vector<HypothesisResult>& results,
                                  std::vector<std::vector<std::vector<double>>>& samples, Search&& search) {
  WorkFarm& farm = *options_.farm;
  KrawczykStats remote_krawczyk;
  TransitionStats remote_search;
  std::mutex remote_mutex;
  FarmWork work;
  work.count = tasks.size();
  // What every process must agree on: these tasks, in this order (FNV-1a
  // over each task's work item and target CF).
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::string& text) {
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;
  };
  for (const Task& t : tasks) mix(std::to_string(t.item) + (t.sampling ? " sampling" : " " + to_string(t.to)));
  work.fingerprint = h;
  work.run = [&](std::size_t k) {
    std::vector<std::vector<double>> sampled;
    TransitionOutcome o = search(tasks[k], &sampled);
    FarmItem item;
    if (tasks[k].sampling) {
      item.shared = farm::encode_samples(sampled);
      return item;
    }
    item.shared = farm::encode_outcome(o);
    if (o.path) {
      const SpooledWitness w = spool_form(*o.path);
      ByteWriter owner;
      owner.str(w.frame);
      owner.str(farm::encode_samples(w.samples));
      item.owner = owner.take();
    }
    return item;
  };
  const bool owner = farm.rank() == 0;
  work.begin_worker = [] {
    krawczyk_stats() = {};
    transition_stats() = {};
  };
  work.end_worker = [&] {
    std::lock_guard<std::mutex> lock(owner ? stats_mutex_ : remote_mutex);
    (owner ? st_.krawczyk : remote_krawczyk).merge(krawczyk_stats());
    (owner ? st_.search : remote_search).merge(transition_stats());
  };
  work.statistics = [&] { return farm::encode_counters(remote_krawczyk, remote_search); };
  work.absorb = [&](const std::string& bytes) {
    std::lock_guard<std::mutex> lock(stats_mutex_);  // (rank 0's own threads merge theirs meanwhile)
    farm::decode_counters(bytes, st_.krawczyk, st_.search);
  };
  std::vector<FarmItem> items = farm.map(work, std::max(1, options_.threads));
  if (items.size() != tasks.size()) throw std::logic_error("work farm: wrong number of results");
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    if (tasks[k].sampling) {
      for (auto& q : farm::decode_samples(items[k].shared, "farm message")) samples[tasks[k].item].push_back(std::move(q));
      continue;
    }
    results[k].to = tasks[k].to;
    results[k].outcome = farm::decode_outcome(items[k].shared);
    if (!items[k].owner.empty()) {
      ByteReader r(items[k].owner, "farm message");
      SpooledWitness w;
      w.frame = r.str();
      w.samples = farm::decode_samples(r.str(), "farm message");
      results[k].witness = std::move(w);
    }
  }
}

// A batch of work items (the whole frontier): each state's hypotheses from
// one of its representatives (all of them from the first; from a further one
// those that failed so far), and, at a state's first expansion, float samples
// of its CF that no route joins to its first representative. The numeric work
// runs on all threads across the batch; everything that decides what the
// graph becomes (which result makes a new state, which configuration becomes
// a representative) is settled in batch order, so the graph is the same
// whatever the thread count.
void GraphBuilder::expand_batch(const std::vector<WorkItem>& batch) {
  struct Task {
    std::size_t item;
    ContactFormation to;  // (a sampling task: empty)
    bool sampling = false;
  };
  std::vector<Task> tasks;
  for (std::size_t b = 0; b < batch.size(); ++b) {
    const WorkItem& item = batch[b];
    Node& node = nodes_[std::size_t(item.node)];
    if (item.rep == 0) {
      const auto t_h = Clock::now();
      node.hypotheses = hypothesize(scene_, node.state.cf);
      st_.seconds_hypothesize += since(t_h);
      const HypothesisReport& h = *node.hypotheses;
      st_.raw_combinations += h.raw_assignments;
      st_.candidates += h.candidates;
      for (std::size_t r = 0; r < 10; ++r) st_.rule_pruned[r] += h.removed_by_rule[r];
      st_.hypothesized += h.hypotheses.size();
      hypothesized_cfs_.insert(h.hypotheses.begin(), h.hypotheses.end());
      if (options_.samples_per_state > 0 && options_.max_representatives > 1) tasks.push_back({b, {}, true});
    }
    for (const auto& to : node.hypotheses->hypotheses) {
      if (node.reached.count(to)) {
        // (settled before this expansion: counted as valid now, see reverse_arrivals)
        if (item.rep == 0) ++st_.geometrically_valid;
        continue;
      }
      if (item.rep == 0 || failed_.count({item.node, to})) tasks.push_back({b, to});
    }
  }
  {
    std::vector<ContactFormation> targets;
    for (const Task& t : tasks)
      if (!t.sampling) targets.push_back(t.to);
    prepare_systems(std::move(targets));
  }
  std::vector<HypothesisResult> results(tasks.size());
  std::vector<std::vector<std::vector<double>>> samples(batch.size());  // not joined to the first representative
  auto options_for = [&](const WorkItem& item) {
    TransitionOptions o;
    o.certify = options_.certify;
    o.seed = unsigned(options_.seed);
    o.random_approaches = item.rep == 0;  // (a further representative is itself another start)
    return o;
  };
  // The searches, in parallel over the whole batch, each item's approach
  // walks computed once for all its hypotheses.
  const auto t_t = Clock::now();
  std::vector<std::vector<std::vector<double>>> walks(batch.size());
  parallel_for(batch.size(), [&](std::size_t b) {
    const WorkItem& item = batch[b];
    if (!options_for(item).random_approaches) return;
    StateCertificate float_cert;
    walks[b] = approach_walks(scene_, anchor(nodes_[std::size_t(item.node)], item.rep, float_cert), options_for(item));
  });
  // Task k: a sampling task's configurations, or a hypothesis's outcome.
  auto sample = [&](const Task& task) {
    const WorkItem& item = batch[task.item];
    const Node& node = nodes_[std::size_t(item.node)];
    std::vector<std::vector<double>> out;
    for (auto& q : sample_float_states(scene_, node.state.cf, options_.samples_per_state, 4 * options_.samples_per_state,
                                       options_.seed * 7919u + unsigned(item.node)))
      if (!joins_any(node, q, 0)) out.push_back(std::move(q));
    return out;
  };
  auto search = [&](const Task& task) {
    const WorkItem& item = batch[task.item];
    StateCertificate float_cert;
    TransitionOptions o = options_for(item);
    if (!walks[task.item].empty()) o.approach_walks = &walks[task.item];
    return find_transition(scene_, anchor(nodes_[std::size_t(item.node)], item.rep, float_cert), task.to, o,
                           prepared_system(task.to).get());
  };
  if (options_.farm) {
    search_on_farm(tasks, results, samples, [&](const Task& task, std::vector<std::vector<double>>* sampled) {
      if (task.sampling) {
        *sampled = sample(task);
        return TransitionOutcome{};
      }
      return search(task);
    });
  } else {
    TextSpool* const spooled = options_.compact_witnesses ? &spool() : nullptr;  // (made before the threads share it)
    parallel_for(tasks.size(), [&](std::size_t k) {
      const Task& task = tasks[k];
      if (task.sampling) {
        samples[task.item] = sample(task);
        return;
      }
      results[k].to = task.to;
      results[k].outcome = search(task);
      // (The witness leaves memory as it is found, as from a farm: no
      // compaction pass after the batch, which scaled 1.46x on 2 threads,
      // and no copy of it in the serial merge.)
      if (options_.compact_witnesses && results[k].outcome.path) {
        SpooledWitness w = spool_form(*results[k].outcome.path);
        to_disk(w, *spooled);
        results[k].witness = std::move(w);
        results[k].outcome.path.reset();
      }
      // Only the drawing subset of the numeric path is kept (add_transition's;
      // the subset of a subset is itself): a batch holds every result of the
      // frontier until the merge.
      results[k].outcome.samples = farm::drawing_subset(results[k].outcome.samples);
    });
  }
  st_.seconds_transitions += since(t_t);
  // Where each valid motion leads, in batch order: a state there already,
  // a CF that the first motion reaching it in this batch makes a state, or
  // one that an earlier motion of the batch makes a state.
  enum class Role { None, Existing, Creates, Joins };
  std::vector<Role> role(tasks.size(), Role::None);
  std::map<ContactFormation, std::size_t> creator;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    if (tasks[k].sampling || results[k].outcome.status != TransitionOutcome::Status::Valid) continue;
    if (find_node(results[k].to) >= 0) role[k] = Role::Existing;
    else role[k] = creator.emplace(results[k].to, k).second ? Role::Creates : Role::Joins;
  }
  // Where the motions ended, walked to typical configurations of their CFs:
  // the new states' representatives (certified), and candidates for further
  // representatives of states that were there (checked against theirs).
  const auto t_s = Clock::now();
  parallel_for(tasks.size(), [&](std::size_t k) {
    if (role[k] == Role::None) return;
    HypothesisResult& res = results[k];
    const WorkItem& item = batch[tasks[k].item];
    const int target = find_node(res.to);
    const ConstraintSystem& sys_j = *prepared_system(res.to);
    res.typical = random_walk(scene_, sys_j, res.outcome.endpoint_float, size_, 6, 0.03,
                              unsigned(options_.seed) * 104729u + unsigned(k) + 7919u * unsigned(item.node) + 7u * unsigned(item.rep));
    if (role[k] == Role::Creates) {
      res.new_state = on_heap(certified_rep(sys_j, res.typical, &res.outcome.endpoint_float, &res.new_state_failure));
    } else if (role[k] == Role::Existing) {
      const Node& t = nodes_[std::size_t(target)];
      res.reps_seen = t.reps.size();
      res.joined = int(t.reps.size()) >= options_.max_representatives || joins_any(t, res.typical, 0);
    }
  });
  st_.seconds_states += since(t_s);
  // The graph, in batch order.
  std::vector<Candidate> candidates;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const WorkItem& item = batch[tasks[k].item];
    const int id = item.node;
    const bool first = item.rep == 0;
    if (tasks[k].sampling) {
      for (auto& q : samples[tasks[k].item]) candidates.push_back({id, std::move(q), 1});
      continue;
    }
    HypothesisResult& res = results[k];
    // (Another representative's retry earlier in this batch found it: one
    // motion is enough, and this retry does not count.)
    if (!first && !failed_.count({id, res.to})) continue;
    ++checked_;
    const TransitionOutcome& o = res.outcome;
    if (options_.on_outcome) options_.on_outcome(nodes_[std::size_t(id)].state, res.to, o);
    if (!first) ++st_.retried;
    const bool mixed = o.rejection == TransitionOutcome::Rejection::Mixed;
    const bool valid = o.status == TransitionOutcome::Status::Valid ||
                       (o.status == TransitionOutcome::Status::Uncertified && options_.keep_uncertified);
    if (first && o.status == TransitionOutcome::Status::Rejected) {
      ++st_.rejected;
      if (mixed) ++st_.mixed;
      if (o.rejection == TransitionOutcome::Rejection::Unrealizable) ++st_.unrealizable;
    }
    if (first && o.status == TransitionOutcome::Status::Uncertified) ++st_.uncertified;
    if (!valid) {
      if (first && !mixed) {
        const bool arrival = o.assignment && o.assignment->direction == ChangeAssignment::Direction::Arrival;
        failed_[{id, res.to}] = Failure{o.status, item.rep, arrival,
                                        o.status == TransitionOutcome::Status::Uncertified ? o.endpoint_float
                                                                                           : std::vector<double>{},
                                        o.rejection == TransitionOutcome::Rejection::Unrealizable};
      }
      continue;
    }
    if (!first) {
      // Recounted: from the first representative it was rejected or uncertified.
      auto was = failed_.find({id, res.to});
      if (was->second.status == TransitionOutcome::Status::Rejected) --st_.rejected;
      else --st_.uncertified;
      ++st_.found_from_other_representative;
      failed_.erase(was);
    }
    int to = find_node(res.to);
    if (to < 0) {
      // The first motion of the batch into this CF (or a later one, when the
      // earlier one's certification failed: certified here, in order).
      if (role[k] != Role::Creates && options_.certify) {
        const ConstraintSystem& sys_j = *system_for(res.to);
        res.new_state = on_heap(certified_rep(sys_j, res.typical, &res.outcome.endpoint_float, &res.new_state_failure));
      }
      if (options_.certify && !res.new_state) {
        ++st_.state_certificate_failed;
        continue;
      }
      if (nodes_.size() >= options_.max_states) {
        ++st_.states_over_cap;
        continue;
      }
      to = add_node(res.to, res.new_state ? std::move(*res.new_state) : Rep{std::nullopt, res.typical},
                    nodes_[std::size_t(id)].state.found_from_seed, false);
    } else if (role[k] == Role::Joins || !res.joined) {
      candidates.push_back({to, res.typical, role[k] == Role::Joins ? 0 : res.reps_seen});
    }
    add_transition(id, to, item.rep, std::move(res.outcome), std::move(res.witness));
  }
  // Candidates for further representatives: whether a route joins each to
  // the representatives its state had (in parallel), then, in order, the
  // rest certified and added while there is room.
  std::vector<char> joined(candidates.size(), 0);
  std::map<int, std::size_t> reps_at_check;  // each state's representatives when `joined` is computed
  for (const Candidate& c : candidates) reps_at_check.emplace(c.node, nodes_[std::size_t(c.node)].reps.size());
  parallel_for(candidates.size(), [&](std::size_t c) {
    const Node& n = nodes_[std::size_t(candidates[c].node)];
    joined[c] = int(n.reps.size()) >= options_.max_representatives || joins_any(n, candidates[c].q, candidates[c].checked_reps);
  });
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (joined[c]) continue;
    const Node& n = nodes_[std::size_t(candidates[c].node)];
    if (int(n.reps.size()) >= options_.max_representatives || joins_any(n, candidates[c].q, reps_at_check[candidates[c].node]))
      continue;
    add_representative(candidates[c].node, candidates[c].q);
  }
}

void GraphBuilder::run_bfs() {
  while (!frontier_.empty()) {
    const std::vector<WorkItem> batch(frontier_.begin(), frontier_.end());
    frontier_.clear();
    expand_batch(batch);
    compact_witnesses();
    if (options_.progress) options_.progress({nodes_.size(), frontier_.size(), checked_, since(t_total_)});
  }
}

// Every CF of the highest cardinality found that survives the rules (single
// PCs when the scene has no seeds, or none was certified) seeds a BFS.
void GraphBuilder::auto_seeds() {
  std::size_t k = 1;
  for (const auto& n : nodes_) k = std::max(k, n.state.cf.cardinality());
  std::vector<PrincipalContact> all;
  for (std::size_t i = 0; i < scene_.polygon.size(); ++i) {
    for (int kind_a = 0; kind_a < 2; ++kind_a) {
      Element a = kind_a ? Element::vertex(int(i)) : Element::edge(int(i));
      for (std::size_t j = 0; j <= scene_.chain.links(); ++j) all.push_back({a, Element::vertex(int(j))});
      for (std::size_t j = 0; j < scene_.chain.links(); ++j) all.push_back({a, Element::edge(int(j))});
    }
  }
  RuleContext ctx(scene_);
  std::vector<std::size_t> pick;
  std::vector<ContactFormation> candidates;
  std::function<void(std::size_t)> choose = [&](std::size_t from) {
    if (pick.size() == k) {
      std::vector<PrincipalContact> pcs;
      for (std::size_t p : pick) pcs.push_back(all[p]);
      ContactFormation cf(pcs);
      if (first_firing_rule(ctx, cf) == 0 && find_node(cf) < 0) candidates.push_back(cf);
      return;
    }
    for (std::size_t p = from; p < all.size(); ++p) {
      pick.push_back(p);
      choose(p + 1);
      pick.pop_back();
    }
  };
  if (k > 0) choose(0);
  std::sort(candidates.begin(), candidates.end());
  for (const auto& cf : candidates) {
    if (find_node(cf) >= 0) continue;  // reached by an earlier automatic seed's BFS
    const auto t_s = Clock::now();
    const std::size_t before = st_.seeds.size();
    try_seed(cf, std::nullopt, true, options_.auto_seed_candidates);
    st_.seconds_seeds += since(t_s);
    if (st_.seeds.size() > before && !st_.seeds.back().certified) st_.seeds.pop_back();  // unrealizable: not a seed
    run_bfs();
  }
}

// The reverse pass: a motion x -> j that was found, whose reverse j -> x was
// hypothesised from j but not found from j's representatives, is searched
// again starting where x -> j ended (see TransitionOptions::hints).
void GraphBuilder::reverse_pass() {
  struct Retry {
    int from, to;
    std::vector<double> hint;
    TransitionOutcome outcome;
  };
  std::vector<Retry> retries;
  std::set<std::pair<int, int>> present;
  for (const auto& t : graph_.transitions) present.insert({t.from, t.to});
  for (const auto& t : graph_.transitions) {
    if (t.samples.empty() || present.count({t.to, t.from})) continue;
    if (!failed_.count({t.to, nodes_[std::size_t(t.from)].state.cf})) continue;
    retries.push_back({t.to, t.from, t.samples.back(), {}});
    present.insert({t.to, t.from});  // one retry per pair
  }
  const auto t_r = Clock::now();
  parallel_for(retries.size(), [&](std::size_t k) {
    Retry& r = retries[k];
    TransitionOptions to_opts;
    to_opts.certify = options_.certify;
    to_opts.seed = unsigned(options_.seed);
    to_opts.hints = {r.hint};
    StateCertificate float_cert;
    const Node& target = nodes_[std::size_t(r.to)];
    r.outcome = find_transition(scene_, anchor(nodes_[std::size_t(r.from)], 0, float_cert), target.state.cf, to_opts,
                                target.system.get());
  });
  st_.seconds_transitions += since(t_r);
  for (const auto& r : retries) {
    const ContactFormation& to_cf = nodes_[std::size_t(r.to)].state.cf;
    if (options_.on_outcome) options_.on_outcome(nodes_[std::size_t(r.from)].state, to_cf, r.outcome);
    if (r.outcome.status != TransitionOutcome::Status::Valid) continue;
    // Recounted: the hypothesis was counted as rejected or uncertified.
    if (failed_.at({r.from, to_cf}).status == TransitionOutcome::Status::Rejected) --st_.rejected;
    else --st_.uncertified;
    failed_.erase({r.from, to_cf});
    ++st_.found_by_reverse_end;
    add_transition(r.from, r.to, 0, TransitionOutcome(r.outcome));
  }
}

// A failed arrival i -> j into a CF that is no state, tried the other way:
// CF_j certified where the search ended (or at state i's representative
// projected onto CF_j's manifold), and the departure j -> i searched from
// there. When it certifies, j becomes a state with that departure, and
// i -> j is recorded as the departure run backwards (an arrival into CF_j:
// DESIGN §5). Departures leave a manifold easily where arrivals must hit a
// thin target (a state of dimension 0 only by its coincidences). Returns
// whether a state was added.
bool GraphBuilder::reverse_arrivals() {
  struct Attempt {
    int from;  // state i
    ContactFormation to;
    Failure failure;
    std::optional<Rep> rep;  // CF_j's certified configuration
    TransitionOutcome outcome;
  };
  std::vector<Attempt> attempts;
  std::set<ContactFormation> seen;
  for (const auto& [key, f] : failed_) {
    if (!f.arrival || find_node(key.second) >= 0 || !seen.insert(key.second).second) continue;
    attempts.push_back({key.first, key.second, f, std::nullopt, {}});
  }
  {
    std::vector<ContactFormation> targets;
    for (const Attempt& a : attempts) targets.push_back(a.to);
    prepare_systems(std::move(targets));
  }
  const auto t_r = Clock::now();
  parallel_for(attempts.size(), [&](std::size_t k) {
    Attempt& a = attempts[k];
    const ConstraintSystem& sys_j = *prepared_system(a.to);
    if (!sys_j.incidences().contradictions().empty() || sys_j.dimension() < 0) return;
    if (a.failure.unrealizable) return;  // (no certificate can exist; k, and so the seeds, unchanged)
    std::vector<double> guess = a.failure.endpoint;
    if (guess.empty()) {
      std::vector<QuadraticPolynomial> eqs;
      for (const auto& e : sys_j.equations()) eqs.push_back(e.poly);
      NewtonResult proj = project_onto(eqs, nodes_[std::size_t(a.from)].reps[std::size_t(a.failure.rep)].q);
      if (!proj.converged) return;
      guess = proj.q;
    }
    if (!check_configuration(scene_, sys_j.incidences(), a.to, guess).ok) return;
    const std::vector<double> typical = random_walk(scene_, sys_j, guess, size_, 6, 0.03, unsigned(options_.seed) * 7u + unsigned(k));
    a.rep = certified_rep(sys_j, typical, &guess, nullptr);
    if (!a.rep) return;
    StateCertificate float_cert;
    Node tmp{ContactState{}, prepared_system(a.to), {*a.rep}, std::nullopt, {}};
    tmp.state.cf = a.to;
    TransitionOptions to_opts;
    to_opts.certify = options_.certify;
    to_opts.seed = unsigned(options_.seed);
    const Node& back_to = nodes_[std::size_t(a.from)];
    a.outcome = find_transition(scene_, anchor(tmp, 0, float_cert), back_to.state.cf, to_opts, back_to.system.get());
  });
  st_.seconds_transitions += since(t_r);
  bool added = false;
  for (Attempt& a : attempts) {
    if (!a.rep || a.outcome.status != TransitionOutcome::Status::Valid) continue;
    if (nodes_.size() >= options_.max_states) {
      ++st_.states_over_cap;
      continue;
    }
    const int j = add_node(a.to, std::move(*a.rep), nodes_[std::size_t(a.from)].state.found_from_seed, false);
    added = true;
    // j -> i, a departure found from j's representative (counted as valid
    // when j's hypotheses are counted at its expansion); and i -> j, the
    // hypothesis that failed, now valid as its reverse.
    add_transition(j, a.from, 0, TransitionOutcome(a.outcome));
    --st_.geometrically_valid;  // (see expand: counted with j's hypotheses)
    const int departure_id = int(graph_.transitions.size()) - 1;
    if (a.failure.status == TransitionOutcome::Status::Rejected) --st_.rejected;
    else --st_.uncertified;
    failed_.erase({a.from, a.to});
    ++st_.found_by_reversal;
    ++st_.geometrically_valid;
    Transition t;
    t.id = int(graph_.transitions.size());
    t.from = a.from;
    t.to = j;
    const std::vector<ChangeAssignment> as = change_assignments(scene_, nodes_[std::size_t(a.from)].state.cf, a.to);
    for (const auto& c : as)
      if (c.direction == ChangeAssignment::Direction::Arrival) t.assignment = c;
    t.variant = "reversal of " + a.outcome.variant;
    t.from_representative = -1;
    t.reverse_of = departure_id;
    t.certified = options_.certify;
    for (auto it = graph_.transitions[std::size_t(departure_id)].samples.rbegin();
         it != graph_.transitions[std::size_t(departure_id)].samples.rend(); ++it)
      t.samples.push_back(*it);
    if (options_.on_outcome) {
      options_.on_outcome(nodes_[std::size_t(j)].state, nodes_[std::size_t(a.from)].state.cf, a.outcome);
      TransitionOutcome reversed;
      reversed.status = TransitionOutcome::Status::Valid;
      reversed.assignment = t.assignment;
      reversed.variant = t.variant;
      reversed.reason = "certified as the opposite departure (transition " + std::to_string(departure_id) + ") run backwards";
      options_.on_outcome(nodes_[std::size_t(a.from)].state, a.to, reversed);
    }
    graph_.transitions.push_back(std::move(t));
    nodes_[std::size_t(a.from)].reached.insert(a.to);
  }
  return added;
}

// Certified CF-compliant paths between each state's representatives (the
// states in parallel, each state's pairs in a fixed order, so the result is
// the same with any number of threads): representative b is joined to the
// first earlier one of another region a path reaches.
void GraphBuilder::join_regions() {
  const auto t_joins = Clock::now();
  std::vector<std::size_t> several;
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].reps.size() > 1) several.push_back(i);
  std::vector<std::uint64_t> attempts(several.size(), 0);
  parallel_for(several.size(), [&](std::size_t k) {
    Node& n = nodes_[several[k]];
    ContactState probe;  // regions so far
    for (std::size_t r = 1; r < n.reps.size(); ++r) probe.representatives.emplace_back();
    for (int b = 1; b < int(n.reps.size()); ++b) {
      for (int a = 0; a < b; ++a) {
        if (probe.region_of(a) == probe.region_of(b) || probe.regions()[std::size_t(probe.region_of(a))][0] != a) continue;
        ++attempts[k];
        ContactState::Join j{a, b, std::nullopt};
        if (options_.certify) {
          const JoinOutcome o = join_representatives(scene_, StateAnchor{&*n.reps[std::size_t(a)].certificate, n.system.get()},
                                                     StateAnchor{&*n.reps[std::size_t(b)].certificate, n.system.get()},
                                                     unsigned(options_.seed + std::uint64_t(b)));
          if (!o.joined) continue;
          j.witness = o.path;
        } else {
          // Float-only: the same route search, followed numerically (so
          // that its regions are the certified run's, without proofs).
          StateCertificate fa, fb;
          if (!join_representatives(scene_, anchor(n, a, fa), anchor(n, b, fb), unsigned(options_.seed + std::uint64_t(b)), 3,
                                    /*certify=*/false)
                   .joined)
            continue;
        }
        probe.joins.push_back(j);
        n.state.joins.push_back(std::move(j));
        break;
      }
    }
  });
  for (std::size_t k = 0; k < several.size(); ++k) {
    st_.join_attempts += attempts[k];
    st_.joins += nodes_[several[k]].state.joins.size();
  }
  st_.seconds_joins += since(t_joins);
}

ContactStateGraph GraphBuilder::finish() {
  compact_witnesses();
  for (auto& n : nodes_) {
    ContactState s = std::move(n.state);
    s.certificate = std::move(n.reps[0].certificate);
    s.vertices = s.certificate ? s.certificate->vertices_float : pairs(n.reps[0].q);
    for (std::size_t r = 1; r < n.reps.size(); ++r) {
      Representative rep;
      rep.vertices = n.reps[r].certificate ? n.reps[r].certificate->vertices_float : pairs(n.reps[r].q);
      rep.certificate = std::move(n.reps[r].certificate);
      s.representatives.push_back(std::move(rep));
    }
    graph_.states.push_back(std::move(s));
  }
  st_.states = graph_.states.size();
  st_.distinct_hypothesized = hypothesized_cfs_.size();
  st_.transitions = graph_.transitions.size();
  for (const auto& s : graph_.states) ++st_.states_by_cardinality[s.cf.cardinality()];
  st_.seconds_total = since(t_total_);
  return std::move(graph_);
}

ContactStateGraph GraphBuilder::run() {
  if (options_.farm && !options_.compact_witnesses)
    throw std::logic_error("generate_graph: a work farm needs compact_witnesses (its witnesses arrive as file text)");
  const auto t_seeds = Clock::now();
  // (A seed without a guess is searched for longer than the automatic seeds:
  // each candidate that fails the float check costs microseconds.)
  for (const auto& seed : parse_seeds(scene_)) try_seed(seed.cf, seed.spec->guess, false, CertifyOptions{}.max_candidates, seed.spec->place);
  st_.seconds_seeds += since(t_seeds);
  run_bfs();
  if (options_.auto_seeds) auto_seeds();
  // New states from reversed arrivals are expanded in turn (a few rounds:
  // each adds states only where the last one found some).
  for (int round = 0; round < 4 && options_.reverse_arrivals && reverse_arrivals(); ++round) run_bfs();
  reverse_pass();
  join_regions();
  return finish();
}

}  // namespace

ContactStateGraph generate_graph(const Scene& scene, const GenerateOptions& options) {
  return GraphBuilder(scene, options).run();
}

}  // namespace csgen
