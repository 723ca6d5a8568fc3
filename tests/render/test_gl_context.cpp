// Contexts: offscreen gives OpenGL 3.3 or better (or the reason), and a window with no display is
// an error value, not a crash.
#include <gtest/gtest.h>

#include <GLFW/glfw3.h>

#include "xvfb_server.h"

#include <cstdlib>
#include <optional>
#include <string>

#include "render/gl/framebuffer.h"
#include "render/gl/gl.h"
#include "render/gl/gl_context.h"

namespace kenban::render {
namespace {

TEST(GlContext, OffscreenIsOpenGl33Core) {
  std::string why;
  auto ctx = GlContext::createOffscreen(why);
  if (!ctx) GTEST_SKIP() << "no offscreen OpenGL 3.3 context: " << why;
  EXPECT_FALSE(ctx->isWindow());
  EXPECT_EQ(ctx->window(), nullptr);
  EXPECT_FALSE(ctx->renderer().empty());
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  EXPECT_GE(major * 10 + minor, 33);
  // A framebuffer clears and reads back, top row first.
  std::string error;
  Framebuffer fb(8, 4, error);
  ASSERT_TRUE(fb.valid()) << error;
  fb.bind();
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 3, 8, 1);  // GL's top row
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const Image img = fb.read();
  ASSERT_EQ(img.width, 8);
  ASSERT_EQ(img.height, 4);
  EXPECT_EQ(img.at(0, 0)[2], 255);  // the top row is blue
  EXPECT_EQ(img.at(0, 3)[0], 255);  // the bottom row red
  EXPECT_EQ(fb.resize(16, 16), "");
  EXPECT_EQ(fb.width(), 16);
}

// With a display (Xvfb), a hidden window is a 3.3 core context too.
TEST(GlContext, HiddenWindowWhereThereIsADisplay) {
  // The display set, else a private Xvfb for this test.
  test::XvfbServer xvfb;
  std::string why;
  if (!xvfb.start(why)) GTEST_SKIP() << "no X display for a window: " << why;
  auto ctx = GlContext::createWindow(320, 200, "kenban test", false, why);
  ASSERT_TRUE(ctx) << why;
  EXPECT_TRUE(ctx->isWindow());
  EXPECT_NE(ctx->window(), nullptr);
  int w = 0, h = 0;
  ctx->framebufferSize(w, h);
  EXPECT_GT(w, 0);
  EXPECT_GT(h, 0);
  EXPECT_GE(ctx->contentScale(), 1.0f);
  ctx->swapBuffers();
  // GLFW lets go of the display before the test's X server goes.
  ctx.reset();
  glfwTerminate();
}

TEST(GlContext, AWindowWithNoDisplayIsAnError) {
  if (const char* d = std::getenv("DISPLAY"); d && *d) GTEST_SKIP() << "a display is set";
  if (const char* d = std::getenv("WAYLAND_DISPLAY"); d && *d) GTEST_SKIP() << "a display is set";
  std::string why;
  auto ctx = GlContext::createWindow(320, 200, "kenban test", false, why);
  EXPECT_EQ(ctx, nullptr);
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace kenban::render
