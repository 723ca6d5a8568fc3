// Helpers shared by all test executables: where the corpus and the source tree are, file reading.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "music/piece.h"

namespace kenban::test {

// The corpus folder: $KENBAN_CORPUS, else ../shared/corpus beside the source tree.
// Returns nullopt when it is absent; callers then GTEST_SKIP() with corpusMissingMessage().
std::optional<std::filesystem::path> corpusDir();
std::string corpusMissingMessage();

// The source tree's root (for config/ and golden files).
std::filesystem::path sourceDir();
// The build tree (for the kenban executable and generated files).
std::filesystem::path binaryDir();

std::vector<std::uint8_t> readBytes(const std::filesystem::path& p);
std::string readText(const std::filesystem::path& p);

// Runs a shell command line; its output (what it sends to stdout, and whatever the command line
// itself redirects there) and its exit status (-1 when it did not exit normally).
struct ShellResult {
  int status = -1;
  std::string out;
};
ShellResult runShell(const std::string& commandLine);

// True when golden files are to be rewritten rather than verified (KENBAN_UPDATE_GOLDEN=1).
bool updateGolden();

// A copy with every hand cleared and every note in track 0, channel 0: only pitch and time
// remain (what the cost split of the hands sees).
Piece stripped(const Piece& p);
// Share of notes (same order, same count) with the same hand; 0 when the counts differ.
double handAgreement(const Piece& a, const Piece& b);

// Adds a note of `pitch` from `on` to `off` (s) in `hand` to p.
void addNote(Piece& p, int pitch, double on, double off, Hand hand = Hand::Right);

}  // namespace kenban::test

// Skips the current test when the corpus is absent, else binds `dir` to it.
#define KENBAN_REQUIRE_CORPUS(dir)                                              \
  auto dir##_opt = ::kenban::test::corpusDir();                                 \
  if (!dir##_opt) GTEST_SKIP() << ::kenban::test::corpusMissingMessage();       \
  const std::filesystem::path dir = *dir##_opt
