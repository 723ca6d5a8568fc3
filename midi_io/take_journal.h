// Take recording: every event of a take is journaled to disk as it arrives, and the take becomes
// a Standard MIDI File when it ends; a journal left by a killed process is recovered on the next
// start. Sections: journal format, events to SMF, the journal writer, recovery.
//
// The writer runs on the consumer side (the thread that drains the event ring), never in a MIDI
// callback. Each append goes to the file with one write(2), so a killed process loses nothing that
// was appended; fdatasync runs at most 100 ms after new data (from append or poll), so a power cut
// loses at most that much.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "config/result.h"
#include "midi_io/midi_event.h"
#include "midi_io/smf.h"
#include "midi_io/status.h"

namespace kenban::midi {

// --- journal format ----------------------------------------------------------------------------
// Little-endian. Header (32 bytes): "KBJRNL01", u32 version 1, u32 record size 32, i64 start
// (steady_clock ns), i64 start (Unix wall clock ns). Then 32-byte records: i64 timeNs, u32
// fullSize, u16 sourceId, u8 flags, u8 size, 8 message bytes, u32 sequence number, u32 CRC-32 of
// the 28 bytes before it. Reading stops at the first short or damaged record (a torn last write).
inline constexpr std::size_t kJournalHeaderSize = 32;
inline constexpr std::size_t kJournalRecordSize = 32;
inline constexpr const char* kJournalExtension = ".kbj";
inline constexpr std::int64_t kJournalSyncPeriodNs = 100'000'000;

struct JournalContents {
  std::int64_t startNs = 0;       // steady_clock time of the take's start
  std::int64_t wallUnixNs = 0;    // wall-clock time of the take's start
  std::vector<MidiEvent> events;  // in arrival order
  std::size_t ignoredBytes = 0;   // bytes after the last good record (a torn write), 0 if none
};

// Parses a journal's bytes; `name` is used in errors. A bad header is an error; a bad tail is not.
Result<JournalContents> parseJournal(std::span<const std::uint8_t> bytes, const std::string& name);
Result<JournalContents> readJournal(const std::filesystem::path& path);

// --- events to SMF -----------------------------------------------------------------------------
// A format-0 file, 960 ticks per quarter at 120 bpm (about 0.5 ms per tick), time 0 = `startNs`.
// Channel messages and complete SysEx are kept; real-time, system-common and cut SysEx are not
// representable in a file and are left out. Events are ordered by time (stable).
SmfFile eventsToSmf(std::span<const MidiEvent> events, std::int64_t startNs,
                    const std::string& trackName = "kenban take");

// Writes bytes to `path` through a temporary in the same folder, fsync and rename.
Status writeFileDurably(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

// --- the journal writer ------------------------------------------------------------------------
class TakeJournal {
 public:
  TakeJournal() = default;
  ~TakeJournal();  // closes without finishing: the journal stays and is recovered on next start
  TakeJournal(const TakeJournal&) = delete;
  TakeJournal& operator=(const TakeJournal&) = delete;

  // Starts a take in `takesDir` (created if needed): NAME.kbj with NAME = take-YYYYMMDD-HHMMSS
  // (local time, made unique), header written and synced, the file locked while the take lasts.
  Status open(const std::filesystem::path& takesDir, std::int64_t startNs);
  bool isOpen() const { return fd_ >= 0; }

  // Appends events (one write(2) for the batch) and syncs when the last sync is 100 ms old.
  Status append(std::span<const MidiEvent> events, std::int64_t nowNs);
  Status append(const MidiEvent& event, std::int64_t nowNs) { return append({&event, 1}, nowNs); }
  // Syncs pending data when due; call it from the consumer's loop, events or not.
  Status poll(std::int64_t nowNs);

  // Ends the take: NAME.mid written (temporary, then rename), the journal removed. Returns the
  // file's path. The journal is kept when the file cannot be written.
  Result<std::filesystem::path> finish();

  std::size_t eventCount() const { return events_.size(); }
  const std::filesystem::path& journalPath() const { return path_; }
  std::size_t syncCount() const { return syncs_; }  // fdatasync calls so far

 private:
  Status sync(std::int64_t nowNs);
  void close();

  int fd_ = -1;
  std::filesystem::path path_;
  std::int64_t startNs_ = 0;
  std::int64_t lastSyncNs_ = 0;
  bool dirty_ = false;
  std::uint32_t sequence_ = 0;
  std::size_t syncs_ = 0;
  std::vector<MidiEvent> events_;     // kept for finish(), so the journal is never read back
  std::vector<std::uint8_t> buffer_;  // one batch of encoded records
};

// --- recovery ----------------------------------------------------------------------------------
struct RecoveredTake {
  std::filesystem::path journal;  // the journal found (now removed)
  std::filesystem::path midi;     // the file written; empty when the take had no events
  std::size_t events = 0;
  std::size_t ignoredBytes = 0;  // a torn tail that was dropped
};

struct RecoveryReport {
  std::vector<RecoveredTake> recovered;
  std::vector<std::string> problems;  // journals that could not be recovered, and why (kept)
  // One line per take and problem, e.g. "recovered an interrupted take (812 events) into PATH".
  std::vector<std::string> lines() const;
};

// Turns every journal in `takesDir` that no running take holds into NAME.mid beside it and
// removes the journal. A folder that does not exist holds nothing to recover.
RecoveryReport recoverTakes(const std::filesystem::path& takesDir);

}  // namespace kenban::midi
