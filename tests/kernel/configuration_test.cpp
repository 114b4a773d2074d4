#include <gtest/gtest.h>

#include "csgen/kernel/configuration.h"

namespace csgen {
namespace {

Chain chain(std::vector<Rational> lengths) { return Chain(std::move(lengths)); }

TEST(Configuration, FromVerticesChecksLinkLengthsExactly) {
  Chain c = chain({ratio(5, 2)});
  // (0,0) to (1.5, 2): 1.5^2 + 2^2 = 6.25 = 2.5^2.
  Configuration ok = Configuration::from_vertices(c, {{0, 0}, {ratio(3, 2), 2}});
  EXPECT_EQ(ok.vertex(1).y, Rational(2));
  try {
    Configuration::from_vertices(c, {{0, 0}, {ratio(3, 2), Rational(2) + ratio(1, 1000000)}});
    FAIL() << "a length off by a millionth must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link e0 from v0 to v1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Configuration::from_vertices(c, {{0, 0}}), std::invalid_argument);
}

TEST(Configuration, HalfAngleTangentsGiveExactRotations) {
  // t = 1/2: cos = (1 - 1/4)/(1 + 1/4) = 3/5, sin = 1/(5/4) = 4/5.
  ExactPoint u = unit_from_half_tangent(ratio(1, 2));
  EXPECT_EQ(u.x, ratio(3, 5));
  EXPECT_EQ(u.y, ratio(4, 5));
  // t = 1 is a quarter turn.
  ExactPoint q = unit_from_half_tangent(Rational(1));
  EXPECT_EQ(q.x, Rational(0));
  EXPECT_EQ(q.y, Rational(1));
}

TEST(Configuration, FromPoseChainsRotationsExactly) {
  Chain c = chain({Rational(5), Rational(2), ratio(106, 25)});
  // Base at (1, 1) heading along (3/5, 4/5); joint 1 turns by a quarter turn
  // (t = 1), joint 2 by -90 degrees (t = -1).
  Configuration cfg = Configuration::from_pose(c, {1, 1}, ratio(1, 2), {Rational(1), Rational(-1)});
  // p1 = (1,1) + 5 (3/5, 4/5) = (4, 5); link 1 heads (-4/5, 3/5): p2 = (4 - 8/5, 5 + 6/5);
  // link 2 heads back along (3/5, 4/5): p3 = p2 + 106/25 (3/5, 4/5).
  EXPECT_EQ(cfg.vertex(1).x, Rational(4));
  EXPECT_EQ(cfg.vertex(1).y, Rational(5));
  EXPECT_EQ(cfg.vertex(2).x, ratio(12, 5));
  EXPECT_EQ(cfg.vertex(2).y, ratio(31, 5));
  EXPECT_EQ(cfg.vertex(3).x, ratio(12, 5) + ratio(318, 125));
  // Every link length is exact, so from_vertices accepts the result.
  EXPECT_NO_THROW(Configuration::from_vertices(c, cfg.vertices()));
  auto f = cfg.to_float();
  EXPECT_DOUBLE_EQ(f[2][1], 6.2);
}

TEST(VertexList, ParsesExactDecimalsAndFractions) {
  auto v = parse_vertex_list("24/5,76/15  3,8/3 1.8,4.2");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].y, ratio(76, 15));
  EXPECT_EQ(v[2].x, ratio(9, 5));
  EXPECT_EQ(format_vertex_list(v), "4.8,76/15 3,8/3 1.8,4.2");
  EXPECT_THROW(parse_vertex_list("1,2,3"), std::invalid_argument);
  EXPECT_THROW(parse_vertex_list("1;2"), std::invalid_argument);
  EXPECT_THROW(parse_vertex_list("1,nan"), std::invalid_argument);
  EXPECT_THROW(parse_vertex_list("  "), std::invalid_argument);
}

}  // namespace
}  // namespace csgen
