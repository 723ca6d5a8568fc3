// Test fixtures for live MIDI over JACK: a private jackd (dummy driver) per test process, and
// child processes (the kenban executable) whose output is kept for the test to read.
// Sections: the JACK server, child processes.
#pragma once
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace kenban::test {

// --- the JACK server -----------------------------------------------------------------------------
// Starts `jackd -S -n NAME -d dummy -r 48000 -p 64` with a name unique to this process, sets
// JACK_DEFAULT_SERVER=NAME in this process's environment (children inherit it) and waits until a
// client can connect. Stopped (kill + waitpid) by stop() or the destructor.
class JackServer {
 public:
  JackServer() = default;
  ~JackServer() { stop(); }
  JackServer(const JackServer&) = delete;
  JackServer& operator=(const JackServer&) = delete;

  static bool installed();  // jackd and jack_lsp on PATH
  static std::string notInstalledMessage();

  // False with `error` set when it did not come up within 10 s.
  bool start(std::string& error);
  void stop();
  const std::string& name() const { return name_; }
  // The JACK ports there are now (jack_lsp), one name per entry.
  std::vector<std::string> ports() const;

 private:
  pid_t pid_ = -1;
  std::string name_;
  std::filesystem::path log_;
};

// --- child processes -----------------------------------------------------------------------------
// A process started from `argv` (argv[0] a path or a name on PATH) with stdout and stderr in one
// file. The child dies with the test process (PR_SET_PDEATHSIG).
class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool start(const std::vector<std::string>& argv, const std::filesystem::path& outputFile);
  bool running();
  // Exit status (0..255), 128 + signal when killed, or nullopt when it is still running at the end.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  std::string output() const;  // what it printed so far
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::filesystem::path outputFile_;
};

struct CommandResult {
  int status = -1;     // as ChildProcess::wait; -1 on timeout (the process is then killed)
  std::string output;  // stdout and stderr together
};
// Runs a command to its end (at most `timeout`).
CommandResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout);

// A fresh empty folder under the system's temporary folder, named after `tag` and this process.
std::filesystem::path freshTempDir(const std::string& tag);

}  // namespace kenban::test
