// Images: PNG round trip, the write leaves no partial file, and the comparison measures.
#include <gtest/gtest.h>

#include <filesystem>

#include "render/gl/image.h"

namespace kenban::render {
namespace {

Image checker(int w, int h) {
  Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 11);
      p[2] = ((x + y) % 2) ? 255 : 0;
      p[3] = 255;
    }
  return img;
}

TEST(Image, PngRoundTripKeepsEveryPixel) {
  const auto dir = std::filesystem::temp_directory_path() / "kenban_render_image_test";
  std::filesystem::create_directories(dir);
  const Image a = checker(37, 21);
  ASSERT_EQ(writePng(dir / "a.png", a), "");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png.tmp"));
  std::string error;
  const auto b = readPng(dir / "a.png", error);
  ASSERT_TRUE(b) << error;
  EXPECT_EQ(b->width, 37);
  EXPECT_EQ(b->height, 21);
  EXPECT_EQ(b->rgba, a.rgba);
  EXPECT_EQ(differingShare(a, *b, 0), 0.0);
}

TEST(Image, ErrorsAreValues) {
  std::string error;
  EXPECT_FALSE(readPng("/nonexistent/x.png", error));
  EXPECT_NE(error.find("/nonexistent/x.png"), std::string::npos);
  EXPECT_NE(writePng("/nonexistent/dir/x.png", checker(4, 4)), "");
  EXPECT_NE(writePng("/tmp/x.png", Image{}), "");
}

TEST(Image, DifferingShareCountsPixelsBeyondTheTolerance) {
  const Image a = checker(10, 10);
  Image b = a;
  for (int i = 0; i < 10; ++i) b.rgba[static_cast<std::size_t>(i) * 4] ^= 0x80;  // 10 of 100 pixels, by 128
  EXPECT_DOUBLE_EQ(differingShare(a, b, 24), 0.10);
  EXPECT_DOUBLE_EQ(differingShare(a, b, 200), 0.0);
  EXPECT_DOUBLE_EQ(differingShare(a, checker(10, 11), 24), 1.0);
  const Image d = diffImage(a, b, 24);
  EXPECT_EQ(d.at(0, 0)[0], 255);
  EXPECT_EQ(d.at(5, 5)[0], d.at(5, 5)[1]);  // grey where equal
}

}  // namespace
}  // namespace kenban::render
