#include "app/sounder.h"

#include <algorithm>

namespace kenban::app {

namespace {
constexpr std::uint8_t kClickOn = 0x99;   // note-on, channel 10 (General MIDI percussion)
constexpr std::uint8_t kDownbeat = 76;    // hi wood block on the first beat of a bar
constexpr std::uint8_t kBeat = 77;        // low wood block on the others
constexpr double kClickSec = 0.03;
constexpr std::uint8_t kOtherOn = 0x90;   // the other hand's part on channel 1
}  // namespace

midi::Status Sounder::open(const std::string& port, midi::MidiApi api) {
  midi::MidiOutputConfig cfg;
  cfg.api = api;
  cfg.clientName = "kenban-sound";
  cfg.destination = port;
  midi::Status s = out_.open(cfg);
  open_ = s.ok();
  return s;
}

void Sounder::send(std::uint8_t s, std::uint8_t d1, std::uint8_t d2) {
  const std::uint8_t m[3] = {s, d1, d2};
  (void)out_.send(m);  // a port gone mid-take costs the sound, not the take
}

void Sounder::update(const session::Session& session, double nowSec) {
  if (!open_) return;
  const follow::Follower& f = session.follower();
  const follow::FollowState st = f.state(nowSec);
  // The clicks: the count-in, and every beat in play-along.
  if (lastSec_ > -1e8) {
    const bool clicks = f.settings().mode == follow::FollowMode::PlayAlong || nowSec < f.leadInSec();
    if (clicks) {
      const std::vector<double>& bars = session.piece().barStartsSec;
      for (double t : f.beatTimes(lastSec_, nowSec)) {
        const double pos = f.state(t).positionSec;
        const bool down = std::any_of(bars.begin(), bars.end(), [&](double b) { return std::abs(b - pos) < 1e-3; });
        send(kClickOn, down ? kDownbeat : kBeat, 100);
        offs_.push_back({t + kClickSec, false, kClickOn, down ? kDownbeat : kBeat});
        ++clicks_;
      }
    }
  }
  // The other hand's part, when one hand is practised.
  const follow::HandsToPlay hands = f.settings().hands;
  if (hands != follow::HandsToPlay::Both && !session.freePlay()) {
    const Piece& piece = session.piece();
    const Hand other = hands == follow::HandsToPlay::Right ? Hand::Left : Hand::Right;
    if (!ordered_) {
      for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
        if (piece.notes[i].hand == other) order_.push_back(i);
      }
      std::stable_sort(order_.begin(), order_.end(),
                       [&](int a, int b) { return piece.notes[a].onsetSec < piece.notes[b].onsetSec; });
      ordered_ = true;
    }
    const double pos = st.positionSec;
    if (st.phase == follow::Phase::Playing) {
      if (pos < lastPos_ - 0.5) {
        // The timeline went back (a loop, a jump): sound from there.
        next_ = static_cast<std::size_t>(std::lower_bound(order_.begin(), order_.end(), pos, [&](int i, double p) {
                                           return piece.notes[i].onsetSec < p;
                                         }) - order_.begin());
      }
      while (next_ < order_.size() && piece.notes[order_[next_]].onsetSec <= pos) {
        const Note& n = piece.notes[order_[next_++]];
        if (n.onsetSec < pos - 0.25) continue;  // long passed (a jump ahead): not played late
        send(kOtherOn, static_cast<std::uint8_t>(n.pitch), static_cast<std::uint8_t>(std::clamp(n.velocity, 1, 127)));
        offs_.push_back({n.offsetSec, true, kOtherOn, static_cast<std::uint8_t>(n.pitch)});
        ++notes_;
      }
      lastPos_ = pos;
    }
  }
  // Releases that are due.
  const double pos = st.positionSec;
  for (auto it = offs_.begin(); it != offs_.end();) {
    if ((it->timeline ? pos : nowSec) >= it->atSec) {
      send(static_cast<std::uint8_t>(0x80 | (it->status & 0x0F)), it->pitch, 0);
      it = offs_.erase(it);
    } else {
      ++it;
    }
  }
  lastSec_ = nowSec;
}

void Sounder::stop() {
  if (!open_) return;
  for (const Off& o : offs_) send(static_cast<std::uint8_t>(0x80 | (o.status & 0x0F)), o.pitch, 0);
  offs_.clear();
  out_.close();
  open_ = false;
}

}  // namespace kenban::app
