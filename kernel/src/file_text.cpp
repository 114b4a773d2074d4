#include "csgen/kernel/file_text.h"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <streambuf>
#include <vector>

#include "csgen/kernel/input_error.h"

#include <fcntl.h>
#include <unistd.h>

namespace csgen {
namespace {

bool is_zstd(const std::string& raw) {
  // The frame magic 0xFD2FB528, little-endian.
  return raw.size() >= 4 && static_cast<unsigned char>(raw[0]) == 0x28 && static_cast<unsigned char>(raw[1]) == 0xB5 &&
         static_cast<unsigned char>(raw[2]) == 0x2F && static_cast<unsigned char>(raw[3]) == 0xFD;
}

std::string too_large(std::size_t max_bytes) {
  return "file is larger than " + std::to_string(max_bytes >> 20) + " MiB";
}

// Decompresses every frame of `raw`, at most `limit` bytes of text. With
// `head_only`, returns the first `limit` bytes (or what precedes corrupt
// data) instead of failing.
std::string decompress(const std::string& raw, const std::string& path, std::size_t limit, bool head_only) {
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!dctx) throw std::bad_alloc();
  std::string out;
  std::vector<char> chunk(ZSTD_DStreamOutSize());
  ZSTD_inBuffer in{raw.data(), raw.size(), 0};
  std::size_t last = 0;
  while (in.pos < in.size) {
    ZSTD_outBuffer o{chunk.data(), chunk.size(), 0};
    last = ZSTD_decompressStream(dctx.get(), &o, &in);
    if (ZSTD_isError(last)) {
      if (head_only) return out;
      throw InputError(path, "", std::string("corrupt zstd data (") + ZSTD_getErrorName(last) + ")");
    }
    if (out.size() + o.pos > limit) {
      if (head_only) return out.append(chunk.data(), limit - out.size());
      throw InputError(path, "", too_large(limit) + " once decompressed");
    }
    out.append(chunk.data(), o.pos);
  }
  // A frame left open: the data was cut off.
  if (last != 0 && !head_only) throw InputError(path, "", "truncated zstd data");
  return out;
}

std::string read_raw(const std::string& path, std::size_t max_bytes, bool head_only) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw InputError(path, "", "cannot read file");
  std::size_t n = static_cast<std::size_t>(size);
  if (n > max_bytes) {
    if (!head_only) throw InputError(path, "", too_large(max_bytes));
    n = max_bytes;
  }
  in.seekg(0);
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  if (!in) throw InputError(path, "", "cannot read file");
  return text;
}

using Compressor = std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)>;

void check_zstd(std::size_t r) {
  if (ZSTD_isError(r)) throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(r));
}

// A compression context at `level`, with a content checksum: a damaged
// file is refused, not read as other text.
Compressor new_compressor(int level) {
  Compressor cctx(ZSTD_createCCtx(), ZSTD_freeCCtx);
  if (!cctx) throw std::bad_alloc();
  check_zstd(ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_compressionLevel, level));
  check_zstd(ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_checksumFlag, 1));
  return cctx;
}

}  // namespace

std::string read_file_text(const std::string& path, std::size_t max_bytes) {
  std::string raw = read_raw(path, max_bytes, false);
  if (!is_zstd(raw)) return raw;
  return decompress(raw, path, max_bytes, false);
}

std::string read_file_head(const std::string& path, std::size_t n) {
  try {
    // zstd decodes whole blocks (at most 128 KiB, compressed or stored as
    // they are): the first n bytes of text lie in the first n + 256 KiB of a file.
    std::string raw = read_raw(path, n + (std::size_t(1) << 18), true);
    if (!is_zstd(raw)) return raw.substr(0, n);
    return decompress(raw, path, n, true);
  } catch (const InputError&) {
    return {};
  }
}

bool wants_zstd(const std::string& path) { return path.size() >= 4 && path.compare(path.size() - 4, 4, ".zst") == 0; }

std::string zstd_compress(std::string_view text, int level) {
  // One context per thread and level, reused: a generation compresses two
  // small frames a transition (its witness and its drawing samples), and a
  // fresh context's set-up cost more than compressing them. (ZSTD_compress2
  // starts a new frame with the context's parameters: the same bytes.)
  thread_local Compressor cctx(nullptr, ZSTD_freeCCtx);
  thread_local int cctx_level = 0;
  if (!cctx || cctx_level != level) {
    cctx = new_compressor(level);
    cctx_level = level;
  }
  std::string out(ZSTD_compressBound(text.size()), '\0');
  const std::size_t n = ZSTD_compress2(cctx.get(), out.data(), out.size(), text.data(), text.size());
  check_zstd(n);
  out.resize(n);
  out.shrink_to_fit();  // kept for the whole run: no slack
  return out;
}

std::string zstd_decompress(std::string_view frame) {
  const unsigned long long size = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN) {
    throw std::runtime_error("zstd_decompress: not a zstd frame of known size");
  }
  std::string out(static_cast<std::size_t>(size), '\0');
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), frame.data(), frame.size());
  if (ZSTD_isError(n) || n != out.size()) throw std::runtime_error("zstd_decompress: corrupt frame");
  return out;
}

class ZstdOStream::Buffer : public std::streambuf {
 public:
  Buffer(std::ostream& sink, int level)
      : sink_(sink), cctx_(new_compressor(level)), in_(ZSTD_CStreamInSize()), out_(ZSTD_CStreamOutSize()) {
    setp(in_.data(), in_.data() + in_.size());
  }
  void finish() {
    if (finished_) return;
    compress(ZSTD_e_end);
    finished_ = true;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (finished_) return traits_type::eof();
    compress(ZSTD_e_continue);
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return sink_ ? traits_type::not_eof(ch) : traits_type::eof();
  }
  int sync() override { return sink_ ? 0 : -1; }

 private:
  // Compresses what the put area holds; with ZSTD_e_end, until the frame is closed.
  void compress(ZSTD_EndDirective mode) {
    ZSTD_inBuffer in{pbase(), static_cast<std::size_t>(pptr() - pbase()), 0};
    for (;;) {
      ZSTD_outBuffer o{out_.data(), out_.size(), 0};
      const std::size_t left = ZSTD_compressStream2(cctx_.get(), &o, &in, mode);
      check_zstd(left);
      sink_.write(out_.data(), static_cast<std::streamsize>(o.pos));
      const bool done = mode == ZSTD_e_end ? left == 0 : in.pos == in.size;
      if (done) break;
    }
    setp(in_.data(), in_.data() + in_.size());
  }
  std::ostream& sink_;
  Compressor cctx_;
  std::vector<char> in_, out_;
  bool finished_ = false;
};

// Reads the file chunk by chunk; zstd data (every frame) is decompressed
// as it is read. Errors are InputErrors thrown from underflow().
class TextIStream::Buffer : public std::streambuf {
 public:
  Buffer(const std::string& path, std::size_t max_bytes, std::size_t max_held)
      : path_(path),
        max_bytes_(max_bytes),
        max_held_(max_held),
        file_(path, std::ios::binary),
        raw_(ZSTD_DStreamInSize()),
        text_(std::max(ZSTD_DStreamOutSize(), raw_.size())) {  // (text_ takes a first plain chunk whole)
    if (!file_) throw InputError(path, "", "cannot open file");
    raw_size_ = read_raw_chunk();
    zstd_ = is_zstd(std::string(raw_.data(), std::min<std::size_t>(raw_size_, 4)));
    if (zstd_) {
      dctx_.reset(ZSTD_createDCtx());
      if (!dctx_) throw std::bad_alloc();
    }
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    count_lines(egptr());  // (the chunk handed out before)
    const std::size_t n = zstd_ ? next_decompressed() : next_plain();
    if (n == 0) return traits_type::eof();
    chunk_start_ = total_;
    total_ += n;
    if (total_ > max_bytes_) throw InputError(path_, "", too_large(max_bytes_) + (zstd_ ? " once decompressed" : ""));
    if (total_ - released_ > max_held_) {
      throw InputError(path_, "", "more than " + std::to_string(max_held_ >> 20) + " MiB of text to hold at once");
    }
    setg(text_.data(), text_.data(), text_.data() + n);
    return traits_type::to_int_type(*gptr());
  }

 public:
  // The text read so far is no longer held by the reader (TextIStream::release).
  void release() { released_ = total_ - std::size_t(egptr() - gptr()); }

  // "line L, column C" of byte `position` when it lies in the chunk being
  // read (where a parser stops), else "byte N": the text before is gone.
  std::string where(std::size_t position) const {
    if (position < chunk_start_ || position > total_) return "byte " + std::to_string(position);
    std::size_t line = lines_, column_start = last_line_start_;
    const char* base = eback();
    for (std::size_t i = chunk_start_; i < position; ++i) {
      if (base[i - chunk_start_] == '\n') {
        ++line;
        column_start = i + 1;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(position - column_start + 1);
  }

 private:
  // Lines and the start of the last one, up to the end of the chunk that ends at `end`.
  void count_lines(const char* end) {
    if (!eback()) return;
    for (const char* c = eback(); c < end; ++c) {
      if (*c == '\n') {
        ++lines_;
        last_line_start_ = chunk_start_ + std::size_t(c - eback()) + 1;
      }
    }
  }

 private:
  std::size_t read_raw_chunk() {
    file_.read(raw_.data(), static_cast<std::streamsize>(raw_.size()));
    if (file_.bad()) throw InputError(path_, "", "cannot read file");
    return static_cast<std::size_t>(file_.gcount());
  }

  std::size_t next_plain() {
    if (raw_pos_ < raw_size_) {  // the chunk read to sniff the kind
      std::copy(raw_.begin(), raw_.begin() + std::ptrdiff_t(raw_size_), text_.begin());
      raw_pos_ = raw_size_;
      return raw_size_;
    }
    file_.read(text_.data(), static_cast<std::streamsize>(text_.size()));
    if (file_.bad()) throw InputError(path_, "", "cannot read file");
    return static_cast<std::size_t>(file_.gcount());
  }

  std::size_t next_decompressed() {
    for (;;) {
      if (raw_pos_ == raw_size_) {
        raw_size_ = read_raw_chunk();
        raw_pos_ = 0;
        // A frame left open: the data was cut off.
        if (raw_size_ == 0) {
          if (last_ != 0) throw InputError(path_, "", "truncated zstd data");
          return 0;
        }
      }
      ZSTD_inBuffer in{raw_.data(), raw_size_, raw_pos_};
      ZSTD_outBuffer out{text_.data(), text_.size(), 0};
      last_ = ZSTD_decompressStream(dctx_.get(), &out, &in);
      if (ZSTD_isError(last_)) throw InputError(path_, "", std::string("corrupt zstd data (") + ZSTD_getErrorName(last_) + ")");
      raw_pos_ = in.pos;
      if (out.pos > 0) return out.pos;
    }
  }

  std::string path_;
  std::size_t max_bytes_;
  std::size_t max_held_;
  std::ifstream file_;
  bool zstd_ = false;
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx_{nullptr, ZSTD_freeDCtx};
  std::vector<char> raw_, text_;
  std::size_t raw_size_ = 0, raw_pos_ = 0;
  std::size_t last_ = 0;   // ZSTD_decompressStream's last answer: 0 at a frame's end
  std::size_t total_ = 0;  // text handed out
  std::size_t released_ = 0;      // text the reader no longer holds
  std::size_t chunk_start_ = 0;   // offset of the chunk being read
  std::size_t lines_ = 1;         // the line the chunk starts in
  std::size_t last_line_start_ = 0;
};

TextIStream::TextIStream(const std::string& path, std::size_t max_bytes, std::size_t max_held)
    : std::istream(nullptr), buffer_(std::make_unique<Buffer>(path, max_bytes, std::min(max_bytes, max_held))) {
  rdbuf(buffer_.get());
}

void TextIStream::release() { buffer_->release(); }

std::string TextIStream::where(std::size_t position) const { return buffer_->where(position); }

TextIStream::~TextIStream() = default;

TextSpool::TextSpool() {
  const char* env = std::getenv("TMPDIR");
  const std::string dir = env && *env ? env : "/tmp";
  std::string name = dir + "/csgen-spool-XXXXXX";
  fd_ = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("cannot make a temporary file in " + dir + " (set TMPDIR): " + std::strerror(errno));
  ::unlink(name.c_str());
}

TextSpool::~TextSpool() {
  if (fd_ >= 0) ::close(fd_);
}

TextSpool::Handle TextSpool::append(std::string_view text) { return append_frame(zstd_compress(text)); }

TextSpool::Handle TextSpool::append_frame(std::string_view frame) {
  // Each frame gets its own place; writes to distinct places need no lock.
  const Handle h{end_.fetch_add(frame.size()), frame.size()};
  for (std::size_t done = 0; done < frame.size();) {
    const ssize_t n = ::pwrite(fd_, frame.data() + done, frame.size() - done, off_t(h.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("cannot write the temporary witness file: ") + (n < 0 ? std::strerror(errno) : "nothing written"));
    done += std::size_t(n);
  }
  return h;
}

std::string TextSpool::read(const Handle& handle) const {
  std::string frame(handle.size, '\0');
  for (std::size_t done = 0; done < frame.size();) {
    const ssize_t n = ::pread(fd_, frame.data() + done, frame.size() - done, off_t(handle.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("cannot read the temporary witness file: ") + (n < 0 ? std::strerror(errno) : "it ends early"));
    done += std::size_t(n);
  }
  return zstd_decompress(frame);
}

std::uint64_t TextSpool::bytes() const { return end_.load(); }

ZstdOStream::ZstdOStream(std::ostream& sink, int level)
    : std::ostream(nullptr), buffer_(std::make_unique<Buffer>(sink, level)) {
  rdbuf(buffer_.get());
}

ZstdOStream::~ZstdOStream() = default;

void ZstdOStream::finish() {
  flush();
  buffer_->finish();
  if (buffer_->pubsync() != 0) setstate(std::ios::badbit);
}

}  // namespace csgen
