#include "midi_io/mxl_archive.h"

#include <memory>
#include <optional>
#include <vector>

#include <pugixml.hpp>
#include <zip.h>

namespace kenban::midi {

namespace {

constexpr std::string_view kContainer = "META-INF/container.xml";

struct ArchiveCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
struct EntryCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};
using Archive = std::unique_ptr<zip_t, ArchiveCloser>;

LoadError problem(const std::string& file, std::string message) {
  return LoadError{file, std::nullopt, std::nullopt, std::move(message)};
}

bool endsWith(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

// The whole of one entry, at most `limit` bytes uncompressed.
Result<std::string> readEntry(zip_t* z, zip_int64_t index, const std::string& where, std::size_t limit) {
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(z, static_cast<zip_uint64_t>(index), 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE)) {
    return problem(where, std::string("cannot be read from the archive: ") + zip_strerror(z));
  }
  if (st.size > limit) {
    return problem(where, "is " + std::to_string(st.size) + " bytes uncompressed, over the limit of " +
                              std::to_string(limit));
  }
  std::unique_ptr<zip_file_t, EntryCloser> f(zip_fopen_index(z, static_cast<zip_uint64_t>(index), 0));
  if (!f) return problem(where, std::string("cannot be read from the archive: ") + zip_strerror(z));
  std::string text(static_cast<std::size_t>(st.size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const zip_int64_t n = zip_fread(f.get(), text.data() + got, text.size() - got);
    if (n < 0) return problem(where, std::string("cannot be read from the archive: ") + zip_file_strerror(f.get()));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got != text.size()) return problem(where, "is shorter than the archive says");
  return text;
}

// The path of the main score, from the container's rootfiles.
Result<std::string> rootfileOf(std::string_view container, const std::string& where) {
  pugi::xml_document doc;
  if (!doc.load_buffer(container.data(), container.size())) {
    return problem(where, "is not well-formed XML");
  }
  const pugi::xml_node rootfiles = doc.child("container").child("rootfiles");
  for (pugi::xml_node r = rootfiles.child("rootfile"); r; r = r.next_sibling("rootfile")) {
    const std::string type = r.attribute("media-type").as_string();
    const std::string path = r.attribute("full-path").as_string();
    if (path.empty()) continue;
    if (type.empty() || type.find("musicxml") != std::string::npos) return path;
  }
  return problem(where, "names no MusicXML score (no <rootfile full-path=...>)");
}

}  // namespace

bool looksLikeZip(std::string_view bytes) { return bytes.size() >= 4 && bytes.substr(0, 4) == "PK\x03\x04"; }

Result<MxlScore> readMxlArchive(std::string_view bytes, const std::string& name) {
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &err);
  if (!src) {
    LoadError e = problem(name, std::string("is not a readable .mxl archive: ") + zip_error_strerror(&err));
    zip_error_fini(&err);
    return e;
  }
  Archive z(zip_open_from_source(src, ZIP_RDONLY, &err));
  if (!z) {
    LoadError e = problem(name, std::string("is not a readable .mxl archive: ") + zip_error_strerror(&err));
    zip_source_free(src);
    zip_error_fini(&err);
    return e;
  }
  zip_error_fini(&err);

  std::string scorePath;
  const zip_int64_t containerIndex = zip_name_locate(z.get(), std::string(kContainer).c_str(), 0);
  if (containerIndex >= 0) {
    const std::string where = name + "/" + std::string(kContainer);
    Result<std::string> container = readEntry(z.get(), containerIndex, where, kMaxMxlContainerBytes);
    if (!container) return container.error();
    Result<std::string> root = rootfileOf(container.value(), where);
    if (!root) return root.error();
    scorePath = root.value();
  } else {
    std::vector<std::string> candidates;
    const zip_int64_t entries = zip_get_num_entries(z.get(), 0);
    for (zip_int64_t i = 0; i < entries; ++i) {
      const char* entry = zip_get_name(z.get(), static_cast<zip_uint64_t>(i), 0);
      if (!entry) continue;
      const std::string_view e(entry);
      if (e.substr(0, 9) == "META-INF/") continue;
      if (endsWith(e, ".xml") || endsWith(e, ".musicxml")) candidates.emplace_back(e);
    }
    if (candidates.size() != 1) {
      return problem(name, "has no " + std::string(kContainer) + " and " +
                               (candidates.empty() ? std::string("no MusicXML file")
                                                   : std::to_string(candidates.size()) + " MusicXML files") +
                               "; cannot tell which is the score");
    }
    scorePath = candidates.front();
  }

  const std::string where = name + "/" + scorePath;
  const zip_int64_t scoreIndex = zip_name_locate(z.get(), scorePath.c_str(), 0);
  if (scoreIndex < 0) return problem(where, "is named by the container but is not in the archive");
  Result<std::string> text = readEntry(z.get(), scoreIndex, where, kMaxMxlScoreBytes);
  if (!text) return text.error();
  return MxlScore{scorePath, std::move(text.value())};
}

}  // namespace kenban::midi
