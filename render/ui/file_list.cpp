// FileList and RecentFiles. Sections: kinds, listing, recent files.
#include "render/ui/file_list.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <string_view>
#include <system_error>

namespace kenban::ui {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool lessNoCase(const FileEntry& a, const FileEntry& b) {
  const std::string la = lower(a.name), lb = lower(b.name);
  return la != lb ? la < lb : a.name < b.name;
}

}  // namespace

// --- kinds ---------------------------------------------------------------------------------------
bool isReadableKind(const fs::path& file) {
  static constexpr std::array<std::string_view, 9> kKinds = {".mid", ".midi", ".kar", ".rmi", ".smf",
                                                             ".txt", ".musicxml", ".xml", ".mxl"};
  const std::string ext = lower(file.extension().string());
  return std::find(kKinds.begin(), kKinds.end(), ext) != kKinds.end();
}

bool isHandFileKind(const fs::path& file) { return lower(file.extension().string()) == ".toml"; }

// --- listing -------------------------------------------------------------------------------------
std::optional<std::string> FileList::open(const fs::path& dir) {
  std::error_code ec;
  fs::path where = fs::absolute(dir.empty() ? fs::path(".") : dir, ec).lexically_normal();
  if (where.filename().empty() && where.has_relative_path()) where = where.parent_path();  // a/b/
  std::vector<FileEntry> dirs, files;
  fs::directory_iterator it(where, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    error_ = where.string() + ": " + ec.message();
    return error_;
  }
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) break;
    const fs::path p = it->path();
    const std::string name = p.filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code typeEc;
    if (it->is_directory(typeEc)) {
      dirs.push_back({name + "/", p, true, false});
    } else if (!typeEc && (filter_ == FileFilter::Music ? isReadableKind(p) : isHandFileKind(p))) {
      files.push_back({name, p, false, false});
    }
  }
  if (ec) {
    error_ = where.string() + ": " + ec.message();
    return error_;
  }
  std::sort(dirs.begin(), dirs.end(), lessNoCase);
  std::sort(files.begin(), files.end(), lessNoCase);
  entries_.clear();
  const fs::path parent = where.has_relative_path() ? where.parent_path() : where;
  entries_.push_back({"..", parent, true, true});
  entries_.insert(entries_.end(), dirs.begin(), dirs.end());
  entries_.insert(entries_.end(), files.begin(), files.end());
  dir_ = where;
  error_.clear();
  return std::nullopt;
}

std::optional<std::string> FileList::enter(const FileEntry& entry) {
  if (!entry.directory) return entry.path.string() + ": not a folder";
  return open(entry.path);
}

// --- recent files --------------------------------------------------------------------------------
void RecentFiles::add(const std::string& path) {
  if (path.empty()) return;
  remove(path);
  paths_.insert(paths_.begin(), path);
  if (paths_.size() > kMax) paths_.resize(kMax);
}

void RecentFiles::remove(const std::string& path) {
  paths_.erase(std::remove(paths_.begin(), paths_.end(), path), paths_.end());
}

std::optional<std::string> RecentFiles::load(const fs::path& file) {
  paths_.clear();
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;  // no list yet
  std::ifstream in(file, std::ios::binary);
  if (!in) return file.string() + ": cannot be read";
  constexpr std::size_t kMaxLine = 4096;
  std::vector<std::string> read;
  std::string line;
  while (std::getline(in, line) && read.size() < 10 * kMax) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const bool control = std::any_of(line.begin(), line.end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (line.empty() || control || line.size() > kMaxLine) continue;
    if (std::find(read.begin(), read.end(), line) == read.end()) read.push_back(line);
  }
  if (read.size() > kMax) read.resize(kMax);
  paths_ = std::move(read);
  return std::nullopt;
}

std::optional<std::string> RecentFiles::save(const fs::path& file) const {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  if (ec) return file.parent_path().string() + ": " + ec.message();
  fs::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return tmp.string() + ": cannot be written";
    for (const std::string& p : paths_) out << p << '\n';
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return tmp.string() + ": cannot be written";
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return file.string() + ": " + ec.message();
  }
  return std::nullopt;
}

}  // namespace kenban::ui
