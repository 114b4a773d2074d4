// The csgen command line, run as a user runs it: exit codes and one-line errors.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

namespace {

struct CommandResult {
  int code;
  std::string out, err;
};

// A shell command line (its stderr captured), and csgen with arguments.
CommandResult run_shell(const std::string& command) {
  // One stderr file per process and call: ctest runs these tests in parallel.
  static int calls = 0;
  const std::string err_file =
      ::testing::TempDir() + "/csgen_stderr_" + std::to_string(getpid()) + "_" + std::to_string(++calls) + ".txt";
  const std::string cmd = "(" + command + ") 2>" + err_file;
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
CommandResult run(const std::string& args) { return run_shell(std::string(CSGEN_BINARY) + " " + args); }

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

TEST(Cli, HypothesizeRefusesACfTooLongToWalk) {
  // Found by fuzzing (fuzz/regressions/cf/): 6^9 - 2 = 10 077 694
  // keep/change/remove assignments (each vi-ej has 4 neighbours), beyond
  // the 10^6 csgen walks; before the limit the command ran for minutes.
  CommandResult r = run("hypothesize paper --cf '{v0-e0, v0-e1, v0-e2, v1-e0, v1-e1, v1-e2, v2-e0, v2-e1, v2-e2}'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("csgen: error: --cf: {v0-e0, v0-e1, v0-e2, v1-e0, v1-e1, v1-e2, v2-e0, v2-e1, v2-e2} has 9 PCs and "
                       "10077694 keep/change/remove assignments; csgen hypothesizes at most 1000000"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, AGraphCutAtTheStateCapSaysSoAndStillVerifies) {
  // Resource limits (issue 15): generate stops adding states at
  // --max-states and says the graph is incomplete, instead of a silently
  // smaller graph. The segment-against-triangle graph has 18 states; cut at
  // 5, the seed's four neighbours ({e1-e0}, {e2-e0}, {v2-v0}, {v2-v1}) are
  // states and the motions out of them into new CFs are left out. What is
  // there is certified: verify accepts it.
  const std::string out = ::testing::TempDir() + "/csgen_cap_" + std::to_string(getpid()) + ".json";
  CommandResult r = run("generate " + scene("segment_triangle.json") + " --max-states 5 -o " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("INCOMPLETE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the graph reached 5 states, the cap (--max-states)"), std::string::npos) << r.out;
  CommandResult v = run("verify " + out);
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_NE(v.out.find("verified  5 states"), std::string::npos) << v.out;
  std::remove(out.c_str());
  EXPECT_EQ(run("generate " + scene("segment_triangle.json") + " --max-states 0").code, 2);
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

std::string slurp(const std::string& path) {
  std::string out;
  if (FILE* f = std::fopen(path.c_str(), "r")) {
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) out.append(buf.data(), n);
    std::fclose(f);
  }
  return out;
}
bool exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

TEST(Cli, GenerateProgressIsALineARoundWhenAsked) {
  // Not on a terminal (the test captures stderr): a short run prints no
  // progress unless asked (lines start after 10 s); with --progress a line
  // of its own after every BFS round. The BFS ends when its frontier is
  // empty, so the last line says frontier 0 and the states of the summary
  // (the segment-against-triangle scene: 18 states, README); the states
  // and the hypotheses checked never fall from one round to the next.
  const std::string out = ::testing::TempDir() + "/csgen_progress_" + std::to_string(getpid()) + ".json";
  CommandResult plain = run("generate " + scene("segment_triangle.json") + " -o " + out);
  EXPECT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  CommandResult r = run("generate " + scene("segment_triangle.json") + " --progress -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.err);
  std::string line;
  std::size_t rounds = 0, states = 0, frontier = 1, checked = 0;
  const std::regex form(R"(csgen: [0-9]+\.[0-9] s: states ([0-9]+), frontier ([0-9]+), hypotheses checked ([0-9]+) \([0-9]+/s\))");
  while (std::getline(in, line)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, form)) << line;
    EXPECT_GE(std::stoul(m[1]), states) << line;
    EXPECT_GE(std::stoul(m[3]), checked) << line;
    states = std::stoul(m[1]);
    frontier = std::stoul(m[2]);
    checked = std::stoul(m[3]);
    ++rounds;
  }
  EXPECT_GE(rounds, 2u);
  EXPECT_EQ(frontier, 0u);
  EXPECT_EQ(states, 18u);
  EXPECT_NE(r.out.find("states                             18"), std::string::npos) << r.out;
  std::remove(out.c_str());
}

TEST(Cli, GenerateFromAnUnrealizableSeedIsABadInput) {
  // The one-link chain with its ends on e0 and e1 of the triangle: every such
  // segment is a chord of the convex triangle, inside A, so the seed
  // {e0-v0, e1-v1} has no free configuration. Before issue 12 this wrote an
  // empty graph with exit 0; now: one line naming the file and the seed,
  // exit 2, no graph file.
  const std::string dir = ::testing::TempDir() + "/csgen_bad_seed_" + std::to_string(getpid());
  const std::string bad = dir + ".json", out = dir + ".graph.json";
  {
    FILE* f = std::fopen(bad.c_str(), "w");
    std::fputs(R"({"polygon": {"vertices": [["0", "0"], ["6", "0"], ["2", "3"]]}, "chain": {"links": ["2.5"]},
                   "seeds": [{"cf": ["e0-v0", "e1-v1"]}]})", f);
    std::fclose(f);
  }
  CommandResult r = run("generate " + bad + " -q -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("csgen: error: " + bad + ": seeds[0]: {e0-v0, e1-v1} is not certified: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("not free"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out));
  std::remove(bad.c_str());
}

TEST(Cli, AnExhaustedResourceIsExitThree) {
  // DESIGN §6: exit 3 for an internal error or an exhausted resource, never
  // 1 (which verify uses for a refutation). 60 MB of address space is far
  // below what comb_five_links needs (its resident size passes 60 MB within
  // 5 s and grows to hundreds; the paper example now fits in it, issue 16),
  // so an allocation fails within seconds; the command must say so in one
  // line and exit 3, writing nothing.
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space for its shadow: ulimit -v cannot run an "
                  "instrumented csgen at all (it crashes at start; make sanitize, 2026-12-20)";
#endif
  const std::string out = ::testing::TempDir() + "/csgen_oom_" + std::to_string(getpid()) + ".json";
  const std::string cmd =
      "ulimit -v 60000; " + std::string(CSGEN_BINARY) + " generate " + scene("comb_five_links.json") + " -q -o " + out;
  CommandResult limited = run_shell(cmd);
  EXPECT_EQ(limited.code, 3) << limited.err;
  EXPECT_EQ(limited.err, "csgen: internal error: out of memory\n");
  EXPECT_FALSE(exists(out));
}

TEST(Cli, RenderAConfigurationLabelsItsExactCf) {
  // The classify test's configuration: exactly {v3-e0, v5-e1}, joint v1 at "--".
  const std::string out = ::testing::TempDir() + "/csgen_render_" + std::to_string(getpid()) + ".svg";
  CommandResult r = run("render " + scene("notch_two_links.json") + " --vertices '24/5,76/15 3,8/3 9/5,64/15' -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "wrote " + out + ": {v3-e0, v5-e1}\n");
  const std::string svg = slurp(out);
  EXPECT_NE(svg.find(">v3-e0</text>"), std::string::npos);
  EXPECT_NE(svg.find(">v5-e1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">v1 --</text>"), std::string::npos);
  std::remove(out.c_str());
}

TEST(Cli, RenderAndReportRefuseBadInputWithoutWriting) {
  const std::string out = ::testing::TempDir() + "/csgen_render_bad_" + std::to_string(getpid()) + ".svg";
  CommandResult r = run("render " + scene("notch_two_links.json") + " --vertices '24/5,76/15 3,8/3' -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "csgen: error: --vertices: expected 3 chain vertices v0..v2, got 2\n");
  EXPECT_FALSE(exists(out));
  // A graph file made here, then asked for a state it does not have.
  const std::string graph = ::testing::TempDir() + "/csgen_render_graph_" + std::to_string(getpid()) + ".json";
  ASSERT_EQ(run("generate " + scene("segment_triangle.json") + " -q -o " + graph).code, 0);
  r = run("render " + graph + " --state 18 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "csgen: error: --state: no state 18 (the file has 18)\n");
  EXPECT_FALSE(exists(out));
  r = run("render " + graph + " --state 1 --transition 2 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(exists(out));
  // And the same file drawn: a state, a transition, and the report.
  EXPECT_EQ(run("render " + graph + " --transition 2 --filmstrip -o " + out).code, 0);
  EXPECT_NE(slurp(out).find(">start</text>"), std::string::npos);
  const std::string html = out + ".html";
  r = run("report " + graph + " -o " + html + " -q --no-graph");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string page = slurp(html);
  std::size_t pictures = 0;
  for (std::size_t i = page.find("class=\"state-picture\""); i != std::string::npos; i = page.find("class=\"state-picture\"", i + 1)) ++pictures;
  EXPECT_EQ(pictures, 18u);  // the segment-triangle graph's 18 states
  EXPECT_EQ(page.find("http"), page.find("http://www.w3.org/2000/svg"));  // no link out but the SVG namespace
  // A truncated graph file: one line naming the file, exit 2, nothing written.
  const std::string cut = graph + ".cut.json";
  {
    const std::string text = slurp(graph);
    FILE* f = std::fopen(cut.c_str(), "w");
    std::fwrite(text.data(), 1, text.size() / 2, f);
    std::fclose(f);
  }
  std::remove(html.c_str());
  r = run("report " + cut + " -o " + html + " -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(cut), std::string::npos) << r.err;
  EXPECT_FALSE(exists(html));
  for (const std::string& f : {out, graph, cut}) std::remove(f.c_str());
}

}  // namespace

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/csgen_" + name + "_" + std::to_string(getpid()) + ".json";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}
}  // namespace

TEST(Cli, ValidateExitCodes) {
  // Two true states of the segment-triangle scene and their edge (chain v0
  // on e0 at (3, 0) with the link straight down; chain v0 at A's corner
  // (6, 0) with the link along (0.6, -0.8)): exit 0. With the second one's
  // link 2.6 long instead of 2.5: exit 1, the table says so. A PC of an
  // element the triangle lacks: exit 2, one line naming the file and the
  // place, no report.
  const std::string good = write_temp("validate_good", R"({"states": [
      {"cf": ["e0-v0"], "vertices": [[3, 0], [3, -2.5]]},
      {"cf": ["v1-v0"], "vertices": [[6, 0], [7.5, -2]]}], "edges": [[0, 1]]})");
  const std::string report = ::testing::TempDir() + "/csgen_validate_report_" + std::to_string(getpid()) + ".json";
  CommandResult r = run("validate " + scene("segment_triangle.json") + " " + good + " -o " + report);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("  states         2           0         0           0       2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  edges          1           0         0           0       1"), std::string::npos) << r.out;
  r = run("verify " + report);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("a csgen-validation/1 report: 2 states (2 confirmed"), std::string::npos) << r.out;

  const std::string bad = write_temp("validate_bad", R"({"states": [
      {"cf": ["e0-v0"], "vertices": [[3, 0], [3, -2.5]]},
      {"cf": ["v1-v0"], "vertices": [[6, 0], [7.56, -2.08]]}], "edges": [[0, 1]]})");
  r = run("validate " + scene("segment_triangle.json") + " " + bad);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.out.find("refuted state 1 {v1-v0}: link 0 is 2.6 long"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("refuted edge 0 (0 -- 1): its end state 1 is refuted"), std::string::npos) << r.out;

  std::remove(report.c_str());
  const std::string malformed = write_temp("validate_malformed", R"({"states": [
      {"cf": ["e0-v0"], "vertices": [[3, 0], [3, -2.5]]},
      {"cf": ["v1-e3"], "vertices": [[6, 0], [7.5, -2]]}], "edges": [[0, 1]]})");
  r = run("validate " + scene("segment_triangle.json") + " " + malformed + " -o " + report);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "csgen: error: " + malformed + ": states[1].cf: PC \"v1-e3\": chain B has no link e3 (it has e0)\n");
  EXPECT_FALSE(exists(report));
  r = run("validate " + scene("segment_triangle.json") + " " + good + " --tol 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  for (const auto& f : {good, bad, malformed}) std::remove(f.c_str());
}

TEST(Cli, ValidateConfirmsEveryStateOfTheFloatOnlyPaperGraph) {
  // csgen's float-only mode is the first foreign implementation (issue 13):
  // its graph of the paper's example, validated against the certified
  // checks, has every state confirmed (the float views are within 1e-6 of
  // the scene's size of a certified configuration) and nothing refuted.
  const std::string graph = ::testing::TempDir() + "/csgen_float_paper_" + std::to_string(getpid()) + ".json";
  const std::string report = graph + ".validation.json";
  ASSERT_EQ(run("generate --float-only --threads 2 -q -o " + graph).code, 0);
  CommandResult r = run("validate paper " + graph + " --threads 2 -q -o " + report);
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream in(report);
  ASSERT_TRUE(in.good());
  // Only the summary (the report holds every witness: read it as a stream of lines).
  std::string line, head;
  while (std::getline(in, line) && line.rfind(" \"states\": [", 0) != 0) head += line + "\n";
  const nlohmann::json summary = nlohmann::json::parse(head.substr(0, head.find_last_of(',')) + "}")["summary"];
  const auto& states = summary["states"];
  EXPECT_GT(states["total"].get<int>(), 300);
  EXPECT_EQ(states["confirmed"], states["total"]) << summary.dump();
  EXPECT_EQ(summary["edges"]["refuted"], 0) << summary.dump();
  // Nearly every edge confirmed (measured: 3364 of 3366; docs/performance.md).
  EXPECT_GT(summary["edges"]["confirmed"].get<double>(), 0.98 * summary["edges"]["total"].get<double>()) << summary.dump();
  std::remove(graph.c_str());
  std::remove(report.c_str());
}

TEST(Cli, EveryCommandValidatesTheWholeScene) {
  // Issue 15: `classify` with a scene whose seed names a PC of an element the
  // triangle lacks (v7) exited 0 while `generate` refused it. Every command
  // reading a scene now refuses it the same way: exit 2, one line naming the
  // file and the seed.
  const std::string bad = write_temp("bad_seed_pc", R"({"polygon": {"vertices": [["0", "0"], ["6", "0"], ["2", "3"]]},
      "chain": {"links": ["2.5"]}, "seeds": [{"cf": ["v7-e0"]}]})");
  for (const std::string& args : {"classify " + bad + " --vertices '3,0 3,-5/2'", "generate " + bad + " -q",
                                  "certify " + bad + " --cf '{e0-v0}'"}) {
    CommandResult r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, "csgen: error: " + bad + ": seeds[0].cf: PC \"v7-e0\": polygon A has no vertex v7 (it has v0..v2)\n") << args;
  }
  std::remove(bad.c_str());
}

TEST(Cli, ACompressedGraphFileIsReadLikeAPlainOne) {
  // Issue 16: `-o graph.json.zst` writes the graph zstd-compressed, and
  // verify, render, report and validate read it without being told. The
  // segment-against-triangle graph, written both ways: the compressed one
  // holds the same JSON (but for the run's seconds) and is much smaller.
  const std::string base = ::testing::TempDir() + "/csgen_zst_" + std::to_string(getpid());
  const std::string plain = base + ".json", packed = base + ".json.zst";
  ASSERT_EQ(run("generate " + scene("segment_triangle.json") + " -q -o " + plain).code, 0);
  ASSERT_EQ(run("generate " + scene("segment_triangle.json") + " -q -o " + packed).code, 0);
  const std::string raw = slurp(packed);
  ASSERT_GE(raw.size(), 4u);
  EXPECT_EQ(static_cast<unsigned char>(raw[0]), 0x28);  // the zstd frame magic, not JSON text
  EXPECT_LT(raw.size() * 4, slurp(plain).size());
  // The same graph: verify prints the same line for both (its counts of
  // states, transitions, segments and pieces; not its seconds).
  CommandResult vp = run("verify " + plain), vz = run("verify " + packed);
  EXPECT_EQ(vz.code, 0) << vz.err;
  auto counts = [](const std::string& s) { return s.substr(0, s.find(" checked in")); };
  EXPECT_EQ(counts(vz.out), counts(vp.out));
  EXPECT_NE(vz.out.find("verified  18 states, 60 transitions"), std::string::npos) << vz.out;
  // Drawn and cross-checked from the compressed file.
  const std::string svg = base + ".svg", html = base + ".html";
  EXPECT_EQ(run("render " + packed + " --state 3 -o " + svg).code, 0);
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  EXPECT_EQ(run("report " + packed + " -q --no-graph -o " + html).code, 0);
  CommandResult v = run("validate " + scene("segment_triangle.json") + " " + packed + " -q");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  // A damaged compressed file: one line naming it, exit 2.
  const std::string cut = base + ".cut.json.zst";
  {
    FILE* f = std::fopen(cut.c_str(), "w");
    std::fwrite(raw.data(), 1, raw.size() / 2, f);
    std::fclose(f);
  }
  CommandResult bad = run("verify " + cut);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "csgen: error: " + cut + ": truncated zstd data\n");
  for (const std::string& f : {plain, packed, svg, html, cut}) std::remove(f.c_str());
}
