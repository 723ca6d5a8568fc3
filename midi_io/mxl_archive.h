// Compressed MusicXML (.mxl): a zip archive holding the score and META-INF/container.xml, which
// names it. Read with libzip, from memory.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

#include "config/result.h"

namespace kenban::midi {

// Limits on what an archive may make us inflate (a small file can unpack to gigabytes).
constexpr std::size_t kMaxMxlScoreBytes = 64u << 20;     // the score itself
constexpr std::size_t kMaxMxlContainerBytes = 1u << 20;  // META-INF/container.xml

struct MxlScore {
  std::string path;  // the score's path inside the archive, as the container names it
  std::string text;  // the score, uncompressed
};

// True when the bytes begin as a zip archive does.
bool looksLikeZip(std::string_view bytes);

// The main score of an .mxl archive: the first rootfile of META-INF/container.xml that is
// MusicXML; without a container, the archive's only .xml or .musicxml file outside META-INF.
// Errors name `name` and the entry (e.g. "a.mxl/score.xml: ...").
Result<MxlScore> readMxlArchive(std::string_view bytes, const std::string& name);

}  // namespace kenban::midi
