// The csgen command line, run as a user runs it: exit codes and one-line errors.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace {

struct CommandResult {
  int code;
  std::string out, err;
};

CommandResult run(const std::string& args) {
  // One stderr file per process and call: ctest runs these tests in parallel.
  static int calls = 0;
  const std::string err_file =
      ::testing::TempDir() + "/csgen_stderr_" + std::to_string(getpid()) + "_" + std::to_string(++calls) + ".txt";
  const std::string cmd = std::string(CSGEN_BINARY) + " " + args + " 2>" + err_file;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  int status = pclose(pipe);
  std::string err;
  if (FILE* f = std::fopen(err_file.c_str(), "r")) {
    while (std::fgets(buf.data(), buf.size(), f)) err += buf.data();
    std::fclose(f);
  }
  std::remove(err_file.c_str());
  return {WEXITSTATUS(status), out, err};
}

std::string scene(const std::string& name) { return std::string(CSGEN_SOURCE_DIR) + "/scenes/" + name; }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, ClassifyPrintsTheExactCf) {
  CommandResult r = run("classify " + scene("notch_two_links.json") + " --vertices '24/5,76/15 3,8/3 9/5,64/15'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("CF          {v3-e0, v5-e1}  (cardinality 2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("free        yes"), std::string::npos);
}

TEST(Cli, ClassifyJsonHasTheDocumentedFields) {
  CommandResult r = run("classify " + scene("segment_triangle.json") + " --vertices '1,0.5 3.5,0.5' --json --stats");
  ASSERT_EQ(r.code, 0) << r.err;  // a well-formed configuration: exit 0 even when not free
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["cf"].is_array());
  EXPECT_TRUE(j["touching"].is_array());
  EXPECT_TRUE(j["joint_states"].is_object());
  EXPECT_EQ(j["free"], false);
  EXPECT_EQ(j["why_not_free"][0], "link e0 has its end v0 strictly inside A");
  EXPECT_GT(j["predicate_stats"]["orientation"]["interval"].get<int>(), 0);
}

TEST(Cli, WrongLinkLengthIsABadInput) {
  CommandResult r = run("classify " + scene("segment_triangle.json") + " --vertices '0,0 2,0'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--vertices: link e0 from v0 to v1 has squared length 4"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, BadPcNamesTheElement) {
  CommandResult r = run("hypothesize " + scene("segment_triangle.json") + " --cf '{v7-e0}'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "csgen: error: --cf: PC \"v7-e0\": polygon A has no vertex v7 (it has v0..v2)\n");
}

TEST(Cli, BadSceneFileIsOneLineWithFileAndPlace) {
  const std::string path = ::testing::TempDir() + "/bad_scene.json";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(R"({"polygon": {"vertices": [[0,0],[1,0]]}, "chain": {"links": [1]}})", f);
  std::fclose(f);
  CommandResult r = run("classify " + path + " --vertices '0,0 1,0'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "csgen: error: " + path + ": polygon.vertices: a polygon needs at least 3 vertices, got 2\n");
  CommandResult missing = run("classify /nonexistent.json --vertices '0,0 1,0'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(lines(missing.err), 1);
}

TEST(Cli, BadArgumentsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("classify").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  CommandResult r = run("classify paper --vertices '1,2,3'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_EQ(run("--help").code, 0);
}

TEST(Cli, HypothesizeThePapersSeed) {
  CommandResult r = run("hypothesize paper --cf '{v0-e0, v1-e1, v2-e2}' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["raw_assignments"], 214);  // 6^3 - 2, see topology/hypotheses_test.cpp
  EXPECT_EQ(j["pruned"].get<int>() + static_cast<int>(j["hypotheses"].size()), j["candidates"].get<int>());
}

TEST(Cli, CertifyThePapersSeedAsJson) {
  CommandResult r = run("certify paper --cf '{v0-e0, v1-e1, v2-e2}' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["kind"], "box");
  EXPECT_EQ(j["precision_bits"], 53);
  EXPECT_EQ(j["certificate"]["box"].size(), 8u);
  EXPECT_EQ(j["certificate"]["slices"].size(), 2u);
  EXPECT_EQ(j["certificate"]["system"].size(), 6u);
}

TEST(Cli, CertifyFailureIsExitZeroWithAReason) {
  // {e0-v0, e1-v1} on segment_triangle: the chord across the corner is inside A.
  CommandResult r = run("certify " + scene("segment_triangle.json") + " --cf '{e0-v0, e1-v1}' --guess '5,0 3.42,1.936' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["certified"], false);
  EXPECT_NE(j["reason"].get<std::string>().find("not free"), std::string::npos);
  CommandResult bad = run("certify " + scene("segment_triangle.json") + " --cf '{v0-e0}' --guess '5,0'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "csgen: error: --guess: expected 2 chain vertices, got 1\n");
}

}  // namespace
