// The transition search (find_transition): for each keep/change/remove
// assignment, the variants of search_variants.cpp in order, each candidate
// built (path_candidates.cpp), tracked and certified (path_certification.cpp);
// the first certified path is the witness. Also the search's statistics.

#include "csgen/motion/transition.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <stdexcept>
#include <array>
#include <functional>
#include <map>

#include "csgen/motion/newton.h"
#include "csgen/motion/tracking.h"
#include "csgen/topology/unrealizable.h"
#include "path_certification.h"

namespace csgen {

std::string to_string(TransitionOutcome::Status s) {
  switch (s) {
    case TransitionOutcome::Status::Valid: return "valid";
    case TransitionOutcome::Status::Rejected: return "rejected";
    case TransitionOutcome::Status::Uncertified: return "uncertified";
  }
  return "?";
}

std::string variant_family(const std::string& variant) {
  std::string f = variant.substr(0, variant.find(" signs "));
  if (f.rfind("reverse-end", 0) == 0) f = "reverse-end";
  return f;
}

void TransitionStats::merge(const TransitionStats& o) {
  for (const auto& [k, v] : o.found_by_variant) found_by_variant[k] += v;
  for (const auto& [k, v] : o.variants) {
    VariantTally& t = variants[k];
    t.tried += v.tried;
    t.tracked += v.tracked;
    t.valid += v.valid;
    t.ended_not_free += v.ended_not_free;
    t.failed_before_tracking += v.failed_before_tracking;
    t.seconds += v.seconds;
  }
  mixed += o.mixed;
  rejected += o.rejected;
  seconds_search += o.seconds_search;
  seconds_certify += o.seconds_certify;
  pieces += o.pieces;
  segments += o.segments;
  uncertified += o.uncertified;
  valid += o.valid;
}

TransitionStats& transition_stats() {
  thread_local TransitionStats s;
  return s;
}


using namespace transition_detail;

namespace {

std::optional<TransitionOutcome> certify_attempt(const SearchContext& ctx, Attempt& attempt, std::size_t& level,
                                                 VariantTally& tally, std::string& why,
                                                 std::optional<PathCandidate>& failed_path);

// One search variant: build and track its candidate path; certify it
// (certified mode), rebuilding it finer when that fails. nullopt when nothing
// tracked (`why` says what stopped it); else a valid or uncertified outcome
// (the first failure's, its path in `failed_path`). Tallied per variant family.
// CSGEN_DEBUG_VARIANTS set: each hypothesis and each candidate build (its
// microseconds and how it ended) on stderr.
bool debug_variants() {
  static const bool on = std::getenv("CSGEN_DEBUG_VARIANTS") != nullptr;
  return on;
}

std::optional<TransitionOutcome> run_attempt(const SearchContext& ctx, Attempt& attempt, std::string& why,
                                             std::optional<PathCandidate>& failed_path) {
  VariantTally& tally = transition_stats().variants[variant_family(attempt.variant)];
  ++tally.tried;
  std::optional<TransitionOutcome> failed;  // the first candidate that tracked but did not certify
  for (std::size_t level = 0; level < attempt.levels; ++level) {
    std::optional<PathCandidate> path;
    std::optional<TransitionOutcome> o = certify_attempt(ctx, attempt, level, tally, why, path);
    if (!o) break;
    if (o->status == TransitionOutcome::Status::Valid) return o;
    // Only a failed Krawczyk test (a singular point of the slices, which a
    // finer subdivision re-chooses) is worth a rebuild: a grazing contact
    // stays grazing (measured: retrying those cost 30 % of the paper run).
    const bool singular = o->reason.find("parametric Krawczyk failed") != std::string::npos;
    if (!failed) {
      failed = std::move(o);
      failed_path = std::move(path);
    }
    if (!singular) break;
  }
  if (debug_variants() && failed) std::fprintf(stderr, "  variant %s: %s\n", attempt.variant.c_str(), failed->reason.c_str());
  return failed;
}

// One build (from subdivision `level` on), track and certification.
std::optional<TransitionOutcome> certify_attempt(const SearchContext& ctx, Attempt& attempt, std::size_t& level,
                                                 VariantTally& tally, std::string& why,
                                                 std::optional<PathCandidate>& failed_path) {
  TransitionStats& stats = transition_stats();
  const auto t_search = std::chrono::steady_clock::now();
  std::optional<PathCandidate> cand = attempt.build(why, level);
  const double searched = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_search).count();
  stats.seconds_search += searched;
  tally.seconds += searched;
  if (debug_variants()) std::fprintf(stderr, "  variant %s (level %zu) %.1f: %s\n", attempt.variant.c_str(), level, searched * 1e6, cand ? "tracked" : why.c_str());
  if (!cand) return std::nullopt;
  ++tally.tracked;
  TransitionOutcome o;
  o.assignment = ctx.assignment;
  o.variant = cand->variant;
  o.endpoint_float = cand->tracks.back().q.back();
  for (const auto& tr : cand->tracks)
    for (const auto& q : tr.q) o.samples.push_back(q);
  if (!ctx.options.certify) {
    ++tally.valid;
    o.status = TransitionOutcome::Status::Valid;
    o.reason = "numeric motion found (float-only, not certified)";
    return o;
  }
  const auto t_cert = std::chrono::steady_clock::now();
  CertifyPathResult cp = certify_path(ctx.scene, ctx.from, ctx.sys_j, *cand, kSearchDepth);
  const double certified = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cert).count();
  stats.seconds_certify += certified;
  tally.seconds += certified;
  stats.pieces += cp.pieces;
  stats.segments += long(cand->segments.size());
  o.pieces = cp.pieces;
  o.mpfi_pieces = cp.mpfi_pieces;
  if (cp.ok) {
    ++tally.valid;
    o.status = TransitionOutcome::Status::Valid;
    o.reason = "certified witness path (" + attempt.variant + ")";
    cp.path.samples = drawing_samples(cp.path);
    o.path = std::move(cp.path);
    return o;
  }
  o.status = TransitionOutcome::Status::Uncertified;
  o.reason = "numeric motion found (" + attempt.variant + "), certification failed: " + cp.reason;
  failed_path = std::move(cand);
  return o;
}

// The uncertified outcome's path once more with pieces down to
// kGrazingDepth, when what failed was an undecided predicate.
bool certify_grazing(const Scene& scene, const StateAnchor& from, const ConstraintSystem& sys_j, const PathCandidate& path,
                     TransitionOutcome& o) {
  if (o.reason.find("undecided:") == std::string::npos) return false;
  TransitionStats& stats = transition_stats();
  const auto t_cert = std::chrono::steady_clock::now();
  CertifyPathResult cp = certify_path(scene, from, sys_j, path, kGrazingDepth);
  const double certified = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cert).count();
  stats.seconds_certify += certified;
  stats.pieces += cp.pieces;
  VariantTally& tally = stats.variants[variant_family(o.variant)];
  tally.seconds += certified;
  if (!cp.ok) return false;
  ++tally.valid;
  o.status = TransitionOutcome::Status::Valid;
  o.reason = "certified witness path (" + o.variant + ", pieces down to 2^-" + std::to_string(kGrazingDepth) + ")";
  o.pieces = cp.pieces;
  o.mpfi_pieces = cp.mpfi_pieces;
  cp.path.samples = drawing_samples(cp.path);
  o.path = std::move(cp.path);
  return true;
}

}  // namespace

std::vector<std::vector<double>> drawing_samples(const WitnessPath& path, std::size_t count) {
  std::vector<const Tube*> tubes;
  for (const auto& seg : path.segments)
    for (const auto& piece : seg.pieces) tubes.push_back(&piece.tube);
  std::vector<std::vector<double>> out;
  if (tubes.empty() || count < 2) return out;
  // Spread evenly over the pieces (x in [0, P] pieces), each on its piece's
  // centre line c + (s - s_mid) t: from the path's start to its end.
  const double P = double(tubes.size());
  for (std::size_t k = 0; k < count; ++k) {
    const double x = P * double(k) / double(count - 1);
    const std::size_t i = std::min(tubes.size() - 1, std::size_t(x));
    const Tube& tube = *tubes[i];
    const double s = tube.s_lo + (x - double(i)) * (tube.s_hi - tube.s_lo);
    std::vector<double> q = tube.centre;
    for (std::size_t v = 0; v < q.size(); ++v) {
      q[v] += (s - tube.s_mid()) * tube.tangent[v];
      // (the decimal on a grid of at most half the radius: within a quarter of it)
      q[v] = round_to_decimal(q[v], decimal_places_for_grid(tube.radius[v] / 2)).value_or(q[v]);
    }
    out.push_back(std::move(q));
  }
  return out;
}

TransitionOutcome find_transition(const Scene& scene, const StateAnchor& from, const ContactFormation& to_cf,
                                  const TransitionOptions& options, const ConstraintSystem* to_system) {
  if (to_system && !(to_system->cf() == to_cf))
    throw std::invalid_argument("find_transition: the given system is " + to_string(to_system->cf()) + "'s, not " +
                                to_string(to_cf) + "'s");
  const auto t0 = std::chrono::steady_clock::now();
  TransitionOutcome out;
  auto finish = [&](TransitionOutcome o) {
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    TransitionStats& st = transition_stats();
    if (o.status == TransitionOutcome::Status::Valid) {
      ++st.valid;
      ++st.found_by_variant[o.variant];
    } else if (o.status == TransitionOutcome::Status::Uncertified) {
      ++st.uncertified;
    } else {
      ++st.rejected;
    }
    return o;
  };
  const ContactFormation& cf_i = from.system->cf();
  std::vector<ChangeAssignment> assignments = change_assignments(scene, cf_i, to_cf);
  if (assignments.empty()) {
    out.reason = to_string(to_cf) + " is not obtained from " + to_string(cf_i) + " by keep/change/remove";
    out.rejection = TransitionOutcome::Rejection::NotFound;
    return finish(out);
  }
  // No search where no free configuration has CF_j (an exact argument from
  // the CF alone, topology/unrealizable.h): rejected as a search that found
  // nothing would be, without one. (Assignments of one hypothesis share their
  // direction, so this never hides a "mixed" rejection.)
  const bool all_mixed = std::all_of(assignments.begin(), assignments.end(), [](const ChangeAssignment& a) {
    return a.direction == ChangeAssignment::Direction::Mixed;
  });
  if (!all_mixed && options.reject_unrealizable) {
    if (std::optional<std::string> why = unrealizable(RuleContext(scene), to_cf)) {
      out.reason = "no motion: no free configuration has " + to_string(to_cf) + " (" + *why + ")";
      out.rejection = TransitionOutcome::Rejection::Unrealizable;
      out.assignment = assignments[0];
      return finish(out);
    }
  }
  std::optional<TransitionOutcome> uncertified;
  std::optional<PathCandidate> uncertified_path;
  std::string rejection;  // mixed if any assignment is, else the first why no motion was found
  bool rejection_mixed = false;
  std::optional<ConstraintSystem> own_sys_j;
  if (!to_system) own_sys_j.emplace(scene, to_cf);
  const ConstraintSystem& sys_j = to_system ? *to_system : *own_sys_j;
  if (debug_variants()) std::fprintf(stderr, "hypothesis %s -> %s\n", to_string(cf_i).c_str(), to_string(to_cf).c_str());
  for (const auto& a : assignments) {
    if (a.direction == ChangeAssignment::Direction::Mixed) {
      ++transition_stats().mixed;
      rejection = "mixes changes that gain and lose constraints: the motion passes through another CF";
      rejection_mixed = true;  // (the reason whatever the other assignments found)
      continue;
    }
    SearchContext ctx{scene, from, cf_i, to_cf, a, options, sys_j, scene_size(scene), start_configuration(from)};
    for (const auto& c : a.changes) ctx.departure_rows.push_back(c.down() ? departure_progress(scene, c) : DepartureProgress{});
    if (a.direction == ChangeAssignment::Direction::Arrival) {
      std::string why;
      std::optional<std::vector<std::size_t>> driving = driving_changes(scene, *from.system, sys_j, a, why);
      if (!driving) {
        if (rejection.empty()) rejection = "no motion found; " + why;
        continue;
      }
      if (int(driving->size()) < a.ups()) ctx.driven_cf = with_changes(a, *driving);
      ctx.driving = std::move(*driving);
      // A manifold of dimension d can meet at most d independent new
      // constraints: with fewer dimensions than driving changes no variant
      // can arrive (each would find it out at its first step; measured on
      // the paper's example: 587 builds).
      if (from.system->dimension() < int(ctx.driving.size())) {
        if (rejection.empty())
          rejection = "no motion found; CF_i's manifold has " + std::to_string(from.system->dimension()) +
                      " dimensions, fewer than the " + std::to_string(ctx.driving.size()) + " independent changes";
        continue;
      }
    }
    // Candidate paths in the search order; each that tracks numerically is
    // certified, and the first certified one is the witness (one that fails
    // certification is kept as the uncertified outcome, and the search goes on).
    std::vector<Attempt> attempts =
        a.direction == ChangeAssignment::Direction::Arrival ? arrival_attempts(ctx) : departure_attempts(ctx);
    std::string first_reason;
    for (auto& attempt : attempts) {
      std::string why;
      std::optional<PathCandidate> path;
      std::optional<TransitionOutcome> o = run_attempt(ctx, attempt, why, path);
      if (!o) {
        if (first_reason.empty()) first_reason = attempt.variant + ": " + why;
        continue;
      }
      if (o->status == TransitionOutcome::Status::Valid) return finish(*o);
      if (!uncertified) {
        uncertified = std::move(*o);
        uncertified_path = std::move(path);
      }
    }
    if (rejection.empty()) rejection = "no motion found; " + first_reason;
  }
  if (uncertified) {
    if (uncertified_path) certify_grazing(scene, from, sys_j, *uncertified_path, *uncertified);
    return finish(*uncertified);
  }
  out.status = TransitionOutcome::Status::Rejected;
  out.reason = rejection;
  out.rejection = rejection_mixed ? TransitionOutcome::Rejection::Mixed : TransitionOutcome::Rejection::NotFound;
  if (!assignments.empty()) out.assignment = assignments[0];
  return finish(out);
}

}  // namespace csgen
