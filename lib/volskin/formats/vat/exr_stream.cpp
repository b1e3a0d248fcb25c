#include "formats/vat/exr_stream.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <Iex.h>
#include <Imath/half.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {

const char* to_string(ExrPrecision p) { return p == ExrPrecision::Half ? "half" : "float"; }

namespace {

constexpr int kMaxSide = 1 << 30;
const char* const kChannel[4] = {"R", "G", "B", "A"};

// OpenEXR's own file stream reports a failed write by an exception that
// ~OutputFile swallows (it writes the scanline offset table there), so a full
// disk at the very end would go unnoticed. This stream remembers the first
// error; finish() checks it after the OutputFile is gone.
class FileStream : public Imf::OStream {
public:
  FileStream(const std::string& name, FILE* f) : Imf::OStream(name.c_str()), f_(f) {}
  void write(const char c[], int n) override {
    if (error_) throw Iex::IoExc(std::strerror(error_));
    if (n > 0 && std::fwrite(c, 1, size_t(n), f_) != size_t(n)) fail();
  }
  uint64_t tellp() override {
    const off_t at = ftello(f_);
    if (at < 0) fail();
    return uint64_t(at);
  }
  void seekp(uint64_t pos) override {
    if (fseeko(f_, off_t(pos), SEEK_SET) != 0) fail();
  }
  int error() const { return error_; }

private:
  [[noreturn]] void fail() {
    if (!error_) error_ = errno ? errno : EIO;
    throw Iex::IoExc(std::strerror(error_));
  }
  FILE* f_;
  int error_ = 0;
};

std::string temp_name(const std::string& path) {
  const fs::path target(path);
  return (target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
}

}  // namespace

struct ExrStreamWriter::Impl {
  std::string path, tmp;
  int width = 0, height = 0, rows = 0;
  ExrPrecision precision = ExrPrecision::Half;
  FILE* f = nullptr;
  std::unique_ptr<FileStream> stream;
  std::unique_ptr<Imf::OutputFile> file;
  std::vector<Imath::half> halves;  // the last call's rows, converted (reused)
  bool finished = false, broken = false;

  [[noreturn]] void fail(const std::string& why) {
    broken = true;
    throw OutputError(path + ": cannot write: " + why);
  }

  // Closes and deletes the temporary file; never throws.
  void abandon() noexcept {
    try {
      file.reset();
    } catch (...) {
    }
    stream.reset();
    if (f) std::fclose(f);
    f = nullptr;
    if (!tmp.empty()) std::remove(tmp.c_str());
    broken = true;
  }

  // Value i of the call's rows cannot be stored: names where and why.
  [[noreturn]] void refuse(size_t i, float v) const {
    const size_t texel = i / 4;
    const size_t row = size_t(rows) + texel / size_t(width), column = texel % size_t(width);
    char value[32];
    std::snprintf(value, sizeof value, "%.9g", double(v));
    const char* what = std::isfinite(v) ? "rounds to infinity in half (the largest half is 65504)" : "is not finite";
    throw OutputError(path + ": row " + std::to_string(row) + ", column " + std::to_string(column) + ", channel " +
                      kChannel[i % 4] + ": value " + value + " " + what);
  }
};

ExrStreamWriter::ExrStreamWriter(const std::string& path, int width, int height, ExrPrecision precision)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.width = width;
  m.height = height;
  m.precision = precision;
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw OutputError(path + ": cannot write a " + std::to_string(width) + " x " + std::to_string(height) +
                      " image (each side must be 1.." + std::to_string(kMaxSide) + ")");
  m.tmp = temp_name(path);
  m.f = std::fopen(m.tmp.c_str(), "wb");
  if (!m.f) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.lineOrder() = Imf::INCREASING_Y;
    const Imf::PixelType type = precision == ExrPrecision::Half ? Imf::HALF : Imf::FLOAT;
    for (const char* c : kChannel) header.channels().insert(c, Imf::Channel(type));
    m.stream = std::make_unique<FileStream>(m.tmp, m.f);
    m.file = std::make_unique<Imf::OutputFile>(*m.stream, header, Imf::globalThreadCount());
  } catch (const std::exception& e) {
    const std::string why = e.what();
    m.abandon();
    throw OutputError(path + ": cannot write: " + why);
  }
}

ExrStreamWriter::~ExrStreamWriter() {
  if (impl_ && !impl_->finished) impl_->abandon();
}

void ExrStreamWriter::write_rows(const float* rgba, int rows) {
  Impl& m = *impl_;
  if (m.finished) throw InternalError("ExrStreamWriter::write_rows after finish()");
  if (m.broken) throw OutputError(m.path + ": cannot write: an earlier write failed");
  if (rows < 0 || rows > m.height - m.rows)
    throw InternalError("ExrStreamWriter::write_rows: " + std::to_string(rows) + " rows after " +
                           std::to_string(m.rows) + " of " + std::to_string(m.height));
  if (rows == 0) return;
  const size_t count = size_t(rows) * size_t(m.width) * 4;
  const char* base;
  size_t value_size;
  // Check (and convert) every value first, so a refused call writes nothing.
  if (m.precision == ExrPrecision::Half) {
    m.halves.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const float v = rgba[i];
      const Imath::half h(v);
      if (!std::isfinite(v) || h.isInfinity()) m.refuse(i, v);
      m.halves[i] = h;
    }
    base = reinterpret_cast<const char*>(m.halves.data());
    value_size = sizeof(Imath::half);
  } else {
    for (size_t i = 0; i < count; ++i)
      if (!std::isfinite(rgba[i])) m.refuse(i, rgba[i]);
    base = reinterpret_cast<const char*>(rgba);
    value_size = sizeof(float);
  }
  try {
    const Imf::PixelType type = m.precision == ExrPrecision::Half ? Imf::HALF : Imf::FLOAT;
    const size_t x_stride = 4 * value_size, y_stride = x_stride * size_t(m.width);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 4; ++c)
      fb.insert(kChannel[c], Imf::Slice::Make(type, base + size_t(c) * value_size, Imath::V2i(0, m.rows), m.width,
                                              rows, x_stride, y_stride));
    m.file->setFrameBuffer(fb);
    m.file->writePixels(rows);
  } catch (const std::exception& e) {
    m.fail(e.what());
  }
  m.rows += rows;
}

void ExrStreamWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw InternalError("ExrStreamWriter::finish called twice");
  if (m.broken) {
    m.abandon();
    throw OutputError(m.path + ": cannot write: an earlier write failed");
  }
  if (m.rows != m.height) {
    m.abandon();
    throw OutputError(m.path + ": cannot write: " + std::to_string(m.rows) + " of " + std::to_string(m.height) +
                      " rows were given");
  }
  try {
    m.file.reset();  // writes the scanline offset table
  } catch (const std::exception& e) {
    const std::string why = e.what();
    m.abandon();
    throw OutputError(m.path + ": cannot write: " + why);
  }
  const int stream_error = m.stream->error();
  m.stream.reset();
  const int closed = std::fclose(m.f);
  const int close_error = closed ? (errno ? errno : EIO) : 0;
  m.f = nullptr;
  if (stream_error || close_error) {
    m.abandon();
    throw OutputError(m.path + ": cannot write: " + std::strerror(stream_error ? stream_error : close_error));
  }
  if (std::rename(m.tmp.c_str(), m.path.c_str()) != 0) {
    const int e = errno;
    m.abandon();
    throw OutputError(m.path + ": cannot write: " + std::strerror(e));
  }
  m.finished = true;
}

int ExrStreamWriter::width() const { return impl_->width; }
int ExrStreamWriter::height() const { return impl_->height; }
int ExrStreamWriter::rows_written() const { return impl_->rows; }
const std::string& ExrStreamWriter::path() const { return impl_->path; }

}  // namespace volskin
