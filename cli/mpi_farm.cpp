// csgen-mpi's work farm: the BFS rounds' hypotheses over MPI ranks (issue 17).
//
// Every rank runs the same generate_graph; at each farm call rank 0 hands out
// the items in chunks, on request (dynamic load balancing), while its own
// threads take items from the same counter; a worker rank computes a chunk on
// its threads and sends the results back with its next request. When every
// item is in, rank 0 broadcasts the shared parts (outcomes, without witness
// text) so that every rank continues from the same results. Only the main
// thread calls MPI (MPI_THREAD_FUNNELED); rank 0's main thread polls for
// requests and sleeps between polls, leaving the cores to the searches.
//
// Faults: MPI's default error handler (MPI_ERRORS_ARE_FATAL) ends the whole
// job when a rank dies or a message fails; an exception on any rank ends it
// through abort_farm (MPI_Abort). Either way rank 0 has written nothing yet:
// graph files are written, to a temporary name then renamed, after the BFS.

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <deque>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "commands.h"
#include "csgen/kernel/byte_codec.h"
#include "csgen/kernel/mpfi_interval.h"
#include "farm.h"

namespace csgen::cli {
namespace {

constexpr int kRequest = 1;  // worker -> 0: the last chunk's results, and "more, please"
constexpr int kChunk = 2;    // 0 -> worker: [begin, end), or begin == end: no more
constexpr int kCounters = 3; // worker -> 0: its search counters for this call

// Items of one message: index, shared, owner, one after another.
void pack(ByteWriter& out, std::size_t k, const FarmItem& item) {
  out.u64(k);
  out.str(item.shared);
  out.str(item.owner);
}
template <class F>
void unpack(const std::string& in, F&& each) {
  ByteReader r(in, "MPI farm message");
  while (!r.done()) {
    const std::uint64_t k = r.u64();
    FarmItem item;
    item.shared = r.str();
    item.owner = r.str();
    each(std::size_t(k), std::move(item));
  }
}

// Messages of any length (MPI counts are int: longer texts go in pieces).
constexpr std::size_t kPiece = std::size_t(1) << 30;
void send_text(const std::string& s, int to, int tag) {
  const std::uint64_t n = s.size();
  MPI_Send(&n, 1, MPI_UINT64_T, to, tag, MPI_COMM_WORLD);
  for (std::size_t at = 0; at < s.size(); at += kPiece)
    MPI_Send(s.data() + at, int(std::min(kPiece, s.size() - at)), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}
std::string receive_text(int from, int tag) {
  std::uint64_t n = 0;
  MPI_Recv(&n, 1, MPI_UINT64_T, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::string s(n, '\0');
  for (std::size_t at = 0; at < s.size(); at += kPiece)
    MPI_Recv(s.data() + at, int(std::min(kPiece, s.size() - at)), MPI_CHAR, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}
void broadcast_text(std::string& s) {
  std::uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  s.resize(n);
  for (std::size_t at = 0; at < s.size(); at += kPiece)
    MPI_Bcast(s.data() + at, int(std::min(kPiece, s.size() - at)), MPI_CHAR, 0, MPI_COMM_WORLD);
}

// work.run over the items handed out by `take` on `threads` threads; the
// first exception is rethrown here after all have joined.
template <class Take, class Store>
void compute(const FarmWork& work, int threads, Take&& take, Store&& store) {
  std::exception_ptr error;
  std::mutex error_mutex;
  std::atomic<bool> failed{false};
  auto run = [&] {
    try {
      if (work.begin_worker) work.begin_worker();
      for (std::size_t k; !failed && take(k);) store(k, work.run(k));
      if (work.end_worker) work.end_worker();
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
    release_thread_caches();  // (MPFR's per-thread caches: kernel/mpfi_interval.h)
  };
  std::vector<std::thread> helpers;
  try {
    for (int t = 0; t < threads; ++t) helpers.emplace_back(run);
  } catch (...) {
    failed = true;  // (a thread that cannot start: the ones that did are joined first)
    for (auto& h : helpers) h.join();
    throw;
  }
  for (auto& h : helpers) h.join();
  if (error) std::rethrow_exception(error);
}

class MpiFarm final : public WorkFarm {
 public:
  MpiFarm() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) throw std::runtime_error("MPI does not support threads (MPI_THREAD_FUNNELED)");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    open_ = this;
  }
  ~MpiFarm() override {
    open_ = nullptr;
    // CSGEN_DEBUG_FARM=1: what travelled (docs/performance.md's figures).
    if (std::getenv("CSGEN_DEBUG_FARM") && rank_ == 0)
      std::fprintf(stderr,
                   "farm: %d ranks, %llu calls, %llu items (%llu computed on rank 0), %llu chunks handed out; "
                   "to rank 0: %llu bytes shared + %llu bytes witness text; broadcast: %llu bytes\n",
                   size_, ull(calls_), ull(items_), ull(local_items_), ull(chunks_), ull(shared_in_), ull(owner_in_),
                   ull(broadcast_));
    MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  bool all(bool mine) override {
    int in = mine ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return out != 0;
  }
  std::vector<FarmItem> map(const FarmWork& work, int threads) override {
    try {
      std::vector<FarmItem> items(work.count);
      ++calls_;
      items_ += work.count;
      if (rank_ == 0) serve(work, threads, items);
      else ask(work, threads);
      share(items);
      return items;
    } catch (const std::exception& e) {
      fail(e.what());
    } catch (...) {
      fail("an unknown exception");
    }
  }
  static MpiFarm* open_;

 private:
  // Rank 0: its threads compute while this thread hands out chunks.
  void serve(const FarmWork& work, int threads, std::vector<FarmItem>& items) {
    const std::size_t n = work.count;
    std::atomic<std::size_t> next{0};
    // Chunks shrink as the call nears its end (guided): fewer messages
    // early, a balanced finish.
    auto chunk = [&](std::size_t& begin, std::size_t& end) {
      const std::size_t left = n - std::min(n, next.load());
      const std::size_t want = std::max<std::size_t>(1, std::min<std::size_t>(64, left / (4 * std::size_t(size_) * std::size_t(threads))));
      begin = std::min(n, next.fetch_add(want));
      end = std::min(n, begin + want);
    };
    std::exception_ptr error;
    std::atomic<bool> local_failed{false};
    std::thread local([&] {
      try {
        compute(work, threads, [&](std::size_t& k) { return (k = next++) < n; },
                [&](std::size_t k, FarmItem&& item) {
                  items[k] = std::move(item);
                  ++local_items_;
                });
      } catch (...) {
        error = std::current_exception();
        local_failed = true;
      }
    });
    int finished = 0;
    std::vector<char> done(std::size_t(size_), 0);
    try {
      while (finished < size_ - 1) {
        if (local_failed) break;  // (rethrown below: every rank ends at once)
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
        if (!flag) {
          std::this_thread::sleep_for(std::chrono::microseconds(100));
          continue;
        }
        const int from = status.MPI_SOURCE;
        const std::string text = receive_text(from, status.MPI_TAG);
        if (status.MPI_TAG == kCounters) {
          if (work.absorb) work.absorb(text);
          ++finished;
          continue;
        }
        ByteReader request(text, "MPI farm request");
        const std::uint64_t count = request.u64(), fingerprint = request.u64();
        if (count != n || fingerprint != work.fingerprint)
          throw std::runtime_error("rank " + std::to_string(from) + " is at other tasks than rank 0 (" + std::to_string(count) +
                                   " against " + std::to_string(n) + "): the ranks left each other's step");
        unpack(request.str(), [&](std::size_t k, FarmItem&& item) {
          if (k >= n) throw std::runtime_error("MPI farm: an item beyond the call's count");
          shared_in_ += item.shared.size();
          owner_in_ += item.owner.size();
          items[k] = std::move(item);
        });
        std::uint64_t range[2] = {0, 0};
        std::size_t b = n, e = n;
        if (!done[std::size_t(from)]) chunk(b, e);
        if (b >= e) done[std::size_t(from)] = 1;
        else ++chunks_;
        range[0] = b;
        range[1] = e;
        MPI_Send(range, 2, MPI_UINT64_T, from, kChunk, MPI_COMM_WORLD);
      }
    } catch (const std::exception& e) {
      fail(e.what());  // (the local threads still run: no unwinding past them)
    }
    local.join();
    if (error) std::rethrow_exception(error);
  }

  // A worker rank: chunks on request until there are none, then its counters.
  void ask(const FarmWork& work, int threads) {
    ByteWriter results;
    for (;;) {
      ByteWriter request;
      request.u64(work.count);
      request.u64(work.fingerprint);
      request.str(results.take());
      send_text(request.take(), 0, kRequest);
      results = ByteWriter();
      std::uint64_t range[2];
      MPI_Recv(range, 2, MPI_UINT64_T, 0, kChunk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (range[0] >= range[1]) break;
      std::atomic<std::size_t> next{std::size_t(range[0])};
      const std::size_t end = std::size_t(range[1]);
      std::mutex out_mutex;
      compute(work, threads, [&](std::size_t& k) { return (k = next++) < end; },
              [&](std::size_t k, FarmItem&& item) {
                std::lock_guard<std::mutex> lock(out_mutex);
                pack(results, k, item);
              });
    }
    send_text(work.statistics ? work.statistics() : std::string(), 0, kCounters);
  }

  // Every rank gets every shared part; rank 0 keeps the owner parts.
  void share(std::vector<FarmItem>& items) {
    ByteWriter packed;
    if (rank_ == 0) {
      for (std::size_t k = 0; k < items.size(); ++k) pack(packed, k, FarmItem{items[k].shared, {}});
    }
    std::string all = packed.take();
    broadcast_text(all);
    broadcast_ += all.size();
    if (rank_ == 0) return;
    unpack(all, [&](std::size_t k, FarmItem&& item) {
      if (k >= items.size()) throw std::runtime_error("MPI farm: an item beyond the call's count");
      items[k].shared = std::move(item.shared);
    });
  }

  // The other ranks wait for this one: end them all (exit 3).
  [[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "csgen: internal error (MPI rank %d of %d): %s\n", rank_, size_, what);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 3);
    std::_Exit(3);
  }

  static unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

  int rank_ = 0, size_ = 1;
  std::uint64_t calls_ = 0, items_ = 0, chunks_ = 0, shared_in_ = 0, owner_in_ = 0, broadcast_ = 0;
  std::atomic<std::uint64_t> local_items_{0};
};
MpiFarm* MpiFarm::open_ = nullptr;

}  // namespace

WorkFarm& mpi_farm() {
  static MpiFarm farm;  // (finalised at exit, after main)
  return farm;
}

namespace {

constexpr int kClaim = 11;    // worker -> 0: "from transition i on, a block, please"
constexpr int kGrant = 12;    // 0 -> worker: [begin, end) (begin == end: none left)
constexpr int kResults = 13;  // worker -> 0: its transitions' results
constexpr std::uint64_t kBlock = 8;

// verify --mpi's claims. Every rank reads the whole file, in order. A worker
// asks rank 0 for a block when it reaches the end of its last one; rank 0
// grants blocks ahead of where it reads (so it never grants what it took)
// and takes every transition it reaches that no block holds. So each
// transition is checked once, and the faster a rank the more it checks.
class VerifyClaims {
 public:
  explicit VerifyClaims(MpiFarm& farm) : farm_(farm) {
    d_.owner = farm.rank() == 0;
    d_.claim = [this](std::size_t i) {
      const bool mine = farm_.rank() == 0 ? take(i) : ask(i);
      claimed_ += mine;
      return mine;
    };
    d_.gather = [this](const std::string& mine) { return gather(mine); };
  }
  const proofs::VerifyOptions::Distribution& distribution() const { return d_; }

 private:
  // Rank 0 at transition i.
  bool take(std::size_t i) {
    position_ = i;
    serve(false);
    while (!granted_.empty() && granted_.front().second <= i) granted_.pop_front();
    return granted_.empty() || i < granted_.front().first;
  }
  // Pending claims answered (rank 0); with `finished`, none is granted.
  void serve(bool finished) {
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kClaim, MPI_COMM_WORLD, &flag, &status);
      if (!flag) return;
      std::uint64_t from = 0;
      MPI_Recv(&from, 1, MPI_UINT64_T, status.MPI_SOURCE, kClaim, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::uint64_t range[2] = {0, 0};
      if (!finished) {
        const std::uint64_t begin = std::max({from, next_free_, std::uint64_t(position_) + 1});
        range[0] = begin;
        range[1] = begin + kBlock;
        next_free_ = range[1];
        granted_.emplace_back(range[0], range[1]);
      }
      MPI_Send(range, 2, MPI_UINT64_T, status.MPI_SOURCE, kGrant, MPI_COMM_WORLD);
    }
  }
  // A worker at transition i.
  bool ask(std::size_t i) {
    if (i < end_) return i >= begin_;
    if (exhausted_) return false;
    const std::uint64_t from = i;
    MPI_Send(&from, 1, MPI_UINT64_T, 0, kClaim, MPI_COMM_WORLD);
    std::uint64_t range[2];
    MPI_Recv(range, 2, MPI_UINT64_T, 0, kGrant, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (range[0] >= range[1]) {
      exhausted_ = true;
      return false;
    }
    begin_ = std::size_t(range[0]);
    end_ = std::size_t(range[1]);
    return i >= begin_ && i < end_;
  }
  std::vector<std::string> gather(const std::string& mine) {
    if (std::getenv("CSGEN_DEBUG_FARM"))  // (tests/mpi: every rank checked some)
      std::fprintf(stderr, "verify: rank %d of %d checked %llu transitions\n", farm_.rank(), farm_.size(),
                   static_cast<unsigned long long>(claimed_));
    std::vector<std::string> others;
    if (farm_.rank() != 0) {
      send_text(mine, 0, kResults);
      return others;
    }
    // Claims still to come are answered "none": rank 0 read the whole file
    // and took every transition no block held.
    while (int(others.size()) < farm_.size() - 1) {
      serve(true);
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kResults, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      others.push_back(receive_text(status.MPI_SOURCE, kResults));
    }
    return others;
  }

  MpiFarm& farm_;
  proofs::VerifyOptions::Distribution d_;
  std::uint64_t claimed_ = 0;
  // rank 0
  std::size_t position_ = 0;
  std::uint64_t next_free_ = 0;
  std::deque<std::pair<std::uint64_t, std::uint64_t>> granted_;
  // a worker
  std::size_t begin_ = 0, end_ = 0;
  bool exhausted_ = false;
};

}  // namespace

const proofs::VerifyOptions::Distribution& mpi_verify_distribution() {
  static VerifyClaims claims(static_cast<MpiFarm&>(mpi_farm()));
  return claims.distribution();
}
int farm_rank() { return MpiFarm::open_ ? MpiFarm::open_->rank() : 0; }
void abort_farm(int code) {
  if (MpiFarm::open_ && MpiFarm::open_->size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

}  // namespace csgen::cli
