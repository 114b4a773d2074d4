// Whole-file reading and streamed writing, zstd-compressed or not
// (file_text.h): what is written compressed reads back as the same text,
// and damaged compressed data is bad input naming the file.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "csgen/kernel/file_text.h"
#include "csgen/kernel/input_error.h"

namespace csgen {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/csgen_file_text_" + std::to_string(getpid()) + "_" + name;
}

void write_raw(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f << bytes;
}

// `text` compressed by ZstdOStream, written in pieces of `chunk` bytes.
std::string compressed(const std::string& text, std::size_t chunk = 1000) {
  std::ostringstream sink;
  ZstdOStream z(sink);
  for (std::size_t i = 0; i < text.size(); i += chunk) z << text.substr(i, chunk);
  z.finish();
  EXPECT_TRUE(z.good());
  return sink.str();
}

// A few megabytes of JSON-like text, more than one compression buffer
// (ZSTD_CStreamInSize() is 128 KiB) and with the repeats a graph file has.
std::string sample_text() {
  std::string s = "{\"pieces\": [";
  for (int i = 0; i < 60000; ++i) s += "{\"s\": [\"" + std::to_string(i) + "/1024\", \"" + std::to_string(i + 1) + "/1024\"]},";
  return s + "{}]}";
}

// The text as TextIStream hands it out, read through its buffer (as
// nlohmann's parser reads it).
std::string streamed(const std::string& path, std::size_t limit) {
  TextIStream in(path, limit);
  return std::string(std::istreambuf_iterator<char>(in.rdbuf()), std::istreambuf_iterator<char>());
}

// Why the file is refused, read whole and read as a stream: the two
// readers must refuse the same files for the same reason.
std::string problem_of(const std::string& path, std::size_t limit) {
  std::string whole = "accepted", stream = "accepted";
  try {
    read_file_text(path, limit);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    whole = e.problem();
  }
  try {
    streamed(path, limit);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    stream = e.problem();
  }
  EXPECT_EQ(whole, stream) << path;
  return whole;
}

TEST(FileText, ACompressedFileReadsAsItsText) {
  const std::string text = sample_text(), path = temp_path("a.json.zst");
  const std::string z = compressed(text, 777);  // writes that straddle the buffer's end
  // The frame magic 28 b5 2f fd, and at least fivefold smaller on text that repeats like this.
  ASSERT_GE(z.size(), 4u);
  EXPECT_EQ(static_cast<unsigned char>(z[0]), 0x28);
  EXPECT_EQ(static_cast<unsigned char>(z[3]), 0xFD);
  EXPECT_LT(z.size() * 5, text.size());
  write_raw(path, z);
  EXPECT_EQ(read_file_text(path, text.size()), text);  // exactly at the limit: accepted
  EXPECT_EQ(streamed(path, text.size()), text);
  EXPECT_EQ(read_file_head(path, 12), text.substr(0, 12));
  std::remove(path.c_str());
}

TEST(FileText, APlainFileReadsAsItIs) {
  const std::string path = temp_path("plain.json");
  write_raw(path, "{\"a\": 1}");
  EXPECT_EQ(read_file_text(path, 100), "{\"a\": 1}");
  EXPECT_EQ(streamed(path, 100), "{\"a\": 1}");
  EXPECT_EQ(read_file_head(path, 3), "{\"a");
  EXPECT_EQ(problem_of(path, 4), "file is larger than 0 MiB");
  std::remove(path.c_str());
}

TEST(FileText, ConcatenatedFramesReadAsOneText) {
  // zstd files may hold several frames (`cat a.zst b.zst`): all are read.
  const std::string path = temp_path("two.zst");
  write_raw(path, compressed("first half, ") + compressed("second half"));
  EXPECT_EQ(read_file_text(path, 1000), "first half, second half");
  EXPECT_EQ(streamed(path, 1000), "first half, second half");
  std::remove(path.c_str());
}

TEST(FileText, DamagedCompressedDataIsBadInput) {
  const std::string text = sample_text(), z = compressed(text), path = temp_path("bad.zst");
  // Cut off in the middle: the frame never ends.
  write_raw(path, z.substr(0, z.size() / 2));
  EXPECT_EQ(problem_of(path, text.size()), "truncated zstd data");
  // Bytes flipped in the middle: the block decoding or the frame's content
  // checksum (ZstdOStream writes one) fails, a one-line refusal either way.
  std::string flipped = z;
  for (std::size_t i = z.size() / 2; i < z.size() / 2 + 8; ++i) flipped[i] = static_cast<char>(flipped[i] ^ 0x5A);
  write_raw(path, flipped);
  const std::string problem = problem_of(path, 2 * text.size());
  EXPECT_EQ(problem.rfind("corrupt zstd data (", 0), 0u) << problem;
  // Only the magic: an unfinished frame header.
  write_raw(path, z.substr(0, 4));
  EXPECT_EQ(problem_of(path, 100), "truncated zstd data");
  std::remove(path.c_str());
}

TEST(FileText, TheLimitHoldsForTheDecompressedText) {
  // A small file that decompresses to more than the limit (a zip bomb's
  // shape) is refused once the limit is passed, not read whole first.
  const std::string path = temp_path("bomb.zst");
  const std::string z = compressed(std::string(std::size_t(3) << 20, 'x'));
  ASSERT_LT(z.size(), 4096u);
  write_raw(path, z);
  EXPECT_EQ(problem_of(path, std::size_t(2) << 20), "file is larger than 2 MiB once decompressed");
  EXPECT_EQ(read_file_head(path, 5), "xxxxx");
  std::remove(path.c_str());
}

TEST(FileText, AStreamHandsOutTheWholeTextOfLargeFiles) {
  // More than one read chunk (128 KiB) each way, plain and compressed, and
  // an empty file and one shorter than zstd's 4-byte magic.
  const std::string text = sample_text(), path = temp_path("large");
  ASSERT_GT(text.size(), std::size_t(1) << 20);
  write_raw(path, text);
  EXPECT_EQ(streamed(path, text.size()), text);
  EXPECT_EQ(problem_of(path, text.size() - 1), "file is larger than " + std::to_string((text.size() - 1) >> 20) + " MiB");
  write_raw(path, compressed(text));
  EXPECT_EQ(streamed(path, text.size()), text);
  write_raw(path, "");
  EXPECT_EQ(streamed(path, 10), "");
  write_raw(path, "\x28\xb5");
  EXPECT_EQ(streamed(path, 10), "\x28\xb5");
  std::remove(path.c_str());
}

// The generator's witness spool: what goes in comes back, by handle, from
// any thread, and takes compressed space on disk, not memory.
TEST(TextSpool, ReadsBackEveryTextByItsHandle) {
  TextSpool spool;
  const std::string big = sample_text();
  std::vector<std::string> texts = {"", "one", big, "{\"certificate\": []}"};
  std::vector<TextSpool::Handle> handles;
  for (const std::string& t : texts) handles.push_back(spool.append(t));
  for (std::size_t k = 0; k < texts.size(); ++k) EXPECT_EQ(spool.read(handles[k]), texts[k]) << k;
  // The sample text repeats like a witness: its frame is at least five times smaller.
  EXPECT_LT(handles[2].size * 5, big.size());
  EXPECT_EQ(spool.bytes(), handles[0].size + handles[1].size + handles[2].size + handles[3].size);
  // Appended from 4 threads at once: each text under its own handle.
  std::vector<TextSpool::Handle> parallel(64);
  std::vector<std::thread> pool;
  for (int w = 0; w < 4; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t k = std::size_t(w); k < parallel.size(); k += 4) parallel[k] = spool.append("text " + std::to_string(k));
    });
  for (auto& th : pool) th.join();
  for (std::size_t k = 0; k < parallel.size(); ++k) EXPECT_EQ(spool.read(parallel[k]), "text " + std::to_string(k));
  EXPECT_EQ(spool.read(handles[2]), big);  // still there
}

TEST(FileText, AMissingFileCannotBeOpened) {
  EXPECT_EQ(problem_of(temp_path("missing.json"), 100), "cannot open file");
  EXPECT_EQ(read_file_head(temp_path("missing.json"), 10), "");
}

TEST(FileText, OnlyTheZstSuffixAsksForCompression) {
  EXPECT_TRUE(wants_zstd("graph.json.zst"));
  EXPECT_TRUE(wants_zstd(".zst"));
  EXPECT_FALSE(wants_zstd("graph.json"));
  EXPECT_FALSE(wants_zstd("graph.zstd"));
  EXPECT_FALSE(wants_zstd("zst"));
}

}  // namespace
}  // namespace csgen
