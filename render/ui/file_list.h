// FileList and RecentFiles: what the in-window file dialog shows (a folder's subfolders and the
// files kenban reads) and the list of recently opened files. No ImGui here; errors are messages.
// Sections: the kinds of file, the folder listing, recent files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace kenban::ui {

// --- the kinds of file ---------------------------------------------------------------------------
// True for the files kenban reads, by extension, case-insensitively: Standard MIDI Files (.mid
// .midi .kar .smf), PIG fingering files (.txt) and MusicXML (.musicxml .xml .mxl).
bool isReadableKind(const std::filesystem::path& file);
// True for hand configuration files (.toml), as `--hand FILE` reads them.
bool isHandFileKind(const std::filesystem::path& file);

// Which files a listing shows (folders are always shown).
enum class FileFilter : std::uint8_t { Music, HandFile };

// --- the folder listing --------------------------------------------------------------------------
struct FileEntry {
  std::string name;            // as shown: ".." for the parent, a folder's name ends with '/'
  std::filesystem::path path;  // absolute
  bool directory = false;
  bool parent = false;         // the ".." entry
};

class FileList {
 public:
  explicit FileList(FileFilter filter = FileFilter::Music) : filter_(filter) {}
  FileFilter filter() const { return filter_; }
  void setFilter(FileFilter filter) { filter_ = filter; }  // takes effect at the next open()

  // Lists `dir`: "..", then its subfolders, then the files the filter accepts, each group sorted by
  // name (case-insensitively). An unreadable or missing folder gives its message and changes
  // nothing else (the previous listing stays, to go on from). Hidden entries (".name") are left out.
  std::optional<std::string> open(const std::filesystem::path& dir);
  // Opens the entry's folder (a folder or ".."); a file is not opened (returns a message).
  std::optional<std::string> enter(const FileEntry& entry);
  // Lists the folder again (files may have come or gone).
  std::optional<std::string> refresh() { return open(dir_); }

  const std::filesystem::path& directory() const { return dir_; }
  const std::vector<FileEntry>& entries() const { return entries_; }
  const std::string& error() const { return error_; }  // the last open's message, "" if it worked

 private:
  FileFilter filter_ = FileFilter::Music;
  std::filesystem::path dir_;
  std::vector<FileEntry> entries_;
  std::string error_;
};

// --- recent files --------------------------------------------------------------------------------
// Most recent first, at most kMax, no duplicates. Stored as a small text file, one path per line.
class RecentFiles {
 public:
  static constexpr std::size_t kMax = 10;

  // Puts `path` first (moving it there if it was listed) and drops the oldest beyond kMax.
  void add(const std::string& path);
  void remove(const std::string& path);
  void clear() { paths_.clear(); }
  const std::vector<std::string>& paths() const { return paths_; }

  // Reads the list: a missing file is an empty list and no message; lines that cannot be paths
  // (empty, control characters, overlong) are skipped; duplicates and the surplus are dropped.
  // A file that exists but cannot be read leaves the list empty and gives its message.
  std::optional<std::string> load(const std::filesystem::path& file);
  // Writes the list (through a temporary beside it, then renamed, so a crash never leaves half a
  // list); creates the folder. Returns a message where it cannot.
  std::optional<std::string> save(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> paths_;
};

}  // namespace kenban::ui
