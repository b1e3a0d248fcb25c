#include "output/exr_read.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfTileDescription.h>

#include <exception>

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
  const Imath::Box2i dw = h.dataWindow();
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

ExrImage read_exr_rgba(const std::string& path) {
  ExrImage image;
  try {
    Imf::InputFile file(path.c_str());
    image.info = info_of(file.header());
    const Imath::Box2i dw = file.header().dataWindow();
    const size_t w = size_t(image.info.width), h = size_t(image.info.height);
    image.rgba.assign(w * h * 4, 0.0f);
    const char* const names[4] = {"R", "G", "B", "A"};
    Imf::FrameBuffer fb;
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, image.rgba.data() + c, dw, 4 * sizeof(float),
                                           4 * sizeof(float) * w, 1, 1, c == 3 ? 1.0 : 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not a readable OpenEXR file: ") + e.what());
  }
  return image;
}

}  // namespace volskin
