// Scene files: exact reading, and every rejection of DESIGN.md §3 with a
// message naming the problem and the place.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>
#include <sstream>

#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"

namespace csgen {
namespace {

std::string scene_path(const std::string& name) { return std::string(CSGEN_SOURCE_DIR) + "/scenes/" + name; }

// A valid triangle scene; `patch` replaces parts of it.
std::string scene_text(const std::string& polygon = R"([["0","0"],["6","0"],["2","3"]])",
                       const std::string& chain = R"({"links": ["2.5"]})", const std::string& extra = "") {
  return R"({"name": "t", "polygon": {"vertices": )" + polygon + R"(}, "chain": )" + chain + extra + "}";
}

// Expects parse failure; returns the InputError's place and problem.
std::pair<std::string, std::string> rejection(const std::string& text) {
  try {
    parse_scene_text(text, "bad.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    return {e.place(), e.problem()};
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(SceneFile, ReadsThePaperExampleExactly) {
  Scene s = read_scene_file(scene_path("tang_xiao_2007.json"));
  EXPECT_EQ(s.name, "tang-xiao-2007-fig10");
  ASSERT_EQ(s.polygon.size(), 3u);
  EXPECT_EQ(s.polygon.vertex(0).x, ratio(1996667, 1000000));
  EXPECT_EQ(s.polygon.vertex(0).y, ratio(299555, 100000));
  ASSERT_EQ(s.chain.links(), 3u);
  EXPECT_EQ(s.chain.length(1), ratio(106, 25));  // "4.24"
  EXPECT_EQ(s.chain.length(2), ratio(559, 100));
  // (1.996667, 2.99555), (0, 0), (6, 0): cross((-2,-3), (4,-3)) > 0, counter-clockwise, convex.
  EXPECT_EQ(s.polygon.orientation(), 1);
  EXPECT_TRUE(s.polygon.is_convex());
  ASSERT_EQ(s.seeds.size(), 1u);
  EXPECT_EQ(s.seeds[0].pcs, (std::vector<std::string>{"v0-e0", "v1-e1", "v2-e2"}));
  ASSERT_TRUE(s.seeds[0].guess.has_value());
  EXPECT_DOUBLE_EQ((*s.seeds[0].guess)[3][0], 6.343);
  EXPECT_FALSE(s.chain.has_joint_limits());
}

TEST(SceneFile, BuiltInPaperExampleIsTheScenesFile) {
  Scene file = read_scene_file(scene_path("tang_xiao_2007.json"));
  EXPECT_EQ(scene_to_json(builtin_paper_scene()), scene_to_json(file));
}

TEST(SceneFile, NotchHasAReflexVertexAndJointLimits) {
  Scene s = read_scene_file(scene_path("notch_two_links.json"));
  // (0,0) (6,0) (6,4) (4,4) (3,1.5) (2,4) (0,4): counter-clockwise; at v4 = (3, 1.5)
  // the boundary turns clockwise (cross((-1,-2.5), (-1,2.5)) = -5 < 0): reflex.
  EXPECT_EQ(s.polygon.orientation(), 1);
  EXPECT_FALSE(s.polygon.vertex_convex(4));
  EXPECT_TRUE(s.polygon.vertex_convex(3));
  EXPECT_FALSE(s.polygon.is_convex());
  ASSERT_TRUE(s.chain.has_joint_limits());
  EXPECT_EQ(s.chain.joint_limit(1).lo_deg, Rational(-150));
}

TEST(SceneFile, ClockwiseNumberingIsKept) {
  Scene s = parse_scene_text(scene_text(R"([["0","0"],["2","3"],["6","0"]])"), "cw.json");
  EXPECT_EQ(s.polygon.orientation(), -1);
  EXPECT_EQ(s.polygon.vertex(1).x, Rational(2));  // the user's numbering
  EXPECT_TRUE(s.polygon.is_convex());
}

TEST(SceneFile, AcceptsJsonNumbersStringsAndFractions) {
  Scene s = parse_scene_text(scene_text(R"([[0, 0], [6.0, "0"], ["2", "3/1"]])", R"({"links": [2.5]})"), "x.json");
  EXPECT_EQ(s.chain.length(0), ratio(5, 2));
  // A JSON float literal is read from its text: 0.1 is exactly 1/10.
  Scene t = parse_scene_text(scene_text(R"([[0, 0], [0.1, 0], [0, 0.1]])"), "x.json");
  EXPECT_EQ(t.polygon.vertex(1).x, ratio(1, 10));
}

TEST(SceneFile, RoundTripsThroughItsJsonForm) {
  Scene s = read_scene_file(scene_path("notch_two_links.json"));
  Scene back = scene_from_json(parse_json_exact(scene_to_json(s).dump(), "rt"), "rt");
  EXPECT_EQ(scene_to_json(back), scene_to_json(s));
  EXPECT_EQ(back.polygon.vertex(4).y, ratio(3, 2));
}

TEST(SceneRejects, FewerThanThreeVertices) {
  auto [place, problem] = rejection(scene_text(R"([["0","0"],["1","0"]])"));
  EXPECT_EQ(place, "polygon.vertices");
  EXPECT_EQ(problem, "a polygon needs at least 3 vertices, got 2");
}

TEST(SceneRejects, RepeatedVertex) {
  auto [place, problem] = rejection(scene_text(R"([["0","0"],["4","0"],["0","0.0"],["0","3"]])"));
  EXPECT_EQ(place, "polygon.vertices[2]");
  EXPECT_EQ(problem, "repeats vertex v0 (0, 0)");
}

TEST(SceneRejects, ThreeConsecutiveCollinearVertices) {
  // (0,0), (2,0), (4,0) are collinear at v1.
  auto [place, problem] = rejection(scene_text(R"([["0","0"],["2","0"],["4","0"],["2","3"]])"));
  EXPECT_EQ(place, "polygon.vertices[1]");
  EXPECT_EQ(problem, "vertices v0, v1, v2 are collinear (three consecutive collinear vertices)");
}

TEST(SceneRejects, SelfIntersection) {
  // A bow tie: e0 from (0,0) to (4,4) crosses e2 from (4,0) to (0,4).
  auto [place, problem] = rejection(scene_text(R"([["0","0"],["4","4"],["4","0"],["0","4"]])"));
  EXPECT_EQ(place, "polygon");
  EXPECT_EQ(problem, "edges e0 and e2 intersect (the polygon must be simple)");
}

TEST(SceneRejects, SelfTouchingAtAVertex) {
  // v3 = (2, 0) lies on e0 from (0,0) to (4,0): not simple.
  auto [place, problem] = rejection(scene_text(R"([["0","0"],["4","0"],["4","3"],["2","0"],["0","3"]])"));
  EXPECT_EQ(place, "polygon");
  EXPECT_NE(problem.find("intersect"), std::string::npos);
}

TEST(SceneRejects, NonFiniteAndAbsurdNumbers) {
  auto [p1, m1] = rejection(scene_text(R"([["nan","0"],["6","0"],["2","3"]])"));
  EXPECT_EQ(p1, "polygon.vertices[0][0]");
  EXPECT_EQ(m1, "not a finite number: \"nan\"");
  auto [p2, m2] = rejection(scene_text(R"([["0","0"],["6","1e30"],["2","3"]])"));
  EXPECT_EQ(p2, "polygon.vertices[1][1]");
  EXPECT_EQ(m2.rfind("absurd magnitude", 0), 0u) << m2;
  auto [p3, m3] = rejection(scene_text(R"([["0","0"],["6","0"],["2", true]])"));
  EXPECT_EQ(p3, "polygon.vertices[2][1]");
  EXPECT_EQ(m3, "expected a number");
}

TEST(SceneRejects, BadLinks) {
  auto [p1, m1] = rejection(scene_text(R"([["0","0"],["6","0"],["2","3"]])", R"({"links": ["2", "0"]})"));
  EXPECT_EQ(p1, "chain.links[1]");
  EXPECT_EQ(m1, "link length must be positive, got 0");
  auto [p2, m2] = rejection(scene_text(R"([["0","0"],["6","0"],["2","3"]])", R"({"links": []})"));
  EXPECT_EQ(p2, "chain.links");
  EXPECT_EQ(m2, "a chain needs at least one link");
}

TEST(SceneRejects, BadJointLimits) {
  const std::string tri = R"([["0","0"],["6","0"],["2","3"]])";
  auto [p1, m1] = rejection(scene_text(tri, R"({"links": ["1","1","1"], "joint_limits_deg": [[-90, 90]]})"));
  EXPECT_EQ(p1, "chain.joint_limits_deg");
  EXPECT_EQ(m1, "expected 2 joint limits (one per joint v1..v2), got 1");
  auto [p2, m2] = rejection(scene_text(tri, R"({"links": ["1","1"], "joint_limits_deg": [[-180, 90]]})"));
  EXPECT_EQ(p2, "chain.joint_limits_deg[0]");
  EXPECT_EQ(m2, "joint limits must lie inside (-180, 180) degrees");
  auto [p3, m3] = rejection(scene_text(tri, R"({"links": ["1","1"], "joint_limits_deg": [[30, 30]]})"));
  EXPECT_EQ(m3, "lower limit must be below upper limit");
}

TEST(SceneRejects, MalformedJsonNamesLineAndColumn) {
  auto [place, problem] = rejection("{\n  \"polygon\": {\"vertices\": [[0, 0],, ]}\n}");
  EXPECT_EQ(place.rfind("line 2, column", 0), 0u) << place;
  EXPECT_EQ(problem.rfind("invalid JSON", 0), 0u) << problem;
}

TEST(SceneRejects, UnknownMissingAndDuplicateKeys) {
  auto [p1, m1] = rejection(scene_text(R"([["0","0"],["6","0"],["2","3"]])", R"({"links": ["1"]})", R"(, "seed": [])"));
  EXPECT_EQ(p1, "seed");
  EXPECT_EQ(m1, "unknown key (expected one of: name, description, units, polygon, chain, seeds)");
  auto [p2, m2] = rejection(R"({"polygon": {"vertices": [[0,0],[1,0],[0,1]]}})");
  EXPECT_EQ(p2, "top level");
  EXPECT_EQ(m2, "missing \"chain\"");
  auto [p3, m3] = rejection(R"({"name": "a", "name": "b"})");
  EXPECT_EQ(m3, "duplicate key \"name\"");
}

TEST(SceneRejects, SeedGuessWithWrongVertexCount) {
  auto [place, problem] = rejection(scene_text(R"([["0","0"],["6","0"],["2","3"]])", R"({"links": ["2.5"]})",
                                               R"(, "seeds": [{"cf": ["v2-e0"], "guess": {"vertices": [[0,0]]}}])"));
  EXPECT_EQ(place, "seeds[0].guess.vertices");
  EXPECT_EQ(problem, "expected 2 chain vertices, got 1");
}

TEST(SceneRejects, DeepNestingAndHugeFiles) {
  std::string deep(100, '[');
  auto [place, problem] = rejection(deep);
  EXPECT_EQ(problem, "JSON nesting deeper than 64 levels");
  JsonLimits small;
  small.max_bytes = 10;
  EXPECT_THROW(parse_json_exact(std::string(11, ' '), "big.json", small), InputError);
}

TEST(SceneRejects, MissingFile) {
  try {
    read_scene_file("/nonexistent/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.json: cannot open file");
  }
}

// count_only: the listed keys' arrays and objects are parsed but stored as
// their element counts (direct elements only); everything else is kept.
TEST(ExactJson, CountOnlyKeysKeepTheirSizeNotTheirContent) {
  const nlohmann::json j = parse_json_exact(
      R"({"a": {"pieces": [{"x": [1, 2, 3]}, [4, [5]], 6], "rows": {"p": 1, "q": 2}, "keep": [1.5, 2]},
          "pieces": 7, "b": [{"pieces": []}]})",
      "t.json", {}, {"pieces", "rows"});
  EXPECT_EQ(j["a"]["pieces"], 3);          // an object, an array and a number
  EXPECT_EQ(j["a"]["rows"], 2);            // an object's members count too
  EXPECT_EQ(j["a"]["keep"][0], "1.5");     // float literals stay exact text
  EXPECT_EQ(j["pieces"], 7);               // a scalar under the key is kept as it is
  EXPECT_EQ(j["b"][0]["pieces"], 0);
  // What is skipped must still be JSON.
  EXPECT_THROW(parse_json_exact(R"({"pieces": [1, }]})", "t.json", {}, {"pieces"}), InputError);
}

// Streaming one top-level array (a graph file's transitions): its
// elements come one by one with their indices, the members before it are
// seen when it opens, and the rest of the document is kept with the
// element count in the array's place. The file is read as a stream, so a
// compressed file reads the same and a parse error still names its line.
TEST(ExactJson, AStreamedArrayHandsOnItsElementsInOrder) {
  const std::string path = ::testing::TempDir() + "/csgen_stream_" + std::to_string(::getpid()) + ".json";
  {
    std::ofstream f(path);
    f << R"({"head": {"n": 2.50}, "items": [{"items": [1, 2]}, 7, [8, [9]], "x", 0.1],
             "after": 3, "b": [{"items": []}]})";
  }
  std::vector<std::string> elements;
  std::vector<std::size_t> indices;
  nlohmann::json seen_before;
  JsonArrayStream stream{"items", [&](nlohmann::json& before) { seen_before = before; },
                         [&](nlohmann::json&& e, std::size_t i) {
                           elements.push_back(e.dump());
                           indices.push_back(i);
                           return true;
                         }};
  const nlohmann::json rest = read_json_file_exact_streaming(path, stream);
  // A nested "items" is not the top-level array: it stays in its element.
  EXPECT_EQ(elements, (std::vector<std::string>{R"({"items":[1,2]})", "7", "[8,[9]]", R"("x")", R"("0.1")"}));
  EXPECT_EQ(indices, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(seen_before["head"]["n"], "2.50");  // exact text, as parse_json_exact keeps it
  EXPECT_FALSE(seen_before.contains("after"));
  EXPECT_EQ(rest["items"], 5);
  EXPECT_EQ(rest["after"], 3);
  EXPECT_EQ(rest["b"][0]["items"].size(), 0u);
  // Errors: the place of a syntax error (line 3 of the text below), a
  // duplicate of the streamed key, and what the callbacks throw.
  {
    std::ofstream f(path);
    f << "{\"items\": [1,\n 2,\n ]}";
  }
  try {
    read_json_file_exact_streaming(path, stream);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place().rfind("line 3, column", 0), 0u) << e.what();
  }
  {
    std::ofstream f(path);
    f << R"({"items": [], "items": []})";
  }
  EXPECT_THROW(read_json_file_exact_streaming(path, stream), InputError);
  {
    std::ofstream f(path);
    f << R"({"items": [1, 2, 3]})";
  }
  JsonArrayStream refusing{"items", [](nlohmann::json&) {},
                           [&](nlohmann::json&&, std::size_t i) {
                             if (i == 1) throw InputError(path, "items[1]", "refused");
                             return true;
                           }};
  EXPECT_THROW(read_json_file_exact_streaming(path, refusing), InputError);
  std::remove(path.c_str());
}

// What a streamed read holds at once is bounded by limits.max_bytes (a
// hostile file cannot make it hold more): elements dropped as they come
// do not count, what is not streamed and elements kept do. With a 1 MiB
// bound: 3 MiB of 1 KB elements read; a 2 MiB member, or the same
// elements kept, refused.
TEST(ExactJson, AStreamedReadHoldsAtMostTheLimit) {
  const std::string path = ::testing::TempDir() + "/csgen_stream_held_" + std::to_string(::getpid()) + ".json";
  const std::string element = "\"" + std::string(1000, 'x') + "\"";
  auto write = [&](const std::string& head) {
    std::ofstream f(path);
    f << "{" << head << "\"items\": [";
    for (int k = 0; k < 3000; ++k) f << (k ? "," : "") << element;
    f << "]}";
  };
  JsonLimits limits;
  limits.max_bytes = std::size_t(1) << 20;
  std::size_t seen = 0;
  auto stream = [&](bool drop) {
    return JsonArrayStream{"items", [](nlohmann::json&) {}, [&, drop](nlohmann::json&&, std::size_t) {
                             ++seen;
                             return drop;
                           }};
  };
  write("");
  EXPECT_EQ(read_json_file_exact_streaming(path, stream(true), limits, std::size_t(64) << 20)["items"], 3000);
  EXPECT_EQ(seen, 3000u);
  auto refusal = [&](bool drop) {
    try {
      read_json_file_exact_streaming(path, stream(drop), limits, std::size_t(64) << 20);
    } catch (const InputError& e) {
      return e.problem();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal(false), "more than 1 MiB of text to hold at once");
  write("\"head\": \"" + std::string(std::size_t(2) << 20, 'y') + "\", ");
  EXPECT_EQ(refusal(true), "more than 1 MiB of text to hold at once");
  // The file's own cap still holds (here below its 3 MiB).
  write("");
  try {
    read_json_file_exact_streaming(path, stream(true), limits, std::size_t(2) << 20);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "file is larger than 2 MiB");
  }
  std::remove(path.c_str());
}

// Large polygons (issue 15): validation sorts the vertices to find
// repetitions and sweeps the edges' bounding boxes for crossings, where it
// compared every pair (10 000 vertices took about a minute in exact
// arithmetic). The polygon: A's vertices on the strictly convex parabola
// arc y = x^2 / m for x = 0..m-1 (no three collinear), closed by the chord
// back to (0, 0): simple and convex.
std::vector<ExactPoint> parabola(int m) {
  std::vector<ExactPoint> v;
  for (int k = 0; k < m; ++k) v.push_back({Rational(k), Rational(k) * Rational(k) / Rational(m)});
  return v;
}

TEST(LargePolygons, TenThousandVerticesValidate) {
  const Polygon p(parabola(10000));
  EXPECT_EQ(p.size(), 10000u);
  EXPECT_TRUE(p.is_convex());
}

TEST(LargePolygons, TheFirstFaultInTheUsersNumberingIsNamed) {
  // A repetition: v7000 moved onto v20 (and v9000 onto v20 too): v20 is
  // repeated first at v7000.
  std::vector<ExactPoint> v = parabola(10000);
  v[7000] = v[20];
  v[9000] = v[20];
  try {
    Polygon p(v, "big.json", "polygon");
    FAIL() << "accepted a repeated vertex";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "polygon.vertices[7000]");
    EXPECT_EQ(e.problem(), "repeats vertex v20 (20, 0.04)");
  }
  // A crossing: the polygon lies between the arc and the chord e9999 from
  // (9999, 9999^2/m) back to (0, 0), y = 0.9999 x; v5000 pulled up to
  // (5000, 100000), above the chord: its edges e4999 and e5000 cross e9999,
  // and the first pair in the numbering is (e4999, e9999).
  v = parabola(10000);
  v[5000] = {Rational(5000), Rational(100000)};
  try {
    Polygon p(v, "big.json", "polygon");
    FAIL() << "accepted a self-intersecting polygon";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "edges e4999 and e9999 intersect (the polygon must be simple)");
  }
}

// The caps say what they are and why (docs/reliability.md, "Resource
// limits"): one more vertex or link than csgen accepts is bad input
// naming the list, with the count and the limit.
TEST(ResourceLimits, ScenesBeyondTheCapsAreRefusedWithTheReason) {
  auto problem = [](const std::string& text) {
    try {
      parse_scene_text(text, "big.json");
    } catch (const InputError& e) {
      return e.place() + ": " + e.problem();
    }
    return std::string("accepted");
  };
  std::string links = "[\"1\"";
  for (int k = 1; k < 31; ++k) links += ", \"1\"";
  links += "]";
  EXPECT_EQ(problem(R"({"polygon": {"vertices": [["0","0"],["4","0"],["2","3"]]}, "chain": {"links": )" + links + "}}"),
            "chain.links: 31 links, more than the 30 csgen accepts (a longer chain's certificates exceed the checker's caps: "
            "docs/reliability.md)");
  std::string vertices = "[";
  for (int k = 0; k < 100001; ++k) vertices += std::string(k ? "," : "") + "[\"" + std::to_string(k) + "\",\"" + std::to_string(k % 2) + "\"]";
  vertices += "]";
  EXPECT_EQ(problem(R"({"polygon": {"vertices": )" + vertices + R"(}, "chain": {"links": ["1"]}})"),
            "polygon.vertices: 100001 vertices, more than the 100000 csgen accepts (beyond, generate and verify would take hours: "
            "docs/reliability.md)");
}

}  // namespace
}  // namespace csgen
