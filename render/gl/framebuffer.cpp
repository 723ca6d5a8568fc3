// Framebuffer: renderbuffers, the multisample fallback, resolve and read-back.
#include "render/gl/framebuffer.h"

#include <algorithm>
#include <cstring>

#include "render/gl/gl.h"

namespace kenban::render {

Framebuffer::Framebuffer(int widthPx, int heightPx, std::string& error) { error = resize(widthPx, heightPx); }

Framebuffer::~Framebuffer() { release(); }

void Framebuffer::release() {
  const GLuint fbos[] = {msFbo_, resolveFbo_};
  const GLuint rbs[] = {msColour_, msDepth_, colour_, depth_};
  glDeleteFramebuffers(2, fbos);
  glDeleteRenderbuffers(4, rbs);
  msFbo_ = msColour_ = msDepth_ = resolveFbo_ = colour_ = depth_ = 0;
}

std::string Framebuffer::allocate(int samples) {
  auto makeTarget = [&](int s, GLuint& fbo, GLuint& colour, GLuint& depth) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  };
  if (samples > 0 && !makeTarget(samples, msFbo_, msColour_, msDepth_)) return "multisampled buffer incomplete";
  if (!makeTarget(0, resolveFbo_, colour_, depth_)) return "framebuffer (RGBA8, depth24) incomplete";
  samples_ = samples;
  return {};
}

std::string Framebuffer::resize(int widthPx, int heightPx) {
  release();
  width_ = std::max(1, widthPx);
  height_ = std::max(1, heightPx);
  GLint maxSamples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
  std::string error = maxSamples >= 4 ? allocate(4) : std::string("no multisampling");
  if (!error.empty()) {
    release();
    error = allocate(0);
    if (!error.empty()) release();
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return error;
}

void Framebuffer::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, msFbo_ ? msFbo_ : resolveFbo_);
  glViewport(0, 0, width_, height_);
}

Image Framebuffer::read() {
  if (msFbo_) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msFbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolveFbo_);
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(static_cast<std::size_t>(width_) * height_ * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  // GL's rows run bottom-up.
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height_ / 2; ++y) {
    std::uint8_t* a = img.rgba.data() + y * row;
    std::uint8_t* b = img.rgba.data() + (height_ - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, msFbo_ ? msFbo_ : resolveFbo_);
  return img;
}

}  // namespace kenban::render
