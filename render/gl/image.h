// Image: RGBA pixels, top row first; PNG files (written whole or not at all) and comparisons for
// golden tests.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace kenban::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, rows top-down

  // The pixel at column x, row y (from the top): r, g, b, a.
  const std::uint8_t* at(int x, int y) const { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
};

// Writes a PNG through a temporary file beside `path`, then renames it. Empty = written, else the error.
std::string writePng(const std::filesystem::path& path, const Image& image);
// Reads a PNG as RGBA; nullopt plus `error` when it cannot.
std::optional<Image> readPng(const std::filesystem::path& path, std::string& error);

// Share of pixels (0..1) where some channel differs by more than `tolerance`; 1 if the sizes differ.
double differingShare(const Image& a, const Image& b, int tolerance);
// A picture of the differences: pixels that differ by more than `tolerance` in red, the others
// as a dimmed grey copy of `a`. Sizes differing: the larger canvas, outside either image in red.
Image diffImage(const Image& a, const Image& b, int tolerance);

}  // namespace kenban::render
