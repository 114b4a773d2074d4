#include "csgen/graph/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "csgen/topology/principal_contact.h"

namespace csgen {
namespace {

using P = std::array<double, 2>;

// Colours: A in slate blue, the chain in brick red, contacts in amber, the
// changing contacts in green (colour-blind safe against the red chain).
constexpr const char* kPolygonFill = "#dbe4ee";
constexpr const char* kPolygonStroke = "#34495e";
constexpr const char* kChain = "#b03a2e";
constexpr const char* kContact = "#e69500";
constexpr const char* kHighlight = "#1e8449";
constexpr const char* kText = "#1b2631";

std::vector<P> polygon_points(const Scene& scene) {
  std::vector<P> out;
  for (const auto& v : scene.polygon.vertices()) out.push_back({to_double(v.x), to_double(v.y)});
  return out;
}

P centroid(const std::vector<P>& pts) {
  P c{0, 0};
  for (const P& p : pts) {
    c[0] += p[0] / double(pts.size());
    c[1] += p[1] / double(pts.size());
  }
  return c;
}

P unit(P d, P fallback = {0, 1}) {
  const double n = std::hypot(d[0], d[1]);
  return n > 0 ? P{d[0] / n, d[1] / n} : fallback;
}

std::string esc(const std::string& s) { return xml_escape(s); }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// World (y up) to SVG user units (y down), fitting a world box into a
// panel with a margin, below a title band.
struct Frame {
  double scale = 1, ox = 0, oy = 0;  // user = (world - min) * scale + offset
  double minx = 0, maxy = 0;
  double width = 0, height = 0;      // the panel's drawing area (without the bands)
  double top = 0, left = 0;

  Frame(const std::vector<P>& pts, double panel_width, double aspect_cap, double top_band, double left_offset) {
    double x0 = pts[0][0], x1 = x0, y0 = pts[0][1], y1 = y0;
    for (const P& p : pts) {
      x0 = std::min(x0, p[0]);
      x1 = std::max(x1, p[0]);
      y0 = std::min(y0, p[1]);
      y1 = std::max(y1, p[1]);
    }
    const double span = std::max({x1 - x0, y1 - y0, 1e-9});
    const double pad = 0.14 * span;  // room for the labels around the scene
    x0 -= pad;
    x1 += pad;
    y0 -= pad;
    y1 += pad;
    width = panel_width;
    scale = width / (x1 - x0);
    height = std::min((y1 - y0) * scale, aspect_cap * width);
    if ((y1 - y0) * scale > height) {  // too tall: fit the height instead, centre horizontally
      scale = height / (y1 - y0);
      ox = (width - (x1 - x0) * scale) / 2;
    }
    minx = x0;
    maxy = y1;
    top = top_band;
    left = left_offset;
  }
  double X(double x) const { return left + ox + (x - minx) * scale; }
  double Y(double y) const { return top + oy + (maxy - y) * scale; }
  std::string pt(const P& p) const { return num(X(p[0])) + "," + num(Y(p[1])); }
};

struct Style {
  double font, small, link, joint, dot, overlap;
  explicit Style(double w)
      : font(w / 26), small(w / 34), link(std::max(1.5, w / 130)), joint(w / 95), dot(w / 70), overlap(w / 38) {}
};

std::string text(double x, double y, const std::string& s, double size, const char* colour, const char* anchor = "middle",
                 const char* weight = "normal") {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"" + num(size) + "\" fill=\"" + colour +
         "\" text-anchor=\"" + anchor + "\" font-weight=\"" + weight +
         "\" stroke=\"white\" stroke-width=\"" + num(size / 4) + "\" paint-order=\"stroke\">" + esc(s) + "</text>";
}

std::string polyline(const Frame& f, const FloatVertices& v) {
  std::string pts;
  for (const auto& p : v) pts += (pts.empty() ? "" : " ") + f.pt(p);
  return pts;
}

// Labels are placed last, greedily: each tries positions around its anchor
// and takes the one that overlaps the fewest earlier labels, links, edges
// and contact marks (a readable picture needs no manual placement).
class Labels {
 public:
  struct Label {
    P anchor;   // user units
    P prefer;   // preferred direction (user units, y down)
    double radius, size;
    std::string text;
    const char* colour;
    bool bold;
    int priority;  // lower is placed first (gets the better spot)
  };
  void obstacle_segment(P a, P b) { segments_.push_back({a, b}); }
  void obstacle_box(P c, double half) { boxes_.push_back({c[0] - half, c[1] - half, c[0] + half, c[1] + half}); }
  void add(Label l) { labels_.push_back(std::move(l)); }

  void emit(std::ostringstream& o, double width, double height) {
    std::stable_sort(labels_.begin(), labels_.end(), [](const Label& a, const Label& b) { return a.priority < b.priority; });
    for (const Label& l : labels_) {
      const double w = 0.6 * l.size * double(l.text.size()) + 0.2 * l.size, h = 1.05 * l.size;
      double best = 1e300;
      P where = l.anchor;
      for (double rscale : {1.0, 1.6, 2.3}) {
        for (int k = 0; k < 16; ++k) {
          // Alternating around the preferred direction: 0, +22.5, -22.5, +45, ...
          const double ang = std::atan2(l.prefer[1], l.prefer[0]) + (k % 2 ? 1 : -1) * double((k + 1) / 2) * M_PI / 8;
          // The box's nearest point sits `radius` from the anchor.
          const P d{std::cos(ang), std::sin(ang)};
          const P c{l.anchor[0] + d[0] * (l.radius * rscale + w / 2 * std::fabs(d[0])),
                    l.anchor[1] + d[1] * (l.radius * rscale + h / 2 * std::fabs(d[1]))};
          const std::array<double, 4> box{c[0] - w / 2, c[1] - h / 2, c[0] + w / 2, c[1] + h / 2};
          double cost = 0.25 * double((k + 1) / 2) + 1.5 * (rscale - 1);
          for (const auto& b : boxes_) cost += 40 * overlap(box, b) / (w * h);
          for (const auto& [p, q] : segments_) cost += 6 * crossing(box, p, q);
          if (box[0] < 0 || box[2] > width || box[1] < 0 || box[3] > height) cost += 50;
          if (cost < best) {
            best = cost;
            where = c;
          }
        }
      }
      boxes_.push_back({where[0] - w / 2, where[1] - h / 2, where[0] + w / 2, where[1] + h / 2});
      o << text(where[0], where[1] + l.size * 0.35, l.text, l.size, l.colour, "middle", l.bold ? "bold" : "normal");
    }
  }

 private:
  static double overlap(const std::array<double, 4>& a, const std::array<double, 4>& b) {
    const double w = std::min(a[2], b[2]) - std::max(a[0], b[0]), h = std::min(a[3], b[3]) - std::max(a[1], b[1]);
    return w > 0 && h > 0 ? w * h : 0;
  }
  // How much of the segment runs through the box (sampled).
  static double crossing(const std::array<double, 4>& b, P p, P q) {
    int inside = 0;
    constexpr int kSamples = 24;
    for (int i = 0; i <= kSamples; ++i) {
      const double t = double(i) / kSamples;
      const double x = p[0] + t * (q[0] - p[0]), y = p[1] + t * (q[1] - p[1]);
      if (x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]) ++inside;
    }
    return inside > 0 ? 1.0 + double(inside) / kSamples : 0.0;
  }
  std::vector<Label> labels_;
  std::vector<std::pair<P, P>> segments_;
  std::vector<std::array<double, 4>> boxes_;
};

P user(const Frame& f, const P& w) { return {f.X(w[0]), f.Y(w[1])}; }
P user_dir(P world_dir) { return {world_dir[0], -world_dir[1]}; }

void draw_polygon(std::ostringstream& o, const Scene& scene, const Frame& f, const Style& st, Labels* labels) {
  const std::vector<P> a = polygon_points(scene);
  std::string pts;
  for (const P& p : a) pts += (pts.empty() ? "" : " ") + f.pt(p);
  o << "<polygon points=\"" << pts << "\" fill=\"" << kPolygonFill << "\" stroke=\"" << kPolygonStroke
    << "\" stroke-width=\"" << num(st.link * 0.8) << "\" stroke-linejoin=\"round\"/>";
  if (!labels) return;
  const P c = centroid(a);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const P& b = a[(i + 1) % a.size()];
    labels->obstacle_segment(user(f, a[i]), user(f, b));
    labels->add({user(f, a[i]), user_dir(unit({a[i][0] - c[0], a[i][1] - c[1]})), st.small * 0.4, st.small,
                 "v" + std::to_string(i), kPolygonStroke, false, 2});
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const P& b = a[(i + 1) % a.size()];
    const P m{(a[i][0] + b[0]) / 2, (a[i][1] + b[1]) / 2};
    // Edge names inside A, next to the edge's midpoint.
    labels->add({user(f, m), user_dir(unit({c[0] - m[0], c[1] - m[1]})), st.small * 0.3, st.small * 0.9,
                 "e" + std::to_string(i), "#7f8c8d", false, 3});
  }
}

// The outward side of a chain vertex: away from the bisector of its links.
P outside_of_joint(const FloatVertices& v, std::size_t j) {
  if (j == 0 || j + 1 >= v.size()) {
    const std::size_t k = j == 0 ? 1 : j - 1;
    return unit({v[j][0] - v[k][0], v[j][1] - v[k][1]});
  }
  const P u = unit({v[j - 1][0] - v[j][0], v[j - 1][1] - v[j][1]});
  const P w = unit({v[j + 1][0] - v[j][0], v[j + 1][1] - v[j][1]});
  const P b{u[0] + w[0], u[1] + w[1]};
  if (std::hypot(b[0], b[1]) < 1e-6) return {-u[1], u[0]};  // straight: either normal
  return unit({-b[0], -b[1]});
}

void draw_chain(std::ostringstream& o, const Frame& f, const Style& st, const FloatVertices& v, const char* colour,
                double opacity, bool dashed) {
  o << "<polyline points=\"" << polyline(f, v) << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\""
    << num(st.link) << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\" opacity=\"" << opacity << "\""
    << (dashed ? " stroke-dasharray=\"" + num(st.link * 2) + "," + num(st.link * 1.5) + "\"" : "") << "/>";
}

void draw_joints(std::ostringstream& o, const Frame& f, const Style& st, const FloatVertices& v) {
  for (std::size_t j = 0; j < v.size(); ++j) {
    const bool end = j == 0 || j + 1 == v.size();
    o << "<circle cx=\"" << num(f.X(v[j][0])) << "\" cy=\"" << num(f.Y(v[j][1])) << "\" r=\"" << num(st.joint)
      << "\" fill=\"" << (end ? kChain : "white") << "\" stroke=\"" << kChain << "\" stroke-width=\""
      << num(st.link * 0.6) << "\"/>";
  }
}

// Chain vertex names, with the joint states at the joints ("v1 ++").
void label_chain(Labels& labels, const Frame& f, const Style& st, const FloatVertices& v,
                 const std::vector<std::string>& joint_states) {
  for (std::size_t j = 0; j + 1 < v.size(); ++j) labels.obstacle_segment(user(f, v[j]), user(f, v[j + 1]));
  for (std::size_t j = 0; j < v.size(); ++j) labels.obstacle_box(user(f, v[j]), st.joint);
  for (std::size_t j = 0; j < v.size(); ++j) {
    const bool end = j == 0 || j + 1 == v.size();
    std::string label = "v" + std::to_string(j);
    if (!end && j - 1 < joint_states.size()) label += " " + joint_states[j - 1];
    labels.add({user(f, v[j]), user_dir(outside_of_joint(v, j)), st.joint * 1.4, st.small, label, kChain, false, 1});
  }
}

bool highlighted(const std::vector<std::string>& highlight, const std::string& name) {
  return std::find(highlight.begin(), highlight.end(), name) != highlight.end();
}

// Point contacts as dots, line contacts as a thick band along the overlap.
void draw_contact_marks(std::ostringstream& o, const Scene& scene, const Frame& f, const Style& st, const FloatVertices& v,
                        const std::vector<std::string>& pcs, const std::vector<std::string>& highlight) {
  for (const std::string& name : pcs) {
    const ContactMark m = contact_mark(scene, v, name);
    const char* colour = highlighted(highlight, name) ? kHighlight : kContact;
    if (m.line) {
      o << "<line x1=\"" << num(f.X(m.p[0])) << "\" y1=\"" << num(f.Y(m.p[1])) << "\" x2=\"" << num(f.X(m.q[0]))
        << "\" y2=\"" << num(f.Y(m.q[1])) << "\" stroke=\"" << colour << "\" stroke-width=\"" << num(st.overlap)
        << "\" stroke-linecap=\"butt\" opacity=\"0.75\"/>";
    } else {
      o << "<circle cx=\"" << num(f.X(m.p[0])) << "\" cy=\"" << num(f.Y(m.p[1])) << "\" r=\"" << num(st.dot)
        << "\" fill=\"" << colour << "\" opacity=\"0.85\"/>";
    }
  }
}

// Each PC's name next to its mark, preferably on the side away from A.
void label_contacts(Labels& labels, const Scene& scene, const Frame& f, const Style& st, const FloatVertices& v,
                    const std::vector<std::string>& pcs, const std::vector<std::string>& highlight) {
  const P c = centroid(polygon_points(scene));
  for (const std::string& name : pcs) {
    const ContactMark m = contact_mark(scene, v, name);
    labels.obstacle_box(user(f, m.p), st.dot);
    if (m.line) labels.obstacle_box(user(f, m.q), st.dot);
  }
  for (const std::string& name : pcs) {
    const ContactMark m = contact_mark(scene, v, name);
    const P mid{(m.p[0] + m.q[0]) / 2, (m.p[1] + m.q[1]) / 2};
    labels.add({user(f, mid), user_dir(unit({mid[0] - c[0], mid[1] - c[1]})), st.dot * 1.5, st.font, name,
                highlighted(highlight, name) ? kHighlight : "#9a6400", true, 0});
  }
}

std::string header(double w, double h, const SvgOptions& opt) {
  std::string cls = opt.css_class.empty() ? "" : " class=\"" + esc(opt.css_class) + "\"";
  return "<svg xmlns=\"http://www.w3.org/2000/svg\"" + cls + " width=\"" + num(w) + "\" height=\"" + num(h) +
         "\" viewBox=\"0 0 " + num(w) + " " + num(h) +
         "\" font-family=\"Helvetica, Arial, sans-serif\"><rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
}

std::vector<P> all_points(const Scene& scene, const std::vector<FloatVertices>& configs) {
  std::vector<P> pts = polygon_points(scene);
  for (const auto& v : configs) pts.insert(pts.end(), v.begin(), v.end());
  return pts;
}

void check_vertices(const Scene& scene, const FloatVertices& v) {
  if (v.size() != scene.chain.links() + 1) {
    throw std::invalid_argument("a configuration of this chain has " + std::to_string(scene.chain.links() + 1) +
                                " vertices, not " + std::to_string(v.size()));
  }
  for (const auto& p : v)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw std::invalid_argument("a vertex is not finite");
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string o;
  for (char c : text) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string cf_text(const std::vector<std::string>& pcs) {
  std::string s = "{";
  for (std::size_t i = 0; i < pcs.size(); ++i) s += (i ? ", " : "") + pcs[i];
  return s + "}";
}

ContactMark contact_mark(const Scene& scene, const FloatVertices& v, const std::string& name) {
  const PrincipalContact pc = parse_principal_contact(name, scene, "", "pc");
  const std::vector<P> a = polygon_points(scene);
  const std::size_t m = a.size();
  ContactMark out;
  switch (pc.type()) {
    case PrincipalContact::Type::VV:
    case PrincipalContact::Type::VE: out.p = out.q = a[std::size_t(pc.a.index) % m]; break;
    case PrincipalContact::Type::EV: out.p = out.q = v[std::size_t(pc.b.index)]; break;
    case PrincipalContact::Type::EE: {
      // The link's ends projected onto the edge, clipped to the edge: their
      // overlap is the line contact.
      const P e0 = a[std::size_t(pc.a.index) % m], e1 = a[(std::size_t(pc.a.index) + 1) % m];
      const P d{e1[0] - e0[0], e1[1] - e0[1]};
      const double len2 = d[0] * d[0] + d[1] * d[1];
      auto t_of = [&](const P& p) { return ((p[0] - e0[0]) * d[0] + (p[1] - e0[1]) * d[1]) / len2; };
      const double t0 = t_of(v[std::size_t(pc.b.index)]), t1 = t_of(v[std::size_t(pc.b.index) + 1]);
      const double lo = std::clamp(std::min(t0, t1), 0.0, 1.0), hi = std::clamp(std::max(t0, t1), 0.0, 1.0);
      out.line = true;
      out.p = {e0[0] + lo * d[0], e0[1] + lo * d[1]};
      out.q = {e0[0] + hi * d[0], e0[1] + hi * d[1]};
      break;
    }
  }
  return out;
}

std::string state_svg(const Scene& scene, const StatePicture& pic, const SvgOptions& opt) {
  check_vertices(scene, pic.vertices);
  const Style st(opt.width);
  const double top = pic.title.empty() ? st.font * 0.6 : st.font * 1.9;
  const Frame f(all_points(scene, {pic.vertices}), opt.width, 1.1, top, 0);
  const double h = top + f.height + st.font * 2.0;
  std::ostringstream o;
  Labels labels;
  o << header(opt.width, h, opt);
  if (!pic.title.empty()) o << text(opt.width / 2, st.font * 1.3, pic.title, st.font, kText, "middle", "bold");
  draw_polygon(o, scene, f, st, &labels);
  draw_contact_marks(o, scene, f, st, pic.vertices, pic.cf, pic.highlight);
  draw_chain(o, f, st, pic.vertices, kChain, 1, false);
  draw_joints(o, f, st, pic.vertices);
  label_chain(labels, f, st, pic.vertices, pic.joint_states);
  label_contacts(labels, scene, f, st, pic.vertices, pic.cf, pic.highlight);
  labels.emit(o, opt.width, h - st.font * 1.6);
  o << text(opt.width / 2, h - st.font * 0.7, cf_text(pic.cf), st.font, kText);
  o << "</svg>";
  return o.str();
}

std::string path_animation_svg(const Scene& scene, const PathPicture& path, const SvgOptions& opt, double seconds) {
  if (path.frames.empty()) throw std::invalid_argument("a path picture needs at least one configuration");
  for (const auto& v : path.frames) check_vertices(scene, v);
  const Style st(opt.width);
  const double top = path.title.empty() ? st.font * 0.6 : st.font * 1.9;
  const Frame f(all_points(scene, path.frames), opt.width, 1.1, top, 0);
  const double h = top + f.height + st.font * (path.caption.empty() ? 1.0 : 2.2);
  const FloatVertices &first = path.frames.front(), &last = path.frames.back();
  std::ostringstream o;
  o << header(opt.width, h, opt);
  if (!path.title.empty()) o << text(opt.width / 2, st.font * 1.3, path.title, st.font, kText, "middle", "bold");
  Labels labels;
  draw_polygon(o, scene, f, st, &labels);
  // Where it starts and where it arrives, faintly; the contacts that change
  // marked at both ends.
  draw_chain(o, f, st, first, "#7f8c8d", 0.45, true);
  draw_chain(o, f, st, last, kHighlight, 0.45, true);
  draw_contact_marks(o, scene, f, st, first, path.changing_from, {});
  draw_contact_marks(o, scene, f, st, last, path.changing_to, path.changing_to);
  label_contacts(labels, scene, f, st, first, path.changing_from, {});
  label_contacts(labels, scene, f, st, last, path.changing_to, path.changing_to);
  for (const FloatVertices* v : {&first, &last})
    for (std::size_t j = 0; j + 1 < v->size(); ++j) labels.obstacle_segment(user(f, (*v)[j]), user(f, (*v)[j + 1]));
  labels.emit(o, opt.width, h);
  // The moving chain: the frames in order, held for a moment at each end.
  const std::size_t k = path.frames.size();
  std::string times, pts_values;
  std::vector<std::string> cx(first.size()), cy(first.size());
  auto add = [&](const FloatVertices& v, double t) {
    times += (times.empty() ? "" : ";") + num(t);
    pts_values += (pts_values.empty() ? "" : ";") + polyline(f, v);
    for (std::size_t j = 0; j < v.size(); ++j) {
      cx[j] += (cx[j].empty() ? "" : ";") + num(f.X(v[j][0]));
      cy[j] += (cy[j].empty() ? "" : ";") + num(f.Y(v[j][1]));
    }
  };
  add(first, 0);
  for (std::size_t i = 0; i < k; ++i) add(path.frames[i], 0.1 + 0.75 * (k == 1 ? 1.0 : double(i) / double(k - 1)));
  add(last, 1);
  const std::string anim = "dur=\"" + num(seconds) + "s\" repeatCount=\"indefinite\" calcMode=\"linear\" keyTimes=\"" +
                           std::string(times) + "\"";
  o << "<polyline points=\"" << polyline(f, first) << "\" fill=\"none\" stroke=\"" << kChain << "\" stroke-width=\""
    << num(st.link * 1.2) << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"><animate attributeName=\"points\" values=\""
    << pts_values << "\" " << anim << "/></polyline>";
  for (std::size_t j = 0; j < first.size(); ++j) {
    const bool end = j == 0 || j + 1 == first.size();
    o << "<circle cx=\"" << num(f.X(first[j][0])) << "\" cy=\"" << num(f.Y(first[j][1])) << "\" r=\"" << num(st.joint)
      << "\" fill=\"" << (end ? kChain : "white") << "\" stroke=\"" << kChain << "\" stroke-width=\"" << num(st.link * 0.6)
      << "\"><animate attributeName=\"cx\" values=\"" << cx[j] << "\" " << anim << "/><animate attributeName=\"cy\" values=\""
      << cy[j] << "\" " << anim << "/></circle>";
  }
  if (!path.caption.empty()) o << text(opt.width / 2, h - st.font * 0.7, path.caption, st.font * 0.85, kText);
  o << "</svg>";
  return o.str();
}

std::string path_filmstrip_svg(const Scene& scene, const PathPicture& path, const SvgOptions& opt, int panels) {
  if (path.frames.empty()) throw std::invalid_argument("a path picture needs at least one configuration");
  for (const auto& v : path.frames) check_vertices(scene, v);
  panels = std::max(2, std::min(panels, int(path.frames.size()) < 2 ? 2 : int(path.frames.size())));
  const double panel_w = opt.width;
  const Style st(panel_w);
  const double top = st.font * 1.9;
  const std::vector<P> pts = all_points(scene, path.frames);
  const double total_w = panel_w * panels;
  const double title_band = path.title.empty() ? 0 : st.font * 1.8;
  std::ostringstream body;
  double h = 0;
  for (int k = 0; k < panels; ++k) {
    const std::size_t i = std::size_t(std::lround(double(k) * double(path.frames.size() - 1) / double(panels - 1)));
    const FloatVertices& v = path.frames[i];
    const Frame f(pts, panel_w, 1.1, title_band + top, panel_w * k);
    h = title_band + top + f.height + st.font * 2.0;
    const bool first = k == 0, last = k == panels - 1;
    const std::string label = first ? "start" : last ? "end" : std::to_string(k) + "/" + std::to_string(panels - 1);
    body << text(panel_w * (k + 0.5), title_band + st.font * 1.3, label, st.font, kText);
    Labels labels;
    draw_polygon(body, scene, f, st, first ? &labels : nullptr);
    const std::vector<std::string>& cf = last ? path.to_cf : first ? path.from_cf : std::vector<std::string>{};
    const std::vector<std::string> changing = last ? path.changing_to : path.changing_from;
    draw_contact_marks(body, scene, f, st, v, cf, changing);
    draw_chain(body, f, st, v, kChain, 1, false);
    draw_joints(body, f, st, v);
    label_contacts(labels, scene, f, st, v, cf, changing);
    labels.emit(body, panel_w * (k + 1), h);
    if (first || last) body << text(panel_w * (k + 0.5), h - st.font * 0.7, cf_text(cf), st.font * 0.9, kText);
    if (!last) {
      body << "<line x1=\"" << num(panel_w * (k + 1)) << "\" y1=\"" << num(title_band + st.font * 0.5) << "\" x2=\""
           << num(panel_w * (k + 1)) << "\" y2=\"" << num(h - st.font * 0.3) << "\" stroke=\"#d5d8dc\"/>";
    }
  }
  std::ostringstream o;
  o << header(total_w, h, opt);
  if (!path.title.empty()) o << text(total_w / 2, st.font * 1.3, path.title, st.font, kText, "middle", "bold");
  o << body.str() << "</svg>";
  return o.str();
}

std::string graphviz_svg(const std::string& dot, const std::string& engine) {
  if (engine != "dot" && engine != "sfdp" && engine != "neato" && engine != "fdp") {
    throw std::runtime_error("unknown Graphviz engine \"" + engine + "\" (dot, sfdp, neato or fdp)");
  }
  char in_path[] = "/tmp/csgen-graph-XXXXXX";
  const int fd = mkstemp(in_path);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for Graphviz");
  close(fd);
  {
    std::ofstream f(in_path);
    f << dot;
  }
  const std::string command = engine + " -Tsvg '" + std::string(in_path) + "' 2>/dev/null";
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p) {
    char buf[65536];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, got);
  }
  const int status = p ? pclose(p) : -1;
  std::remove(in_path);
  if (status != 0 || out.find("<svg") == std::string::npos) {
    throw std::runtime_error("Graphviz '" + engine + "' failed or is not installed (it comes with Debian's graphviz; scripts/install-deps installs it)");
  }
  return out.substr(out.find("<svg"));  // without the XML prologue and doctype, for inlining
}

}  // namespace csgen
