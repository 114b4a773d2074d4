#pragma once
// Internal to motion/: the transition search's shared pieces. transition.cpp
// runs them; path_candidates.cpp builds candidate paths (slices along a path,
// arrival and departure segments); path_certification.cpp certifies them
// (path_certification.h); search_variants.cpp lists the search
// variants in the order they are tried (paper §V.B's wiggling, DESIGN §5's
// CF-compliant approaches). Not installed; include only from motion/src
// (and its white-box tests).

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "csgen/motion/tracking.h"
#include "csgen/motion/transition.h"

namespace csgen::transition_detail {

// A candidate path: its segments, and their numeric tracks once tracked.
struct PathCandidate {
  std::vector<PathSegment> segments;
  std::vector<TrackResult> tracks;
  std::string variant;
  // An arrival's numeric path end: its last segment's changing end is
  // checked there first (check_end_near), before the segments are tracked.
  std::vector<double> aimed_end = {};
};

// One hypothesis's search: state i, the CF sought, the assignment tried.
struct SearchContext {
  const Scene& scene;
  const StateAnchor& from;
  const ContactFormation& cf_i;
  const ContactFormation& cf_j;
  const ChangeAssignment& assignment;
  const TransitionOptions& options;
  const ConstraintSystem& sys_j;  // CF_j's (built once per search)
  double size;
  std::vector<double> q_start;
  // Arrivals: the changes whose progress rows drive the motion (indices into
  // assignment.changes; driving_changes). Departures: empty.
  std::vector<std::size_t> driving = {};
  // When not every change drives: the CF the driving changes alone give.
  std::optional<ContactFormation> driven_cf = {};
  // Each change's departure rows (departure_progress; empty for the changes
  // that gain a constraint), by change index, built with the context: every
  // variant family's prepared departure reads them.
  std::vector<DepartureProgress> departure_rows = {};

  // The incidence structure of CF_i or CF_j (segments hold one of them).
  const IncidenceStructure& incidences(const ContactFormation& cf) const {
    return cf == cf_i ? from.system->incidences() : sys_j.incidences();
  }
};

// A candidate path, built on demand.
// `build(why, level)` builds the path at subdivision `level` or finer (more
// segments follow the numeric path more closely and re-choose slices more
// often) and sets `level` to the one whose candidate tracked; a candidate
// that then fails certification is rebuilt one level finer, up to `levels`.
struct Attempt {
  std::string variant;
  std::function<std::optional<PathCandidate>(std::string&, std::size_t&)> build;
  std::size_t levels = 1;
};

// Built in path_candidates.cpp, used by the variants and the certification:
// state i's configuration as floats (its exact one, or its box's centre);
std::vector<double> start_configuration(const StateAnchor& from);
// the largest magnitude of a vector's entries;
double max_abs(const std::vector<double>& v);
// indices of `segments` + 1 points spread over 0..count-1;
std::vector<std::size_t> subsample(std::size_t count, std::size_t segments);
// a CF_i-compliant route from the start to a hint (nullopt: it leaves CF_i);
std::optional<std::vector<std::vector<double>>> compliant_route(const SearchContext& ctx, const std::vector<double>& hint);
// whether a numeric arrival path's end, corrected onto CF_j's equations,
// may be free: false, with the reason, when a box around it wider than the
// distance to any tracked end is certified not free (every candidate would
// fail at s = 1); counted in the variant's family as ended_not_free, off
// with TransitionOptions::reject_penetrating_ends;
bool arrival_end_is_free(const SearchContext& ctx, const std::string& variant, const std::vector<double>& end,
                         std::string& reason);
// the candidate's segments tracked one after another;
bool track_all(const SearchContext& ctx, PathCandidate& cand, std::string& reason);
// an arrival path through the numeric points (approach up to the residual's
// last maximum or `approach_until`, then the change), `segments` pieces;
std::optional<PathCandidate> arrival_candidate(const SearchContext& ctx, const std::vector<std::vector<double>>& path,
                                               std::size_t segments, const std::vector<ArrivalProgress>& progress,
                                               std::string& reason, bool starts_at_fold = false,
                                               std::size_t approach_until = 0);
// a departure after approach waypoints within CF_i, before the directions of
// its free progress rows are chosen: the approach segments (tracked once,
// when first needed) and the departure segment's rows held or moving;
struct PreparedDeparture {
  PathCandidate approach;
  std::vector<double> junction;  // the numeric approach's end, where the departure is aimed from
  bool approach_tracked = false, approach_ok = false;
  std::string approach_failure;
  std::vector<PathRow> equations, slices;  // of the departure segment, constant in s
  struct Progress {
    QuadraticPolynomial phi;
    Rational start;
    int direction;  // 0: either way (a free sign row)
    std::string label;
    double gradient;  // |grad phi| at the junction
    // Where the row moves to, start + the departure step (rational), going
    // down ([0]) and up ([1]): computed once, read by every sign choice.
    std::array<Rational, 2> moved_to;
  };
  std::vector<Progress> progress;
};
std::optional<PreparedDeparture> prepare_departure(const SearchContext& ctx, const std::vector<std::vector<double>>& approach,
                                                   std::string& reason);
// the departure with its free rows moved by `signs`, tracked after the approach.
bool track_departure(const SearchContext& ctx, PreparedDeparture& prep, const std::vector<int>& signs, PathCandidate& out,
                     std::string& reason);
// how many departure rows may move either way;
int free_sign_rows(const SearchContext& ctx);
// a change's departure rows, from the context (built with it).
const DepartureProgress& departure_rows_of(const SearchContext& ctx, std::size_t change);
// a float as the exact rational it is;
Rational exact(double v);
// the coordinate q_v as a polynomial.
QuadraticPolynomial coordinate(int v);

// Slice rows f_m(q) = value_m along a path (coordinates, or other functions
// after a switch).
struct SliceSet {
  std::vector<QuadraticPolynomial> f;
  std::vector<std::string> label;
  std::vector<Rational> value;
  std::size_t size() const { return f.size(); }
};
// The slices a path from state i starts with: its certificate's own (box),
// or well-conditioned coordinates at its exact configuration.
SliceSet initial_slices(const SearchContext& ctx);
// Segments through the waypoints within CF_i, slices re-chosen per segment;
// the first `fixed` rows of `current` stay (progress rows), taking
// `final_values` at the last waypoint when given (an arrival's targets).
bool follow_waypoints(const SearchContext& ctx, SliceSet& current, std::size_t fixed, const std::vector<double>& from,
                      const std::vector<std::vector<double>>& waypoints, const std::vector<Rational>* final_values,
                      PathSegment::Kind kind, std::vector<PathSegment>& out, std::string& reason);
// Segments at configuration q switching `current` to the functions of
// `target` (a function may change sign to keep the system's orientation).
bool switch_slices(const SearchContext& ctx, SliceSet& current, const SliceSet& target, const std::vector<double>& q,
                   std::vector<PathSegment>& out);
// A segment within CF_i holding its equations (no slice rows yet).
PathSegment base_segment(const SearchContext& ctx, PathSegment::Kind kind);

// In search_variants.cpp: the variants for an arrival / a departure, in order.
std::vector<Attempt> arrival_attempts(const SearchContext& ctx);
std::vector<Attempt> departure_attempts(const SearchContext& ctx);

}  // namespace csgen::transition_detail
