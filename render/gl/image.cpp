// PNG reading and writing (stb) and image comparison.
#include "render/gl/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace kenban::render {
namespace {

bool pixelDiffers(const std::uint8_t* p, const std::uint8_t* q, int tolerance) {
  for (int c = 0; c < 4; ++c)
    if (std::abs(static_cast<int>(p[c]) - static_cast<int>(q[c])) > tolerance) return true;
  return false;
}

}  // namespace

std::string writePng(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    return path.string() + ": not a valid image (" + std::to_string(image.width) + "x" +
           std::to_string(image.height) + ", " + std::to_string(image.rgba.size()) + " bytes)";
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  if (!stbi_write_png(tmp.string().c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4)) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return tmp.string() + ": cannot write the PNG";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return path.string() + ": cannot rename the written PNG into place: " + ec.message();
  }
  return {};
}

std::optional<Image> readPng(const std::filesystem::path& path, std::string& error) {
  int w = 0, h = 0, n = 0;
  std::uint8_t* data = stbi_load(path.string().c_str(), &w, &h, &n, 4);
  if (!data) {
    const char* why = stbi_failure_reason();
    error = path.string() + ": cannot read the image" + (why ? std::string(": ") + why : std::string());
    return std::nullopt;
  }
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(data, data + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(data);
  return img;
}

double differingShare(const Image& a, const Image& b, int tolerance) {
  if (a.width != b.width || a.height != b.height || a.width <= 0 || a.height <= 0) return 1.0;
  std::size_t differing = 0;
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t i = 0; i < n; ++i)
    if (pixelDiffers(&a.rgba[i * 4], &b.rgba[i * 4], tolerance)) ++differing;
  return static_cast<double>(differing) / static_cast<double>(n);
}

Image diffImage(const Image& a, const Image& b, int tolerance) {
  Image d;
  d.width = std::max(a.width, b.width);
  d.height = std::max(a.height, b.height);
  d.rgba.assign(static_cast<std::size_t>(d.width) * d.height * 4, 0);
  for (int y = 0; y < d.height; ++y) {
    for (int x = 0; x < d.width; ++x) {
      std::uint8_t* o = &d.rgba[(static_cast<std::size_t>(y) * d.width + x) * 4];
      const bool inA = x < a.width && y < a.height, inB = x < b.width && y < b.height;
      o[3] = 255;
      if (!inA || !inB || pixelDiffers(a.at(x, y), b.at(x, y), tolerance)) {
        o[0] = 255;
        continue;
      }
      const std::uint8_t* p = a.at(x, y);
      const auto grey = static_cast<std::uint8_t>((p[0] * 3 + p[1] * 5 + p[2] * 2) / 10 / 3);
      o[0] = o[1] = o[2] = grey;
    }
  }
  return d;
}

}  // namespace kenban::render
