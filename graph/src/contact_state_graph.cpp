#include "csgen/graph/contact_state_graph.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "csgen/kernel/predicate_stats.h"
#include "csgen/motion/tracking.h"
#include "csgen/topology/hypotheses.h"

namespace csgen {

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

// A state's certified anchor, kept with its system for transitions.
struct Node {
  ContactState state;
  std::optional<ConstraintSystem> system;
};

// Float-only: a stand-in anchor holding the float configuration (never
// certified; the search only tracks numerically from it).
StateAnchor anchor_of(const Node& n, StateCertificate& float_cert) {
  if (n.state.certificate) return StateAnchor{&*n.state.certificate, &*n.system};
  float_cert.kind = StateCertificate::Kind::Exact;
  float_cert.cf = n.state.cf;
  for (const auto& v : n.state.vertices) {
    float_cert.exact_vertices.push_back({rational_from_double(v[0]), rational_from_double(v[1])});
  }
  return StateAnchor{&float_cert, &*n.system};
}

// The result of checking one hypothesis (possibly on a worker thread).
struct HypothesisResult {
  ContactFormation to;
  TransitionOutcome outcome;
  std::optional<StateCertificate> new_state;   // certified mode: the reached state's own certificate
  std::optional<std::vector<double>> new_float;  // float-only mode
  std::string new_state_failure;
  double seconds_states = 0;
};

}  // namespace

ContactStateGraph generate_graph(const Scene& scene, const GenerateOptions& options) {
  const auto t_total = Clock::now();
  ContactStateGraph g{scene, options.certify, {}, {}, {}};
  GraphStats& st = g.stats;
  std::vector<Node> nodes;
  std::deque<int> frontier;
  std::mutex stats_mutex;
  std::size_t checked = 0;

  auto add_state = [&](const ContactFormation& cf, std::optional<StateCertificate> cert,
                       std::vector<std::array<double, 2>> vertices, int seed_index, bool is_seed) {
    Node n;
    n.state.id = int(nodes.size());
    n.state.cf = cf;
    n.system.emplace(scene, cf);
    n.state.dimension = n.system->dimension();
    n.state.seed = is_seed;
    n.state.found_from_seed = seed_index;
    n.state.vertices = cert ? cert->vertices_float : std::move(vertices);
    n.state.certificate = std::move(cert);
    nodes.push_back(std::move(n));
    frontier.push_back(int(nodes.size()) - 1);
    if (seed_index >= 0) ++st.seeds[std::size_t(seed_index)].states_contributed;
    return int(nodes.size()) - 1;
  };
  auto find_node = [&](const ContactFormation& cf) {
    for (const auto& n : nodes)
      if (n.state.cf == cf) return n.state.id;
    return -1;
  };

  // Seeds: certify (or, float-only, snap) each and start from it.
  auto try_seed = [&](const ContactFormation& cf, std::optional<std::vector<std::array<double, 2>>> guess, bool automatic,
                      int budget) {
    GraphStats::SeedInfo info;
    info.cf = to_string(cf);
    info.automatic = automatic;
    const int existing = find_node(cf);
    CertifyOptions co;
    co.guess = std::move(guess);
    co.seed = options.seed;
    co.max_candidates = budget;
    const int seed_index = int(st.seeds.size());
    if (existing >= 0) {
      nodes[std::size_t(existing)].state.seed = true;
      info.certified = true;
      info.reason = "already a state";
      st.seeds.push_back(info);
      return;
    }
    if (options.certify) {
      CertifyResult r = certify_state(scene, cf, co);
      info.certified = r.certified;
      info.reason = r.certified ? "" : r.reason;
      st.seeds.push_back(info);
      if (r.certified) add_state(cf, std::move(r.certificate), {}, seed_index, true);
    } else {
      std::optional<std::vector<double>> q = find_float_state(scene, cf, co);
      info.certified = q.has_value();
      info.reason = q ? "" : "no configuration found";
      st.seeds.push_back(info);
      if (q) add_state(cf, std::nullopt, pairs(*q), seed_index, true);
    }
  };

  auto add_transition = [&](int from, int to, const TransitionOutcome& o) {
    if (o.status == TransitionOutcome::Status::Valid) {
      ++st.geometrically_valid;
      ++st.found_by_variant[o.variant];
    }
    Transition t;
    t.id = int(g.transitions.size());
    t.from = from;
    t.to = to;
    t.assignment = *o.assignment;
    t.variant = o.variant;
    t.witness = o.path;
    t.certified = options.certify && o.status == TransitionOutcome::Status::Valid;
    // A handful of configurations along the path for drawing (the last is
    // the path's end).
    const std::size_t count = o.samples.size();
    for (std::size_t k = 0; k < 12 && count > 0; ++k) t.samples.push_back(o.samples[k * (count - 1) / 11]);
    g.transitions.push_back(std::move(t));
  };
  std::set<ContactFormation> hypothesized_cfs;
  // Hypotheses whose search failed (not as mixed), for the reverse pass.
  std::map<std::pair<int, ContactFormation>, TransitionOutcome::Status> failed;

  // BFS, one state's hypotheses checked in parallel, merged in order.
  auto expand = [&](int id) {
    Node& node = nodes[std::size_t(id)];
    const auto t_h = Clock::now();
    HypothesisReport h = hypothesize(scene, node.state.cf);
    st.seconds_hypothesize += since(t_h);
    st.raw_combinations += h.raw_assignments;
    st.candidates += h.candidates;
    for (std::size_t r = 0; r < 10; ++r) st.rule_pruned[r] += h.removed_by_rule[r];
    st.hypothesized += h.hypotheses.size();
    hypothesized_cfs.insert(h.hypotheses.begin(), h.hypotheses.end());

    std::vector<HypothesisResult> results(h.hypotheses.size());
    std::atomic<std::size_t> next{0};
    const Node* from = &node;
    TransitionOptions to_opts;
    to_opts.certify = options.certify;
    to_opts.seed = unsigned(options.seed);
    auto work = [&]() {
      // Each worker counts in its own thread-local stats and merges them at the end.
      krawczyk_stats() = {};
      transition_stats() = {};
      for (std::size_t k = next++; k < results.size(); k = next++) {
        HypothesisResult& res = results[k];
        res.to = h.hypotheses[k];
        StateCertificate float_cert;
        res.outcome = find_transition(scene, anchor_of(*from, float_cert), res.to, to_opts);
        if (res.outcome.status != TransitionOutcome::Status::Valid) continue;
        const auto t_s = Clock::now();
        // The new state's representative: a CF-compliant walk from the
        // path's endpoint (which lies just past the CF's boundary) to a
        // typical configuration of the CF, then its own certificate.
        ConstraintSystem sys_j(scene, res.to);
        const double size = scene_size(scene);
        std::vector<double> typical = random_walk(scene, sys_j, res.outcome.endpoint_float, size, 6, 0.03,
                                                  unsigned(options.seed) * 104729u + unsigned(k));
        if (options.certify) {
          CertifyResult c = certify_near(scene, sys_j, typical, true, 256, true);
          if (!c.certified) c = certify_near(scene, sys_j, res.outcome.endpoint_float, true, 256, true);
          if (c.certified) res.new_state = std::move(c.certificate);
          else res.new_state_failure = c.reason;
        } else {
          res.new_float = typical;
        }
        res.seconds_states = since(t_s);
      }
      std::lock_guard<std::mutex> lock(stats_mutex);
      st.krawczyk.merge(krawczyk_stats());
      st.search.merge(transition_stats());
    };
    const auto t_t = Clock::now();
    const int threads = std::max(1, std::min<int>(options.threads, int(results.size())));
    if (threads <= 1) {
      work();
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) pool.emplace_back(work);
      for (auto& th : pool) th.join();
    }
    st.seconds_transitions += since(t_t);
    // Merge in hypothesis order (deterministic whatever the thread count).
    for (auto& res : results) {
      ++checked;
      const TransitionOutcome& o = res.outcome;
      if (options.on_outcome) options.on_outcome(nodes[std::size_t(id)].state, res.to, o);
      st.seconds_states += res.seconds_states;
      if (o.status == TransitionOutcome::Status::Rejected) {
        ++st.rejected;
        if (o.reason.find("passes through another CF") != std::string::npos) {
          ++st.mixed;
        } else {
          failed[{id, res.to}] = o.status;
        }
        continue;
      }
      if (o.status == TransitionOutcome::Status::Uncertified) {
        ++st.uncertified;
        if (!options.keep_uncertified) {
          failed[{id, res.to}] = o.status;
          continue;
        }
      }
      int to = find_node(res.to);
      if (to < 0) {
        if (options.certify && !res.new_state) {
          ++st.state_certificate_failed;
          continue;
        }
        if (nodes.size() >= options.max_states) continue;
        to = add_state(res.to, res.new_state, res.new_float ? pairs(*res.new_float) : std::vector<std::array<double, 2>>{},
                       nodes[std::size_t(id)].state.found_from_seed, false);
      }
      add_transition(id, to, o);
    }
  };

  const auto t_seeds = Clock::now();
  for (const auto& seed : parse_seeds(scene)) try_seed(seed.cf, seed.spec->guess, false, 400);
  st.seconds_seeds += since(t_seeds);
  auto run_bfs = [&]() {
    while (!frontier.empty()) {
      const int id = frontier.front();
      frontier.pop_front();
      expand(id);
      if (options.progress) {
        options.progress({nodes.size(), frontier.size(), checked, since(t_total)});
      }
    }
  };
  run_bfs();
  if (options.auto_seeds) {
    // Every CF of the highest cardinality found that survives the rules
    // (single PCs when the scene has no seeds, or none was certified).
    std::size_t k = 1;
    for (const auto& n : nodes) k = std::max(k, n.state.cf.cardinality());
    std::vector<PrincipalContact> all;
    for (std::size_t i = 0; i < scene.polygon.size(); ++i) {
      for (int kind_a = 0; kind_a < 2; ++kind_a) {
        Element a = kind_a ? Element::vertex(int(i)) : Element::edge(int(i));
        for (std::size_t j = 0; j <= scene.chain.links(); ++j) all.push_back({a, Element::vertex(int(j))});
        for (std::size_t j = 0; j < scene.chain.links(); ++j) all.push_back({a, Element::edge(int(j))});
      }
    }
    RuleContext ctx(scene);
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
      const std::size_t before = st.seeds.size();
      try_seed(cf, std::nullopt, true, options.auto_seed_candidates);
      st.seconds_seeds += since(t_s);
      if (st.seeds.size() > before && !st.seeds.back().certified) st.seeds.pop_back();  // unrealizable: not a seed
      run_bfs();
    }
  }
  // The reverse pass: a motion x -> j that was found, whose reverse j -> x
  // was hypothesised from j but not found from j's representative, is
  // searched again starting where x -> j ended (see TransitionOptions::hints).
  {
    struct Retry {
      int from, to;
      std::vector<double> hint;
      TransitionOutcome outcome;
    };
    std::vector<Retry> retries;
    std::set<std::pair<int, int>> present;
    for (const auto& t : g.transitions) present.insert({t.from, t.to});
    for (const auto& t : g.transitions) {
      if (t.samples.empty() || present.count({t.to, t.from})) continue;
      auto it = failed.find({t.to, nodes[std::size_t(t.from)].state.cf});
      if (it == failed.end()) continue;
      retries.push_back({t.to, t.from, t.samples.back(), {}});
      present.insert({t.to, t.from});  // one retry per pair
    }
    const auto t_r = Clock::now();
    std::atomic<std::size_t> next{0};
    auto work = [&]() {
      krawczyk_stats() = {};
      transition_stats() = {};
      for (std::size_t k = next++; k < retries.size(); k = next++) {
        Retry& r = retries[k];
        TransitionOptions to_opts;
        to_opts.certify = options.certify;
        to_opts.seed = unsigned(options.seed);
        to_opts.hints = {r.hint};
        StateCertificate float_cert;
        r.outcome = find_transition(scene, anchor_of(nodes[std::size_t(r.from)], float_cert),
                                    nodes[std::size_t(r.to)].state.cf, to_opts);
      }
      std::lock_guard<std::mutex> lock(stats_mutex);
      st.krawczyk.merge(krawczyk_stats());
      st.search.merge(transition_stats());
    };
    const int threads = std::max(1, std::min<int>(options.threads, int(retries.size())));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    st.seconds_transitions += since(t_r);
    for (const auto& r : retries) {
      if (options.on_outcome) options.on_outcome(nodes[std::size_t(r.from)].state, nodes[std::size_t(r.to)].state.cf, r.outcome);
      if (r.outcome.status != TransitionOutcome::Status::Valid) continue;
      // Recounted: the hypothesis was counted as rejected or uncertified.
      const auto was = failed.at({r.from, nodes[std::size_t(r.to)].state.cf});
      if (was == TransitionOutcome::Status::Rejected) --st.rejected;
      else --st.uncertified;
      ++st.found_by_reverse_end;
      add_transition(r.from, r.to, r.outcome);
    }
  }
  for (auto& n : nodes) g.states.push_back(std::move(n.state));
  st.states = g.states.size();
  st.distinct_hypothesized = hypothesized_cfs.size();
  st.transitions = g.transitions.size();
  for (const auto& s : g.states) ++st.states_by_cardinality[s.cf.cardinality()];
  st.seconds_total = since(t_total);
  return g;
}

}  // namespace csgen
