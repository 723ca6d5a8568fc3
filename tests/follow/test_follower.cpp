// The follower on synthetic takes of a synthetic piece, where the truth is known note by note.
// Sections: the piece and takes, perfect play, errors, jumps and tempo, modes, hands and loops,
// statistics, cost.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "follow/follower.h"
#include "follow/take_stats.h"

namespace kenban::follow {
namespace {

// --- the piece and takes ------------------------------------------------------------------------
constexpr double kBeatSec = 0.5;  // 4/4 at 120 bpm
constexpr double kBarSec = 2.0;

// Right hand: eighth notes on a pseudo-random walk in C major (no two bars alike); left hand: a
// fifth on every beat.
Piece makePiece(int bars = 16) {
  static const int kScale[] = {0, 2, 4, 5, 7, 9, 11};
  Piece p;
  unsigned state = 12345;
  int degree = 14;  // C5
  for (int i = 0; i < bars * 8; ++i) {
    state = state * 1103515245u + 12345u;
    const int step = static_cast<int>((state >> 16) % 5) - 2;
    degree = std::clamp(degree + (step == 0 ? 1 : step), 9, 20);
    Note n;
    n.onsetSec = i * 0.25;
    n.offsetSec = n.onsetSec + 0.24;
    n.pitch = 48 + 12 * (degree / 7) + kScale[degree % 7];
    n.hand = Hand::Right;
    p.notes.push_back(n);
  }
  for (int b = 0; b < bars * 4; ++b) {
    const int root = 36 + kScale[(b * 3) % 7];
    for (int d : {0, 7}) {
      Note n;
      n.onsetSec = b * kBeatSec;
      n.offsetSec = n.onsetSec + 0.45;
      n.pitch = root + d;
      n.hand = Hand::Left;
      p.notes.push_back(n);
    }
  }
  std::stable_sort(p.notes.begin(), p.notes.end(), [](const Note& a, const Note& b) {
    return a.onsetSec != b.onsetSec ? a.onsetSec < b.onsetSec : a.pitch < b.pitch;
  });
  for (int b = 0; b <= bars; ++b) p.barStartsSec.push_back(b * kBarSec);
  for (int b = 0; b <= bars * 4; ++b) p.beatStartsSec.push_back(b * kBeatSec);
  return p;
}

// One played note with its truth.
struct Played {
  double timeSec = 0.0;
  int pitch = 60;
  double scoreSec = std::numeric_limits<double>::quiet_NaN();  // NaN: an inserted note
  Hand hand = Hand::Unknown;
};

// Plays the piece's notes with onsets in [fromSec, toSec) at `tempo`, starting at perfSec.
// Chord notes come 8 ms apart, lowest first (a real chord is never exactly together).
std::vector<Played> play(const Piece& p, double fromSec, double toSec, double perfSec, double tempo = 1.0,
                         Hand only = Hand::Unknown) {
  std::vector<Played> out;
  double lastOnset = -1.0;
  int inChord = 0;
  for (const Note& n : p.notes) {
    if (n.onsetSec < fromSec - 1e-9 || n.onsetSec >= toSec - 1e-9) continue;
    if (only != Hand::Unknown && n.hand != only) continue;
    inChord = n.onsetSec == lastOnset ? inChord + 1 : 0;
    lastOnset = n.onsetSec;
    out.push_back({perfSec + (n.onsetSec - fromSec) * tempo + 0.008 * inChord, n.pitch, n.onsetSec, n.hand});
  }
  return out;
}

struct Take {
  std::vector<std::vector<MatchResult>> perNote;  // the results of each played note's event
};

Take feed(Follower& f, const std::vector<Played>& notes) {
  Take t;
  for (const Played& n : notes) {
    auto r = f.noteOn(n.timeSec, n.pitch, 64);
    t.perNote.emplace_back(r.begin(), r.end());
  }
  return t;
}

// The result of the played note itself (the last of its event).
const MatchResult& own(const Take& t, std::size_t i) { return t.perNote[i].back(); }

int countKind(const Follower& f, MatchKind k) {
  return static_cast<int>(std::count_if(f.results().begin(), f.results().end(),
                                        [&](const MatchResult& r) { return r.kind == k; }));
}

// --- perfect play -------------------------------------------------------------------------------
TEST(Follower, PerfectPlayIsAllCorrectAndTracks) {
  const Piece p = makePiece();
  Follower f(p);
  const std::vector<Played> notes = play(p, 0.0, 1e9, 3.0);
  for (std::size_t i = 0; i < notes.size(); ++i) {
    const auto r = f.noteOn(notes[i].timeSec, notes[i].pitch, 64);
    ASSERT_EQ(r.size(), 1u) << "note " << i;
    EXPECT_TRUE(pitchCorrect(r.back().kind)) << "note " << i;
    EXPECT_EQ(r.back().kind, MatchKind::Correct) << "note " << i;
    EXPECT_NEAR(r.back().scoreSec, notes[i].scoreSec, 1e-9);
    // Half way to the next note, the position is between the two.
    if (i + 1 < notes.size() && notes[i + 1].timeSec - notes[i].timeSec > 0.1) {
      const double mid = 0.5 * (notes[i].timeSec + notes[i + 1].timeSec);
      EXPECT_NEAR(f.state(mid).followerSec, notes[i].scoreSec + (mid - notes[i].timeSec), 0.03) << i;
    }
  }
  f.finish(notes.back().timeSec + 1.0);
  EXPECT_EQ(countKind(f, MatchKind::Missed), 0);
  EXPECT_NEAR(f.state(notes.back().timeSec).tempo, 1.0, 0.02);
  for (NoteStatus s : f.noteStatus()) EXPECT_EQ(s, NoteStatus::Correct);
}

TEST(Follower, FollowsASlowerPlayerTempo) {
  const Piece p = makePiece();
  Follower f(p);
  const std::vector<Played> notes = play(p, 0.0, 1e9, 0.0, 1.6);
  feed(f, notes);
  EXPECT_EQ(countKind(f, MatchKind::WrongPitch) + countKind(f, MatchKind::Extra), 0);
  EXPECT_NEAR(f.state(notes.back().timeSec).tempo, 1.6, 0.05);
}

// --- errors -------------------------------------------------------------------------------------
// Index of the first played note at or after score time `sec`.
std::size_t at(const std::vector<Played>& notes, double sec) {
  for (std::size_t i = 0; i < notes.size(); ++i) {
    if (notes[i].scoreSec >= sec - 1e-9) return i;
  }
  return notes.size();
}

// All notes from `from` on are right and on the right chord.
void expectRightFrom(const Take& t, const std::vector<Played>& notes, std::size_t from) {
  for (std::size_t i = from; i < notes.size(); ++i) {
    if (std::isnan(notes[i].scoreSec)) continue;
    EXPECT_TRUE(pitchCorrect(own(t, i).kind)) << "note " << i << " " << matchKindName(own(t, i).kind);
    EXPECT_NEAR(own(t, i).scoreSec, notes[i].scoreSec, 1e-9) << "note " << i;
  }
}

TEST(Follower, RecoversFromAWrongNote) {
  const Piece p = makePiece();
  std::vector<Played> notes = play(p, 0.0, 1e9, 1.0);
  const std::size_t i = at(notes, 10.25);  // a right-hand eighth between beats
  ASSERT_EQ(notes[i].hand, Hand::Right);
  notes[i].pitch += 1;
  Follower f(p);
  const Take t = feed(f, notes);
  EXPECT_EQ(own(t, i).kind, MatchKind::WrongPitch);
  EXPECT_NEAR(own(t, i).scoreSec, 10.25, 1e-9);
  expectRightFrom(t, notes, i + 1);
  EXPECT_EQ(countKind(f, MatchKind::WrongPitch), 1);
}

TEST(Follower, RecoversFromAnExtraNote) {
  const Piece p = makePiece();
  std::vector<Played> notes = play(p, 0.0, 1e9, 1.0);
  const std::size_t i = at(notes, 12.25);
  notes.insert(notes.begin() + static_cast<long>(i), Played{notes[i].timeSec - 0.1, 97});
  Follower f(p);
  const Take t = feed(f, notes);
  EXPECT_EQ(own(t, i).kind, MatchKind::Extra);
  expectRightFrom(t, notes, i + 1);
  EXPECT_EQ(countKind(f, MatchKind::Extra), 1);
  EXPECT_EQ(countKind(f, MatchKind::WrongPitch), 0);
}

TEST(Follower, RecoversFromASkippedChord) {
  const Piece p = makePiece();
  std::vector<Played> notes = play(p, 0.0, 1e9, 1.0);
  // Leave out the whole chord at 9.0 s (a right-hand note and a left-hand fifth).
  std::erase_if(notes, [](const Played& n) { return std::abs(n.scoreSec - 9.0) < 1e-9; });
  Follower f(p);
  const Take t = feed(f, notes);
  expectRightFrom(t, notes, 0);
  EXPECT_EQ(countKind(f, MatchKind::Missed), 3);
  for (const MatchResult& r : f.results()) {
    if (r.kind == MatchKind::Missed) {
      EXPECT_NEAR(r.scoreSec, 9.0, 1e-9);
    }
  }
}

// --- jumps and tempo ----------------------------------------------------------------------------
// The number of notes after `from` until the follower is right again and stays right.
std::size_t notesToRecover(const Take& t, const std::vector<Played>& notes, std::size_t from) {
  std::size_t lastWrong = from;
  bool any = false;
  for (std::size_t i = from; i < notes.size(); ++i) {
    const bool right = pitchCorrect(own(t, i).kind) && std::abs(own(t, i).scoreSec - notes[i].scoreSec) < 1e-9;
    if (!right) {
      lastWrong = i;
      any = true;
    }
  }
  return any ? lastWrong - from + 1 : 0;
}

TEST(Follower, RecoversFromAJumpBackOfSeveralBars) {
  const Piece p = makePiece();
  std::vector<Played> notes = play(p, 0.0, 20.0, 1.0);  // bars 1..10
  const std::size_t jump = notes.size();
  const double resume = notes.back().timeSec + 0.6;
  std::vector<Played> again = play(p, 8.0, 1e9, resume);  // back to bar 5
  notes.insert(notes.end(), again.begin(), again.end());
  Follower f(p);
  const Take t = feed(f, notes);
  const std::size_t n = notesToRecover(t, notes, jump);
  std::printf("[ measured ] jump back of 6 bars: recovered after %zu notes\n", n);
  EXPECT_LE(n, 4u);
  // Bar 5 is expected again: its notes were judged twice, right both times.
  const int barFive = f.score().barAt(8.0 + 1e-6);
  int judgedTwice = 0;
  for (std::size_t i = 0; i < f.score().notes.size(); ++i) {
    if (f.score().notes[i].bar != barFive) continue;
    const auto c = std::count_if(f.results().begin(), f.results().end(), [&](const MatchResult& r) {
      return r.expectedNote == static_cast<int>(i) && pitchCorrect(r.kind);
    });
    judgedTwice += c == 2 ? 1 : 0;
  }
  EXPECT_GE(judgedTwice, 10);  // 8 right-hand + 8 left-hand notes, less those the jump took to find
}

void tempoChange(double factor) {
  const Piece p = makePiece(24);
  std::vector<Played> notes = play(p, 0.0, 16.0, 1.0);
  const std::size_t change = notes.size();
  const double resume = 1.0 + 16.0;
  std::vector<Played> rest = play(p, 16.0, 1e9, resume, factor);
  notes.insert(notes.end(), rest.begin(), rest.end());
  Follower f(p);
  Take t;
  double worstMs = 0.0;  // position error half way between notes, from two bars after the change
  for (std::size_t i = 0; i < notes.size(); ++i) {
    auto r = f.noteOn(notes[i].timeSec, notes[i].pitch, 64);
    t.perNote.emplace_back(r.begin(), r.end());
    if (notes[i].scoreSec >= 20.0 && i + 1 < notes.size() && notes[i + 1].timeSec - notes[i].timeSec > 0.05) {
      const double mid = 0.5 * (notes[i].timeSec + notes[i + 1].timeSec);
      const double truth = notes[i].scoreSec + (mid - notes[i].timeSec) / factor;
      worstMs = std::max(worstMs, 1000.0 * std::abs(f.state(mid).followerSec - truth));
    }
  }
  const std::size_t n = notesToRecover(t, notes, change);
  EXPECT_LE(n, 3u) << "factor " << factor;
  EXPECT_LT(worstMs, 40.0) << "factor " << factor;
  const double tempo = f.state(notes.back().timeSec).tempo;
  std::printf("[ measured ] tempo x%.1f: recovered after %zu notes, position error <= %.0f ms two bars on, "
              "tempo %.3f at the end\n", factor, n, worstMs, tempo);
  EXPECT_NEAR(tempo, factor, 0.05 * factor);
}

TEST(Follower, FollowsATempoChangeOfPlus30Percent) { tempoChange(1.3); }
TEST(Follower, FollowsATempoChangeOfMinus30Percent) { tempoChange(0.7); }

// --- modes --------------------------------------------------------------------------------------
TEST(Follower, WaitModeHoldsUntilTheChordIsPlayed) {
  const Piece p = makePiece();
  FollowSettings s;
  s.mode = FollowMode::Wait;
  s.strictness = WaitStrictness::AllNotes;
  Follower f(p, s);
  f.start(0.0);
  // Chord 0: C-fifth in the left hand and the first right-hand note (3 notes at 0.0 s).
  const ExpectedChord& c0 = f.score().chords[0];
  ASSERT_EQ(c0.noteCount, 3);
  EXPECT_EQ(f.state(5.0).heldChord, 0);
  EXPECT_NEAR(f.state(5.0).positionSec, 0.0, 1e-9);  // held at the first chord however long it waits
  f.noteOn(1.0, f.score().notes[c0.firstNote].pitch, 64);
  f.noteOn(1.01, f.score().notes[c0.firstNote + 1].pitch, 64);
  EXPECT_EQ(f.state(3.0).heldChord, 0);  // one note still missing
  // A slip: a wrong note, then the missing one.
  f.noteOn(2.0, f.score().notes[c0.firstNote + 2].pitch + 1, 64);
  EXPECT_EQ(f.state(2.5).heldChord, 0);
  f.noteOn(3.0, f.score().notes[c0.firstNote + 2].pitch, 64);
  EXPECT_EQ(f.state(3.0).heldChord, 1);
  // The timeline moves on at the set tempo, then holds at chord 1 (0.25 s).
  EXPECT_NEAR(f.state(3.1).positionSec, 0.1, 1e-9);
  EXPECT_NEAR(f.state(9.0).positionSec, 0.25, 1e-9);
  // The slip does not cascade: the next chords, played slowly and right, are all right.
  double t = 10.0;
  for (int c = 1; c < 12; ++c) {
    const ExpectedChord& ch = f.score().chords[c];
    for (int k = 0; k < ch.noteCount; ++k) {
      const auto r = f.noteOn(t, f.score().notes[ch.firstNote + k].pitch, 64);
      EXPECT_TRUE(pitchCorrect(r.back().kind)) << "chord " << c;
      t += 0.02;
    }
    t += 3.0 + c;  // the player takes their time
    EXPECT_EQ(f.state(t).heldChord, c + 1);
  }
  EXPECT_EQ(countKind(f, MatchKind::WrongPitch) + countKind(f, MatchKind::Extra), 1);
  EXPECT_EQ(countKind(f, MatchKind::Missed), 0);
}

TEST(Follower, WaitStrictnessSettings) {
  const Piece p = makePiece();
  for (WaitStrictness st : {WaitStrictness::AnyNote, WaitStrictness::AllowOneWrong, WaitStrictness::AllNotes}) {
    FollowSettings s;
    s.mode = FollowMode::Wait;
    s.strictness = st;
    Follower f(p, s);
    f.start(0.0);
    const ExpectedChord& c0 = f.score().chords[0];
    f.noteOn(1.0, f.score().notes[c0.firstNote].pitch, 64);
    const int afterOne = f.state(1.5).heldChord;
    f.noteOn(1.01, f.score().notes[c0.firstNote + 1].pitch + 2, 64);  // wrong
    f.noteOn(1.02, f.score().notes[c0.firstNote + 2].pitch, 64);
    const int afterThree = f.state(1.5).heldChord;
    EXPECT_EQ(afterOne, st == WaitStrictness::AnyNote ? 1 : 0);
    EXPECT_EQ(afterThree, st == WaitStrictness::AllNotes ? 0 : 1);
  }
}

TEST(Follower, PlayAlongJudgesAgainstAFixedTempoWithCountIn) {
  const Piece p = makePiece();
  FollowSettings s;
  s.mode = FollowMode::PlayAlong;
  s.tempoPercent = 50.0;  // a beat takes 1 s
  s.leadInBeats = 4;
  Follower f(p, s);
  f.start(10.0);
  EXPECT_NEAR(f.leadInSec(), 4.0, 1e-9);
  EXPECT_EQ(f.state(11.0).phase, Phase::LeadIn);
  const std::vector<double> clicks = f.beatTimes(10.0, 17.5);
  ASSERT_EQ(clicks.size(), 8u);  // 4 count-in beats, then the piece's beats at 14, 15, 16, 17
  for (std::size_t i = 0; i < clicks.size(); ++i) EXPECT_NEAR(clicks[i], 10.0 + i, 1e-9);
  EXPECT_NEAR(f.state(16.0).positionSec, 1.0, 1e-9);  // the timeline runs without the player
  // Chord 0 at 14 s on time; the right-hand eighth at 0.25 s (due 14.5) 300 ms late; 0.5 s early.
  std::vector<Played> notes = play(p, 0.0, 0.75, 14.0, 2.0);
  for (Played& n : notes) {
    if (std::abs(n.scoreSec - 0.25) < 1e-9) n.timeSec += 0.3;
    if (std::abs(n.scoreSec - 0.5) < 1e-9) n.timeSec -= 0.3;
  }
  const Take t = feed(f, notes);
  for (std::size_t i = 0; i < notes.size(); ++i) {
    const MatchKind want = notes[i].scoreSec == 0.25  ? MatchKind::Late
                           : notes[i].scoreSec == 0.5 ? MatchKind::Early
                                                      : MatchKind::Correct;
    EXPECT_EQ(own(t, i).kind, want) << "note " << i << " at " << notes[i].scoreSec;
  }
  EXPECT_NEAR(own(t, 0).errorMs, 0.0, 1e-6);
}

TEST(Follower, FollowModeLeadIn) {
  const Piece p = makePiece();
  FollowSettings s;
  s.leadInBeats = 2;
  Follower f(p, s);
  EXPECT_EQ(f.state(0.0).phase, Phase::Idle);
  f.start(5.0);
  EXPECT_EQ(f.state(5.5).phase, Phase::LeadIn);
  ASSERT_TRUE(f.firstDueSec());
  EXPECT_NEAR(*f.firstDueSec(), 6.0, 1e-9);
  const std::vector<double> clicks = f.beatTimes(0.0, 6.0);
  ASSERT_EQ(clicks.size(), 2u);
  EXPECT_NEAR(clicks[0], 5.0, 1e-9);
  const Take t = feed(f, play(p, 0.0, 1.0, 6.05));
  EXPECT_EQ(own(t, 0).kind, MatchKind::Correct);
  EXPECT_NEAR(own(t, 0).errorMs, 50.0, 1e-6);
  EXPECT_EQ(f.state(6.1).phase, Phase::Playing);
}

TEST(Follower, FreePlayOnlyRecords) {
  FollowSettings s;
  s.mode = FollowMode::FreePlay;
  Follower f(Piece{}, s);
  EXPECT_TRUE(f.noteOn(1.0, 60, 80).empty());
  f.noteOn(1.5, 64, 70);
  f.noteOff(2.0, 60);
  ASSERT_EQ(f.played().size(), 2u);
  EXPECT_DOUBLE_EQ(f.played()[0].offsetSec, 2.0);
  EXPECT_LT(f.played()[1].offsetSec, 0.0);
  EXPECT_TRUE(f.results().empty());
}

// --- hands and loops ----------------------------------------------------------------------------
TEST(Follower, OneHandIgnoresTheOtherHand) {
  const Piece p = makePiece();
  for (Hand h : {Hand::Right, Hand::Left}) {
    FollowSettings s;
    s.hands = h == Hand::Right ? HandsToPlay::Right : HandsToPlay::Left;
    Follower f(p, s);
    for (const ExpectedNote& n : f.score().notes) EXPECT_EQ(n.hand, h);
    const std::vector<Played> notes = play(p, 0.0, 1e9, 1.0, 1.0, h);
    const Take t = feed(f, notes);
    expectRightFrom(t, notes, 0);
    f.finish(notes.back().timeSec + 1.0);
    EXPECT_EQ(countKind(f, MatchKind::Missed), 0) << handName(h);
  }
}

TEST(Follower, LoopWrapsFromBToA) {
  const Piece p = makePiece();
  FollowSettings s;
  s.loop = LoopRange{4.0, 8.0};  // bars 3 and 4
  Follower f(p, s);
  double t = 1.0;
  std::vector<Played> notes;
  for (int pass = 0; pass < 3; ++pass) {
    const std::vector<Played> one = play(p, 4.0, 8.0, t);
    notes.insert(notes.end(), one.begin(), one.end());
    t += 4.0;
  }
  const Take take = feed(f, notes);
  expectRightFrom(take, notes, 0);
  EXPECT_EQ(f.state(t).loopPass, 2);
  EXPECT_EQ(countKind(f, MatchKind::Missed), 0);
  // Just after the wrap, the loop's later notes are expected again.
  Follower g(p, s);
  feed(g, play(p, 4.0, 8.0, 1.0));
  feed(g, play(p, 4.0, 4.1, 5.0));
  EXPECT_EQ(g.state(5.1).loopPass, 1);
  const int late = g.score().chords[g.score().chordAtOrAfter(7.5)].firstNote;
  EXPECT_EQ(g.noteStatus()[late], NoteStatus::Pending);
  EXPECT_NEAR(g.state(5.0).followerSec, 4.0, 1e-9);
}

// --- statistics ---------------------------------------------------------------------------------
TEST(TakeStats, CountsPerHandBarAndNote) {
  const Piece p = makePiece(4);
  std::vector<Played> notes = play(p, 0.0, 1e9, 1.0);
  const std::size_t w = at(notes, 2.25);  // a right-hand note of bar 2, played wrong
  notes[w].pitch += 1;
  std::erase_if(notes, [](const Played& n) { return std::abs(n.scoreSec - 5.0) < 1e-9 && n.hand == Hand::Left; });
  Follower f(p);
  feed(f, notes);
  f.finish(notes.back().timeSec + 1.0);
  const TakeStats st = computeTakeStats(f);
  EXPECT_EQ(st.overall.counts.judged(), static_cast<int>(f.score().notes.size()));
  EXPECT_EQ(st.overall.counts.wrongPitch, 1);
  EXPECT_EQ(st.overall.counts.missed, 2);
  EXPECT_EQ(st.right.counts.wrongPitch, 1);
  EXPECT_EQ(st.left.counts.missed, 2);
  EXPECT_EQ(st.left.counts.wrongPitch, 0);
  ASSERT_EQ(st.bars.size(), 4u);
  EXPECT_EQ(st.bars[1].stats.counts.wrongPitch, 1);
  EXPECT_EQ(st.bars[2].stats.counts.missed, 2);
  EXPECT_EQ(st.bars[0].stats.counts.accuracy(), 1.0);
  EXPECT_EQ(st.notes.size(), f.score().notes.size());
  int inBins = st.overall.timing.below + st.overall.timing.above;
  for (int c : st.overall.timing.counts) inBins += c;
  EXPECT_EQ(inBins, st.overall.timing.n);
  EXPECT_EQ(st.overall.timing.n, st.overall.counts.pitchCorrect());
  EXPECT_FALSE(st.tempoCurve.empty());
  EXPECT_NEAR(st.bars[3].meanTempo, 1.0, 0.05);
}

// --- cost ---------------------------------------------------------------------------------------
TEST(Follower, WorkPerNoteIsBounded) {
  const Piece p = makePiece(400);  // 6,400 notes
  Follower f(p);
  const FollowerOptions o;
  const std::vector<Played> notes = play(p, 0.0, 1e9, 0.0);
  int maxWindow = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const Played& n : notes) {
    f.noteOn(n.timeSec, n.pitch, 64);
    maxWindow = std::max(maxWindow, f.hmm().windowSize());
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / notes.size();
  std::printf("[ measured ] %zu notes: %.1f us per note, window at most %d chords\n", notes.size(), us, maxWindow);
  EXPECT_LE(maxWindow, o.windowBackChords + o.windowAheadChords + 1 + 2 * o.restartChords);
  EXPECT_EQ(countKind(f, MatchKind::WrongPitch) + countKind(f, MatchKind::Extra), 0);
}

}  // namespace
}  // namespace kenban::follow
