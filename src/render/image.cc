#include "render/image.h"

#include <lodepng.h>
#include <zlib.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace basereact {
namespace {

// lodepng's zlib hook, backed by zlib's deflate (several times faster than lodepng's own).
// custom_context points at the zlib level. lodepng frees *out with free().
unsigned ZlibCompress(unsigned char** out, size_t* outsize, const unsigned char* in, size_t insize,
                      const LodePNGCompressSettings* settings) {
  const int level = *static_cast<const int*>(settings->custom_context);
  uLongf size = compressBound(static_cast<uLong>(insize));
  auto* buffer = static_cast<unsigned char*>(std::malloc(size));
  if (!buffer) return 83;  // lodepng: memory allocation failed
  if (compress2(buffer, &size, in, static_cast<uLong>(insize), level) != Z_OK) {
    std::free(buffer);
    return 111;  // lodepng: unknown error
  }
  *out = buffer;
  *outsize = size;
  return 0;
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const Image& image, PngCompression compression) {
  static const int kFastLevel = 1, kSmallLevel = 9;
  lodepng::State state;
  state.info_raw.colortype = LCT_RGB;
  state.info_raw.bitdepth = 8;
  state.info_png.color.colortype = LCT_RGB;
  state.info_png.color.bitdepth = 8;
  state.encoder.auto_convert = 0;
  state.encoder.zlibsettings.custom_zlib = ZlibCompress;
  if (compression == PngCompression::kFast) {
    state.encoder.filter_strategy = LFS_TWO;  // "up": cheap, and good on flat renders
    state.encoder.zlibsettings.custom_context = &kFastLevel;
  } else {
    state.encoder.filter_strategy = LFS_MINSUM;
    state.encoder.zlibsettings.custom_context = &kSmallLevel;
  }
  std::vector<std::uint8_t> png;
  unsigned error = lodepng::encode(png, image.rgb.data(), static_cast<unsigned>(image.width),
                                   static_cast<unsigned>(image.height), state);
  if (error) throw std::runtime_error(std::string("PNG encoding: ") + lodepng_error_text(error));
  return png;
}

void WritePng(const std::filesystem::path& path, const Image& image, PngCompression compression) {
  std::vector<std::uint8_t> png = EncodePng(image, compression);
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::ofstream out(tmp, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();  // errors of the final flush count too
  if (!out) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, path);
}

Image ReadPng(const std::filesystem::path& path) {
  Image image;
  unsigned w = 0, h = 0;
  unsigned error = lodepng::decode(image.rgb, w, h, path.string(), LCT_RGB, 8);
  if (error) throw std::runtime_error(path.string() + ": " + lodepng_error_text(error));
  image.width = static_cast<int>(w);
  image.height = static_cast<int>(h);
  return image;
}

}  // namespace basereact
