// SmfFile to Piece: notes paired per track, channel and pitch (first in, first out), pedals, names.
// Format 2 tracks are independent sequences played one after another, so each starts where the
// previous one ended (its End-of-Track); formats 0 and 1 play all tracks together.
#include <algorithm>
#include <deque>
#include <map>

#include "midi_io/smf.h"
#include "midi_io/smf_tempo.h"

namespace kenban::midi {
namespace {

constexpr int kReleaseVelocityForNoteOnZero = 64;  // the spec's default release velocity

bool isPedalController(int cc) { return cc == 64 || cc == 66 || cc == 67; }

// Adds the track's notes and pedals, shifted by `startSec`; returns the track's end time, shifted.
double readTrackNotes(const SmfTrack& track, int trackIndex, double startSec, Piece& piece) {
  // Open notes by (channel, pitch): indices into piece.notes, oldest first.
  std::map<int, std::deque<std::size_t>> open;
  double endSec = startSec;
  for (const SmfEvent& e : track.events) {
    const double timeSec = startSec + e.timeSec;
    endSec = std::max(endSec, timeSec);
    if (e.status < 0x80 || e.status >= 0xF0 || e.data.size() < 2) continue;
    const int kind = e.status & 0xF0;
    const int channel = e.status & 0x0F;
    const int a = e.data[0];
    const int b = e.data[1];
    const bool noteOn = kind == 0x90 && b > 0;
    const bool noteOff = kind == 0x80 || (kind == 0x90 && b == 0);
    if (noteOn) {
      Note n;
      n.onsetSec = timeSec;
      n.offsetSec = timeSec;
      n.pitch = a;
      n.velocity = b;
      n.track = trackIndex;
      n.channel = channel;
      open[channel * 128 + a].push_back(piece.notes.size());
      piece.notes.push_back(std::move(n));
    } else if (noteOff) {
      auto it = open.find(channel * 128 + a);
      if (it == open.end() || it->second.empty()) continue;  // a release with no press: nothing sounds
      Note& n = piece.notes[it->second.front()];
      it->second.pop_front();
      n.offsetSec = timeSec;
      n.offVelocity = kind == 0x80 ? b : kReleaseVelocityForNoteOnZero;
    } else if (kind == 0xB0 && isPedalController(a)) {
      piece.pedals.push_back(PedalEvent{timeSec, a, b, channel, trackIndex});
    }
  }
  for (auto& [key, notes] : open) {
    for (std::size_t i : notes) piece.notes[i].offsetSec = endSec;
  }
  return endSec;
}

// Bar lines and beats from the time signatures (4/4 until the first), through the tempo map, up to
// the last event. A signature that changes inside a bar starts a new bar there. Formats 0 and 1
// with a metrical division only: SMPTE time and format 2's separate sequences have no one grid.
void assignBars(const SmfFile& file, Piece& piece) {
  if (file.division <= 0 || file.format == 2) return;
  constexpr std::size_t kMaxBars = 100000;  // a corrupt file's huge end tick stays bounded
  std::vector<std::pair<std::uint64_t, std::uint32_t>> tempo;
  std::vector<std::pair<std::uint64_t, std::pair<int, int>>> sigs;  // tick, (numerator, denominator)
  std::uint64_t endTick = 0;
  for (const SmfTrack& t : file.tracks) {
    for (const SmfEvent& e : t.events) {
      endTick = std::max(endTick, e.tick);
      if (detail::isTempoEvent(e)) tempo.emplace_back(e.tick, detail::tempoUsPerQuarter(e));
      if (e.status == 0xFF && e.metaType == 0x58 && e.data.size() >= 2 && e.data[0] > 0 && e.data[1] <= 6) {
        sigs.push_back({e.tick, {e.data[0], 1 << e.data[1]}});
      }
    }
  }
  const auto byTick = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::stable_sort(tempo.begin(), tempo.end(), byTick);
  std::stable_sort(sigs.begin(), sigs.end(), byTick);
  const detail::TempoMap map(file.division, tempo);
  std::pair<int, int> sig{4, 4};
  std::size_t next = 0;
  long double barTick = 0.0L;
  while (barTick < static_cast<long double>(endTick) && piece.barStartsSec.size() < kMaxBars) {
    while (next < sigs.size() && static_cast<long double>(sigs[next].first) <= barTick) sig = sigs[next++].second;
    long double barLen = static_cast<long double>(file.division) * 4.0L * sig.first / sig.second;
    if (next < sigs.size()) barLen = std::min(barLen, static_cast<long double>(sigs[next].first) - barTick);
    const bool compound = sig.first > 3 && sig.first % 3 == 0 && sig.second >= 8;
    const long double beatLen = static_cast<long double>(file.division) * 4.0L / sig.second * (compound ? 3 : 1);
    piece.barStartsSec.push_back(map.seconds(static_cast<std::uint64_t>(barTick + 0.5L)));
    for (long double b = barTick; b < barTick + barLen - 0.5L && piece.beatStartsSec.size() < 16 * kMaxBars;
         b += beatLen) {
      piece.beatStartsSec.push_back(map.seconds(static_cast<std::uint64_t>(b + 0.5L)));
    }
    barTick += barLen;
  }
}

}  // namespace

Piece smfToPiece(const SmfFile& file) {
  Piece piece;
  double startSec = 0.0;
  for (std::size_t t = 0; t < file.tracks.size(); ++t) {
    piece.trackNames.push_back(file.tracks[t].name);
    const double endSec = readTrackNotes(file.tracks[t], static_cast<int>(t), startSec, piece);
    if (file.format == 2) startSec = endSec;
  }
  std::stable_sort(piece.notes.begin(), piece.notes.end(), [](const Note& x, const Note& y) {
    if (x.onsetSec != y.onsetSec) return x.onsetSec < y.onsetSec;
    return x.pitch < y.pitch;
  });
  std::stable_sort(piece.pedals.begin(), piece.pedals.end(),
                   [](const PedalEvent& x, const PedalEvent& y) { return x.timeSec < y.timeSec; });
  // Formats 0 and 1 name the whole sequence in the first track.
  if (file.format != 2 && !file.tracks.empty()) piece.title = file.tracks[0].name;
  piece.warnings = file.warnings;
  assignBars(file, piece);
  return piece;
}

}  // namespace kenban::midi
