// A private X server for window tests and measurements: Xvfb on a display number it picks itself
// (-displayfd), with $DISPLAY set in this process for GLFW and for children. Where a display is
// already set, start() uses it and starts nothing.
#pragma once
#include <sys/types.h>

#include <string>

namespace kenban::test {

class XvfbServer {
 public:
  XvfbServer() = default;
  ~XvfbServer() { stop(); }
  XvfbServer(const XvfbServer&) = delete;
  XvfbServer& operator=(const XvfbServer&) = delete;

  static bool installed();  // Xvfb on PATH
  // False with `error` set when no display could be had within 10 s.
  bool start(std::string& error, const std::string& screen = "1920x1080x24");
  void stop();
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

}  // namespace kenban::test
