// Status: success, or a message saying what went wrong. The boundary type of the live MIDI code
// (ports, devices, journals): nothing there throws past midi_io, every failure is one of these.
#pragma once
#include <string>
#include <utility>

namespace kenban::midi {

class Status {
 public:
  Status() = default;  // success
  static Status error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& message() const { return message_; }  // empty on success

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace kenban::midi
