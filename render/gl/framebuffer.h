// Framebuffer: an offscreen RGBA8 + depth24 target, drawn with 4x multisampling where the driver
// has it and resolved into a single-sample buffer for reading.
#pragma once

#include <string>

#include "render/gl/image.h"

namespace kenban::render {

class Framebuffer {
 public:
  // Needs a current GL context; `error` is set (and valid() false) when no buffer is complete.
  Framebuffer(int widthPx, int heightPx, std::string& error);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  bool valid() const { return resolveFbo_ != 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }  // 4, or 0 without multisampling

  // Reallocates the buffers (contents are lost). Empty = done, else the error.
  std::string resize(int widthPx, int heightPx);
  // Binds the buffer to draw in and sets the viewport to it.
  void bind();
  // Resolves the drawing and returns it, rows top-down.
  Image read();

 private:
  void release();
  std::string allocate(int samples);

  int width_ = 0, height_ = 0, samples_ = 0;
  unsigned msFbo_ = 0, msColour_ = 0, msDepth_ = 0;        // multisampled (drawn into)
  unsigned resolveFbo_ = 0, colour_ = 0, depth_ = 0;       // single-sample (read from)
};

}  // namespace kenban::render
