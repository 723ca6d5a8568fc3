// Sections: reference fractions and derived dimensions, the built-in default (adult medium),
// checks, TOML parser and loader.
#include "hand/hand_model.h"

#include <cassert>
#include <cmath>
#include <vector>

#include "config/toml_util.h"
#include "hand/kinematics.h"

namespace kenban {

// --- reference fractions and derived dimensions ---------------------------------------

namespace {

// Buchholz, Armstrong & Goldstein 1992: segment length / hand length (metacarpal, proximal,
// middle, distal; the thumb has no middle phalanx).
constexpr double kSegmentFraction[kFingers][kJoints] = {{0.251, 0.196, 0.0, 0.158},
                                                        {0.374, 0.265, 0.143, 0.097},
                                                        {0.373, 0.277, 0.170, 0.108},
                                                        {0.336, 0.259, 0.165, 0.107},
                                                        {0.295, 0.206, 0.117, 0.093}};
// Knuckle (thumb: base) offset from the middle finger's line / hand breadth, toward the thumb.
// Twice the commonly quoted fractions (0.196, 0.126, 0, -0.129, -0.223): those put neighbouring
// knuckle centres 10 mm apart, less than a finger is wide, so that the fingers would overlap;
// these put them about 20 mm apart across an 80 mm hand, as on a real one.
constexpr double kKnuckleFraction[kFingers] = {0.392, 0.252, 0.0, -0.258, -0.446};

constexpr const char* kFingerKeys[kFingers] = {"thumb", "index", "middle", "ring", "little"};
constexpr const char* kSpreadKeys[kFingers - 1] = {"thumb_index", "index_middle", "middle_ring",
                                                   "ring_little"};
constexpr const char* kJointNames[2][kJoints] = {{"CMC spread", "CMC flexion", "MCP", "IP"},
                                                 {"spread", "MCP", "PIP", "DIP"}};

// Sane bounds for any hand, child to very large adult (lengths mm, angles degrees).
const Bounds kHandLengthBounds = Bounds::closed(60.0, 300.0);
const Bounds kHandBreadthBounds = Bounds::closed(25.0, 150.0);
const Bounds kSegmentBounds = Bounds::positive(200.0);
const Bounds kKnuckleBounds = Bounds::closed(-100.0, 100.0);
const Bounds kOffsetBounds = Bounds::closed(-300.0, 300.0);
const Bounds kReachBounds = Bounds::nonNegative(300.0);
const Bounds kAngleBounds = Bounds::closed(-90.0, 180.0);
const Bounds kSpreadLimitBounds = Bounds::positive(179.0);
const Bounds kSpanBounds = Bounds::positive(500.0);
const Bounds kFollowBounds = Bounds::closed(0.0, 1.0);

// The thumb's file lists 3 segments (no middle phalanx): file index -> joint index.
constexpr int kThumbSegmentJoint[3] = {0, 1, 3};

std::string spanKey(int a, int b) { return std::string(kFingerKeys[a]) + "_" + kFingerKeys[b]; }

}  // namespace

const char* fingerKey(int fingerIndex) {
  assert(fingerIndex >= 0 && fingerIndex < kFingers);
  return kFingerKeys[fingerIndex];
}

FingerJoints segmentLengthsFromHandLength(double handLengthMm) {
  FingerJoints s{};
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) s[f][j] = kSegmentFraction[f][j] * handLengthMm;
  }
  return s;
}

std::array<double, kFingers> knuckleOffsetsFromHandBreadth(double handBreadthMm) {
  std::array<double, kFingers> k{};
  for (int f = 0; f < kFingers; ++f) k[f] = kKnuckleFraction[f] * handBreadthMm;
  return k;
}

// --- the built-in default (adult medium) -----------------------------------------------
// The same figures as config/hands/adult-medium.toml, whose comments explain them; a test
// compares the two field by field.

namespace {

void setSpan(HandModel& m, int a, int b, double comfortMm, double maxMm) {
  m.spanComfortMm[a][b] = comfortMm;
  m.spanMaxMm[a][b] = maxMm;
}

HandModel makeAdultMedium() {
  HandModel m;
  m.name = "adult-medium";
  m.handLengthMm = 181.0;
  m.handBreadthMm = 80.0;
  m.segmentMm = segmentLengthsFromHandLength(m.handLengthMm);
  m.knuckleLateralMm = knuckleOffsetsFromHandBreadth(m.handBreadthMm);

  const FingerJoints limitMin = {{{-30, -25, -10, -15},
                                  {-15, -20, 0, 0},
                                  {-15, -20, 0, 0},
                                  {-15, -20, 0, 0},
                                  {-15, -20, 0, 0}}};
  const FingerJoints limitMax = {{{75, 35, 80, 80},
                                  {20, 90, 105, 70},
                                  {15, 90, 105, 70},
                                  {15, 90, 105, 70},
                                  {20, 90, 105, 70}}};
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) m.jointLimits[f][j] = {limitMin[f][j], limitMax[f][j]};
  }
  m.refPostureDeg = {
      {{15.27, 10, 15, 10}, {-6.48, 30, 45, 30}, {0, 30, 45, 30}, {-5.16, 30, 45, 30}, {-9.65, 20, 42, 28}}};
  m.spreadOutDeg = {
      {{50, 0, 5, 0}, {15, 10, 15, 10}, {0, 10, 15, 10}, {10, 10, 15, 10}, {18, 5, 12, 8}}};
  m.drawnInDeg = {
      {{5, 25, 35, 25}, {-9.48, 50, 70, 47}, {0, 50, 70, 47}, {-8.16, 50, 70, 47}, {-12.65, 45, 66, 44}}};
  m.followB = {{{0.3, 0.2, 0.2, 0.2},
                {0.6, 0.4, 0.4, 0.4},
                {0.7, 0.5, 0.5, 0.5},
                {0.8, 0.6, 0.6, 0.6},
                {0.7, 0.5, 0.5, 0.5}}};

  m.refOffsetMm = {-49.7, -23.2, 0.0, 22.5, 42.7};
  m.reachInwardMm = {80.0, 38.9, 25.5, 16.2, 7.0};
  m.reachOutwardMm = {40.0, 13.5, 26.2, 33.5, 37.7};
  m.spreadLimitDeg = {53, 17, 14, 32};

  setSpan(m, 0, 1, 113.6, 142.0);
  setSpan(m, 0, 2, 142.0, 170.4);
  setSpan(m, 0, 3, 170.4, 198.8);
  setSpan(m, 0, 4, 184.6, 213.0);
  setSpan(m, 1, 2, 42.6, 71.0);
  setSpan(m, 1, 3, 71.0, 99.4);
  setSpan(m, 1, 4, 113.6, 142.0);
  setSpan(m, 2, 3, 28.4, 56.8);
  setSpan(m, 2, 4, 71.0, 99.4);
  setSpan(m, 3, 4, 42.6, 71.0);
  return m;
}

}  // namespace

HandModel withChordMinSpans(HandModel m) {
  HandPose p;
  p.jointDeg = m.refPostureDeg;
  const HandGeometry g = forwardKinematics(m, Hand::Right, p);
  for (int a = 0; a < kFingers; ++a) {
    for (int b = 0; b < kFingers; ++b) {
      double w = 0.0;
      if (a >= 1 && b >= a + 2) {
        w = g.fingers[a].radiusMm[1] + g.fingers[b].radiusMm[1];
        for (int k = a + 1; k < b; ++k) w += 2.0 * g.fingers[k].radiusMm[1];
      } else if (a == 0 && b >= 3) {
        // The thumb slips under the index finger, not under the fingers beyond it.
        w = g.fingers[0].radiusMm[1] + g.fingers[b].radiusMm[1];
        for (int k = 2; k < b; ++k) w += 2.0 * g.fingers[k].radiusMm[1];
      }
      m.chordMinSpanMm[a][b] = w;
    }
  }
  return m;
}

const HandModel& defaultHandModel() {
  static const HandModel kModel = [] {
    HandModel m = withChordMinSpans(makeAdultMedium());
    assert(!checkHandModel(m) && "the built-in hand model breaks its own rules");
    return m;
  }();
  return kModel;
}

// --- checks -------------------------------------------------------------------------------

namespace {

// Where a problem is: the table ("" top level), the key, an element of an array; the parser
// turns it into a line.
struct Problem {
  std::string section;
  std::string key;
  std::optional<std::size_t> index;
  std::string message;
};

std::string field(const std::string& section, const std::string& key,
                  std::optional<std::size_t> index = std::nullopt) {
  std::string s = section.empty() ? key : section + "." + key;
  if (index) s += "[" + std::to_string(*index) + "]";
  return "'" + s + "'";
}

std::optional<Problem> outOfBounds(const std::string& section, const std::string& key,
                                   std::optional<std::size_t> index, double v, Bounds b) {
  if (b.contains(v)) return std::nullopt;
  return Problem{
      section, key, index,
      field(section, key, index) + " must be " + b.describe() + ", got " + formatNumber(v)};
}

std::optional<Problem> checkFinger(const HandModel& m, int f) {
  const std::string s = kFingerKeys[f];
  const auto& names = kJointNames[f == 0 ? 0 : 1];
  // Segments (the thumb's middle entry must stay 0: it has no middle phalanx).
  for (int j = 0; j < kJoints; ++j) {
    const double v = m.segmentMm[f][j];
    if (f == 0 && j == 2) {
      if (v != 0.0)
        return Problem{s, "segments_mm", std::nullopt,
                       "the thumb has no middle phalanx; its segment must be 0"};
      continue;
    }
    std::size_t fileIndex = static_cast<std::size_t>(j);
    if (f == 0) fileIndex = j == 3 ? 2 : static_cast<std::size_t>(j);
    if (auto p = outOfBounds(s, "segments_mm", fileIndex, v, kSegmentBounds)) return p;
  }
  if (auto p = outOfBounds(s, "knuckle_lateral_mm", {}, m.knuckleLateralMm[f], kKnuckleBounds))
    return p;
  if (auto p = outOfBounds(s, "ref_offset_mm", {}, m.refOffsetMm[f], kOffsetBounds)) return p;
  if (auto p = outOfBounds(s, "reach_inward_mm", {}, m.reachInwardMm[f], kReachBounds)) return p;
  if (auto p = outOfBounds(s, "reach_outward_mm", {}, m.reachOutwardMm[f], kReachBounds)) return p;

  for (int j = 0; j < kJoints; ++j) {
    const auto idx = static_cast<std::size_t>(j);
    const JointRange& r = m.jointLimits[f][j];
    if (auto p = outOfBounds(s, "limit_min_deg", idx, r.minDeg, kAngleBounds)) return p;
    if (auto p = outOfBounds(s, "limit_max_deg", idx, r.maxDeg, kAngleBounds)) return p;
    if (!(r.minDeg < r.maxDeg)) {
      return Problem{s, "limit_min_deg", idx,
                     s + " " + names[j] + ": the minimum " + formatNumber(r.minDeg) +
                         " must be below the maximum " + formatNumber(r.maxDeg)};
    }
    const std::pair<const char*, double> postures[] = {{"reference_deg", m.refPostureDeg[f][j]},
                                                       {"spread_out_deg", m.spreadOutDeg[f][j]},
                                                       {"drawn_in_deg", m.drawnInDeg[f][j]}};
    for (const auto& [key, v] : postures) {
      if (!(v >= r.minDeg && v <= r.maxDeg)) {
        return Problem{s, key, idx,
                       field(s, key, idx) + " (" + names[j] + ") = " + formatNumber(v) +
                           " is outside the joint range " + formatNumber(r.minDeg) + " .. " +
                           formatNumber(r.maxDeg)};
      }
    }
    if (auto p = outOfBounds(s, "follow_b", idx, m.followB[f][j], kFollowBounds)) return p;
  }
  if (m.spreadOutDeg[f][0] < m.drawnInDeg[f][0]) {
    return Problem{s, "drawn_in_deg", std::size_t{0},
                   s + ": the spread-out posture spreads less (" +
                       formatNumber(m.spreadOutDeg[f][0]) + ") than the drawn-in one (" +
                       formatNumber(m.drawnInDeg[f][0]) + ")"};
  }
  return std::nullopt;
}

std::optional<Problem> validate(const HandModel& m) {
  if (m.name.empty()) return Problem{"", "name", {}, "'name' must not be empty"};
  if (auto p = outOfBounds("", "hand_length_mm", {}, m.handLengthMm, kHandLengthBounds)) return p;
  if (auto p = outOfBounds("", "hand_breadth_mm", {}, m.handBreadthMm, kHandBreadthBounds))
    return p;
  if (m.handBreadthMm >= m.handLengthMm) {
    return Problem{
        "", "hand_breadth_mm", {}, "'hand_breadth_mm' must be less than 'hand_length_mm'"};
  }
  for (int f = 0; f < kFingers; ++f) {
    if (auto p = checkFinger(m, f)) return p;
  }
  // Orders across the fingers: knuckles from the thumb side outward, tips likewise.
  if (m.knuckleLateralMm[2] != 0.0) {
    return Problem{"middle",
                   "knuckle_lateral_mm",
                   {},
                   "'middle.knuckle_lateral_mm' must be 0: offsets are measured from the middle "
                   "finger's line"};
  }
  for (int f = 1; f < kFingers; ++f) {
    if (!(m.knuckleLateralMm[f] < m.knuckleLateralMm[f - 1])) {
      return Problem{kFingerKeys[f],
                     "knuckle_lateral_mm",
                     {},
                     std::string("the ") + kFingerKeys[f] +
                         " knuckle must lie further from the thumb than the " + kFingerKeys[f - 1] +
                         " knuckle"};
    }
    if (!(m.refOffsetMm[f] > m.refOffsetMm[f - 1])) {
      return Problem{kFingerKeys[f],
                     "ref_offset_mm",
                     {},
                     field(kFingerKeys[f], "ref_offset_mm") + " (" +
                         formatNumber(m.refOffsetMm[f]) + ") must be greater than the " +
                         kFingerKeys[f - 1] + "'s (" + formatNumber(m.refOffsetMm[f - 1]) + ")"};
    }
  }
  for (int i = 0; i < kFingers - 1; ++i) {
    if (auto p = outOfBounds("spread_limits_deg", kSpreadKeys[i], {}, m.spreadLimitDeg[i],
                             kSpreadLimitBounds))
      return p;
  }
  // Spans, in the file's order (thumb_index, thumb_middle, ...).
  for (int a = 0; a < kFingers; ++a) {
    for (int b = a + 1; b < kFingers; ++b) {
      const std::string key = spanKey(a, b);
      const double comfort = m.spanComfortMm[a][b];
      const double max = m.spanMaxMm[a][b];
      if (auto p = outOfBounds("spans_mm", key, 0, comfort, kSpanBounds)) return p;
      if (auto p = outOfBounds("spans_mm", key, 1, max, kSpanBounds)) return p;
      if (comfort > max) {
        return Problem{"spans_mm", key, 0,
                       "'spans_mm." + key + "': comfortable " + formatNumber(comfort) +
                           " is more than the maximum " + formatNumber(max)};
      }
      const double refDistance = m.refOffsetMm[b] - m.refOffsetMm[a];
      if (comfort < refDistance) {
        return Problem{"spans_mm", key, 0,
                       "'spans_mm." + key + "': comfortable " + formatNumber(comfort) +
                           " is less than the reference posture's distance " +
                           formatNumber(refDistance)};
      }
      // A wider pair of fingers spans at least as much as every pair inside it.
      for (int c = a + 1; c < b; ++c) {
        const std::pair<int, int> inner[] = {{a, c}, {c, b}};
        for (const auto& [x, y] : inner) {
          const std::pair<double, double> cm[] = {{comfort, m.spanComfortMm[x][y]},
                                                  {max, m.spanMaxMm[x][y]}};
          for (std::size_t k = 0; k < 2; ++k) {
            if (cm[k].first < cm[k].second) {
              return Problem{"spans_mm", key, k,
                             "'spans_mm." + key + "' " + (k == 0 ? "comfortable" : "maximum") +
                                 " " + formatNumber(cm[k].first) + " is less than " +
                                 spanKey(x, y) + "'s " + formatNumber(cm[k].second) +
                                 ": a pair of fingers must span at least as much as a pair "
                                 "between them"};
            }
          }
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> checkHandModel(const HandModel& hand) {
  if (auto p = validate(hand)) return std::move(p->message);
  return std::nullopt;
}

// --- TOML parser and loader ----------------------------------------------------------------

namespace {

void readJoints(TomlTable& t, const char* key, Bounds bounds, int f, FingerJoints& out) {
  const std::vector<double> v = t.numbers(key, kJoints, bounds);
  for (int j = 0; j < kJoints; ++j) out[f][j] = v[static_cast<std::size_t>(j)];
}

}  // namespace

Result<HandModel> parseHandModel(std::string_view text, const std::string& name) {
  auto doc = parseToml(text, name);
  if (!doc) return doc.error();
  TomlReader reader(name);
  TomlTable top = TomlTable::root(reader, *doc);
  // Tables by section name, to put a problem found after reading on its line.
  std::vector<std::pair<std::string, TomlTable>> tables;

  HandModel m;
  m.name = top.string("name");
  m.handLengthMm = top.number("hand_length_mm", kHandLengthBounds);
  m.handBreadthMm = top.number("hand_breadth_mm", kHandBreadthBounds);
  m.segmentMm = segmentLengthsFromHandLength(m.handLengthMm);
  m.knuckleLateralMm = knuckleOffsetsFromHandBreadth(m.handBreadthMm);

  for (int f = 0; f < kFingers; ++f) {
    TomlTable t = top.table(kFingerKeys[f]);
    m.refOffsetMm[f] = t.number("ref_offset_mm", kOffsetBounds);
    m.reachInwardMm[f] = t.number("reach_inward_mm", kReachBounds);
    m.reachOutwardMm[f] = t.number("reach_outward_mm", kReachBounds);
    FingerJoints lo{}, hi{};
    readJoints(t, "limit_min_deg", kAngleBounds, f, lo);
    readJoints(t, "limit_max_deg", kAngleBounds, f, hi);
    for (int j = 0; j < kJoints; ++j) m.jointLimits[f][j] = {lo[f][j], hi[f][j]};
    readJoints(t, "reference_deg", kAngleBounds, f, m.refPostureDeg);
    readJoints(t, "spread_out_deg", kAngleBounds, f, m.spreadOutDeg);
    readJoints(t, "drawn_in_deg", kAngleBounds, f, m.drawnInDeg);
    readJoints(t, "follow_b", kFollowBounds, f, m.followB);
    // Measured lengths and knuckle offsets may replace the derived ones.
    if (f == 0) {
      if (auto v = t.optionalNumbers("segments_mm", 3, kSegmentBounds)) {
        for (std::size_t i = 0; i < 3; ++i) m.segmentMm[0][kThumbSegmentJoint[i]] = (*v)[i];
      }
    } else if (auto v = t.optionalNumbers("segments_mm", kJoints, kSegmentBounds)) {
      for (int j = 0; j < kJoints; ++j) m.segmentMm[f][j] = (*v)[static_cast<std::size_t>(j)];
    }
    m.knuckleLateralMm[f] = t.numberOr("knuckle_lateral_mm", m.knuckleLateralMm[f], kKnuckleBounds);
    t.rejectUnknownKeys();
    tables.emplace_back(kFingerKeys[f], t);
  }

  TomlTable spread = top.table("spread_limits_deg");
  for (int i = 0; i < kFingers - 1; ++i) {
    m.spreadLimitDeg[i] = spread.number(kSpreadKeys[i], kSpreadLimitBounds);
  }
  spread.rejectUnknownKeys();
  tables.emplace_back("spread_limits_deg", spread);

  TomlTable spans = top.table("spans_mm");
  for (int a = 0; a < kFingers; ++a) {
    for (int b = a + 1; b < kFingers; ++b) {
      const std::vector<double> v = spans.numbers(spanKey(a, b), 2, kSpanBounds);
      m.spanComfortMm[a][b] = v[0];
      m.spanMaxMm[a][b] = v[1];
    }
  }
  spans.rejectUnknownKeys();
  tables.emplace_back("spans_mm", spans);

  top.rejectUnknownKeys();
  if (!reader.ok()) return reader.error();

  if (auto p = validate(m)) {
    TomlTable* at = &top;
    for (auto& [section, t] : tables) {
      if (section == p->section) at = &t;
    }
    at->fail(p->key, std::move(p->message), p->index);
    return reader.error();
  }
  return withChordMinSpans(std::move(m));
}

Result<HandModel> loadHandModel(const std::filesystem::path& path) {
  auto text = readTextFile(path);
  if (!text) return text.error();
  return parseHandModel(*text, path.string());
}

}  // namespace kenban
