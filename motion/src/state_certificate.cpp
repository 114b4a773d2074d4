#include "csgen/motion/state_certificate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <cctype>
#include <random>
#include <cstdio>
#include <cstdlib>

#include "csgen/motion/newton.h"
#include "csgen/motion/tracking.h"

namespace csgen {

double StateCertificate::box_radius() const { return kind == Kind::Exact ? 0.0 : to_double(box.max_radius()); }

std::vector<double> flatten(const std::vector<std::array<double, 2>>& vertices) {
  std::vector<double> q;
  for (const auto& v : vertices) {
    q.push_back(v[0]);
    q.push_back(v[1]);
  }
  return q;
}

Rational approximate_rational(double v, double tolerance) {
  // Continued-fraction convergents h/k of v until |h/k - v| <= tolerance.
  const Rational target = rational_from_double(v);
  mpz_class h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  Rational x = target;
  for (int step = 0; step < 64; ++step) {
    mpz_class a;
    mpz_fdiv_q(a.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
    mpz_class h2 = a * h1 + h0, k2 = a * k1 + k0;
    h0 = h1, h1 = h2, k0 = k1, k1 = k2;
    Rational approx(h1, k1);
    approx.canonicalize();
    if (abs(approx - target) <= rational_from_double(tolerance)) return approx;
    Rational frac = x - Rational(a);
    if (sgn(frac) == 0) break;
    x = 1 / frac;
  }
  return target;
}

namespace {

std::vector<QuadraticPolynomial> polys(const ConstraintSystem& sys) {
  std::vector<QuadraticPolynomial> out;
  for (const auto& e : sys.equations()) out.push_back(e.poly);
  return out;
}

std::vector<QuadraticPolynomial> rows(const SquareSystem& sq) { return sq.rows; }

CertifyResult failure(std::string reason) {
  CertifyResult r;
  r.reason = std::move(reason);
  return r;
}

// A rational unit vector close to angle phi (exact: from a rational half-angle tangent).
ExactPoint rational_direction(double phi, double tolerance) {
  // tan(phi/2) blows up near +-pi: use the opposite direction there.
  bool flip = std::fabs(phi) > M_PI / 2;
  double psi = flip ? (phi > 0 ? phi - M_PI : phi + M_PI) : phi;
  ExactPoint d = unit_from_half_tangent(approximate_rational(std::tan(psi / 2), tolerance));
  if (flip) d = {-d.x, -d.y};
  return d;
}

// Solves the 2-unknown linear system rows (a, b, c): a x + b y = c exactly,
// returning the solution closest to (x0, y0) (the whole plane, a line or a point).
std::optional<ExactPoint> solve_base(std::vector<std::array<Rational, 3>> eqs, const ExactPoint& near) {
  // Gaussian elimination to row echelon form.
  std::size_t rank = 0;
  for (int col = 0; col < 2 && rank < eqs.size(); ++col) {
    std::size_t piv = rank;
    while (piv < eqs.size() && sgn(eqs[piv][std::size_t(col)]) == 0) ++piv;
    if (piv == eqs.size()) continue;
    std::swap(eqs[rank], eqs[piv]);
    for (std::size_t r = 0; r < eqs.size(); ++r) {
      if (r == rank || sgn(eqs[r][std::size_t(col)]) == 0) continue;
      Rational f = eqs[r][std::size_t(col)] / eqs[rank][std::size_t(col)];
      for (int c = 0; c < 3; ++c) eqs[r][std::size_t(c)] -= f * eqs[rank][std::size_t(c)];
    }
    ++rank;
  }
  for (std::size_t r = rank; r < eqs.size(); ++r) {
    if (sgn(eqs[r][2]) != 0) return std::nullopt;  // inconsistent
  }
  if (rank == 0) return near;
  if (rank == 2) {
    // Rows reduced: each has one pivot column.
    ExactPoint p{};
    for (std::size_t r = 0; r < 2; ++r) {
      if (sgn(eqs[r][0]) != 0) p.x = eqs[r][2] / eqs[r][0];
      else p.y = eqs[r][2] / eqs[r][1];
    }
    return p;
  }
  // One line a x + b y = c: project `near` onto it.
  const Rational &a = eqs[0][0], &b = eqs[0][1], &c = eqs[0][2];
  Rational t = (a * near.x + b * near.y - c) / (a * a + b * b);
  return ExactPoint{near.x - t * a, near.y - t * b};
}

}  // namespace

std::optional<Configuration> find_exact_configuration(const Scene& scene, const ContactFormation& cf,
                                                      const std::vector<double>& q) {
  const Polygon& poly = scene.polygon;
  const Chain& chain = scene.chain;
  const std::size_t n = chain.links();
  for (double tol : {1e-3, 1e-6, 1e-9}) {
    std::vector<ExactPoint> dir(n);
    bool ok = true;
    for (std::size_t k = 0; k < n && ok; ++k) {
      const double dx = q[2 * k + 2] - q[2 * k], dy = q[2 * k + 3] - q[2 * k + 1];
      dir[k] = rational_direction(std::atan2(dy, dx), tol);
      // A line contact needs the link exactly along the edge: only when the
      // edge's direction is a rational unit vector.
      for (const auto& pc : cf) {
        if (pc.type() != PrincipalContact::Type::EE || static_cast<std::size_t>(pc.b.index) != k) continue;
        const std::size_t i = static_cast<std::size_t>(pc.a.index);
        Rational len;
        if (!is_rational_square(poly.edge_length_squared(i), &len)) {
          ok = false;
          break;
        }
        ExactPoint e{(poly.vertex(i + 1).x - poly.vertex(i).x) / len, (poly.vertex(i + 1).y - poly.vertex(i).y) / len};
        dir[k] = (e.x * dx + e.y * dy >= 0) ? e : ExactPoint{-e.x, -e.y};
      }
    }
    if (!ok) return std::nullopt;
    // p_j = p_0 + o_j with exact offsets; the incidences are linear in p_0.
    std::vector<ExactPoint> off{{0, 0}};
    for (std::size_t k = 0; k < n; ++k) {
      off.push_back({off.back().x + chain.length(k) * dir[k].x, off.back().y + chain.length(k) * dir[k].y});
    }
    std::vector<std::array<Rational, 3>> eqs;
    auto on_line = [&](std::size_t i, std::size_t j) {  // p_j on the line of edge i
      const ExactPoint &a = poly.vertex(i), &b = poly.vertex(i + 1);
      const Rational ex = b.x - a.x, ey = b.y - a.y;
      // cross(e, p0 + o - a) = ex (y + o.y - a.y) - ey (x + o.x - a.x) = 0
      eqs.push_back({-ey, ex, -(ex * (off[j].y - a.y) - ey * (off[j].x - a.x))});
    };
    for (const auto& pc : cf) {
      const std::size_t ai = static_cast<std::size_t>(pc.a.index), bi = static_cast<std::size_t>(pc.b.index);
      switch (pc.type()) {
        case PrincipalContact::Type::VV:
          eqs.push_back({Rational(1), Rational(0), poly.vertex(ai).x - off[bi].x});
          eqs.push_back({Rational(0), Rational(1), poly.vertex(ai).y - off[bi].y});
          break;
        case PrincipalContact::Type::EV: on_line(ai, bi); break;
        case PrincipalContact::Type::EE:
          on_line(ai, bi);
          on_line(ai, bi + 1);
          break;
        case PrincipalContact::Type::VE: {
          // cross(d, a - p_k) = 0 with p_k = p0 + o_k.
          const ExactPoint& a = poly.vertex(ai);
          const ExactPoint& d = dir[bi];
          eqs.push_back({d.y, -d.x, d.y * (a.x - off[bi].x) - d.x * (a.y - off[bi].y)});
          break;
        }
      }
    }
    ExactPoint near{approximate_rational(q[0], tol), approximate_rational(q[1], tol)};
    std::optional<ExactPoint> base = solve_base(eqs, near);
    if (!base) continue;
    std::vector<ExactPoint> vs;
    for (const auto& o : off) vs.push_back({base->x + o.x, base->y + o.y});
    Configuration config = Configuration::from_vertices(chain, vs);
    Classification c = classify_exact(scene, config);
    if (c.free && c.cf == cf) return config;
  }
  return std::nullopt;
}

namespace {

StateCertificate exact_certificate(const Scene& scene, const ConstraintSystem& sys, const Configuration& config) {
  StateCertificate cert;
  const ExactSigns signs(scene.polygon, scene.chain, config);
  cert.joint_states = joint_states(signs);
  cert.b_labels = classify(signs).b_labels;
  cert.kind = StateCertificate::Kind::Exact;
  cert.cf = sys.cf();
  cert.dimension = sys.dimension();
  cert.exact_vertices = config.vertices();
  cert.vertices_float = config.to_float();
  return cert;
}

struct BoxAttempt {
  enum class Outcome { Certified, KrawczykFailed, Undecided, Refuted } outcome;
  std::string detail;
  std::optional<StateCertificate> certificate;
};

// One box: Krawczyk, then the certified classification.
BoxAttempt try_box(const Scene& scene, const ConstraintSystem& sys, const std::vector<Slice>& slices,
                   const SquareSystem& square, const Box& box, const std::vector<Rational>& centre,
                   const RationalMatrix& Y, int bits) {
  KrawczykResult kr = bits == 53 ? krawczyk_test_double(square, box, centre, Y)
                                 : krawczyk_test_mpfi(square, box, centre, Y, bits);
  if (!kr.passed) {
    return {BoxAttempt::Outcome::KrawczykFailed,
            "Krawczyk test failed at component " + std::to_string(kr.failing_component) + " (contraction " +
                std::to_string(kr.contraction) + ")",
            std::nullopt};
  }
  BoxClassification bc = bits == 53 ? classify_box_double(scene, sys.incidences(), box)
                                    : classify_box_mpfi(scene, sys.incidences(), box, bits);
  const Classification& c = bc.classification;
  if (!c.decided) return {BoxAttempt::Outcome::Undecided, "undecided predicate: " + c.undecided_at, std::nullopt};
  // A state's certificate states every label (a path's pieces need only the CF).
  for (std::size_t j = 0; j < c.b_labels.size(); ++j) {
    if (c.b_labels[j] == VertexLabel::Undecided) {
      return {BoxAttempt::Outcome::Undecided, "undecided predicate: concavity of chain vertex v" + std::to_string(j),
              std::nullopt};
    }
  }
  if (c.cf != sys.cf()) {
    return {BoxAttempt::Outcome::Refuted, "the certified configuration has CF " + to_string(c.cf) + ", not " + to_string(sys.cf()),
            std::nullopt};
  }
  if (!c.free) {
    return {BoxAttempt::Outcome::Refuted, "the certified configuration is not free: " + describe(c.violations[0], scene),
            std::nullopt};
  }
  StateCertificate cert;
  cert.kind = StateCertificate::Kind::Box;
  cert.cf = sys.cf();
  cert.dimension = sys.dimension();
  cert.slices = slices;
  cert.box = box;
  cert.centre = centre;
  cert.preconditioner = Y;
  cert.precision_bits = bits;
  cert.predicates = std::move(bc.tally);
  cert.joint_states = std::move(bc.joint_states);
  cert.b_labels = c.b_labels;
  for (std::size_t j = 0; j + 1 < centre.size(); j += 2) cert.vertices_float.push_back({to_double(centre[j]), to_double(centre[j + 1])});
  return {BoxAttempt::Outcome::Certified, {}, std::move(cert)};
}

Rational power_of_two(int e) {
  Rational r(1);
  if (e >= 0) mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  else mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  return r;
}

}  // namespace

namespace {

// Certifies the square system [F; slices] near q: the box ladder in double
// intervals, then (up to max_bits) the same in MPFI.
BoxAttempt certify_sliced(const Scene& scene, const ConstraintSystem& sys, const std::vector<Slice>& slices,
                          const std::vector<double>& q, int max_bits) {
  const std::size_t N = sys.variable_count();
  const SquareSystem square = make_square(sys, slices);
  NewtonResult sol = solve_square(rows(square), q);
  const std::vector<double>& qt = sol.q;
  double scale = 1;
  for (double v : qt) scale = std::max(scale, std::fabs(v));

  BoxAttempt last{BoxAttempt::Outcome::KrawczykFailed, "the sliced system is singular at the solution", std::nullopt};
  std::vector<Rational> centre;
  for (double v : qt) centre.push_back(rational_from_double(v));
  if (sol.converged) {
    if (auto Y = double_preconditioner(square, qt)) {
      for (double rel : {1e-7, 1e-9, 1e-11, 1e-13}) {
        Box box = Box::around(qt, std::vector<double>(N, rel * scale));
        BoxAttempt a = try_box(scene, sys, slices, square, box, centre, *Y, 53);
        if (a.outcome == BoxAttempt::Outcome::Certified || a.outcome == BoxAttempt::Outcome::Refuted) return a;
        last = std::move(a);
      }
    }
  }
  if (max_bits < 128) return last;
  // Double intervals could not decide: the same test in MPFI at rising precision.
  ++krawczyk_stats().escalations;
  const int scale_exp = static_cast<int>(std::ceil(std::log2(scale)));
  std::string undecided_before;  // undecided predicate at the previous precision's smallest box
  for (int bits = 128; bits <= max_bits; bits *= 2) {
    std::optional<HighPrecisionCentre> hp = refine_centre_mpfi(square, centre, bits);
    if (!hp) {
      last = {BoxAttempt::Outcome::KrawczykFailed, "the sliced system is singular at " + std::to_string(bits) + " bits",
              std::nullopt};
      continue;
    }
    std::string undecided_here;
    for (int denom : {4, 3, 2}) {
      Rational r = power_of_two(scale_exp - bits / denom);
      Box box;
      for (const auto& c : hp->centre) {
        box.lo.push_back(c - r);
        box.hi.push_back(c + r);
      }
      BoxAttempt a = try_box(scene, sys, slices, square, box, hp->centre, hp->Y, bits);
      if (a.outcome == BoxAttempt::Outcome::Certified || a.outcome == BoxAttempt::Outcome::Refuted) return a;
      undecided_here = a.outcome == BoxAttempt::Outcome::Undecided ? a.detail : "";
      last = std::move(a);
      last.detail += " at " + std::to_string(bits) + " bits";
    }
    // The same predicate undecided in ever smaller boxes at rising precision
    // vanishes at the solution without being forced by the CF's equations:
    // the configuration has another contact, and more bits will not help.
    if (!undecided_here.empty() && undecided_here == undecided_before) {
      last.detail = undecided_here + " in boxes down to 2^" + std::to_string(scale_exp - bits / 2) +
                    ": it vanishes at the solution though the CF's equations do not force it";
      return last;
    }
    undecided_before = undecided_here;
  }
  return last;
}

CertifyResult from_attempt(BoxAttempt a) {
  CertifyResult r;
  r.certified = a.outcome == BoxAttempt::Outcome::Certified;
  r.certificate = std::move(a.certificate);
  r.reason = std::move(a.detail);
  return r;
}

}  // namespace

CertifyResult certify_near(const Scene& scene, const ConstraintSystem& sys, const std::vector<double>& q0,
                           bool prefer_exact, int max_bits, bool move_after_refutation) {
  const std::size_t N = sys.variable_count();
  if (q0.size() != N) return failure("a guess needs " + std::to_string(N / 2) + " chain vertices");
  if (!sys.incidences().contradictions().empty()) {
    return failure("the CF's incidences contradict each other: " + sys.incidences().contradictions()[0]);
  }
  if (sys.dimension() < 0) {
    return failure("the CF is over-determined: " + std::to_string(sys.equations().size()) + " independent equations in " +
                   std::to_string(N) + " unknowns");
  }
  NewtonResult proj = project_onto(polys(sys), q0);
  if (!proj.converged) {
    return failure("Gauss-Newton found no configuration with the CF's incidences near the guess (residual " +
                   std::to_string(proj.residual) + ")");
  }
  const std::vector<double>& qs = proj.q;
  if (prefer_exact) {
    if (auto config = find_exact_configuration(scene, sys.cf(), qs)) {
      CertifyResult r;
      r.certified = true;
      r.certificate = exact_certificate(scene, sys, *config);
      return r;
    }
  }
  // Slices: d coordinates, chosen for conditioning, fixed at the projected values.
  std::vector<int> sliced = best_coordinate_slices(tangent_basis(polys(sys), qs, N));
  if (int(sliced.size()) != sys.dimension()) {
    // The Jacobian loses rank here: a singular point of the CF's equations.
    return failure("the CF's equations are singular at the configuration found (rank below " +
                   std::to_string(sys.equations().size()) + ")");
  }
  std::sort(sliced.begin(), sliced.end());
  auto slices_at = [&](const std::vector<double>& values) {
    std::vector<Slice> out;
    for (std::size_t k = 0; k < sliced.size(); ++k) out.push_back(coordinate_slice(sliced[k], rational_from_double(values[k])));
    return out;
  };
  std::vector<double> base;
  for (int v : sliced) base.push_back(qs[std::size_t(v)]);
  BoxAttempt first = certify_sliced(scene, sys, slices_at(base), qs, max_bits);
  // Refuted: a certified configuration here has another CF or is not free;
  // near a guess on the boundary of the CF's free region, a small move helps.
  if (first.outcome == BoxAttempt::Outcome::Certified || sliced.empty() ||
      (first.outcome == BoxAttempt::Outcome::Refuted && !move_after_refutation)) {
    return from_attempt(std::move(first));
  }
  // The snapped point may be a degenerate point of the CF's region (a covered
  // chain vertex exactly at A's vertex, two links exactly touching): any
  // configuration with the CF will do, so move the slices a little within the
  // CF's manifold and try again (double intervals, then 128 bits).
  double scale = 1;
  for (double v : qs) scale = std::max(scale, std::fabs(v));
  for (double amplitude : {1e-6, 1e-4, 1e-3}) {
    for (std::size_t k = 0; k < sliced.size(); ++k) {
      for (double sign : {1.0, -1.0}) {
        std::vector<double> moved = base;
        moved[k] += sign * amplitude * scale;
        BoxAttempt a = certify_sliced(scene, sys, slices_at(moved), qs, std::min(max_bits, 128));
        if (a.outcome == BoxAttempt::Outcome::Certified) return from_attempt(std::move(a));
      }
    }
  }
  return from_attempt(std::move(first));
}

namespace {

// Candidate configurations for the search without a guess: the chain placed
// at one of the CF's contacts, the other links in random directions biased
// away from A; deterministic for a given seed.
class CandidateGenerator {
 public:
  CandidateGenerator(const Scene& scene, const ContactFormation& cf, std::uint64_t seed)
      : scene_(scene), cf_(cf), rng_(seed) {
    const Polygon& poly = scene.polygon;
    for (const auto& v : poly.vertices()) {
      cx_ += to_double(v.x) / double(poly.size());
      cy_ += to_double(v.y) / double(poly.size());
    }
  }

  // A candidate: on odd attempts for CFs of several PCs, the raw chain
  // moved onto every contact with each contact point held inside its
  // element (DESIGN §6's seeds without a guess; a long chain's raw candidate
  // projected onto the CF's equations alone lands with some vertex on an
  // element's line but outside it, and loses that contact).
  std::vector<double> next(int attempt) {
    std::vector<double> q = raw(attempt);
    if (cf_.cardinality() >= 2 && attempt % 2 == 1) return contacts_inside(std::move(q));
    return q;
  }

 private:
  // The chain moved onto the CF's contacts with each contact point at a
  // chosen place inside its element: A's vertex a on link k at
  // p_k + t (p(k+1) - p_k), chain vertex j on edge e at e0 + u (e1 - e0), a
  // line contact with its first end at such a place and the other on the
  // edge's line, every t and u drawn from (0.2, 0.8); minimum-norm Newton
  // steps from q on that system (link lengths kept). When that asks too
  // much (fewer freedoms than the places fix), the places are left free.
  // (A guide: the candidate is certified, or not, as any other.)
  std::vector<double> contacts_inside(const std::vector<double>& q) {
    std::vector<double> solved = contact_solve(q, false);
    if (solved.empty()) solved = contact_solve(q, true);
    return solved.empty() ? q : solved;
  }

  std::vector<double> contact_solve(const std::vector<double>& q, bool free_places) {
    const Polygon& poly = scene_.polygon;
    const std::size_t n = scene_.chain.links();
    std::vector<double> x = q;
    std::vector<QuadraticPolynomial> eqs;
    for (std::size_t k = 0; k < n; ++k) {
      QuadraticPolynomial len;
      for (int c : {0, 1}) {
        const int a = int(2 * k) + c, b = int(2 * k + 2) + c;
        len.add_quadratic(a, a, Rational(1));
        len.add_quadratic(b, b, Rational(1));
        len.add_quadratic(a, b, Rational(-2));
      }
      len.add_constant(-scene_.chain.length_squared(k));
      eqs.push_back(std::move(len));
    }
    std::uniform_real_distribution<double> inside(0.2, 0.8);
    // A place along an element: a fixed rational, or a further unknown.
    struct Place {
      int var = -1;
      Rational value;
    };
    auto place = [&]() {
      const double v = inside(rng_);
      if (!free_places) return Place{-1, approximate_rational(v, 1e-3)};
      x.push_back(v);
      return Place{int(x.size()) - 1, Rational(0)};
    };
    // chain vertex j (coordinate c) = e0 + place * (e1 - e0)
    auto chain_on_edge = [&](std::size_t j, std::size_t e, const Place& u) {
      const ExactPoint &e0 = poly.vertex(e), &e1 = poly.vertex(poly.next(e));
      for (int c : {0, 1}) {
        const Rational d = c ? e1.y - e0.y : e1.x - e0.x;
        QuadraticPolynomial f;
        f.add_linear(int(2 * j) + c, Rational(1));
        f.add_constant(-(c ? e0.y : e0.x));
        if (u.var >= 0) f.add_linear(u.var, -d);
        else f.add_constant(-u.value * d);
        eqs.push_back(std::move(f));
      }
    };
    for (const auto& pc : cf_) {
      const std::size_t ia = std::size_t(pc.a.index), ib = std::size_t(pc.b.index);
      switch (pc.type()) {
        case PrincipalContact::Type::VV:
          for (int c : {0, 1}) {
            QuadraticPolynomial f;
            f.add_linear(int(2 * ib) + c, Rational(1));
            f.add_constant(-(c ? poly.vertex(ia).y : poly.vertex(ia).x));
            eqs.push_back(std::move(f));
          }
          break;
        case PrincipalContact::Type::VE: {
          const Place t = place();
          for (int c : {0, 1}) {
            const int lo = int(2 * ib) + c, hi = int(2 * ib + 2) + c;
            QuadraticPolynomial f;  // a - p_k - t (p(k+1) - p_k)
            f.add_constant(c ? poly.vertex(ia).y : poly.vertex(ia).x);
            f.add_linear(lo, Rational(-1));
            if (t.var >= 0) {
              f.add_quadratic(t.var, hi, Rational(-1));
              f.add_quadratic(t.var, lo, Rational(1));
            } else {
              f.add_linear(hi, -t.value);
              f.add_linear(lo, t.value);
            }
            eqs.push_back(std::move(f));
          }
          break;
        }
        case PrincipalContact::Type::EV: chain_on_edge(ib, ia, place()); break;
        case PrincipalContact::Type::EE: {
          chain_on_edge(ib, ia, place());
          // the other end on the edge's line: cross(e1 - e0, p(k+1) - e0)
          const ExactPoint &e0 = poly.vertex(ia), &e1 = poly.vertex(poly.next(ia));
          QuadraticPolynomial f;
          f.add_linear(int(2 * ib + 3), e1.x - e0.x);
          f.add_linear(int(2 * ib + 2), -(e1.y - e0.y));
          f.add_constant(-(e1.x - e0.x) * e0.y + (e1.y - e0.y) * e0.x);
          eqs.push_back(std::move(f));
          break;
        }
      }
    }
    if (eqs.size() > x.size()) return {};
    NewtonResult r = project_onto(eqs, x, 40);
    if (!r.converged) return {};
    // Free places must have stayed inside their elements.
    for (std::size_t i = q.size(); i < r.q.size(); ++i)
      if (!(r.q[i] > 0 && r.q[i] < 1)) return {};
    return std::vector<double>(r.q.begin(), r.q.begin() + long(q.size()));
  }

  std::vector<double> raw(int attempt) {
    const Polygon& poly = scene_.polygon;
    const Chain& chain = scene_.chain;
    const std::size_t n = chain.links();
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const PrincipalContact& pc = cf_.pcs()[std::size_t(attempt) % cf_.cardinality()];
    auto a = [&](std::size_t i) { return std::array<double, 2>{to_double(poly.vertex(i).x), to_double(poly.vertex(i).y)}; };
    // The contact point on A.
    std::array<double, 2> anchor;
    double edge_angle = 2 * M_PI * u01(rng_);
    if (pc.a.is_vertex()) {
      anchor = a(std::size_t(pc.a.index));
    } else {
      auto p = a(std::size_t(pc.a.index)), r = a(poly.next(std::size_t(pc.a.index)));
      double t = 0.15 + 0.7 * u01(rng_);
      anchor = {p[0] + t * (r[0] - p[0]), p[1] + t * (r[1] - p[1])};
      edge_angle = std::atan2(r[1] - p[1], r[0] - p[0]) + (u01(rng_) < 0.5 ? 0 : M_PI);
    }
    // Which chain vertex sits at the anchor, or which link passes through it.
    std::vector<std::array<double, 2>> v(n + 1);
    std::size_t fixed;
    double angle_of_fixed_link = std::nan("");
    if (pc.b.is_vertex()) {
      fixed = std::size_t(pc.b.index);
      v[fixed] = anchor;
    } else {
      const std::size_t k = std::size_t(pc.b.index);
      // Along the edge for e-e; past A's vertex roughly tangentially for v-e.
      std::normal_distribution<double> spread(0.0, 0.5);
      double phi = pc.a.is_edge() ? edge_angle
                                  : outward_angle(anchor) + (u01(rng_) < 0.5 ? 1 : -1) * M_PI / 2 + spread(rng_);
      double s = 0.1 + 0.8 * u01(rng_);
      const double l = to_double(chain.length(k));
      v[k] = {anchor[0] - s * l * std::cos(phi), anchor[1] - s * l * std::sin(phi)};
      fixed = k;
      angle_of_fixed_link = phi;
    }
    // Grow the chain forwards and backwards from the fixed vertex.
    for (std::size_t k = fixed; k < n; ++k) {
      double phi = (k == fixed && !std::isnan(angle_of_fixed_link)) ? angle_of_fixed_link : random_angle(v[k]);
      const double l = to_double(chain.length(k));
      v[k + 1] = {v[k][0] + l * std::cos(phi), v[k][1] + l * std::sin(phi)};
    }
    for (std::size_t k = fixed; k-- > 0;) {
      double phi = random_angle(v[k + 1]);
      const double l = to_double(chain.length(k));
      v[k] = {v[k + 1][0] + l * std::cos(phi), v[k + 1][1] + l * std::sin(phi)};
    }
    return flatten(v);
  }

  // The chain's free tails (the links before its first contact element and
  // after its last, which no PC holds) drawn again in random directions:
  // every contact is kept, so a candidate that failed only because a tail
  // entered A or touched something gets another chance at no cost to the
  // contacts. Empty when the CF holds both end vertices' links.
 public:
  std::vector<double> redraw_tails(const std::vector<double>& q) {
    const std::size_t n = scene_.chain.links();
    std::size_t first = n, last = 0;  // chain vertices bounding the held part
    for (const auto& pc : cf_) {
      const std::size_t b = std::size_t(pc.b.index);
      first = std::min(first, b);
      last = std::max(last, pc.b.is_vertex() ? b : b + 1);
    }
    if (first == 0 && last == n) return {};
    std::vector<std::array<double, 2>> v(n + 1);
    for (std::size_t k = 0; k <= n; ++k) v[k] = {q[2 * k], q[2 * k + 1]};
    for (std::size_t k = last; k < n; ++k) {
      const double phi = random_angle(v[k]), l = to_double(scene_.chain.length(k));
      v[k + 1] = {v[k][0] + l * std::cos(phi), v[k][1] + l * std::sin(phi)};
    }
    for (std::size_t k = first; k-- > 0;) {
      const double phi = random_angle(v[k + 1]), l = to_double(scene_.chain.length(k));
      v[k] = {v[k + 1][0] + l * std::cos(phi), v[k + 1][1] + l * std::sin(phi)};
    }
    return flatten(v);
  }

 private:
  double outward_angle(const std::array<double, 2>& p) const { return std::atan2(p[1] - cy_, p[0] - cx_); }
  double random_angle(const std::array<double, 2>& from) {
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    if (u01(rng_) < 0.5) return 2 * M_PI * u01(rng_);
    std::normal_distribution<double> spread(0.0, 1.0);
    return outward_angle(from) + spread(rng_);
  }

  const Scene& scene_;
  const ContactFormation& cf_;
  std::mt19937_64 rng_;
  double cx_ = 0, cy_ = 0;
};

}  // namespace

std::optional<std::vector<double>> find_float_state(const Scene& scene, const ContactFormation& cf,
                                                    const CertifyOptions& options) {
  ConstraintSystem sys(scene, cf);
  if (!sys.incidences().contradictions().empty() || sys.dimension() < 0) return std::nullopt;
  std::vector<QuadraticPolynomial> eqs = polys(sys);
  auto try_from = [&](const std::vector<double>& q0) -> std::optional<std::vector<double>> {
    NewtonResult proj = project_onto(eqs, q0);
    if (!proj.converged) return std::nullopt;
    if (!check_configuration(scene, sys.incidences(), cf, proj.q).ok) return std::nullopt;
    return proj.q;
  };
  if (options.guess) return try_from(flatten(*options.guess));
  CandidateGenerator gen(scene, cf, options.seed);
  for (int attempt = 0; attempt < options.max_candidates; ++attempt) {
    if (auto q = try_from(gen.next(attempt))) return q;
  }
  return std::nullopt;
}

std::vector<std::vector<double>> sample_float_states(const Scene& scene, const ContactFormation& cf, int count, int attempts,
                                                     std::uint64_t seed) {
  std::vector<std::vector<double>> out;
  ConstraintSystem sys(scene, cf);
  if (!sys.incidences().contradictions().empty() || sys.dimension() < 0) return out;
  const std::vector<QuadraticPolynomial> eqs = polys(sys);
  CandidateGenerator gen(scene, cf, seed);
  for (int attempt = 0; attempt < attempts && int(out.size()) < count; ++attempt) {
    NewtonResult proj = project_onto(eqs, gen.next(attempt));
    if (proj.converged && check_configuration(scene, sys.incidences(), cf, proj.q).ok) out.push_back(proj.q);
  }
  return out;
}

CertifyResult certify_state(const Scene& scene, const ContactFormation& cf, const CertifyOptions& options) {
  ConstraintSystem sys(scene, cf);
  if (options.guess) {
    CertifyResult r = certify_near(scene, sys, flatten(*options.guess), options.prefer_exact, options.max_bits);
    r.candidates_tried = 1;
    return r;
  }
  if (!sys.incidences().contradictions().empty() || sys.dimension() < 0) {
    return certify_near(scene, sys, std::vector<double>(sys.variable_count(), 0.0), false, 0);  // reports why
  }
  CandidateGenerator gen(scene, cf, options.seed);
  constexpr int kTailRedraws = 8;  // per candidate; a float check each
  // Failures grouped by their kind (numbers dropped), each with its first
  // example as the words reported.
  std::map<std::string, std::pair<int, std::string>> reasons;
  auto count = [&](const std::string& why) {
    std::string key = why;
    for (char& ch : key)
      if (std::isdigit(static_cast<unsigned char>(ch))) ch = '#';
    auto& [n, example] = reasons[key];
    if (n++ == 0) example = why;
  };
  const std::vector<QuadraticPolynomial> eqs = polys(sys);
  for (int attempt = 0; attempt < options.max_candidates; ++attempt) {
    // The float check first: a candidate with another CF, a penetration or
    // a predicate vanishing where nothing forces it (which no precision
    // decides, at great cost in MPFI) is passed over at once.
    NewtonResult proj = project_onto(eqs, gen.next(attempt));
    if (!proj.converged) {
      count("Gauss-Newton found no configuration with the CF's incidences near the candidate");
      continue;
    }
    FloatCheck check = check_configuration(scene, sys.incidences(), cf, proj.q);
    for (int redraw = 0; !check.ok && redraw < kTailRedraws; ++redraw) {
      std::vector<double> q = gen.redraw_tails(proj.q);
      if (q.empty()) break;
      FloatCheck again = check_configuration(scene, sys.incidences(), cf, q);
      if (again.ok) {
        proj.q = std::move(q);
        check = std::move(again);
      }
    }
    if (!check.ok) {
      count("the configuration found has " + check.problem);
      continue;
    }
    CertifyResult r = certify_near(scene, sys, proj.q, options.prefer_exact, options.max_bits,
                                   /*move_after_refutation=*/false);
    if (r.certified) {
      r.candidates_tried = attempt + 1;
      return r;
    }
    count(r.reason.substr(0, r.reason.find('(')));
  }
  auto most = std::max_element(reasons.begin(), reasons.end(),
                               [](const auto& a, const auto& b) { return a.second.first < b.second.first; });
  CertifyResult r;
  r.candidates_tried = options.max_candidates;
  r.reason = "none of " + std::to_string(options.max_candidates) + " candidates (seed " + std::to_string(options.seed) +
             ") certified; most often (" + std::to_string(most->second.first) + "x) " + most->second.second;
  return r;
}

}  // namespace csgen
