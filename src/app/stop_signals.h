// StopSignals: INT, TERM and HUP end a take or a send without a handler or a global flag. They are
// blocked for this thread (and the MIDI threads started after it, which inherit the mask) and
// waited for with sigtimedwait; the old mask comes back when the object goes.
#pragma once
#include <signal.h>

#include <chrono>
#include <ctime>

namespace kenban::app {

class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~StopSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Waits up to `ns` (under a second); false when a stop signal came.
  bool sleep(long ns) {
    timespec ts{0, ns};
    return sigtimedwait(&set_, nullptr, &ts) <= 0;
  }

  // Waits until `due`; false when a stop signal came first.
  bool waitUntil(std::chrono::steady_clock::time_point due) {
    for (;;) {
      const auto left = due - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return true;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
      if (sigtimedwait(&set_, nullptr, &ts) > 0) return false;
      // EAGAIN: the time came; EINTR: another signal; both check the clock again.
    }
  }

 private:
  sigset_t set_{};
  sigset_t old_{};
};

}  // namespace kenban::app
