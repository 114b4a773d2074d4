// GenerateOptions::farm without MPI: "processes" that are threads of this
// test, each running its own generate_graph over one in-memory farm. The
// graph's builder decides only from what the farm hands back (the outcomes
// as bytes, the witnesses as their file text, the other processes' counters
// added to rank 0's), so rank 0's file must be the one a single process
// writes, apart from timing statistics, for any number of processes. (The
// MPI farm itself, with its dynamic hand-out of chunks, is tested under
// mpirun: tests/mpi/.)

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "csgen/graph/contact_state_graph.h"
#include "csgen/graph/graph_io.h"
#include "csgen/graph/work_farm.h"
#include "csgen/kernel/scene_io.h"
#include "farm_codec.h"  // (graph/src: the outcome codec and its drawing subset)

namespace csgen {
namespace {

Scene scene(const std::string& file) { return read_scene_file(std::string(CSGEN_SOURCE_DIR) + "/scenes/" + file); }

// What the thread-processes share: a barrier and the exchange slots.
struct Hub {
  explicit Hub(int n)
      : n(n), parts(std::size_t(n)), counters(std::size_t(n)), votes(std::size_t(n)), fingerprints(std::size_t(n)) {}
  const int n;
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  long generation = 0;
  std::vector<std::vector<std::pair<std::size_t, FarmItem>>> parts;
  std::vector<std::string> counters;
  std::vector<char> votes;
  std::vector<std::uint64_t> fingerprints;
  void barrier() {
    std::unique_lock<std::mutex> lock(m);
    const long g = generation;
    if (++arrived == n) {
      arrived = 0;
      ++generation;
      cv.notify_all();
    } else {
      cv.wait(lock, [&] { return generation != g; });
    }
  }
};

// Process `rank` computes the items k with k % n == rank (a static split:
// which process computes an item must not matter), on one thread.
class ThreadFarm final : public WorkFarm {
 public:
  ThreadFarm(Hub& hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return hub_.n; }
  std::vector<FarmItem> map(const FarmWork& work, int) override {
    std::vector<std::pair<std::size_t, FarmItem>> mine;
    if (work.begin_worker) work.begin_worker();
    for (std::size_t k = std::size_t(rank_); k < work.count; k += std::size_t(hub_.n)) mine.emplace_back(k, work.run(k));
    if (work.end_worker) work.end_worker();
    hub_.parts[std::size_t(rank_)] = std::move(mine);
    if (rank_ != 0) hub_.counters[std::size_t(rank_)] = work.statistics();
    hub_.fingerprints[std::size_t(rank_)] = work.fingerprint;
    hub_.barrier();
    // (Every process at the same tasks: the BFS is the same everywhere.)
    if (rank_ == 0) {
      for (std::uint64_t f : hub_.fingerprints) {
        EXPECT_EQ(f, work.fingerprint);
      }
    }
    std::vector<FarmItem> all(work.count);
    for (int r = 0; r < hub_.n; ++r) {
      for (const auto& [k, item] : hub_.parts[std::size_t(r)]) {
        all[k].shared = item.shared;
        if (rank_ == 0) all[k].owner = item.owner;  // (the witness text: rank 0's alone)
      }
      if (rank_ == 0 && r != 0) work.absorb(hub_.counters[std::size_t(r)]);
    }
    hub_.barrier();  // (every process has read the slots before they are reused)
    return all;
  }
  bool all(bool mine) override {
    hub_.votes[std::size_t(rank_)] = mine;
    hub_.barrier();
    bool every = true;
    for (char v : hub_.votes) every = every && v;
    hub_.barrier();
    return every;
  }

 private:
  Hub& hub_;
  const int rank_;
};

// The graph file's JSON without its timing statistics (stats' seconds*).
nlohmann::json without_timing(nlohmann::json j) {
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& node) {
    if (!node.is_object()) return;
    for (auto it = node.begin(); it != node.end();) {
      if (it.key().rfind("seconds", 0) == 0) {
        it = node.erase(it);
      } else {
        strip(*it);
        ++it;
      }
    }
  };
  strip(j["stats"]);
  return j;
}

nlohmann::json file_of(const ContactStateGraph& g) { return without_timing(nlohmann::json::parse(graph_file_text(g))); }

nlohmann::json on_farm(const Scene& s, GenerateOptions o, int processes) {
  Hub hub(processes);
  std::vector<std::string> files(static_cast<std::size_t>(processes));
  std::vector<std::thread> ranks;
  for (int r = 0; r < processes; ++r) {
    ranks.emplace_back([&, r] {
      ThreadFarm farm(hub, r);
      GenerateOptions mine = o;
      mine.farm = &farm;
      ContactStateGraph g = generate_graph(s, mine);
      if (r == 0) files[0] = graph_file_text(g);
    });
  }
  for (auto& t : ranks) t.join();
  return without_timing(nlohmann::json::parse(files[0]));
}

TEST(Farm, AnyNumberOfProcessesWritesTheOneProcessFile) {
  // The channel (an obstacle scene: rejections, several representatives,
  // joins) and the segment against the triangle (every CF one PC),
  // certified, and the channel float-only (its file holds the search's own
  // samples): 2 and 3 processes write what one writes, witnesses, counters
  // (Krawczyk tests, variants tried) and all, apart from the seconds.
  for (const auto& [file, certify] : {std::pair{"channel.json", true}, std::pair{"segment_triangle.json", true},
                                      std::pair{"channel.json", false}}) {
    const Scene s = scene(file);
    GenerateOptions o;
    o.certify = certify;
    o.compact_witnesses = true;  // (a farm's witnesses arrive as their file text)
    const nlohmann::json one = file_of(generate_graph(s, o));
    ASSERT_GT(one["transitions"].size(), 10u) << file;
    for (int processes : {1, 2, 3}) {
      const nlohmann::json farmed = on_farm(s, o, processes);
      EXPECT_EQ(farmed["states"], one["states"]) << file << ", " << processes << " processes";
      EXPECT_EQ(farmed["transitions"], one["transitions"]) << file << ", " << processes << " processes";
      EXPECT_EQ(farmed["stats"], one["stats"]) << file << ", " << processes << " processes";
    }
  }
}

TEST(Farm, TheOtherProcessesCountersAreAddedToRankZeros) {
  // What rank 0 merges from the others is what they counted: without it
  // (a farm that drops their counters) the Krawczyk tests fall short.
  class Forgetful final : public WorkFarm {
   public:
    explicit Forgetful(ThreadFarm& inner) : inner_(inner) {}
    int rank() const override { return inner_.rank(); }
    int size() const override { return inner_.size(); }
    std::vector<FarmItem> map(const FarmWork& work, int threads) override {
      FarmWork w = work;
      w.absorb = [](const std::string&) {};
      return inner_.map(w, threads);
    }
    bool all(bool mine) override { return inner_.all(mine); }

   private:
    ThreadFarm& inner_;
  };
  const Scene s = scene("channel.json");
  GenerateOptions o;
  o.compact_witnesses = true;
  const nlohmann::json one = file_of(generate_graph(s, o));
  Hub hub(2);
  std::string file0;
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r) {
    ranks.emplace_back([&, r] {
      ThreadFarm farm(hub, r);
      Forgetful forgetful(farm);
      GenerateOptions mine = o;
      mine.farm = &forgetful;
      ContactStateGraph g = generate_graph(s, mine);
      if (r == 0) file0 = graph_file_text(g);
    });
  }
  for (auto& t : ranks) t.join();
  const nlohmann::json farmed = without_timing(nlohmann::json::parse(file0));
  EXPECT_EQ(farmed["transitions"], one["transitions"]);
  EXPECT_LT(farmed["stats"]["krawczyk"]["double_tests"].get<long>(), one["stats"]["krawczyk"]["double_tests"].get<long>());
}

// The drawing subset of a numeric path is taken twice: where the search
// finds the motion (the batch keeps only it until the merge) and in the
// graph (add_transition, and the farm's codec). That is the same only if a
// subset's subset is itself. By hand: the subset of n > 0 samples is those
// at k (n - 1) / 11 for k = 0..11, so it always has 12 (repeating samples
// when n < 12), the first and the last among them; of 12 samples those are
// k * 11 / 11 = k, all of them in order. No samples give none.
TEST(DrawingSubset, IsItsOwnSubsetAndKeepsBothEnds) {
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<std::vector<double>> path;
    for (std::size_t i = 0; i < n; ++i) path.push_back({double(i), -double(i)});
    const auto once = farm::drawing_subset(path);
    ASSERT_EQ(once.size(), n == 0 ? 0u : 12u) << n;
    if (n == 0) continue;
    EXPECT_EQ(once.front(), path.front()) << n;
    EXPECT_EQ(once.back(), path.back()) << n;
    EXPECT_EQ(farm::drawing_subset(once), once) << n;
  }
}

}  // namespace
}  // namespace csgen
