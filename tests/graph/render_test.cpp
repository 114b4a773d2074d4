// Pictures and the graph-file view: where contacts are marked, how the world
// maps onto the SVG, what an animation holds, the view of a generated graph
// file, the graph picture's DOT, and bad view files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "csgen/graph/contact_state_graph.h"
#include "csgen/graph/report.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/graph_view.h"
#include "csgen/graph/render.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

void expect_point(const std::array<double, 2>& p, double x, double y) {
  EXPECT_DOUBLE_EQ(p[0], x);
  EXPECT_DOUBLE_EQ(p[1], y);
}

// Segment against triangle: A = (0,0), (6,0), (2,3); e0 joins v0 and v1
// along y = 0; the link has length 2.5.
TEST(ContactMark, LineContactIsTheOverlapClippedToTheEdge) {
  const Scene s = scene("segment_triangle.json");
  // Link from (1,0) to (3.5,0) on e0: the overlap is the whole link.
  ContactMark m = contact_mark(s, {{1, 0}, {3.5, 0}}, "e0-e0");
  EXPECT_TRUE(m.line);
  expect_point(m.p, 1, 0);
  expect_point(m.q, 3.5, 0);
  // Reversed link: the same overlap (ordered along the edge).
  m = contact_mark(s, {{3.5, 0}, {1, 0}}, "e0-e0");
  expect_point(m.p, 1, 0);
  expect_point(m.q, 3.5, 0);
  // Overhanging v0 by 1: the overlap stops at the edge's end, (0,0)..(1.5,0).
  m = contact_mark(s, {{-1, 0}, {1.5, 0}}, "e0-e0");
  expect_point(m.p, 0, 0);
  expect_point(m.q, 1.5, 0);
}

TEST(ContactMark, PointContactsSitAtTheVertexThatTouches) {
  const Scene s = scene("segment_triangle.json");
  // v2-e0: A's vertex v2 = (2,3) on the link; e1-v0: the chain's v0 on A's e1.
  const ContactMark a = contact_mark(s, {{1, 3}, {3.5, 3}}, "v2-e0");
  EXPECT_FALSE(a.line);
  expect_point(a.p, 2, 3);
  const ContactMark b = contact_mark(s, {{4, 1.5}, {6, 3}}, "e1-v0");
  expect_point(b.p, 4, 1.5);
  EXPECT_THROW(contact_mark(s, {{0, 0}, {2.5, 0}}, "v7-e0"), InputError);  // no vertex 7 in a triangle
}

TEST(StateSvg, WorldMapsOntoThePictureAsDerived) {
  // The link lies inside A's bounding box [0,6] x [0,3], so the box decides:
  // span 6, padding 0.14 * 6 = 0.84 on every side: x in [-0.84, 6.84],
  // y in [-0.84, 3.84]; at 400 px the scale is 400 / 7.68 = 52.083 px per
  // unit. No title: the drawing starts 0.6 font = 0.6 * 400/26 = 9.23 px
  // down, and y flips: Y(y) = 9.23 + (3.84 - y) * 52.083.
  //   v0 (0,0) -> (0.84 * 52.083, 9.23 + 200)    = (43.75, 209.23)
  //   v1 (6,0) -> (6.84 * 52.083, 209.23)        = (356.25, 209.23)
  //   v2 (2,3) -> (2.84 * 52.083, 9.23 + 43.75)  = (147.92, 52.98)
  const Scene s = scene("segment_triangle.json");
  StatePicture p;
  p.vertices = {{1, 0}, {3.5, 0}};
  p.cf = {"e0-e0"};
  const std::string svg = state_svg(s, p);
  EXPECT_NE(svg.find("<polygon points=\"43.75,209.23 356.25,209.23 147.92,52.98\""), std::string::npos) << svg;
  // Height: the drawing (4.68 * 52.083 = 243.75) between the top band and a
  // caption band of 2 fonts (30.77): 9.23 + 243.75 + 30.77 = 283.75.
  EXPECT_NE(svg.find("height=\"283.75\""), std::string::npos);
  // The line contact is a band from (1,0) to (3.5,0): x 95.83 .. 226.04 at y 209.23.
  EXPECT_NE(svg.find("<line x1=\"95.83\" y1=\"209.23\" x2=\"226.04\" y2=\"209.23\""), std::string::npos);
}

TEST(StateSvg, EveryContactJointAndTheCfAreLabelled) {
  const Scene s = scene("notch_two_links.json");
  StatePicture p;
  p.vertices = {{24.0 / 5, 76.0 / 15}, {3, 8.0 / 3}, {9.0 / 5, 64.0 / 15}};  // the classify test's configuration
  p.cf = {"v3-e0", "v5-e1"};
  p.joint_states = {"--"};
  p.title = "state 0";
  SvgOptions o;
  o.css_class = "state-picture";
  const std::string svg = state_svg(s, p, o);
  EXPECT_NE(svg.find("class=\"state-picture\""), std::string::npos);
  EXPECT_NE(svg.find(">v3-e0</text>"), std::string::npos);
  EXPECT_NE(svg.find(">v5-e1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">v1 --</text>"), std::string::npos);           // the joint with its state
  EXPECT_NE(svg.find(">{v3-e0, v5-e1}</text>"), std::string::npos);  // the caption
  EXPECT_NE(svg.find(">state 0</text>"), std::string::npos);
  for (int v = 0; v < 7; ++v) EXPECT_NE(svg.find(">v" + std::to_string(v) + "</text>"), std::string::npos) << v;  // A's vertices
  // Three chain vertices and two point contacts: five circles.
  EXPECT_EQ(count(svg, "<circle"), 5u);
  EXPECT_THROW(state_svg(s, StatePicture{{{0, 0}}, {}, {}, "", {}}), std::invalid_argument);  // 1 vertex for 2 links
}

TEST(PathSvg, TheAnimationHoldsEveryFrameInOrder) {
  const Scene s = scene("segment_triangle.json");
  PathPicture p;
  p.frames = {{{1, 0}, {3.5, 0}}, {{1.5, 0.5}, {4, 0.5}}, {{2, 1}, {4.5, 1}}};
  p.from_cf = {"e0-e0"};
  p.to_cf = {"v2-e0"};
  p.changing_from = {"e0-e0"};
  p.title = "t";
  const std::string svg = path_animation_svg(s, p);
  // One polyline animation and two per chain vertex (cx, cy).
  EXPECT_EQ(count(svg, "<animate "), 1u + 2u * 2u);
  // The frames plus a hold at each end: 5 values and 5 key times from 0 to 1, increasing.
  std::smatch m;
  const std::string anim = svg.substr(svg.find("attributeName=\"points\""));
  ASSERT_TRUE(std::regex_search(anim, m, std::regex("keyTimes=\"([^\"]*)\"")));
  std::vector<double> times;
  std::stringstream ss(m[1].str());
  for (std::string t; std::getline(ss, t, ';');) times.push_back(std::stod(t));
  ASSERT_EQ(times.size(), 5u);
  EXPECT_EQ(times.front(), 0);
  EXPECT_EQ(times.back(), 1);
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_LT(times[i - 1], times[i]);
  ASSERT_TRUE(std::regex_search(anim, m, std::regex("values=\"([^\"]*)\"")));
  EXPECT_EQ(count(m[1].str(), ";"), 4u);
  // The filmstrip: three panels side by side, 3 x 400 px wide.
  const std::string strip = path_filmstrip_svg(s, p, {}, 3);
  EXPECT_NE(strip.find("width=\"1200.00\""), std::string::npos);
  EXPECT_NE(strip.find(">start</text>"), std::string::npos);
  EXPECT_NE(strip.find(">end</text>"), std::string::npos);
}

// The view of a generated graph file agrees with the graph it came from.
class GraphViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    graph_ = new ContactStateGraph(generate_graph(scene("segment_triangle.json"), GenerateOptions{}));
    path_ = new std::string(::testing::TempDir() + "/csgen_view_segment_triangle.json");
    write_text_file(*path_, graph_file_text(*graph_));
  }
  static void TearDownTestSuite() {
    std::remove(path_->c_str());
    delete graph_;
    delete path_;
  }
  static ContactStateGraph* graph_;
  static std::string* path_;
};
ContactStateGraph* GraphViewTest::graph_ = nullptr;
std::string* GraphViewTest::path_ = nullptr;

TEST_F(GraphViewTest, ReadsWhatWasWritten) {
  ASSERT_TRUE(looks_like_graph_file(*path_));
  const GraphView v = read_graph_view(*path_);
  ASSERT_EQ(v.states.size(), graph_->states.size());
  ASSERT_EQ(v.transitions.size(), graph_->transitions.size());
  EXPECT_EQ(v.mode, "certified");
  for (std::size_t i = 0; i < v.states.size(); ++i) {
    EXPECT_EQ(v.states[i].cf.size(), graph_->states[i].cf.cardinality());
    EXPECT_EQ(v.states[i].b_labels.size(), 2u);      // a one-link chain: v0, v1
    EXPECT_TRUE(v.states[i].joint_states.empty());   // and no joints
    EXPECT_FALSE(v.states[i].certificate.empty());
  }
  for (std::size_t i = 0; i < v.transitions.size(); ++i) {
    const Transition& t = graph_->transitions[i];
    std::size_t pieces = 0;
    for (const auto& seg : t.witness->segments) pieces += seg.pieces.size();
    EXPECT_EQ(v.transitions[i].pieces, int(pieces)) << i;  // counted while skipping them
    EXPECT_EQ(v.transitions[i].segments, int(t.witness->segments.size()));
    // What is drawn is the certified path: 12 configurations along its pieces.
    EXPECT_EQ(v.transitions[i].samples.size(), t.witness->samples.size());
    EXPECT_EQ(v.transitions[i].samples.size(), 12u);
  }
  // The summary's piece count is what the file holds (what csgen verify checks).
  std::size_t pieces = 0;
  for (const auto& t : graph_->transitions)
    for (const auto& seg : t.witness->segments) pieces += seg.pieces.size();
  ASSERT_FALSE(v.stats.empty());
  EXPECT_EQ(v.stats.back().second, std::to_string(pieces));
  // Which variants found the motions: their counts add up to the transitions.
  auto by_variant = std::find_if(v.stats.begin(), v.stats.end(),
                                 [](const auto& row) { return row.first == "motions found, by search variant"; });
  ASSERT_NE(by_variant, v.stats.end());
  long sum = 0;
  std::istringstream in(by_variant->second);
  for (std::string word; in >> word;) sum += std::isdigit(static_cast<unsigned char>(word[0])) ? std::stol(word) : 0;
  EXPECT_EQ(sum, long(graph_->transitions.size())) << by_variant->second;
}

TEST_F(GraphViewTest, RepresentativesAndRegionsReachTheReport) {
  // What the file says of each state's representatives and regions is what
  // the view reads and the report prints: "k representatives in r regions",
  // with the groups when some are joined.
  const GraphView v = read_graph_view(*path_);
  ReportOptions o;
  o.graph_picture = false;
  const std::string page = report_html(v, o).html;
  int several = 0;
  for (std::size_t i = 0; i < v.states.size(); ++i) {
    const ContactState& st = graph_->states[i];
    EXPECT_EQ(v.states[i].representatives, int(st.representative_count()));
    if (st.representative_count() < 2) continue;
    ++several;
    EXPECT_EQ(v.states[i].regions, st.regions());
    const std::size_t r = st.regions().size();
    const std::string line = std::to_string(st.representative_count()) + " representatives in " + std::to_string(r) +
                             " region" + (r == 1 ? "" : "s");
    EXPECT_NE(page.find(line), std::string::npos) << line;
  }
  EXPECT_GT(several, 0);  // segment_triangle keeps several for some states
}

TEST_F(GraphViewTest, TheGraphPictureDrawsEachPairOfOppositeTransitionsOnce) {
  const GraphView v = read_graph_view(*path_);
  std::set<std::pair<int, int>> pairs;
  for (const auto& t : v.transitions) pairs.insert({std::min(t.from, t.to), std::max(t.from, t.to)});
  const std::string dot = graph_view_dot(v, "dot");
  EXPECT_EQ(count(dot, " -> "), pairs.size());
  EXPECT_EQ(count(dot, "subgraph cluster_card"), 1u);  // every state here has one PC
  EXPECT_EQ(count(dot, "peripheries=2"), 1u);          // one seed
  EXPECT_EQ(count(graph_view_dot(v, "sfdp"), "subgraph"), 0u);
  EXPECT_EQ(graph_engine(v, "auto"), "dot");  // 18 states
}

TEST_F(GraphViewTest, BadViewFilesNameThePlace) {
  std::ifstream in(*path_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A transition's sample with one coordinate too few.
  const std::size_t at = text.find("\"samples\":[[", text.find("\"transitions\""));
  ASSERT_NE(at, std::string::npos);
  const std::size_t comma = text.find(',', at + 12);
  const std::string bad = text.substr(0, at + 12) + text.substr(comma + 1);
  const std::string bad_path = *path_ + ".bad.json";
  write_text_file(bad_path, bad);
  try {
    read_graph_view(bad_path);
    ADD_FAILURE() << "accepted a short sample";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".samples[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 4 coordinates"), std::string::npos) << e.what();
  }
  std::remove(bad_path.c_str());
}

}  // namespace
}  // namespace csgen
