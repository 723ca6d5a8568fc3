// Hand presets against the reference figures and the derivations their comments document
// (segments, knuckles, reference offsets, reach, spans), the built-in default against its file,
// and broken files rejected at the line of the problem.
// Sections: presets, reference figures, derivations, spans, default model, broken files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "test_support.h"

namespace kenban {
namespace {

namespace fs = std::filesystem;

fs::path handFile(const std::string& name) {
  return test::sourceDir() / "config" / "hands" / (name + ".toml");
}

HandModel loadPreset(const std::string& name) {
  auto m = loadHandModel(handFile(name));
  EXPECT_TRUE(m) << (m ? "" : m.error().toString());
  return m ? *m : HandModel{};
}

struct PresetFigures {
  const char* name;
  double lengthMm;
  double breadthMm;
  double flatSpanMm;  // thumb to little, maximum
};

// Reference: hand sizes, and the pianists' flat span (women 201 mm, men about 226 mm).
const PresetFigures kPresets[] = {{"adult-large", 189, 85, 226},
                                  {"adult-medium", 181, 80, 213},
                                  {"adult-small", 174, 75, 201},
                                  {"child-8", 138, 62, 150}};

// Reference: Buchholz segment fractions; knuckle fractions of hand breadth (twice the commonly
// quoted ones, as src/hand/hand_model.cpp explains).
constexpr double kSegFraction[5][4] = {{0.251, 0.196, 0.0, 0.158},
                                       {0.374, 0.265, 0.143, 0.097},
                                       {0.373, 0.277, 0.170, 0.108},
                                       {0.336, 0.259, 0.165, 0.107},
                                       {0.295, 0.206, 0.117, 0.093}};
constexpr double kKnuckleFraction[5] = {0.392, 0.252, 0.0, -0.258, -0.446};
constexpr double kSplayDeg[5] = {0, -15, -6, 0, 7};    // resting splay (thumb along the middle)
constexpr double kSpreadSign[5] = {-1, -1, -1, 1, 1};  // spread positive toward the thumb: -1

double sinDeg(double d) { return std::sin(d * std::numbers::pi / 180.0); }

// --- presets --------------------------------------------------------------------------------

TEST(HandPresets, EveryPresetLoadsAndNamesItself) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(test::sourceDir() / "config" / "hands")) {
    if (entry.path().extension() != ".toml") continue;
    auto m = loadHandModel(entry.path());
    ASSERT_TRUE(m) << m.error().toString();
    EXPECT_EQ(m->name, entry.path().stem().string());
    EXPECT_FALSE(checkHandModel(*m)) << *checkHandModel(*m);
    ++count;
  }
  EXPECT_EQ(count, 4);
  for (const PresetFigures& p : kPresets) {
    const HandModel m = loadPreset(p.name);
    EXPECT_EQ(m.handLengthMm, p.lengthMm) << p.name;
    EXPECT_EQ(m.handBreadthMm, p.breadthMm) << p.name;
  }
}

// --- reference figures -------------------------------------------------------------------------

TEST(HandReference, SegmentsAndKnucklesFollowTheFractions) {
  for (const PresetFigures& p : kPresets) {
    const HandModel m = loadPreset(p.name);
    for (int f = 0; f < kFingers; ++f) {
      for (int j = 0; j < kJoints; ++j) {
        EXPECT_NEAR(m.segmentMm[f][j], kSegFraction[f][j] * p.lengthMm, 1e-9)
            << p.name << " finger " << f << " segment " << j;
      }
      EXPECT_NEAR(m.knuckleLateralMm[f], kKnuckleFraction[f] * p.breadthMm, 1e-9);
    }
    EXPECT_EQ(m.segmentMm[0][2], 0.0);  // the thumb has no middle phalanx
  }
  // Medium hand, one figure by hand: index proximal phalanx 0.265 x 181.
  EXPECT_NEAR(loadPreset("adult-medium").segmentMm[1][1], 47.965, 1e-9);
}

TEST(HandReference, JointLimitsAreTheClinicalRanges) {
  for (const PresetFigures& p : kPresets) {
    SCOPED_TRACE(p.name);
    const HandModel m = loadPreset(p.name);
    const auto& t = m.jointLimits[0];
    EXPECT_EQ(t[0].minDeg, -30);
    // The CMC spread's maximum is derived (config/hands): at least the clinical 60, and where
    // the flat hand spans its flat span (checked in HandReference.TheFlatHandSpansTheFlatSpan).
    EXPECT_GE(t[0].maxDeg, 60);
    EXPECT_EQ(t[1].minDeg, -25);
    EXPECT_EQ(t[1].maxDeg, 35);
    EXPECT_EQ(t[2].minDeg, -10);
    EXPECT_EQ(t[2].maxDeg, 80);
    EXPECT_EQ(t[3].minDeg, -15);
    EXPECT_EQ(t[3].maxDeg, 80);
    for (int f = 1; f < kFingers; ++f) {
      const auto& l = m.jointLimits[f];
      EXPECT_LE(l[0].minDeg, -15);  // spread about +-15..20
      EXPECT_GE(l[0].minDeg, -20);
      EXPECT_GE(l[0].maxDeg, 15);
      EXPECT_LE(l[0].maxDeg, 20);
      EXPECT_EQ(l[1].minDeg, -20);
      EXPECT_EQ(l[1].maxDeg, 90);
      EXPECT_EQ(l[2].minDeg, 0);
      EXPECT_EQ(l[2].maxDeg, 105);
      EXPECT_EQ(l[3].minDeg, 0);
      EXPECT_NEAR(l[3].maxDeg, l[2].maxDeg * 2.0 / 3.0, 0.5);  // DIPmax = 2/3 PIPmax
    }
    EXPECT_EQ(m.spreadLimitDeg, (std::array<double, 4>{53, 17, 14, 32}));
  }
}

// The hand flat (every flexion 0) with the thumb and little finger spread to their limits
// spans the preset's flat span (thumb_little's maximum) from thumb tip to little fingertip, to
// within a degree of the thumb's spread; so the hand on the keys reaches what the fingering
// plans up to it.
TEST(HandReference, TheFlatHandSpansTheFlatSpan) {
  for (const PresetFigures& p : kPresets) {
    SCOPED_TRACE(p.name);
    const HandModel m = loadPreset(p.name);
    auto flatSpan = [&](double thumbSpreadDeg) {
      HandModel wide = m;
      wide.jointLimits[0][0].maxDeg = std::max(wide.jointLimits[0][0].maxDeg, thumbSpreadDeg);
      HandPose pose;
      for (auto& finger : pose.jointDeg) finger = {0.0, 0.0, 0.0, 0.0};
      pose.jointDeg[0][0] = thumbSpreadDeg;
      pose.jointDeg[4][0] = m.jointLimits[4][0].maxDeg;
      const HandGeometry g = forwardKinematics(wide, Hand::Right, pose);
      return glm::length(g.fingers[4].jointMm[3] - g.fingers[0].jointMm[3]);
    };
    const double limit = m.jointLimits[0][0].maxDeg, want = m.spanMaxMm[0][4];
    EXPECT_LE(flatSpan(limit - 1.0), want);
    EXPECT_GE(flatSpan(limit + 1.0), want);
  }
}

TEST(HandReference, ReferencePostureSitsAtTheSeedOptimumAndInsideTheLimits) {
  const HandModel m = loadPreset("adult-medium");
  for (int f = 1; f < kFingers; ++f) {
    // The striking finger's criterion (theta*2 - theta*3)^2 is 0 at the reference posture.
    auto norm = [&](int j) {
      const JointRange& r = m.jointLimits[f][j];
      return (m.refPostureDeg[f][j] - r.minDeg) / (r.maxDeg - r.minDeg);
    };
    EXPECT_NEAR(norm(2), norm(3), 0.01) << "finger " << f;
  }
  for (int f = 0; f < kFingers; ++f) {
    // Spread out is more spread than the reference, drawn in less (abduction positive).
    EXPECT_GE(m.spreadOutDeg[f][0], m.refPostureDeg[f][0]) << f;
    EXPECT_LE(m.drawnInDeg[f][0], m.refPostureDeg[f][0]) << f;
    for (int j = 0; j < kJoints; ++j) {
      EXPECT_GE(m.followB[f][j], 0.0);
      EXPECT_LE(m.followB[f][j], 1.0);
    }
  }
}

// --- derivations ------------------------------------------------------------------------------

// Fingertip lateral position from the middle knuckle line, by the formula in the preset files.
double tipMm(const HandModel& m, int f, double spreadDeg) {
  const auto& s = m.segmentMm[f];
  const double r = f == 0 ? s[0] + s[1] + s[3] : s[1] + s[2] + s[3];
  return -m.knuckleLateralMm[f] + r * sinDeg(kSplayDeg[f] + kSpreadSign[f] * spreadDeg);
}

TEST(HandDerivation, ReferenceOffsetsFollowTheDocumentedFormula) {
  for (const PresetFigures& p : kPresets) {
    const HandModel m = loadPreset(p.name);
    const double middle = tipMm(m, 2, m.refPostureDeg[2][0]);
    for (int f = 0; f < kFingers; ++f) {
      EXPECT_NEAR(m.refOffsetMm[f], tipMm(m, f, m.refPostureDeg[f][0]) - middle, 0.051)
          << p.name << " finger " << f;
    }
  }
  // Medium hand: about thumb -50, index -23, middle 0, ring +22, little +43; tips about one white
  // key apart, the thumb a little further from the index.
  const HandModel m = loadPreset("adult-medium");
  const double expected[5] = {-50, -23, 0, 22, 43};
  for (int f = 0; f < kFingers; ++f) EXPECT_NEAR(m.refOffsetMm[f], expected[f], 1.0) << f;
  for (int f = 2; f < kFingers; ++f) {
    EXPECT_NEAR(m.refOffsetMm[f] - m.refOffsetMm[f - 1], 23.5, 3.5) << f;
  }
  EXPECT_GT(m.refOffsetMm[1] - m.refOffsetMm[0], m.refOffsetMm[2] - m.refOffsetMm[1]);
  // Scaled by hand size: the child's spread of tips is smaller than the large adult's.
  EXPECT_LT(loadPreset("child-8").refOffsetMm[4] - loadPreset("child-8").refOffsetMm[0],
            loadPreset("adult-large").refOffsetMm[4] - loadPreset("adult-large").refOffsetMm[0]);
}

TEST(HandDerivation, ReachFollowsTheSpreadRangeAndTheThumbReachesFurthest) {
  for (const PresetFigures& p : kPresets) {
    SCOPED_TRACE(p.name);
    const HandModel m = loadPreset(p.name);
    EXPECT_NEAR(m.reachInwardMm[0], 80.0 * p.lengthMm / 181.0, 0.051);
    EXPECT_NEAR(m.reachOutwardMm[0], 40.0 * p.lengthMm / 181.0, 0.051);
    for (int f = 1; f < kFingers; ++f) {
      const JointRange& r = m.jointLimits[f][0];
      const double ref = tipMm(m, f, m.refPostureDeg[f][0]);
      // Toward the thumb: spread toward the thumb side as far as the joint allows.
      const double towardThumb = kSpreadSign[f] < 0 ? r.maxDeg : r.minDeg;
      const double towardLittle = kSpreadSign[f] < 0 ? r.minDeg : r.maxDeg;
      EXPECT_NEAR(m.reachInwardMm[f], ref - tipMm(m, f, towardThumb), 0.051) << f;
      EXPECT_NEAR(m.reachOutwardMm[f], tipMm(m, f, towardLittle) - ref, 0.051) << f;
      EXPECT_LT(m.reachInwardMm[f], m.reachInwardMm[0]);
      EXPECT_LT(m.reachOutwardMm[f], m.reachOutwardMm[0]);
    }
  }
}

// --- spans ------------------------------------------------------------------------------------

// Reference: Parncutt et al. (1997)'s span table (semitones; MaxComf, MaxPrac) for pairs a < b.
constexpr int kParncuttMaxComf[5][5] = {{0, 8, 10, 12, 13}, {0, 0, 3, 5, 8}, {0, 0, 0, 2, 5},
                                        {0, 0, 0, 0, 3}, {0, 0, 0, 0, 0}};
constexpr int kParncuttMaxPrac[5][5] = {{0, 10, 12, 14, 15}, {0, 0, 5, 7, 10}, {0, 0, 0, 4, 7},
                                        {0, 0, 0, 0, 5}, {0, 0, 0, 0, 0}};

TEST(HandSpans, ThumbLittleIsTheFlatSpanAndOtherPairsAreParncuttsTableScaled) {
  const double semitoneMm = 164.5 / 12.0;
  for (const PresetFigures& p : kPresets) {
    SCOPED_TRACE(p.name);
    const HandModel m = loadPreset(p.name);
    EXPECT_EQ(m.spanMaxMm[0][4], p.flatSpanMm);
    const double scale = p.flatSpanMm / (15 * semitoneMm);
    for (int a = 0; a < kFingers; ++a) {
      for (int b = a + 1; b < kFingers; ++b) {
        EXPECT_NEAR(m.spanComfortMm[a][b], scale * kParncuttMaxComf[a][b] * semitoneMm, 0.051)
            << a << "-" << b;
        EXPECT_NEAR(m.spanMaxMm[a][b], scale * kParncuttMaxPrac[a][b] * semitoneMm, 0.051)
            << a << "-" << b;
        EXPECT_GE(m.spanComfortMm[a][b], m.refOffsetMm[b] - m.refOffsetMm[a]);
      }
    }
  }
  // What that means on the keys (centre distances): the medium hand takes an octave (164.5 mm)
  // comfortably and a tenth (211.5 mm) at full stretch; the small hand no tenth; the child no
  // octave; every adult hand a third (47 mm) between index and middle fingers.
  EXPECT_GE(loadPreset("adult-medium").spanComfortMm[0][4], 164.5);
  EXPECT_GE(loadPreset("adult-medium").spanMaxMm[0][4], 211.5);
  EXPECT_LT(loadPreset("adult-small").spanMaxMm[0][4], 211.5);
  EXPECT_LT(loadPreset("child-8").spanMaxMm[0][4], 164.5);
  EXPECT_GE(loadPreset("adult-small").spanMaxMm[1][2], 47.0);
}

TEST(HandSpans, MonotoneAndSmallestBetweenTheMiddleAndRingFingers) {
  for (const PresetFigures& p : kPresets) {
    SCOPED_TRACE(p.name);
    const HandModel m = loadPreset(p.name);
    for (int a = 0; a < kFingers; ++a) {
      for (int b = a + 1; b < kFingers; ++b) {
        for (int c = b + 1; c < kFingers; ++c) {
          EXPECT_GE(m.spanMaxMm[a][c], m.spanMaxMm[a][b]) << a << b << c;
          EXPECT_GE(m.spanMaxMm[a][c], m.spanMaxMm[b][c]) << a << b << c;
          EXPECT_GE(m.spanComfortMm[a][c], m.spanComfortMm[a][b]) << a << b << c;
          EXPECT_GE(m.spanComfortMm[a][c], m.spanComfortMm[b][c]) << a << b << c;
        }
        if (!(a == 2 && b == 3)) {
          EXPECT_GT(m.spanMaxMm[a][b], m.spanMaxMm[2][3]) << a << "-" << b;
        }
      }
    }
  }
}

// --- default model --------------------------------------------------------------------------

TEST(HandDefault, EqualsTheAdultMediumFileFieldByField) {
  const HandModel& d = defaultHandModel();
  const HandModel f = loadPreset("adult-medium");
  EXPECT_EQ(d.name, f.name);
  EXPECT_DOUBLE_EQ(d.handLengthMm, f.handLengthMm);
  EXPECT_DOUBLE_EQ(d.handBreadthMm, f.handBreadthMm);
  for (int i = 0; i < kFingers; ++i) {
    SCOPED_TRACE(fingerKey(i));
    EXPECT_DOUBLE_EQ(d.knuckleLateralMm[i], f.knuckleLateralMm[i]);
    EXPECT_DOUBLE_EQ(d.refOffsetMm[i], f.refOffsetMm[i]);
    EXPECT_DOUBLE_EQ(d.reachInwardMm[i], f.reachInwardMm[i]);
    EXPECT_DOUBLE_EQ(d.reachOutwardMm[i], f.reachOutwardMm[i]);
    for (int j = 0; j < kJoints; ++j) {
      SCOPED_TRACE(j);
      EXPECT_DOUBLE_EQ(d.segmentMm[i][j], f.segmentMm[i][j]);
      EXPECT_DOUBLE_EQ(d.jointLimits[i][j].minDeg, f.jointLimits[i][j].minDeg);
      EXPECT_DOUBLE_EQ(d.jointLimits[i][j].maxDeg, f.jointLimits[i][j].maxDeg);
      EXPECT_DOUBLE_EQ(d.refPostureDeg[i][j], f.refPostureDeg[i][j]);
      EXPECT_DOUBLE_EQ(d.spreadOutDeg[i][j], f.spreadOutDeg[i][j]);
      EXPECT_DOUBLE_EQ(d.drawnInDeg[i][j], f.drawnInDeg[i][j]);
      EXPECT_DOUBLE_EQ(d.followB[i][j], f.followB[i][j]);
    }
    for (int k = 0; k < kFingers; ++k) {
      EXPECT_DOUBLE_EQ(d.spanComfortMm[i][k], f.spanComfortMm[i][k]) << k;
      EXPECT_DOUBLE_EQ(d.spanMaxMm[i][k], f.spanMaxMm[i][k]) << k;
    }
  }
  for (int i = 0; i < kFingers - 1; ++i) {
    EXPECT_DOUBLE_EQ(d.spreadLimitDeg[i], f.spreadLimitDeg[i]);
  }
  EXPECT_FALSE(checkHandModel(d));
}

TEST(HandDefault, CheckCatchesContradictionsInModelsBuiltInCode) {
  HandModel m = defaultHandModel();
  m.followB[2][1] = 1.5;
  EXPECT_TRUE(checkHandModel(m));
  m = defaultHandModel();
  m.jointLimits[1][2] = {110, 105};
  EXPECT_TRUE(checkHandModel(m));
  m = defaultHandModel();
  m.handLengthMm = 100;
  m.handBreadthMm = 120;
  ASSERT_TRUE(checkHandModel(m));
  EXPECT_NE(checkHandModel(m)->find("less than 'hand_length_mm'"), std::string::npos);
  m = defaultHandModel();
  m.spanComfortMm[0][3] = 120;  // both below thumb-middle's
  m.spanMaxMm[0][3] = 150;
  ASSERT_TRUE(checkHandModel(m));
  EXPECT_NE(checkHandModel(m)->find("thumb_middle"), std::string::npos);
}

// --- broken files ------------------------------------------------------------------------------

// Edits adult-medium.toml: in table `section` ("" = top level), the first line starting with
// `prefix` is replaced (or removed when `replacement` is null, or gets `insert` added after it).
struct Edit {
  const char* section;
  const char* prefix;
  const char* replacement;  // null: remove the line
  const char* insertAfter;  // non-null: keep the line and add this one after it
};

// Returns the edited text and the expected error line: the edited or inserted line, or for a
// removed line the header of its table (1 at the top level).
std::pair<std::string, int> applyEdit(const Edit& e) {
  std::istringstream in(test::readText(handFile("adult-medium")));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::size_t start = 0;
  int header = 1;
  if (*e.section) {
    const std::string h = "[" + std::string(e.section) + "]";
    while (start < lines.size() && lines[start] != h) ++start;
    EXPECT_LT(start, lines.size()) << "no table " << h;
    header = static_cast<int>(start) + 1;
  }
  std::size_t at = start;
  while (at < lines.size() && lines[at].rfind(e.prefix, 0) != 0) ++at;
  EXPECT_LT(at, lines.size()) << "no line " << e.prefix << " in [" << e.section << "]";
  int line = static_cast<int>(at) + 1;
  if (e.insertAfter) {
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at) + 1, e.insertAfter);
    line += 1;
  } else if (e.replacement) {
    lines[at] = e.replacement;
  } else {
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
    line = header;
  }
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return {text, line};
}

struct BrokenHand {
  const char* what;
  Edit edit;
  const char* expected;  // a fragment of the message
  int line = 0;          // the expected line when it is not the edited one
};

TEST(HandLoader, BrokenFilesAreRejectedAtTheirLine) {
  const BrokenHand cases[] = {
      {"missing field",
       {"index", "reach_outward_mm", nullptr, nullptr},
       "missing field 'reach_outward_mm' in [index]"},
      {"missing top-level field",
       {"", "hand_breadth_mm", nullptr, nullptr},
       "missing field 'hand_breadth_mm'"},
      {"missing table",
       {"", "[spread_limits_deg]", "[spread_limit_deg]", nullptr},
       "missing field 'spread_limits_deg'",
       1},
      {"field out of range",
       {"ring", "follow_b", "follow_b = [0.8, 1.5, 0.6, 0.6]", nullptr},
       "'ring.follow_b[1]' must be between 0 and 1, got 1.5"},
      {"negative reach",
       {"thumb", "reach_inward_mm", "reach_inward_mm = -80", nullptr},
       "'thumb.reach_inward_mm' must be between 0 and 300, got -80"},
      {"min above max",
       {"index", "limit_min_deg", "limit_min_deg = [-15, -20, 110, 0]", nullptr},
       "index PIP: the minimum 110 must be below the maximum 105"},
      {"posture outside the limits",
       {"middle", "reference_deg", "reference_deg = [0, 30, 45, 75]", nullptr},
       "'middle.reference_deg[3]' (DIP) = 75 is outside the joint range 0 .. 70"},
      {"drawn in spreads more than spread out",
       {"ring", "drawn_in_deg", "drawn_in_deg = [12, 50, 70, 47]", nullptr},
       "spreads less"},
      {"span not monotone",
       {"spans_mm", "thumb_ring", "thumb_ring    = [ 150.0, 160.0 ]", nullptr},
       "'spans_mm.thumb_ring' maximum 160 is less than thumb_middle's 170.4"},
      {"comfort above max",
       {"spans_mm", "index_ring", "index_ring = [95.0, 89.0]", nullptr},
       "comfortable 95 is more than the maximum 89"},
      {"span below the reference posture",
       {"spans_mm", "middle_ring", "middle_ring = [10.0, 43.3]", nullptr},
       "less than the reference posture's distance"},
      {"offsets out of order",
       {"ring", "ref_offset_mm", "ref_offset_mm = -30", nullptr},
       "must be greater than the middle's"},
      {"wrong type",
       {"", "hand_length_mm", "hand_length_mm = \"181\"", nullptr},
       "'hand_length_mm' must be a number, not a string"},
      {"wrong array length",
       {"little", "spread_out_deg", "spread_out_deg = [18, 5, 12]", nullptr},
       "'little.spread_out_deg' must have 4 numbers, got 3"},
      {"thumb segments need three",
       {"thumb", "follow_b", nullptr, "segments_mm = [45, 35, 0, 28]"},
       "'thumb.segments_mm' must have 3 numbers"},
      {"unknown key",
       {"middle", "follow_b", nullptr, "colour = 3"},
       "unknown key 'colour' in [middle]"},
      {"unknown table", {"spans_mm", "ring_little", nullptr, "[extra]"}, "unknown key 'extra'"},
      {"syntax error", {"", "hand_length_mm", "hand_length_mm = 181 mm", nullptr}, "TOML syntax"},
      {"duplicate key",
       {"index", "reach_inward_mm", nullptr, "reach_inward_mm = 20"},
       "TOML syntax"},
  };
  for (const BrokenHand& c : cases) {
    SCOPED_TRACE(c.what);
    auto [text, line] = applyEdit(c.edit);
    if (c.line) line = c.line;
    auto m = parseHandModel(text, "my-hand.toml");
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error().file, "my-hand.toml");
    ASSERT_TRUE(m.error().line) << m.error().toString();
    EXPECT_EQ(*m.error().line, line) << m.error().toString();
    EXPECT_NE(m.error().message.find(c.expected), std::string::npos) << m.error().toString();
  }
}

TEST(HandLoader, MeasuredSegmentsAndKnucklesReplaceTheDerivedOnes) {
  const auto [text, line] = applyEdit(
      {"thumb", "follow_b", nullptr, "segments_mm = [50, 40, 30]\nknuckle_lateral_mm = 36"});
  (void)line;
  auto m = parseHandModel(text, "my-hand.toml");
  ASSERT_TRUE(m) << m.error().toString();
  EXPECT_EQ(m->segmentMm[0][0], 50.0);
  EXPECT_EQ(m->segmentMm[0][1], 40.0);
  EXPECT_EQ(m->segmentMm[0][2], 0.0);
  EXPECT_EQ(m->segmentMm[0][3], 30.0);
  EXPECT_EQ(m->knuckleLateralMm[0], 36.0);
  EXPECT_EQ(m->segmentMm[1][1], defaultHandModel().segmentMm[1][1]);  // others stay derived
}

TEST(HandLoader, MissingFileNamesThePath) {
  auto m = loadHandModel(handFile("no-such-hand"));
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().file.find("no-such-hand.toml"), std::string::npos);
  EXPECT_NE(m.error().message.find("no such file"), std::string::npos);
}

// The least distance within a chord between two fingers with others between them: the widths of
// the fingers between, at the middle phalanx, and half of each of the two (medium hand: radii 8,
// 8, 8 and 7 mm for fingers 2-5). None for neighbours or with the thumb; a smaller hand's is less.
TEST(HandModel, ChordFingersWithOthersBetweenThemNeedTheirRoom) {
  const HandModel& m = defaultHandModel();
  EXPECT_NEAR(m.chordMinSpanMm[1][3], 8.0 + 16.0 + 8.0, 0.2);          // index-ring
  EXPECT_NEAR(m.chordMinSpanMm[1][4], 8.0 + 16.0 + 16.0 + 7.0, 0.2);   // index-little
  EXPECT_NEAR(m.chordMinSpanMm[2][4], 8.0 + 16.0 + 7.0, 0.2);          // middle-little
  // The thumb slips under the index finger: the fingers beyond it count.
  EXPECT_NEAR(m.chordMinSpanMm[0][3], 9.0 + 16.0 + 8.0, 0.2);          // thumb-ring
  EXPECT_NEAR(m.chordMinSpanMm[0][4], 9.0 + 16.0 + 16.0 + 7.0, 0.2);   // thumb-little
  EXPECT_EQ(m.chordMinSpanMm[0][1], 0.0);
  EXPECT_EQ(m.chordMinSpanMm[0][2], 0.0);
  for (int a = 0; a < kFingers; ++a) {
    if (a + 1 < kFingers) {
      EXPECT_EQ(m.chordMinSpanMm[a][a + 1], 0.0);
    }
  }
  const auto child = loadHandModel(handFile("child-8"));
  ASSERT_TRUE(child) << child.error().toString();
  EXPECT_LT(child->chordMinSpanMm[1][4], m.chordMinSpanMm[1][4] - 5.0);
  EXPECT_GT(child->chordMinSpanMm[1][4], 30.0);
  // The shipped file gives the same as the built-in default.
  const auto medium = loadHandModel(handFile("adult-medium"));
  ASSERT_TRUE(medium) << medium.error().toString();
  EXPECT_EQ(medium->chordMinSpanMm, m.chordMinSpanMm);
}

}  // namespace
}  // namespace kenban
