#include "csgen/kernel/scene.h"

#include <algorithm>
#include <optional>

#include "csgen/kernel/input_error.h"
#include "csgen/kernel/interval.h"
#include "csgen/kernel/mpfi_interval.h"

namespace csgen {
namespace {

int exact_sign(const Rational& q) { return sgn(q); }

std::string point_text(const ExactPoint& p) {
  return "(" + to_exact_string(p.x) + ", " + to_exact_string(p.y) + ")";
}

// Closed segments [p, q] and [r, s] share a point (exact).
bool closed_segments_meet(const ExactPoint& p, const ExactPoint& q, const ExactPoint& r, const ExactPoint& s) {
  int o1 = exact_sign(orientation_det(p, q, r)), o2 = exact_sign(orientation_det(p, q, s));
  int o3 = exact_sign(orientation_det(r, s, p)), o4 = exact_sign(orientation_det(r, s, q));
  if (o1 * o2 > 0 || o3 * o4 > 0) return false;
  if (o1 == 0 && o2 == 0) {  // collinear: some endpoint lies in the other segment
    auto on = [](const ExactPoint& x, const ExactPoint& a, const ExactPoint& b) {
      return exact_sign(dot_det(x, a, b)) <= 0;
    };
    return on(r, p, q) || on(s, p, q) || on(p, r, s) || on(q, r, s);
  }
  return true;
}

}  // namespace

Polygon::Polygon(std::vector<ExactPoint> vertices, const std::string& file, const std::string& place)
    : vertices_(std::move(vertices)) {
  const std::size_t m = vertices_.size();
  const std::string vplace = place + ".vertices";
  if (m < 3) {
    throw InputError(file, vplace, "a polygon needs at least 3 vertices, got " + std::to_string(m));
  }
  // Repeated vertices: sorted by position, equal ones are neighbours; the
  // first repetition in the user's numbering is named (O(m log m)).
  {
    std::vector<std::size_t> order(m);
    for (std::size_t i = 0; i < m; ++i) order[i] = i;
    auto less = [&](std::size_t a, std::size_t b) {
      const ExactPoint &p = vertices_[a], &q = vertices_[b];
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    std::optional<std::pair<std::size_t, std::size_t>> first;  // (i, j), i < j, the smallest such pair
    for (std::size_t k = 0; k + 1 < m; ++k) {
      const std::size_t a = order[k], b = order[k + 1];
      if (vertices_[a] != vertices_[b]) continue;
      if (k > 0 && vertices_[order[k - 1]] == vertices_[a]) continue;  // not the group's first two
      if (!first || std::pair{a, b} < *first) first = std::pair{a, b};
    }
    if (first) {
      throw InputError(file, vplace + "[" + std::to_string(first->second) + "]",
                       "repeats vertex v" + std::to_string(first->first) + " " + point_text(vertices_[first->first]));
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (sgn(orientation_det(vertex(prev(i)), vertex(i), vertex(next(i)))) == 0) {
      throw InputError(file, vplace + "[" + std::to_string(i) + "]",
                       "vertices v" + std::to_string(prev(i)) + ", v" + std::to_string(i) + ", v" +
                           std::to_string(next(i)) + " are collinear (three consecutive collinear vertices)");
    }
  }
  for (const auto& p : vertices_) {
    Interval x = to_interval(p.x), y = to_interval(p.y);
    bounds_.push_back({x.inf(), x.sup(), y.inf(), y.sup()});
  }
  // Simplicity: non-adjacent edges must not meet. A sweep over the edges'
  // double bounding boxes (outward-rounded enclosures of the exact ones, so
  // boxes apart means edges apart) leaves the exact test to the pairs whose
  // boxes overlap; the first such pair in the user's numbering is named.
  {
    struct EdgeBox {
      double xlo, xhi, ylo, yhi;
      std::size_t edge;
    };
    std::vector<EdgeBox> boxes;
    for (std::size_t i = 0; i < m; ++i) {
      const auto &a = bounds_[i], &b = bounds_[next(i)];
      boxes.push_back({std::min(a[0], b[0]), std::max(a[1], b[1]), std::min(a[2], b[2]), std::max(a[3], b[3]), i});
    }
    std::sort(boxes.begin(), boxes.end(), [](const EdgeBox& a, const EdgeBox& b) { return a.xlo < b.xlo; });
    std::optional<std::pair<std::size_t, std::size_t>> first;
    for (std::size_t k = 0; k < m; ++k) {
      for (std::size_t l = k + 1; l < m && boxes[l].xlo <= boxes[k].xhi; ++l) {
        if (boxes[l].ylo > boxes[k].yhi || boxes[k].ylo > boxes[l].yhi) continue;
        const std::size_t i = std::min(boxes[k].edge, boxes[l].edge), j = std::max(boxes[k].edge, boxes[l].edge);
        if (j == i + 1 || (i == 0 && j == m - 1)) continue;  // adjacent edges share a vertex
        if (first && std::pair{i, j} >= *first) continue;
        if (closed_segments_meet(vertex(i), vertex(i + 1), vertex(j), vertex(j + 1))) first = std::pair{i, j};
      }
    }
    if (first) {
      throw InputError(file, place,
                       "edges e" + std::to_string(first->first) + " and e" + std::to_string(first->second) +
                           " intersect (the polygon must be simple)");
    }
  }
  Rational twice_area = 0;
  for (std::size_t i = 0; i < m; ++i) {
    twice_area += vertex(i).x * vertex(i + 1).y - vertex(i + 1).x * vertex(i).y;
  }
  orientation_ = sgn(twice_area) > 0 ? 1 : -1;
  convex_.resize(m);
  all_convex_ = true;
  for (std::size_t i = 0; i < m; ++i) {
    convex_[i] = sgn(orientation_det(vertex(prev(i)), vertex(i), vertex(next(i)))) == orientation_;
    all_convex_ = all_convex_ && convex_[i];
  }
}

Rational Polygon::edge_length_squared(std::size_t i) const { return squared_distance(vertex(i), vertex(i + 1)); }

Chain::Chain(std::vector<Rational> lengths, std::vector<JointLimit> limits, const std::string& file,
             const std::string& place)
    : lengths_(std::move(lengths)), limits_(std::move(limits)) {
  if (lengths_.empty()) throw InputError(file, place + ".links", "a chain needs at least one link");
  for (std::size_t k = 0; k < lengths_.size(); ++k) {
    if (sgn(lengths_[k]) <= 0) {
      throw InputError(file, place + ".links[" + std::to_string(k) + "]",
                       "link length must be positive, got " + to_exact_string(lengths_[k]));
    }
    lengths_squared_.push_back(lengths_[k] * lengths_[k]);
  }
  if (!limits_.empty() && limits_.size() != lengths_.size() - 1) {
    throw InputError(file, place + ".joint_limits_deg",
                     "expected " + std::to_string(lengths_.size() - 1) + " joint limits (one per joint v1..v" +
                         std::to_string(lengths_.size() - 1) + "), got " + std::to_string(limits_.size()));
  }
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    const JointLimit& l = limits_[j];
    std::string where = place + ".joint_limits_deg[" + std::to_string(j) + "]";
    if (l.lo_deg <= -180 || l.hi_deg >= 180) {
      throw InputError(file, where, "joint limits must lie inside (-180, 180) degrees");
    }
    if (l.lo_deg >= l.hi_deg) {
      throw InputError(file, where, "lower limit must be below upper limit");
    }
    for (const Rational& degrees : {l.lo_deg, l.hi_deg}) {
      // L / 2 lies in (-90, 90) degrees: tan is finite and increasing there.
      const MpfiInterval::Precision prec = 128;
      const MpfiInterval half = MpfiInterval(degrees, prec) * MpfiInterval::pi(prec) / MpfiInterval(Rational(360), prec);
      const MpfiInterval t = tan(half);
      limit_half_tangents_.push_back({t.lower(), t.upper()});
    }
  }
}

}  // namespace csgen
