#pragma once
// Whole-file reading and streamed writing, zstd-compressed or not.
//
// A graph file of a large scene is hundreds of megabytes of JSON whose
// witness numbers repeat their digits; zstd makes it about a tenth of that.
// Readers never ask which it is: a file that begins with zstd's frame magic
// is decompressed (every frame, concatenated), any other is read as it is.
// Writers compress when the file name ends in ".zst" (`wants_zstd`).
// libzstd is used privately: this header names none of it.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>

namespace csgen {

// The file's text, decompressed if it is zstd data. InputError (naming
// `path`) when it cannot be opened or read, when its text (decompressed) is
// longer than `max_bytes`, or when the zstd data is corrupt or truncated.
std::string read_file_text(const std::string& path, std::size_t max_bytes);

// At most the first `n` bytes of the file's text (decompressed if zstd);
// empty when it cannot be read. For sniffing a file's kind.
std::string read_file_head(const std::string& path, std::size_t n);

// The file's text as a stream, decompressed as it is read when it is zstd
// data: the text is never held whole. The constructor throws InputError when
// the file cannot be opened; reading throws InputError (naming `path`) when
// it cannot be read, when the zstd data is corrupt or truncated, or past
// `max_bytes` of text. Those errors pass through readers that use the
// stream's buffer directly (nlohmann's parser does); istream's own
// operations would turn them into badbit.
//
// `max_held` bounds the text a reader holds at once: at most that much may be
// read past the last release() (a streaming reader releases after each
// element it drops), so no single part of a hostile file can take more.
class TextIStream : public std::istream {
 public:
  TextIStream(const std::string& path, std::size_t max_bytes, std::size_t max_held = SIZE_MAX);
  // What has been read so far is no longer held (see max_held).
  void release();
  // "line L, column C" of text offset `position` if it lies in the chunk
  // being read, else "byte N" (the stream does not keep the text before).
  std::string where(std::size_t position) const;
  ~TextIStream() override;
  TextIStream(const TextIStream&) = delete;
  TextIStream& operator=(const TextIStream&) = delete;

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
};

// Texts kept on disk rather than in memory: each appended text becomes one
// zstd frame in an anonymous temporary file (in $TMPDIR, else /tmp; unlinked
// as soon as it is made, so it goes with the process) and is read back by
// the handle append returned. Safe to use from several threads. Throws
// std::runtime_error when the file cannot be made, written or read (an
// exhausted resource, not bad input).
class TextSpool {
 public:
  struct Handle {
    std::uint64_t offset = 0, size = 0;  // the frame's place in the file
  };
  TextSpool();
  ~TextSpool();
  TextSpool(const TextSpool&) = delete;
  TextSpool& operator=(const TextSpool&) = delete;
  Handle append(std::string_view text);
  // A text already compressed (one zstd_compress frame, e.g. from another
  // process); read() decompresses it like the others.
  Handle append_frame(std::string_view frame);
  std::string read(const Handle& handle) const;
  std::uint64_t bytes() const;  // written so far (compressed)

 private:
  int fd_ = -1;
  std::atomic<std::uint64_t> end_{0};
};

// Whether `path` names a compressed file: it ends in ".zst".
bool wants_zstd(const std::string& path);

// One zstd frame holding `text` (with a content checksum), and its text
// back (std::runtime_error when `frame` is not such data: an internal error,
// for data that never left the process).
std::string zstd_compress(std::string_view text, int level = 1);
std::string zstd_decompress(std::string_view frame);

// An output stream that zstd-compresses what is written to it into `sink`,
// frame by frame as its buffer fills; `finish()` ends the frame (the stream
// is unusable after). Throws std::runtime_error when compression fails and
// marks the stream bad when the sink does.
class ZstdOStream : public std::ostream {
 public:
  explicit ZstdOStream(std::ostream& sink, int level = 3);
  ~ZstdOStream() override;
  ZstdOStream(const ZstdOStream&) = delete;
  ZstdOStream& operator=(const ZstdOStream&) = delete;
  void finish();

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
};

}  // namespace csgen
