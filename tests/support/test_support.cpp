#include "test_support.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace kenban::test {

std::optional<std::filesystem::path> corpusDir() {
  std::filesystem::path p;
  if (const char* env = std::getenv("KENBAN_CORPUS"); env && *env) {
    p = env;
  } else {
    p = KENBAN_CORPUS_DEFAULT;
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(p, ec)) return std::nullopt;
  return std::filesystem::canonical(p, ec);
}

std::string corpusMissingMessage() {
  return "corpus not found: set KENBAN_CORPUS to the shared corpus folder (default " +
         std::string(KENBAN_CORPUS_DEFAULT) + ")";
}

std::filesystem::path sourceDir() { return KENBAN_SOURCE_DIR; }
std::filesystem::path binaryDir() { return KENBAN_BINARY_DIR; }

std::vector<std::uint8_t> readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool updateGolden() {
  const char* env = std::getenv("KENBAN_UPDATE_GOLDEN");
  return env && std::string(env) == "1";
}

Piece stripped(const Piece& p) {
  Piece s = p;
  s.trackNames.clear();
  for (Note& n : s.notes) {
    n.hand = Hand::Unknown;
    n.track = 0;
    n.channel = 0;
  }
  return s;
}

double handAgreement(const Piece& a, const Piece& b) {
  if (a.notes.empty() || a.notes.size() != b.notes.size()) return 0.0;
  int same = 0;
  for (std::size_t i = 0; i < a.notes.size(); ++i) same += a.notes[i].hand == b.notes[i].hand;
  return static_cast<double>(same) / static_cast<double>(a.notes.size());
}

ShellResult runShell(const std::string& commandLine) {
  ShellResult r;
  FILE* p = popen(commandLine.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

void addNote(Piece& p, int pitch, double on, double off, Hand hand) {
  Note n;
  n.pitch = pitch;
  n.onsetSec = on;
  n.offsetSec = off;
  n.hand = hand;
  p.notes.push_back(n);
}

}  // namespace kenban::test
