// JACK server and child process fixtures (see jack_server.h).
#include "jack_server.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

namespace kenban::test {

namespace fs = std::filesystem;

namespace {

std::optional<fs::path> onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir) / exe;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

// fork + exec with output to `out` (or /dev/null); everything the child needs is prepared first,
// since only async-signal-safe calls are allowed between fork and exec.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& out) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string outPath = out.empty() ? std::string("/dev/null") : out.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  const int fd = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::close(fd);
  }
  const int in = ::open("/dev/null", O_RDONLY);
  if (in >= 0) ::dup2(in, 0);
  // Signals blocked in the test (none normally) must not stay blocked in the child.
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::execvp(args[0], args.data());
  ::_exit(127);
}

int decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

// --- the JACK server -----------------------------------------------------------------------------
bool JackServer::installed() { return onPath("jackd") && onPath("jack_lsp"); }

std::string JackServer::notInstalledMessage() {
  return "jackd is not installed (apt-get install jackd2, or tools/setup.sh --tests): live MIDI "
         "tests over JACK skipped";
}

bool JackServer::start(std::string& error) {
  if (pid_ > 0) return true;
  name_ = "kenban-test-" + std::to_string(::getpid());
  ::setenv("JACK_DEFAULT_SERVER", name_.c_str(), 1);
  ::setenv("JACK_NO_AUDIO_RESERVATION", "1", 1);
  ::setenv("JACK_NO_START_SERVER", "1", 1);  // no client may start a default server instead
  log_ = fs::temp_directory_path() / (name_ + "-jackd.log");
  // Synchronous mode (-S): each cycle waits for every client, so that a client late on a busy
  // machine is waited for instead of having its MIDI output dropped or read twice.
  pid_ = spawn({"jackd", "-S", "-n", name_, "-d", "dummy", "-r", "48000", "-p", "64"}, log_);
  if (pid_ < 0) {
    error = "cannot fork jackd";
    return false;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      std::ifstream in(log_);
      error = "jackd exited at once: " + std::string(std::istreambuf_iterator<char>(in), {});
      return false;
    }
    if (runCommand({"jack_lsp"}, std::chrono::seconds(5)).status == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  error = "jackd did not come up within 10 s";
  stop();
  return false;
}

void JackServer::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int st = 0;
  for (int i = 0; i < 300; ++i) {  // up to 3 s, then hard
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
  }
  std::error_code ec;
  fs::remove(log_, ec);
}

std::vector<std::string> JackServer::ports() const {
  const CommandResult r = runCommand({"jack_lsp"}, std::chrono::seconds(5));
  std::vector<std::string> out;
  std::stringstream ss(r.output);
  std::string line;
  while (std::getline(ss, line)) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

// --- child processes -----------------------------------------------------------------------------
ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
}

bool ChildProcess::start(const std::vector<std::string>& argv, const fs::path& outputFile) {
  outputFile_ = outputFile;
  status_.reset();
  pid_ = spawn(argv, outputFile);
  return pid_ > 0;
}

bool ChildProcess::running() {
  if (pid_ <= 0 || status_) return false;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) == pid_) {
    status_ = decode(st);
    return false;
  }
  return true;
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0 && !status_) ::kill(pid_, sig);
}

std::string ChildProcess::output() const {
  std::ifstream in(outputFile_, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CommandResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  const fs::path out = fs::temp_directory_path() /
                       ("kenban-cmd-" + std::to_string(::getpid()) + "-" +
                        std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + ".out");
  CommandResult r;
  {
    ChildProcess c;
    if (!c.start(argv, out)) return r;
    const std::optional<int> st = c.wait(timeout);
    r.status = st ? *st : -1;
    r.output = c.output();
  }  // a child still running is killed here
  std::error_code ec;
  fs::remove(out, ec);
  return r;
}

fs::path freshTempDir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("kenban-" + tag + "-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(p, ec);
  fs::create_directories(p, ec);
  return p;
}

}  // namespace kenban::test
