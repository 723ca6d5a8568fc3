// The incremental fingering solver: an unbounded window and online Viterbi equal the offline plan
// (corpus and generated pieces), window solves equal brute force, commitments hold as the window
// moves, the online commits (convergence and the lag bound), agreement with offline per window
// size, and re-anchoring on what the player's hand evidently did.
// Sections: pieces, exactness, window solves, online Viterbi, agreement, observations, helpers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>

#include "fingering/incremental.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "music/pig.h"
#include "test_support.h"

namespace kenban {
namespace {

// --- pieces --------------------------------------------------------------------------------------
struct NamedPiece {
  std::string name;
  Piece piece;
};

// The corpus scores: every .mid under scores/ and every performance's midi_score.mid, hands
// assigned as the app does; with PIG files too when asked (their fingers are constraints).
std::vector<NamedPiece> corpusPieces(const std::filesystem::path& dir, bool withPig) {
  std::vector<std::filesystem::path> files;
  for (const char* sub : {"scores", "performances"}) {
    if (!std::filesystem::is_directory(dir / sub)) continue;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir / sub)) {
      if (!e.is_regular_file() || e.path().extension() != ".mid") continue;
      if (std::string(sub) == "performances" && e.path().filename() != "midi_score.mid") continue;
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<NamedPiece> out;
  for (const auto& f : files) {
    Result<midi::SmfFile> smf = midi::readSmfFile(f);
    if (!smf) continue;
    NamedPiece np{std::filesystem::relative(f, dir).string(), midi::smfToPiece(smf.value())};
    assignHands(np.piece);
    if (!np.piece.notes.empty()) out.push_back(std::move(np));
  }
  const auto pigDir = dir / "fingering" / "beringer" / "pig";
  if (withPig && std::filesystem::is_directory(pigDir)) {
    std::vector<std::filesystem::path> pigs;
    for (const auto& e : std::filesystem::recursive_directory_iterator(pigDir)) {
      if (e.is_regular_file() && e.path().extension() == ".txt" && e.path().filename() != "README.md") {
        pigs.push_back(e.path());
      }
    }
    std::sort(pigs.begin(), pigs.end());
    for (const auto& f : pigs) {
      Result<Piece> p = loadPig(f);
      if (p && !p.value().notes.empty()) {
        out.push_back({std::filesystem::relative(f, dir).string(), std::move(p.value())});
      }
    }
  }
  return out;
}

// A random piece for both hands: single notes and chords (some wider than a hand), some fixed
// fingers, gaps from very short to phrase breaks.
Piece randomPiece(std::mt19937& rng, int chordsPerHand, bool withFixed) {
  Piece p;
  for (Hand h : {Hand::Right, Hand::Left}) {
    const int centre = h == Hand::Right ? 67 : 50;
    std::uniform_int_distribution<int> step(-5, 5), size(1, 6), jump(0, 9), fix(0, 9);
    std::uniform_real_distribution<double> dt(0.04, 0.7);
    int pitch = centre;
    double t = 0.0;
    for (int i = 0; i < chordsPerHand; ++i) {
      pitch = std::clamp(pitch + step(rng) + (jump(rng) == 0 ? 12 * step(rng) / 5 : 0), centre - 14,
                         centre + 14);
      const int k = size(rng) <= 4 ? 1 : 1 + static_cast<int>(rng() % 5);
      for (int j = 0; j < k; ++j) {
        Note n;
        n.onsetSec = t + 0.002 * j;
        n.offsetSec = t + 0.3;
        n.pitch = std::clamp(pitch + (j == 0 ? 0 : static_cast<int>(rng() % 24) - 4), 21, 108);
        n.hand = h;
        if (withFixed && fix(rng) == 0) n.finger = 1 + static_cast<int>(rng() % 5);
        p.notes.push_back(n);
      }
      t += dt(rng);
    }
  }
  return p;
}

// Fingers per note of a piece from per-hand paths over planFingering's columns.
struct HandColumns {
  Hand hand;
  std::vector<LineChord> chords;
};

std::vector<HandColumns> columnsOf(const Piece& piece, const HandModel& hand, const PlanOptions& opt) {
  std::vector<HandColumns> out;
  for (Hand h : {Hand::Right, Hand::Left}) {
    out.push_back({h, playableLineChords(piece, h, Keyboard(), hand, opt)});
  }
  return out;
}

bool sameFingers(const ChordState& a, const ChordState& b) {
  return a.size == b.size && std::equal(a.fingers.begin(), a.fingers.begin() + a.size, b.fingers.begin());
}

// The follower: before each column the window [pos, pos + W) is planned; the column is then
// played and committed. Returns the committed path.
std::vector<ChordState> followWithWindow(const std::vector<LineChord>& chords, int window,
                                         const HandModel& hand, const SpeedCostConfig& cfg) {
  IncrementalPlanner inc(chords, hand, cfg);
  for (int pos = 0; pos < inc.columns(); ++pos) {
    inc.plan(pos, window);
    inc.commit(pos + 1);
  }
  std::span<const ChordState> p = inc.plan(inc.columns(), 1);
  return {p.begin(), p.end()};
}

// Free play: every column pushed as played, then finished.
std::vector<ChordState> followOnline(const std::vector<LineChord>& chords, int lag,
                                     const HandModel& hand, const SpeedCostConfig& cfg) {
  IncrementalPlanner inc(hand, cfg, lag);
  std::vector<ChordState> out;
  for (const LineChord& c : chords) {
    for (const ChordState& s : inc.push(c)) out.push_back(s);
  }
  for (const ChordState& s : inc.finish()) out.push_back(s);
  return out;
}

// --- exactness: an unbounded window is the offline plan ------------------------------------------
void expectOfflineEquality(const Piece& piece, const std::string& name, const HandModel& hand,
                           const PlanOptions& opt) {
  const PlanResult offline = planFingering(piece, Keyboard(), hand, opt);
  std::vector<int> windowed(piece.notes.size(), 0), online(piece.notes.size(), 0);
  for (const HandColumns& hc : columnsOf(piece, hand, opt)) {
    if (hc.chords.empty()) continue;
    IncrementalPlanner inc(hc.chords, hand, opt.speed);
    applyPath(hc.chords, inc.plan(0, IncrementalPlanner::kUnbounded), windowed);
    const std::vector<ChordState> path = followOnline(hc.chords, IncrementalPlanner::kUnbounded, hand, opt.speed);
    ASSERT_EQ(path.size(), hc.chords.size()) << name;
    applyPath(hc.chords, path, online);
  }
  ASSERT_EQ(windowed, offline.finger) << name << ": unbounded window";
  ASSERT_EQ(online, offline.finger) << name << ": online Viterbi without a lag bound";
}

TEST(IncrementalExactness, UnboundedWindowEqualsOfflineOnTheCorpus) {
  KENBAN_REQUIRE_CORPUS(dir);
  const std::vector<NamedPiece> pieces = corpusPieces(dir, true);
  ASSERT_GE(pieces.size(), 20u) << "corpus scores and PIG files";
  std::size_t notes = 0;
  for (const NamedPiece& np : pieces) {
    expectOfflineEquality(np.piece, np.name, defaultHandModel(), PlanOptions{});
    notes += np.piece.notes.size();
  }
  std::printf("[ measured ] unbounded window = offline on %zu pieces, %zu notes, both hands\n",
              pieces.size(), notes);
}

TEST(IncrementalExactness, UnboundedWindowEqualsOfflineOnGeneratedPieces) {
  std::mt19937 rng(2024);
  PlanOptions stepwise;  // the tonic and phrase terms acting strongly
  stepwise.speed.thumbOnTonic = -1.5;
  stepwise.speed.phraseStart = 0.8;
  for (int iter = 0; iter < 60; ++iter) {
    const Piece p = randomPiece(rng, 40 + iter * 3, iter % 3 == 0);
    expectOfflineEquality(p, "generated " + std::to_string(iter), defaultHandModel(),
                          iter % 2 ? stepwise : PlanOptions{});
  }
}

// Re-planning from the optimum's own prefix with an unbounded window keeps the optimum (Bellman).
TEST(IncrementalExactness, FollowingWithAnUnboundedWindowKeepsTheOptimalCost) {
  std::mt19937 rng(99);
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  for (int iter = 0; iter < 20; ++iter) {
    const Piece p = randomPiece(rng, 60, iter % 2 == 0);
    for (const HandColumns& hc : columnsOf(p, hand, PlanOptions{})) {
      double offline = 0.0;
      solveLine(hc.chords, hand, cfg, &offline);
      const std::vector<ChordState> path = followWithWindow(hc.chords, IncrementalPlanner::kUnbounded, hand, cfg);
      EXPECT_NEAR(pathCost(hc.chords, path, hand, cfg), offline, 1e-9 * std::max(1.0, offline));
    }
  }
}

// --- window solves --------------------------------------------------------------------------------
// The least cost of columns [from, end) given the state of column from - 1, over every sequence of
// the planner's allowed states, by enumeration.
double bruteWindow(const IncrementalPlanner& inc, const std::vector<ChordState>& prefix, int from,
                   int end, const HandModel& hand, const SpeedCostConfig& cfg) {
  std::vector<ChordState> cur(prefix);
  cur.resize(static_cast<std::size_t>(end));
  double best = std::numeric_limits<double>::infinity();
  std::function<void(int, double)> rec = [&](int c, double acc) {
    if (c == end) {
      best = std::min(best, acc);
      return;
    }
    for (const ChordState& s : inc.states(c)) {
      cur[c] = s;
      double v = acc + s.nodeCost;
      if (c > 0) v += transitionCost(inc.chord(c - 1), cur[c - 1], inc.chord(c), s, hand, cfg);
      rec(c + 1, v);
    }
  };
  rec(from, 0.0);
  return best;
}

double windowCost(const IncrementalPlanner& inc, std::span<const ChordState> path, int from, int end,
                  const HandModel& hand, const SpeedCostConfig& cfg) {
  double total = 0.0;
  for (int c = from; c < end; ++c) {
    total += path[c].nodeCost;
    if (c > 0) total += transitionCost(inc.chord(c - 1), path[c - 1], inc.chord(c), path[c], hand, cfg);
  }
  return total;
}

TEST(IncrementalWindow, AWindowSolvedFromACommittedPrefixMatchesBruteForce) {
  std::mt19937 rng(7);
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  int compared = 0, anchoredInside = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const Piece p = randomPiece(rng, 6 + iter % 3, iter % 4 == 0);
    const Hand h = iter % 2 ? Hand::Left : Hand::Right;
    IncrementalPlanner inc(playableLineChords(p, h, Keyboard(), hand, PlanOptions{}), hand, cfg);
    const int n = inc.columns();
    // An arbitrary committed prefix (any states, not the plan's): each column pinned by an
    // observation, then committed.
    const int prefix = static_cast<int>(rng() % static_cast<unsigned>(n));
    std::vector<ChordState> pinned;
    for (int c = 0; c < prefix; ++c) {
      const ChordState s = inc.states(c)[rng() % inc.states(c).size()];
      ASSERT_TRUE(inc.reanchor(c, [&](const ChordState& x) { return sameFingers(x, s); }));
      pinned.push_back(s);
    }
    inc.commit(prefix);
    ASSERT_EQ(inc.committedColumns(), prefix);
    // Sometimes an observation inside the window too.
    if (iter % 3 == 0 && prefix + 1 < n) {
      const int c = prefix + 1;
      const int finger = 1 + static_cast<int>(rng() % 5);
      anchoredInside += inc.excludeFinger(c, 0, finger);
    }
    const int window = 1 + static_cast<int>(rng() % static_cast<unsigned>(n - prefix));
    const std::span<const ChordState> path = inc.plan(prefix, window);
    const int end = prefix + window;
    ASSERT_EQ(static_cast<int>(path.size()), end);
    for (int c = 0; c < prefix; ++c) ASSERT_TRUE(sameFingers(path[c], pinned[c])) << "committed column " << c;
    for (int c = prefix; c < end; ++c) {
      const auto allowed = inc.states(c);
      ASSERT_TRUE(std::any_of(allowed.begin(), allowed.end(), [&](const ChordState& s) { return sameFingers(s, path[c]); }));
    }
    const double got = windowCost(inc, path, prefix, end, hand, cfg);
    const double brute = bruteWindow(inc, pinned, prefix, end, hand, cfg);
    ASSERT_NEAR(got, brute, 1e-9 * std::max(1.0, brute)) << "iteration " << iter;
    ++compared;
  }
  EXPECT_EQ(compared, 400);
  EXPECT_GT(anchoredInside, 50);
}

TEST(IncrementalWindow, CommittedFingersNeverChangeAsTheWindowMoves) {
  std::mt19937 rng(11);
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  for (int iter = 0; iter < 12; ++iter) {
    const Piece p = randomPiece(rng, 120, iter % 2 == 0);
    for (const HandColumns& hc : columnsOf(p, hand, PlanOptions{})) {
      const int window = std::array<int, 4>{1, 4, 8, 32}[iter % 4];
      IncrementalPlanner inc(hc.chords, hand, cfg);
      std::vector<ChordState> shown;  // what was shown as played, in order
      for (int pos = 0; pos < inc.columns(); ++pos) {
        const std::span<const ChordState> plan = inc.plan(pos, window);
        ASSERT_EQ(static_cast<int>(plan.size()), std::min(pos + window, inc.columns()));
        for (int c = 0; c < pos; ++c) ASSERT_TRUE(sameFingers(plan[c], shown[c])) << "column " << c << " at " << pos;
        inc.commit(pos + 1);
        ASSERT_EQ(inc.commitCause(pos), CommitCause::Plan);
        shown.push_back(plan[pos]);
      }
    }
  }
}

TEST(IncrementalWindow, AWindowInSecondsCountsTheColumnsItHolds) {
  std::vector<LineChord> chords;
  for (int i = 0; i < 10; ++i) {
    const int pitch = 60 + i;
    const int id = i;
    chords.push_back(playedLineChord({&pitch, 1}, {&id, 1}, 0.25 * i, Hand::Right, Keyboard(),
                                     chords.empty() ? nullptr : &chords.back()));
  }
  const IncrementalPlanner inc(chords, defaultHandModel(), defaultSpeedCostConfig());
  EXPECT_EQ(inc.columnsWithin(0, 1.0), 4);  // onsets 0, 0.25, 0.5, 0.75
  EXPECT_EQ(inc.columnsWithin(8, 1.0), 2);
  EXPECT_EQ(inc.columnsWithin(3, 0.0), 1);
  EXPECT_EQ(inc.columnsWithin(10, 1.0), 0);
}

// --- online Viterbi -------------------------------------------------------------------------------
// Pushes every column, checking each commit: a column decided by convergence before any lag
// commit is the offline optimum's (a theorem of Viterbi), and no column stays open more than the
// lag behind the newest. Returns {by convergence, by lag}.
std::pair<int, int> checkOnline(const std::vector<LineChord>& chords, int lag, const HandModel& hand,
                                const SpeedCostConfig& cfg, const std::string& name) {
  const std::vector<ChordState> offline = solveLine(chords, hand, cfg);
  IncrementalPlanner inc(hand, cfg, lag);
  bool forced = false;
  int byConvergence = 0, byLag = 0;
  for (int newest = 0; newest < static_cast<int>(chords.size()); ++newest) {
    const int before = inc.committedColumns();
    const std::span<const ChordState> got = inc.push(chords[newest]);
    for (int c = before; c < inc.committedColumns(); ++c) {
      const CommitCause cause = inc.commitCause(c);
      EXPECT_TRUE(cause == CommitCause::Convergence || cause == CommitCause::Lag) << name;
      forced |= cause == CommitCause::Lag;
      byLag += cause == CommitCause::Lag;
      byConvergence += cause == CommitCause::Convergence;
      if (!forced) {
        EXPECT_TRUE(sameFingers(got[c - before], offline[c])) << name << ": column " << c;
      }
    }
    EXPECT_LE(newest - inc.committedColumns(), lag - 1 < 0 ? 0 : lag - 1)
        << name << ": an open column is more than the lag behind";
  }
  inc.finish();
  EXPECT_EQ(inc.committedColumns(), static_cast<int>(chords.size()));
  return {byConvergence, byLag};
}

TEST(IncrementalOnline, ConvergenceCommitsTheOfflinePrefixAndTheLagBoundsTheDelay) {
  std::mt19937 rng(5);
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  int convergence = 0, lagged = 0;
  for (int iter = 0; iter < 30; ++iter) {
    const Piece p = randomPiece(rng, 150, iter % 3 == 0);
    for (const HandColumns& hc : columnsOf(p, hand, PlanOptions{})) {
      for (int lag : {0, 1, 4, 16, IncrementalPlanner::kUnbounded}) {
        const auto [c, l] = checkOnline(hc.chords, lag, hand, cfg, "generated " + std::to_string(iter));
        if (lag == IncrementalPlanner::kUnbounded) {
          EXPECT_EQ(l, 0);
        }
        if (lag == 4) {
          convergence += c;
          lagged += l;
        }
      }
    }
  }
  EXPECT_GT(convergence, 0);
  EXPECT_GT(lagged, 0);  // lag 4 is short enough to force commits
}

TEST(IncrementalOnline, OnTheCorpusConvergenceDecidesMostColumnsWithinTheLag) {
  KENBAN_REQUIRE_CORPUS(dir);
  const HandModel& hand = defaultHandModel();
  const PlanOptions opt;
  long convergence = 0, lagged = 0, same = 0, total = 0;
  for (const NamedPiece& np : corpusPieces(dir, false)) {
    const PlanResult offline = planFingering(np.piece, Keyboard(), hand, opt);
    std::vector<int> online(np.piece.notes.size(), 0);
    for (const HandColumns& hc : columnsOf(np.piece, hand, opt)) {
      const auto [c, l] = checkOnline(hc.chords, 16, hand, opt.speed, np.name);
      convergence += c;
      lagged += l;
      applyPath(hc.chords, followOnline(hc.chords, 16, hand, opt.speed), online);
    }
    for (std::size_t i = 0; i < online.size(); ++i) {
      if (offline.finger[i] == 0) continue;
      ++total;
      same += online[i] == offline.finger[i];
    }
  }
  const double convergedShare = double(convergence) / double(std::max(1L, convergence + lagged));
  const double agreement = double(same) / double(std::max(1L, total));
  std::printf("[ measured ] free play, lag 16: %.1f %% of columns committed by convergence, "
              "%.2f %% of notes as offline (%ld notes)\n",
              100.0 * convergedShare, 100.0 * agreement, total);
  EXPECT_GT(convergedShare, 0.90);
  EXPECT_GT(agreement, 0.97);
}

// --- agreement with offline per window size ------------------------------------------------------
// Share of the notes offline fingers that the follower (window W, committing note by note) fingers
// the same, per window size.
std::array<double, 4> agreementPerWindow(const std::vector<NamedPiece>& pieces,
                                         const std::array<int, 4>& windows, long& total) {
  const HandModel& hand = defaultHandModel();
  const PlanOptions opt;
  std::array<long, 4> same{};
  total = 0;
  for (const NamedPiece& np : pieces) {
    const PlanResult offline = planFingering(np.piece, Keyboard(), hand, opt);
    const std::vector<HandColumns> cols = columnsOf(np.piece, hand, opt);
    for (std::size_t i = 0; i < offline.finger.size(); ++i) total += offline.finger[i] != 0;
    for (std::size_t w = 0; w < windows.size(); ++w) {
      std::vector<int> fingers(np.piece.notes.size(), 0);
      for (const HandColumns& hc : cols) {
        applyPath(hc.chords, followWithWindow(hc.chords, windows[w], hand, opt.speed), fingers);
      }
      for (std::size_t i = 0; i < fingers.size(); ++i) {
        same[w] += offline.finger[i] != 0 && fingers[i] == offline.finger[i];
      }
    }
  }
  std::array<double, 4> share{};
  for (std::size_t w = 0; w < windows.size(); ++w) share[w] = double(same[w]) / double(std::max(1L, total));
  return share;
}

TEST(IncrementalAgreement, AgreementWithOfflineGrowsWithTheWindow) {
  KENBAN_REQUIRE_CORPUS(dir);
  const std::array<int, 4> windows{8, 16, 32, 64};
  // The scores (MIDI); then the PIG pieces with their fingers removed, so that no constraint
  // holds the two plans together.
  const std::vector<NamedPiece> scores = corpusPieces(dir, false);
  std::vector<NamedPiece> pig;
  for (NamedPiece& np : corpusPieces(dir, true)) {
    if (np.name.find("pig") == std::string::npos) continue;
    for (Note& n : np.piece.notes) n.finger = 0;
    pig.push_back(std::move(np));
  }
  long scoreNotes = 0, pigNotes = 0;
  const std::array<double, 4> share = agreementPerWindow(scores, windows, scoreNotes);
  const std::array<double, 4> pigShare = agreementPerWindow(pig, windows, pigNotes);
  ASSERT_GT(scoreNotes, 10000);
  for (std::size_t w = 0; w < windows.size(); ++w) {
    std::printf("[ measured ] window W=%d: %.2f %% of notes fingered as offline (corpus scores, %zu "
                "pieces, %ld notes); %.2f %% (PIG pieces without fingers, %zu pieces, %ld notes)\n",
                windows[w], 100.0 * share[w], scores.size(), scoreNotes, 100.0 * pigShare[w],
                pig.size(), pigNotes);
  }
  // Measured for W = 8, 16, 32, 64: scores 97.66, 99.88, 99.97, 99.97 %; PIG 94.93, 98.09, 98.74,
  // 99.68 %. The bounds sit a little under.
  EXPECT_GT(share[0], 0.96);
  EXPECT_GT(share[1], 0.99);
  EXPECT_GT(share[2], 0.995);
  EXPECT_GT(share[3], 0.995);
  EXPECT_GT(pigShare[0], 0.93);
  EXPECT_GT(pigShare[1], 0.97);
  EXPECT_GT(pigShare[2], 0.975);
  EXPECT_GT(pigShare[3], 0.99);
  for (std::size_t w = 1; w < windows.size(); ++w) {
    EXPECT_GE(share[w], share[w - 1] - 0.002) << "W=" << windows[w];
    EXPECT_GE(pigShare[w], pigShare[w - 1] - 0.002) << "W=" << windows[w];
  }
}

// --- observations -----------------------------------------------------------------------------------
struct ScaleCase {
  std::vector<LineChord> chords;
  std::vector<int> fingers(std::span<const ChordState> path, int from, int to) const {
    std::vector<int> out;
    for (int c = from; c < to; ++c) out.push_back(path[c].fingers[0]);
    return out;
  }
};

// C major up two octaves, right hand, eighth notes at 120 bpm: offline 1231234 1231234 5.
ScaleCase cMajorScale() {
  const int steps[7] = {0, 2, 4, 5, 7, 9, 11};
  ScaleCase sc;
  for (int i = 0; i < 15; ++i) {
    const int pitch = 60 + 12 * (i / 7) + steps[i % 7];
    sc.chords.push_back(playedLineChord({&pitch, 1}, {&i, 1}, 0.25 * i, Hand::Right, Keyboard(),
                                        sc.chords.empty() ? nullptr : &sc.chords.back()));
  }
  return sc;
}

TEST(IncrementalReanchor, AHandSeenOutOfReachOfThePlanReplansFromWhereItWas) {
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  const ScaleCase sc = cMajorScale();
  IncrementalPlanner planned(sc.chords, hand, cfg), anchored(sc.chords, hand, cfg);
  // C D E have been played (1 2 3); the plan passes the thumb under to F.
  for (IncrementalPlanner* inc : {&planned, &anchored}) {
    inc->plan(0, 8);
    inc->commit(3);
  }
  const std::vector<int> before = sc.fingers(planned.plan(3, 8), 3, 11);
  ASSERT_EQ(before.front(), 1);
  // F was played with the hand where finger 4 plays it: from there the thumb would have to
  // reach F further toward the little finger than it can.
  const double observedMm = sc.chords[3].notes[0].uMm - hand.refOffsetMm[3];
  const double plannedMm = planned.plan(3, 8)[3].handMm;
  EXPECT_GT(plannedMm - observedMm, hand.reachOutwardMm[0]);
  ASSERT_TRUE(anchored.reanchorHandAt(3, observedMm, 5.0));
  const std::span<const ChordState> replan = anchored.plan(3, 8);
  const std::vector<int> after = sc.fingers(replan, 3, 11);
  EXPECT_EQ(after.front(), 4) << "the column takes the finger the hand position implies";
  EXPECT_LE(std::fabs(replan[3].handMm - observedMm), 5.0);
  EXPECT_NE(after, before) << "the following fingering is planned from the observed position";
  // The re-plan is the best window from there (brute force over the anchored column).
  std::vector<ChordState> prefix(replan.begin(), replan.begin() + 3);
  EXPECT_NEAR(windowCost(anchored, replan, 3, 11, hand, cfg),
              bruteWindow(anchored, prefix, 3, 11, hand, cfg), 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(replan[i].fingers[0], i + 1) << "played notes keep their fingers";
}

TEST(IncrementalReanchor, AnObservationReopensACommittedColumn) {
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  const ScaleCase sc = cMajorScale();
  IncrementalPlanner inc(sc.chords, hand, cfg);
  inc.plan(0, 8);
  inc.commit(4);  // F shown as played with the thumb
  ASSERT_EQ(inc.plan(4, 8)[3].fingers[0], 1);
  // The next note came too soon and too far for a thumb on F: F was evidently not the thumb's.
  ASSERT_TRUE(inc.excludeFinger(3, 0, 1));
  EXPECT_EQ(inc.committedColumns(), 3);
  EXPECT_EQ(inc.commitCause(3), CommitCause::Open);
  const std::span<const ChordState> replan = inc.plan(3, 8);
  EXPECT_NE(replan[3].fingers[0], 1);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(replan[i].fingers[0], i + 1);
  // An observation no state fits changes nothing.
  EXPECT_FALSE(inc.reanchor(3, [](const ChordState&) { return false; }));
  EXPECT_EQ(inc.states(3).size(), 4u);
}

TEST(IncrementalReanchor, FreePlayReplansTheOpenColumnsFromTheObservation) {
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  const ScaleCase sc = cMajorScale();
  IncrementalPlanner inc(hand, cfg, IncrementalPlanner::kUnbounded);
  for (int i = 0; i < 5; ++i) inc.push(sc.chords[i]);  // C D E F G: best so far 1 2 3 4 5
  const std::vector<int> before = sc.fingers(inc.current(), 0, 5);
  ASSERT_EQ(before, (std::vector<int>{1, 2, 3, 4, 5}));
  // The hand was seen where the thumb plays F: the thumb passed under after E.
  ASSERT_TRUE(inc.reanchorHandAt(3, sc.chords[3].notes[0].uMm - hand.refOffsetMm[0], 5.0));
  const std::vector<int> after = sc.fingers(inc.current(), 0, 5);
  EXPECT_EQ(after[3], 1);
  EXPECT_NE(after[4], 5) << "G is planned from the thumb on F";
  for (int i = 5; i < 15; ++i) inc.push(sc.chords[i]);
  inc.finish();
  EXPECT_EQ(inc.current()[3].fingers[0], 1);
  EXPECT_EQ(inc.committedColumns(), 15);
}

// --- helpers ----------------------------------------------------------------------------------------
TEST(IncrementalChords, APlayedChordIsTheColumnTheScoreWouldGive) {
  std::mt19937 rng(3);
  PlanOptions opt;
  opt.speed.thumbOnTonic = 0.0;  // no tonic marks: a played chord cannot know its key yet
  for (int iter = 0; iter < 20; ++iter) {
    const Piece p = randomPiece(rng, 50, false);
    for (Hand h : {Hand::Right, Hand::Left}) {
      const std::vector<LineChord> score = buildLineChords(p, h, Keyboard(), 0.0);
      const std::vector<Chord> grouped = groupChords(p, h);
      ASSERT_EQ(grouped.size(), score.size());
      std::vector<LineChord> played;
      for (const Chord& c : grouped) {
        std::vector<int> pitches;
        for (int idx : c.notes) pitches.push_back(p.notes[idx].pitch);
        played.push_back(playedLineChord(pitches, c.notes, c.onsetSec, h, Keyboard(),
                                         played.empty() ? nullptr : &played.back()));
      }
      for (std::size_t i = 0; i < score.size(); ++i) {
        ASSERT_EQ(played[i].notes.size(), score[i].notes.size());
        for (std::size_t k = 0; k < score[i].notes.size(); ++k) {
          EXPECT_EQ(played[i].notes[k].noteIndex, score[i].notes[k].noteIndex);
          EXPECT_EQ(played[i].notes[k].uMm, score[i].notes[k].uMm);
          EXPECT_EQ(played[i].notes[k].black, score[i].notes[k].black);
        }
        EXPECT_EQ(played[i].duplicateOf, score[i].duplicateOf);
        EXPECT_EQ(played[i].gapBeforeSec, score[i].gapBeforeSec);
        EXPECT_EQ(played[i].repeat, score[i].repeat);
      }
    }
  }
}

}  // namespace
}  // namespace kenban
