#include "formats/vat/exr_read.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfTileDescription.h>

#include <exception>
#include <memory>
#include <stdexcept>

#include "volskin/errors.h"

namespace volskin {
namespace {

const char* compression_name(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION: return "none";
    case Imf::RLE_COMPRESSION: return "rle";
    case Imf::ZIPS_COMPRESSION: return "zips";
    case Imf::ZIP_COMPRESSION: return "zip";
    case Imf::PIZ_COMPRESSION: return "piz";
    case Imf::PXR24_COMPRESSION: return "pxr24";
    case Imf::B44_COMPRESSION: return "b44";
    case Imf::B44A_COMPRESSION: return "b44a";
    case Imf::DWAA_COMPRESSION: return "dwaa";
    case Imf::DWAB_COMPRESSION: return "dwab";
    default: return "unknown";
  }
}

ExrInfo info_of(const Imf::Header& h) {
  ExrInfo info;
  const Imath::Box2i& dw = h.dataWindow();
  info.width = dw.max.x - dw.min.x + 1;
  info.height = dw.max.y - dw.min.y + 1;
  bool first = true;
  Imf::PixelType type = Imf::HALF;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    info.channels.push_back(it.name());
    if (first) type = it.channel().type;
    else if (it.channel().type != type) info.uniform_type = false;
    first = false;
  }
  info.half = !first && info.uniform_type && type == Imf::HALF;
  info.float32 = !first && info.uniform_type && type == Imf::FLOAT;
  info.compression = compression_name(h.compression());
  info.tiled = h.hasTileDescription();
  info.mipmapped = info.tiled && h.tileDescription().mode != Imf::ONE_LEVEL;
  info.increasing_y = h.lineOrder() == Imf::INCREASING_Y;
  return info;
}

}  // namespace

ExrInfo read_exr_info(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    return info_of(file.header());
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not a readable OpenEXR file: ") + e.what());
  }
}

struct ExrRowReader::Impl {
  std::string path;
  std::unique_ptr<Imf::InputFile> file;
  ExrInfo info;
  Imath::Box2i window;
};

ExrRowReader::ExrRowReader(const std::string& path) : impl_(new Impl) {
  impl_->path = path;
  try {
    impl_->file = std::make_unique<Imf::InputFile>(path.c_str());
    impl_->info = info_of(impl_->file->header());
    impl_->window = impl_->file->header().dataWindow();
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not a readable OpenEXR file: ") + e.what());
  }
}

ExrRowReader::~ExrRowReader() = default;

const ExrInfo& ExrRowReader::info() const { return impl_->info; }

void ExrRowReader::read_rows(int first, int count, float* rgba) {
  const ExrInfo& info = impl_->info;
  if (first < 0 || count < 1 || first > info.height - count)
    throw InternalError("ExrRowReader::read_rows: rows " + std::to_string(first) + " + " + std::to_string(count) +
                            " of " + std::to_string(info.height));
  const Imath::Box2i& dw = impl_->window;
  const size_t w = size_t(info.width);
  // The rows asked for, in OpenEXR's absolute pixel coordinates: rgba[0] is
  // pixel (min.x, min.y + first).
  const Imath::Box2i rows(Imath::V2i(dw.min.x, dw.min.y + first), Imath::V2i(dw.max.x, dw.min.y + first + count - 1));
  const char* const names[4] = {"R", "G", "B", "A"};
  try {
    Imf::FrameBuffer fb;
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgba + c, rows, 4 * sizeof(float), 4 * sizeof(float) * w, 1, 1,
                                           c == 3 ? 1.0 : 0.0));
    impl_->file->setFrameBuffer(fb);
    impl_->file->readPixels(rows.min.y, rows.max.y);
  } catch (const std::exception& e) {
    throw InputError(impl_->path, "", std::string("not a readable OpenEXR file: ") + e.what());
  }
}

ExrImage read_exr_rgba(const std::string& path) {
  ExrRowReader reader(path);
  ExrImage image;
  image.info = reader.info();
  try {
    image.rgba.assign(size_t(image.info.width) * size_t(image.info.height) * 4, 0.0f);
  } catch (const std::exception& e) {  // a header that declares more pixels than memory holds
    throw InputError(path, "", std::string("not a readable OpenEXR file: ") + e.what());
  }
  if (image.info.height > 0) reader.read_rows(0, image.info.height, image.rgba.data());
  return image;
}

}  // namespace volskin
