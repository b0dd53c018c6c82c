// RGB images in memory and as PNG files (lodepng).
#ifndef BASEREACT_RENDER_IMAGE_H_
#define BASEREACT_RENDER_IMAGE_H_

#include <cstdint>
#include <filesystem>
#include <vector>

namespace basereact {

// An 8-bit RGB image, rows top to bottom, pixels left to right: pixel (x, y) is at
// rgb[3 * (y * width + x)].
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width * height

  const std::uint8_t* at(int x, int y) const {
    return &rgb[3 * (static_cast<size_t>(y) * width + x)];
  }
  bool empty() const { return width == 0 || height == 0; }
};

// How strongly PNG files are compressed: kFast (zlib level 1, no filter search; for image
// sequences) or kSmall (lodepng's default; for figures kept in the repository).
enum class PngCompression { kFast, kSmall };

// Encodes `image` as a PNG file (written atomically: a temporary file, then renamed). Throws
// std::runtime_error naming the file on failure.
void WritePng(const std::filesystem::path& path, const Image& image,
              PngCompression compression = PngCompression::kFast);

// Encodes `image` as PNG bytes.
std::vector<std::uint8_t> EncodePng(const Image& image, PngCompression compression);

// Reads an 8-bit PNG (any colour type) as RGB. Throws std::runtime_error naming the file.
Image ReadPng(const std::filesystem::path& path);

}  // namespace basereact

#endif  // BASEREACT_RENDER_IMAGE_H_
