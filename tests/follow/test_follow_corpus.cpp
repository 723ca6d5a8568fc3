// The follower on real performances aligned with their scores (ASAP: performance MIDI, score MIDI,
// and beat annotations in both). Sections: helpers, tracking, robustness, a jump back, bars.
//
// Position error: at each annotated beat of the performance, the follower's score position
// against the score time of the same beat, in score milliseconds and in beats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "follow/follower.h"
#include "follow/take_stats.h"
#include "follow_corpus.h"
#include "test_support.h"

namespace kenban::follow {
namespace {

namespace fs = std::filesystem;

// --- helpers ------------------------------------------------------------------------------------
using corpus::Case;
using corpus::cases;
using corpus::Event;
using corpus::eventsOf;
using corpus::load;
using corpus::Loaded;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

struct Tracking {
  double matchedFraction = 0.0;  // performance notes read as a right pitch
  double medianMs = 0.0;         // |position error| at the annotated beats, score ms
  double p95Ms = 0.0;
  double medianBeats = 0.0;
  double p95Beats = 0.0;
  double within1Beat = 0.0;      // share of beats with |error| <= 1 beat
  int notes = 0;
  int maxWindow = 0;
  std::vector<double> errorBeats;  // per beat pair
};

struct BeatPair {
  double perfSec = 0.0;
  double scoreSec = 0.0;
  bool measured = true;
};

std::vector<BeatPair> pairs(const std::vector<double>& perf, const std::vector<double>& score) {
  std::vector<BeatPair> out;
  for (std::size_t k = 0; k < std::min(perf.size(), score.size()); ++k) out.push_back({perf[k], score[k]});
  return out;
}

// Feeds `events` through a follower of `score` and, at each beat's performance time, compares the
// follower's position with the beat's score time.
Tracking track(const Piece& score, const std::vector<Event>& events, const std::vector<BeatPair>& beatPairs) {
  Follower f(score, FollowSettings{});
  Tracking t;
  std::vector<double> errMs, errBeats;
  std::size_t e = 0;
  int correct = 0;
  const auto feedUntil = [&](double timeSec) {
    for (; e < events.size() && events[e].timeSec <= timeSec; ++e) {
      if (events[e].on) {
        for (const MatchResult& r : f.noteOn(events[e].timeSec, events[e].pitch, events[e].velocity)) {
          if (r.kind != MatchKind::Missed) ++t.notes;
          if (pitchCorrect(r.kind)) ++correct;
        }
        t.maxWindow = std::max(t.maxWindow, f.hmm().windowSize());
      } else {
        f.noteOff(events[e].timeSec, events[e].pitch);
      }
    }
  };
  for (const BeatPair& b : beatPairs) {
    feedUntil(b.perfSec);
    const double pos = f.state(b.perfSec).followerSec;
    const double err = std::abs(pos - b.scoreSec);
    const double beatsErr = err / f.score().beatLengthAt(b.scoreSec);
    t.errorBeats.push_back(beatsErr);
    if (!b.measured) continue;
    errMs.push_back(err * 1000.0);
    errBeats.push_back(beatsErr);
  }
  feedUntil(1e18);
  t.matchedFraction = t.notes > 0 ? static_cast<double>(correct) / t.notes : 0.0;
  t.medianMs = quantile(errMs, 0.5);
  t.p95Ms = quantile(errMs, 0.95);
  t.medianBeats = quantile(errBeats, 0.5);
  t.p95Beats = quantile(errBeats, 0.95);
  t.within1Beat = errBeats.empty() ? 0.0
                  : static_cast<double>(std::count_if(errBeats.begin(), errBeats.end(), [](double b) { return b <= 1.0; })) /
                        errBeats.size();
  return t;
}

void print(const std::string& what, const Tracking& t) {
  std::printf("[ measured ] %s: %d notes, matched %.3f, beat error median %.0f ms p95 %.0f ms "
              "(%.2f / %.2f beats), within 1 beat %.3f, window %d chords\n",
              what.c_str(), t.notes, t.matchedFraction, t.medianMs, t.p95Ms, t.medianBeats, t.p95Beats,
              t.within1Beat, t.maxWindow);
}

// --- tracking -----------------------------------------------------------------------------------
TEST(FollowCorpus, TracksRealPerformances) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Loaded l = load(corpus, c);
    ASSERT_EQ(l.perfBeats.size(), l.scoreBeats.size()) << c.name;
    const Tracking t = track(l.score, eventsOf(l.perf), pairs(l.perfBeats, l.scoreBeats));
    print(c.name, t);
    EXPECT_GE(t.matchedFraction, 0.93) << c.name;
    EXPECT_LT(t.medianBeats, 0.1) << c.name;
    EXPECT_LT(t.p95Beats, 0.3) << c.name;
    EXPECT_GE(t.within1Beat, 0.98) << c.name;
  }
}


// --- robustness ---------------------------------------------------------------------------------
// 5 % of the notes deleted, 5 % given a wrong pitch (1 to 3 semitones off), and 5 % more inserted
// (near a played note, up to an octave away), with a fixed seed.
Piece perturbed(const Piece& perf, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Piece out = perf;
  out.notes.clear();
  for (const Note& n : perf.notes) {
    const double r = u(rng);
    if (r < 0.05) continue;
    Note m = n;
    if (r < 0.10) m.pitch = std::clamp(n.pitch + (u(rng) < 0.5 ? -1 : 1) * (1 + static_cast<int>(u(rng) * 3)), 21, 108);
    out.notes.push_back(m);
    if (u(rng) < 0.05) {
      Note x = n;
      x.onsetSec += 0.02 + 0.13 * u(rng);
      x.offsetSec = x.onsetSec + 0.1;
      x.pitch = std::clamp(n.pitch + (u(rng) < 0.5 ? -1 : 1) * (1 + static_cast<int>(u(rng) * 12)), 21, 108);
      out.notes.push_back(x);
    }
  }
  return out;
}

TEST(FollowCorpus, TracksThroughWrongExtraAndDeletedNotes) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Loaded l = load(corpus, c);
    const Tracking t = track(l.score, eventsOf(perturbed(l.perf, 2024)), pairs(l.perfBeats, l.scoreBeats));
    print(c.name + " with 5 % wrong, 5 % extra, 5 % deleted", t);
    EXPECT_GE(t.matchedFraction, 0.82) << c.name;
    EXPECT_LT(t.medianBeats, 0.1) << c.name;
    EXPECT_LT(t.p95Beats, 0.5) << c.name;
    EXPECT_GE(t.within1Beat, 0.97) << c.name;
  }
}

// --- a jump back --------------------------------------------------------------------------------
// The performance up to beat k1, then again from beat k0 = k1 - back (the player goes back several
// bars), after a pause of half a second.
TEST(FollowCorpus, RecoversFromAJumpBackInARealPerformance) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Loaded l = load(corpus, c);
    const std::size_t nb = std::min(l.perfBeats.size(), l.scoreBeats.size());
    const std::size_t k1 = nb * 6 / 10;
    const std::size_t k0 = k1 - 16;
    const double cut = l.perfBeats[k1] - 0.05;
    const double from = l.perfBeats[k0] - 0.05;
    const double shift = cut + 0.5 - from;
    Piece spliced = l.perf;
    spliced.notes.clear();
    for (const Note& n : l.perf.notes) {
      if (n.onsetSec < cut) {
        Note m = n;
        m.offsetSec = std::min(m.offsetSec, cut);
        spliced.notes.push_back(m);
      }
    }
    for (const Note& n : l.perf.notes) {
      if (n.onsetSec >= from) {
        Note m = n;
        m.onsetSec += shift;
        m.offsetSec += shift;
        spliced.notes.push_back(m);
      }
    }
    std::vector<BeatPair> bp;
    for (std::size_t k = 0; k < k1; ++k) bp.push_back({l.perfBeats[k], l.scoreBeats[k]});
    const std::size_t jumpAt = bp.size();
    for (std::size_t k = k0; k < nb; ++k) bp.push_back({l.perfBeats[k] + shift, l.scoreBeats[k]});
    // The beats after the jump until the error stays within half a beat are not measured.
    Tracking t = track(l.score, eventsOf(spliced), bp);
    std::size_t recovered = bp.size();
    for (std::size_t k = jumpAt; k < bp.size(); ++k) {
      bool stays = true;
      for (std::size_t j = k; j < std::min(bp.size(), k + 8); ++j) stays = stays && t.errorBeats[j] <= 0.5;
      if (stays) {
        recovered = k;
        break;
      }
    }
    for (std::size_t k = jumpAt; k < recovered; ++k) bp[k].measured = false;
    t = track(l.score, eventsOf(spliced), bp);
    char what[160];
    std::snprintf(what, sizeof what, "%s, jump back 16 beats at beat %zu: recovered after %zu beats", c.name.c_str(),
                  k1, recovered - jumpAt);
    print(what, t);
    EXPECT_LE(recovered - jumpAt, 3u) << c.name;
    EXPECT_LT(t.medianBeats, 0.1) << c.name;
    EXPECT_LT(t.p95Beats, 0.3) << c.name;
  }
}

// --- bars ---------------------------------------------------------------------------------------
// The bars read from the score MIDI's time signatures fall on the annotated downbeats.
TEST(FollowCorpus, BarsFromTheTimeSignaturesMatchTheAnnotatedDownbeats) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Loaded l = load(corpus, c);
    std::istringstream in(test::readText(corpus / c.dir / "midi_score_annotations.txt"));
    std::string line;
    int downbeats = 0;
    int found = 0;
    while (std::getline(in, line)) {
      const auto tab = line.rfind('\t');
      if (tab == std::string::npos || line.compare(tab + 1, 2, "db") != 0) continue;
      const double t = std::stod(line.substr(0, line.find('\t')));
      ++downbeats;
      found += std::any_of(l.score.barStartsSec.begin(), l.score.barStartsSec.end(),
                           [&](double b) { return std::abs(b - t) < 0.002; });
    }
    std::printf("[ measured ] %s: %zu bars, %zu beats; %d of %d annotated downbeats on a bar line\n", c.name.c_str(),
                l.score.barStartsSec.size(), l.score.beatStartsSec.size(), found, downbeats);
    EXPECT_GT(downbeats, 0);
    EXPECT_GE(found, downbeats * 95 / 100) << c.name;
  }
}

}  // namespace
}  // namespace kenban::follow
