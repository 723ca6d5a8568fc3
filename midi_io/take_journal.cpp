// Take journals and their conversion to Standard MIDI Files (see take_journal.h).
// Sections: byte codec, parsing, events to SMF, durable writes, the writer, recovery.
#include "midi_io/take_journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>

namespace kenban::midi {

namespace fs = std::filesystem;

namespace {

// --- byte codec --------------------------------------------------------------------------------
constexpr char kMagic[8] = {'K', 'B', 'J', 'R', 'N', 'L', '0', '1'};
constexpr std::uint32_t kVersion = 1;

void putLe(std::uint8_t* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t getLe(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

// CRC-32 (IEEE, reflected), bit by bit: records are 28 bytes, so a table buys nothing.
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void encodeHeader(std::uint8_t* p, std::int64_t startNs, std::int64_t wallNs) {
  std::memcpy(p, kMagic, 8);
  putLe(p + 8, kVersion, 4);
  putLe(p + 12, kJournalRecordSize, 4);
  putLe(p + 16, static_cast<std::uint64_t>(startNs), 8);
  putLe(p + 24, static_cast<std::uint64_t>(wallNs), 8);
}

void encodeRecord(std::uint8_t* p, const MidiEvent& e, std::uint32_t sequence) {
  putLe(p, static_cast<std::uint64_t>(e.timeNs), 8);
  putLe(p + 8, e.fullSize, 4);
  putLe(p + 12, e.sourceId, 2);
  p[14] = e.flags;
  p[15] = e.size;
  std::memcpy(p + 16, e.bytes, kMaxEventBytes);
  putLe(p + 24, sequence, 4);
  putLe(p + 28, crc32(p, 28), 4);
}

bool decodeRecord(const std::uint8_t* p, std::uint32_t expectedSequence, MidiEvent& e) {
  if (getLe(p + 28, 4) != crc32(p, 28)) return false;
  if (getLe(p + 24, 4) != expectedSequence) return false;
  e = MidiEvent{};
  e.timeNs = static_cast<std::int64_t>(getLe(p, 8));
  e.fullSize = static_cast<std::uint32_t>(getLe(p + 8, 4));
  e.sourceId = static_cast<std::uint16_t>(getLe(p + 12, 2));
  e.flags = p[14];
  e.size = p[15];
  std::memcpy(e.bytes, p + 16, kMaxEventBytes);
  return e.size >= 1 && e.size <= kMaxEventBytes;
}

Status writeAll(int fd, const std::uint8_t* p, std::size_t n, const fs::path& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return Status::error(path.string() + ": cannot write: " + std::strerror(errno));
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return {};
}

std::int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string takeStem(std::int64_t wallNs) {
  const std::time_t t = static_cast<std::time_t>(wallNs / 1'000'000'000);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "take-%Y%m%d-%H%M%S", &tm);
  return buf;
}

// `dir/stem.ext`, or `dir/stem-2.ext`, ... : the first name that neither `ext` nor `other` holds.
fs::path uniquePath(const fs::path& dir, const std::string& stem, const std::string& ext,
                    const std::string& other) {
  std::error_code ec;
  for (int n = 1;; ++n) {
    const std::string s = n == 1 ? stem : stem + "-" + std::to_string(n);
    if (!fs::exists(dir / (s + ext), ec) && !fs::exists(dir / (s + other), ec)) return dir / (s + ext);
  }
}

void syncDir(const fs::path& dir) {
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

// --- parsing -----------------------------------------------------------------------------------
Result<JournalContents> parseJournal(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < kJournalHeaderSize || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    return LoadError{name, std::nullopt, 0, "not a kenban take journal (no KBJRNL01 header)"};
  }
  const std::uint8_t* h = bytes.data();
  if (getLe(h + 8, 4) != kVersion || getLe(h + 12, 4) != kJournalRecordSize) {
    return LoadError{name, std::nullopt, 8, "unsupported journal version or record size"};
  }
  JournalContents c;
  c.startNs = static_cast<std::int64_t>(getLe(h + 16, 8));
  c.wallUnixNs = static_cast<std::int64_t>(getLe(h + 24, 8));
  std::size_t pos = kJournalHeaderSize;
  std::uint32_t sequence = 0;
  while (bytes.size() - pos >= kJournalRecordSize) {
    MidiEvent e;
    if (!decodeRecord(bytes.data() + pos, sequence, e)) break;
    c.events.push_back(e);
    pos += kJournalRecordSize;
    ++sequence;
  }
  c.ignoredBytes = bytes.size() - pos;
  return c;
}

Result<JournalContents> readJournal(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return LoadError{path.string(), std::nullopt, std::nullopt, "cannot open the journal"};
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parseJournal(bytes, path.string());
}

// --- events to SMF -----------------------------------------------------------------------------
SmfFile eventsToSmf(std::span<const MidiEvent> events, std::int64_t startNs, const std::string& trackName) {
  constexpr int kDivision = 960;
  constexpr std::uint32_t kUsPerQuarter = 500000;
  constexpr double kTicksPerNs = kDivision * 1e6 / kUsPerQuarter / 1e9;

  std::vector<MidiEvent> sorted(events.begin(), events.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const MidiEvent& a, const MidiEvent& b) { return a.timeNs < b.timeNs; });

  SmfFile f;
  f.format = 0;
  f.division = kDivision;
  f.tracks.resize(1);
  SmfTrack& t = f.tracks[0];
  t.name = trackName;
  auto meta = [](std::uint64_t tick, std::uint8_t type, std::vector<std::uint8_t> data) {
    SmfEvent e;
    e.tick = tick;
    e.status = 0xFF;
    e.metaType = type;
    e.data = std::move(data);
    return e;
  };
  t.events.push_back(meta(0, 0x03, {trackName.begin(), trackName.end()}));
  t.events.push_back(
      meta(0, 0x51,
           {static_cast<std::uint8_t>(kUsPerQuarter >> 16), static_cast<std::uint8_t>(kUsPerQuarter >> 8),
            static_cast<std::uint8_t>(kUsPerQuarter)}));
  std::uint64_t last = 0;
  for (const MidiEvent& m : sorted) {
    const std::int64_t dt = std::max<std::int64_t>(0, m.timeNs - startNs);
    const std::uint64_t tick =
        static_cast<std::uint64_t>(std::llround(static_cast<double>(dt) * kTicksPerNs));
    const std::uint8_t s = m.status();
    SmfEvent e;
    e.tick = tick;
    if (s >= 0x80 && s < 0xF0) {
      const std::size_t need = (s & 0xE0) == 0xC0 ? 2 : 3;
      if (m.size < need) continue;
      e.status = s;
      e.data.assign(m.bytes + 1, m.bytes + need);
    } else if (s == 0xF0 && !(m.flags & kEventTruncated) && m.size >= 2 && m.bytes[m.size - 1] == 0xF7) {
      e.status = 0xF0;
      e.data.assign(m.bytes + 1, m.bytes + m.size);
    } else {
      continue;
    }
    t.events.push_back(std::move(e));
    last = std::max(last, tick);
  }
  t.events.push_back(meta(last, 0x2F, {}));
  // The times in seconds, as the reader would give them (exact at 120 bpm).
  for (SmfEvent& e : t.events) e.timeSec = static_cast<double>(e.tick) / (2.0 * kDivision);
  return f;
}

// --- durable writes ----------------------------------------------------------------------------
Status writeFileDurably(const fs::path& path, std::span<const std::uint8_t> bytes) {
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::error(tmp.string() + ": cannot create: " + std::strerror(errno));
  Status s = writeAll(fd, bytes.data(), bytes.size(), tmp);
  if (s && ::fsync(fd) != 0) s = Status::error(tmp.string() + ": cannot sync: " + std::strerror(errno));
  ::close(fd);
  if (s && ::rename(tmp.c_str(), path.c_str()) != 0) {
    s = Status::error(path.string() + ": cannot rename into place: " + std::strerror(errno));
  }
  if (!s) {
    ::unlink(tmp.c_str());
    return s;
  }
  syncDir(dir);
  return {};
}

// --- the writer --------------------------------------------------------------------------------
TakeJournal::~TakeJournal() { close(); }

void TakeJournal::close() {
  if (fd_ >= 0) {
    if (dirty_) ::fdatasync(fd_);
    ::close(fd_);  // also releases the lock
    fd_ = -1;
  }
}

Status TakeJournal::open(const fs::path& takesDir, std::int64_t startNs) {
  close();
  std::error_code ec;
  fs::create_directories(takesDir, ec);
  if (ec) return Status::error(takesDir.string() + ": cannot create the takes folder: " + ec.message());
  const std::int64_t wall = wallNowNs();
  const std::string stem = takeStem(wall);
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    path_ = uniquePath(takesDir, stem, kJournalExtension, ".mid");
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0 && errno != EEXIST) {
      return Status::error(path_.string() + ": cannot create the journal: " + std::strerror(errno));
    }
  }
  if (fd_ < 0) return Status::error(path_.string() + ": cannot find a free take name");
  // Held until the take ends (or the process dies), so recovery never takes a live journal.
  ::flock(fd_, LOCK_EX | LOCK_NB);
  std::uint8_t header[kJournalHeaderSize];
  encodeHeader(header, startNs, wall);
  Status s = writeAll(fd_, header, sizeof header, path_);
  if (s && ::fdatasync(fd_) != 0) {
    s = Status::error(path_.string() + ": cannot sync: " + std::strerror(errno));
  }
  if (!s) {
    close();
    ::unlink(path_.c_str());
    return s;
  }
  syncDir(takesDir);
  startNs_ = startNs;
  lastSyncNs_ = startNs;
  dirty_ = false;
  sequence_ = 0;
  syncs_ = 0;
  events_.clear();
  return {};
}

Status TakeJournal::append(std::span<const MidiEvent> events, std::int64_t nowNs) {
  if (fd_ < 0) return Status::error("take journal: not open");
  if (!events.empty()) {
    buffer_.resize(events.size() * kJournalRecordSize);
    for (std::size_t i = 0; i < events.size(); ++i) {
      encodeRecord(buffer_.data() + i * kJournalRecordSize, events[i],
                   sequence_ + static_cast<std::uint32_t>(i));
    }
    Status s = writeAll(fd_, buffer_.data(), buffer_.size(), path_);
    if (!s) return s;
    sequence_ += static_cast<std::uint32_t>(events.size());
    events_.insert(events_.end(), events.begin(), events.end());
    dirty_ = true;
  }
  return poll(nowNs);
}

Status TakeJournal::poll(std::int64_t nowNs) {
  if (fd_ < 0 || !dirty_ || nowNs - lastSyncNs_ < kJournalSyncPeriodNs) return {};
  return sync(nowNs);
}

Status TakeJournal::sync(std::int64_t nowNs) {
  if (::fdatasync(fd_) != 0) return Status::error(path_.string() + ": cannot sync: " + std::strerror(errno));
  lastSyncNs_ = nowNs;
  dirty_ = false;
  ++syncs_;
  return {};
}

Result<fs::path> TakeJournal::finish() {
  if (fd_ < 0) return LoadError{path_.string(), std::nullopt, std::nullopt, "take journal: not open"};
  fs::path midi = path_;
  midi.replace_extension(".mid");
  const std::vector<std::uint8_t> bytes = writeSmf(eventsToSmf(events_, startNs_));
  if (Status s = writeFileDurably(midi, bytes); !s) {
    return LoadError{midi.string(), std::nullopt, std::nullopt, s.message()};
  }
  const fs::path journal = path_;
  close();
  ::unlink(journal.c_str());
  syncDir(journal.parent_path());
  return midi;
}

// --- recovery ----------------------------------------------------------------------------------
std::vector<std::string> RecoveryReport::lines() const {
  std::vector<std::string> out;
  for (const RecoveredTake& r : recovered) {
    if (r.midi.empty()) {
      out.push_back("removed an interrupted take with no events: " + r.journal.string());
    } else {
      out.push_back("recovered an interrupted take (" + std::to_string(r.events) + " events) into " +
                    r.midi.string());
    }
  }
  for (const std::string& p : problems) out.push_back("could not recover a take: " + p);
  return out;
}

RecoveryReport recoverTakes(const fs::path& takesDir) {
  RecoveryReport report;
  std::error_code ec;
  if (!fs::is_directory(takesDir, ec)) return report;
  std::vector<fs::path> journals;
  for (const auto& entry : fs::directory_iterator(takesDir, ec)) {
    if (entry.is_regular_file(ec) && entry.path().extension() == kJournalExtension) {
      journals.push_back(entry.path());
    }
  }
  std::sort(journals.begin(), journals.end());
  for (const fs::path& j : journals) {
    const int fd = ::open(j.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      report.problems.push_back(j.string() + ": cannot open: " + std::strerror(errno));
      continue;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {  // a take in progress in another process
      ::close(fd);
      continue;
    }
    Result<JournalContents> c = readJournal(j);
    if (!c) {
      report.problems.push_back(c.error().toString());
      ::close(fd);
      continue;
    }
    RecoveredTake r;
    r.journal = j;
    r.events = c->events.size();
    r.ignoredBytes = c->ignoredBytes;
    if (!c->events.empty()) {
      r.midi = uniquePath(takesDir, j.stem().string(), ".mid", "");
      const std::vector<std::uint8_t> bytes = writeSmf(eventsToSmf(c->events, c->startNs));
      if (Status s = writeFileDurably(r.midi, bytes); !s) {
        report.problems.push_back(s.message());
        ::close(fd);
        continue;
      }
    }
    ::unlink(j.c_str());
    ::close(fd);
    report.recovered.push_back(r);
  }
  if (!report.recovered.empty()) syncDir(takesDir);
  return report;
}

}  // namespace kenban::midi
