// Sections: text helpers, one measure of one part, repeats, the tempo map, the piece, files.
#include "midi_io/musicxml.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <type_traits>
#include <vector>

#include <pugixml.hpp>

#include "midi_io/mxl_archive.h"
#include "music/pitch.h"

namespace kenban::midi {

namespace {

constexpr double kGraceQuarters = 0.125;    // a grace note sounds for a thirty-second note
constexpr std::size_t kMaxPlayedMeasures = 100000;  // repeats of a corrupt file stay bounded
constexpr int kMaxRepeatTimes = 16;
constexpr double kMaxDurationQuarters = 10000.0;  // one note, rest, backup or forward
constexpr double kMaxScoreQuarters = 1e6;         // the whole score played out (over five days at 120)

// --- text helpers ----------------------------------------------------------------------------
std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// The whole of `s` (spaces around it and a leading '+' allowed) as a finite T, else nullopt.
template <class T>
std::optional<T> parseAs(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  T v{};
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  return v;
}
std::optional<double> parseNumber(std::string_view s) { return parseAs<double>(s); }
std::optional<int> parseInt(std::string_view s) { return parseAs<int>(s); }

// MusicXML's dynamics are a percentage of forte, which is MIDI velocity 90.
int velocityOfDynamics(double percent) { return std::clamp(static_cast<int>(std::lround(percent * 0.9)), 1, 127); }

// Thrown inside the reader only; readMusicXml turns it into a LoadError.
struct XmlProblem {
  std::int64_t line;
  std::string message;
};

// Maps pugixml's byte offsets to 1-based lines.
class Lines {
 public:
  explicit Lines(std::string_view text) {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts_.push_back(static_cast<std::ptrdiff_t>(i + 1));
    }
  }
  std::int64_t at(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return static_cast<std::int64_t>(std::upper_bound(starts_.begin(), starts_.end(), offset) - starts_.begin()) + 1;
  }
  std::int64_t of(const pugi::xml_node& n) const { return at(n.offset_debug()); }

 private:
  std::vector<std::ptrdiff_t> starts_;
};

// --- one measure of one part -------------------------------------------------------------------
struct RawNote {
  double posQ = 0.0;   // quarters from the measure's start (grace notes may lie before it)
  double durQ = 0.0;
  int pitch = 60;
  int staff = 1;
  bool tieStart = false;
  bool tieStop = false;
  int finger = 0;
  int fingerEnd = 0;
  int velocity = 64;
  int arpeggiate = 0;  // a rolled chord's note (<arpeggiate>): +1 rolled upward, -1 downward
  std::string spelling;
};

// A rolled chord's notes follow each other this far apart, from the bottom (or from the top,
// rolled downward), and are held together to the chord's end.
constexpr double kRollStepSec = 0.04;

// What a measure says of the score's form: its repeats, endings and time signature.
struct BarForm {
  std::optional<std::pair<int, int>> timeSig;  // set here
  bool forwardRepeat = false;
  bool backwardRepeat = false;
  int repeatTimes = 2;
  std::vector<int> endingStart;  // the passes this measure's ending is played on; empty = no ending starts
  bool endingStop = false;       // an ending ends at this measure
  // Jumps (<sound> attributes): the segno and the coda a jump goes to; D.C. and D.S. at the end of
  // this measure; after such a jump, Fine ends the piece here and To Coda goes on at the coda.
  bool segno = false, coda = false, daCapo = false, dalSegno = false, fine = false, toCoda = false;
};

struct Measure {
  std::vector<RawNote> notes;
  std::vector<std::pair<double, double>> tempos;  // (position in quarters, quarters a minute)
  std::vector<std::pair<double, int>> pedals;     // (position in quarters, CC 64 value)
  double lengthQ = 0.0;                           // the furthest the music in it reaches
  BarForm form;
};

// Where the reading of one measure stands: the time, the last note's start for <chord/>, and the
// grace notes waiting for the note they lead to.
struct MeasureCursor {
  double q = 0.0;             // quarters from the measure start
  double lastStart = 0.0;     // the start of the last note, for <chord/>
  double lastDelay = 0.0;     // how far grace notes put that note after its beat
  double chordShorten = 1.0;  // the staccato of the chord being read
  std::vector<std::size_t> graces;  // indices into Measure::notes
  std::vector<bool> graceNewSlot;   // whether each starts a new slot (not a grace chord)
};

struct PartState {
  double divisions = 0.0;  // per quarter; 0 = not yet given
  int velocity = 64;
  int staves = 1;
};

std::vector<int> parseEndingNumbers(std::string_view s) {
  std::vector<int> out;
  std::string cur;
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      cur += c;
    } else if (!cur.empty()) {
      if (auto v = parseInt(cur)) out.push_back(*v);
      cur.clear();
    }
  }
  if (auto v = parseInt(cur); !cur.empty() && v) out.push_back(*v);
  return out;
}

class MeasureReader {
 public:
  MeasureReader(const Lines& lines, const std::string& name, std::vector<std::string>& warnings)
      : lines_(lines), name_(name), warnings_(warnings) {}

  Measure read(const pugi::xml_node& content, PartState& st) {
    Measure m;
    MeasureCursor c;
    for (pugi::xml_node e : content.children()) {
      const std::string_view tag = e.name();
      if (tag == "attributes") {
        readAttributes(e, st, m);
      } else if (tag == "backup" || tag == "forward") {
        const double d = duration(e, st);
        c.q += tag == "backup" ? -d : d;
        if (c.q < -1e-9) {
          warn(e, "<backup> goes back past the start of the measure; it stops there");
          c.q = 0.0;
        }
      } else if (tag == "note") {
        readNote(e, st, m, c);
      } else if (tag == "direction") {
        readDirection(e, c.q, st, m);
      } else if (tag == "sound") {
        readSound(e, c.q, st, m);
      } else if (tag == "barline") {
        readBarline(e, m.form);
      }
      m.lengthQ = std::max(m.lengthQ, c.q);
    }
    if (!c.graces.empty()) placeGraces(m, c, 0.0);
    return m;
  }

 private:
  void warn(const pugi::xml_node& n, const std::string& what) {
    if (warnings_.size() < 100) warnings_.push_back(name_ + ":" + std::to_string(lines_.of(n)) + ": " + what);
  }
  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& what) { throw XmlProblem{lines_.of(n), what}; }

  // Places the waiting grace notes on the beat at c.q, each slot a thirty-second note (at most
  // half the principal's `principalQ` between them); returns how far they put the principal after.
  static double placeGraces(Measure& m, MeasureCursor& c, double principalQ) {
    int slots = 0;
    for (bool b : c.graceNewSlot) slots += b ? 1 : 0;
    const double each = principalQ > 0 ? std::min(kGraceQuarters, principalQ / (2.0 * slots)) : kGraceQuarters;
    int slot = -1;
    for (std::size_t k = 0; k < c.graces.size(); ++k) {
      if (c.graceNewSlot[k]) ++slot;
      m.notes[c.graces[k]].posQ = c.q + slot * each;
      m.notes[c.graces[k]].durQ = each;
    }
    c.graces.clear();
    c.graceNewSlot.clear();
    return slots * each;
  }

  double duration(const pugi::xml_node& holder, const PartState& st) {
    const pugi::xml_node d = holder.child("duration");
    if (!d) fail(holder, "<" + std::string(holder.name()) + "> without a <duration>");
    const std::optional<double> v = parseNumber(d.child_value());
    if (!v || *v < 0) fail(d, "<duration> '" + std::string(trim(d.child_value())) + "' is not a length");
    if (st.divisions <= 0) fail(d, "a <duration> before any <divisions>");
    const double q = *v / st.divisions;
    if (!(q <= kMaxDurationQuarters)) fail(d, "<duration> " + std::string(trim(d.child_value())) + " is longer than " +
                                               std::to_string(static_cast<int>(kMaxDurationQuarters)) + " quarters");
    return q;
  }

  void readAttributes(const pugi::xml_node& a, PartState& st, Measure& m) {
    if (pugi::xml_node d = a.child("divisions")) {
      const std::optional<double> v = parseNumber(d.child_value());
      if (!v || *v <= 0) fail(d, "<divisions> '" + std::string(trim(d.child_value())) + "' is not a positive number");
      st.divisions = *v;
    }
    if (pugi::xml_node s = a.child("staves")) {
      const std::optional<int> v = parseInt(s.child_value());
      if (!v || *v < 1) fail(s, "<staves> '" + std::string(trim(s.child_value())) + "' is not a count");
      st.staves = std::max(st.staves, *v);
    }
    if (pugi::xml_node t = a.child("time"); t && t.child("beats")) {
      int beats = 0;  // "3+2" is five beats
      const std::string_view written = t.child_value("beats");
      for (std::size_t from = 0; from <= written.size();) {
        const std::size_t plus = std::min(written.find('+', from), written.size());
        const std::optional<int> v = parseInt(written.substr(from, plus - from));
        if (!v || *v <= 0 || *v > 1000) fail(t, "<beats> '" + std::string(trim(written)) + "' is not a number of beats");
        beats += *v;
        from = plus + 1;
      }
      const std::optional<int> type = parseInt(t.child_value("beat-type"));
      if (!type || *type <= 0 || *type > 64 || (*type & (*type - 1)) != 0) {
        fail(t, "<beat-type> '" + std::string(trim(t.child_value("beat-type"))) + "' is not a power of two up to 64");
      }
      m.form.timeSig = std::make_pair(beats, *type);
    }
  }

  void readNote(const pugi::xml_node& n, PartState& st, Measure& m, MeasureCursor& c) {
    const bool grace = static_cast<bool>(n.child("grace"));
    const bool chord = static_cast<bool>(n.child("chord"));
    const bool cue = static_cast<bool>(n.child("cue"));
    double d = 0.0;
    double start = c.q;
    if (!grace) {
      d = duration(n, st);
      if (chord) {
        start = c.lastStart;
        d = std::max(0.0, d - c.lastDelay);
      } else {
        c.lastDelay = c.graces.empty() ? 0.0 : placeGraces(m, c, d);
        c.lastStart = start = c.q + c.lastDelay;
        c.q += d;
        d -= c.lastDelay;
      }
    }
    if (cue || n.child("rest") || n.child("unpitched")) return;
    const pugi::xml_node p = n.child("pitch");
    if (!p) fail(n, "a <note> with no <pitch>, <rest> or <unpitched>");
    const std::string_view step = trim(p.child_value("step"));
    static constexpr int kStepSemis[7] = {9, 11, 0, 2, 4, 5, 7};  // A B C D E F G
    if (step.size() != 1 || step[0] < 'A' || step[0] > 'G') {
      fail(p, "<step> '" + std::string(step) + "' is not a letter A to G");
    }
    double alter = 0.0;
    if (pugi::xml_node al = p.child("alter")) {
      const std::optional<double> v = parseNumber(al.child_value());
      if (!v || std::abs(*v) > 3) fail(al, "<alter> '" + std::string(trim(al.child_value())) + "' is not -3 to 3");
      alter = *v;
      if (alter != std::round(alter)) warn(al, "a microtone is played as the nearest key");
    }
    const std::optional<int> octave = parseInt(p.child_value("octave"));
    if (!octave || *octave < -1 || *octave > 9) {
      fail(p, "<octave> '" + std::string(trim(p.child_value("octave"))) + "' is not -1 to 9");
    }
    const int alterSemis = static_cast<int>(std::lround(alter));
    const int pitch = (*octave + 1) * 12 + kStepSemis[step[0] - 'A'] + alterSemis;
    if (pitch < kMinMidiPitch || pitch > kMaxMidiPitch) fail(p, "the pitch lies outside MIDI 0 to 127");

    RawNote r;
    r.posQ = start;
    r.durQ = d;
    r.pitch = pitch;
    r.velocity = st.velocity;
    if (pugi::xml_attribute dyn = n.attribute("dynamics")) {
      if (const std::optional<double> v = parseNumber(dyn.value()); v && *v >= 0) {
        r.velocity = velocityOfDynamics(*v);
      }
    }
    if (std::abs(alterSemis) <= 2) {
      r.spelling = std::string(1, step[0]) + std::string(static_cast<std::size_t>(std::abs(alterSemis)), alterSemis > 0 ? '#' : 'b') +
                   std::to_string(*octave);
    }
    if (pugi::xml_node s = n.child("staff")) {
      const std::optional<int> v = parseInt(s.child_value());
      if (!v || *v < 1) fail(s, "<staff> '" + std::string(trim(s.child_value())) + "' is not a staff number");
      r.staff = *v;
    }
    // The sounding ties, or where a writer gives none, the notated ones.
    const auto ties = [&](auto nodes) {
      for (pugi::xml_node t : nodes) {
        const std::string_view type = t.attribute("type").value();
        r.tieStart |= type == "start";
        r.tieStop |= type == "stop";
      }
    };
    if (n.child("tie")) {
      ties(n.children("tie"));
    } else {
      ties(n.child("notations").children("tied"));
    }
    readFingering(n, r);
    if (pugi::xml_node a = n.child("notations").child("arpeggiate")) {
      r.arpeggiate = std::string_view(a.attribute("direction").value()) == "down" ? -1 : 1;
    }
    // Staccato shortens the note; a chord's notes share the marking of any of them.
    double shorten = 1.0;
    for (pugi::xml_node art : n.child("notations").children("articulations")) {
      if (art.child("staccatissimo")) shorten = 0.25;
      else if (art.child("staccato") || art.child("spiccato")) shorten = 0.5;
    }
    if (chord && shorten == 1.0) shorten = c.chordShorten;
    if (!grace && !chord) c.chordShorten = shorten;
    r.durQ *= shorten;
    m.notes.push_back(std::move(r));
    if (grace) {
      c.graces.push_back(m.notes.size() - 1);
      c.graceNewSlot.push_back(!chord || c.graces.size() == 1);
    }
  }

  void readFingering(const pugi::xml_node& n, RawNote& r) {
    for (pugi::xml_node tech : n.child("notations").children("technical")) {
      for (pugi::xml_node f : tech.children("fingering")) {
        const std::optional<int> v = parseInt(f.child_value());
        if (!v || *v < 1 || *v > 5) {
          warn(f, "fingering '" + std::string(trim(f.child_value())) + "' is not a finger 1 to 5; it is not used");
          continue;
        }
        const bool substitution = std::string_view(f.attribute("substitution").value()) == "yes";
        if (r.finger == 0) {
          r.finger = *v;
        } else if (substitution && r.fingerEnd == 0 && *v != r.finger) {
          r.fingerEnd = *v;
        }
      }
    }
  }

  void readDirection(const pugi::xml_node& d, double cursor, PartState& st, Measure& m) {
    for (pugi::xml_node dt : d.children("direction-type")) {
      if (dt.child("segno")) m.form.segno = true;  // (a coda sign marks both To Coda and the coda: <sound> tells)
      for (pugi::xml_node p : dt.children("pedal")) {
        const std::string_view type = p.attribute("type").value();
        if (type == "start" || type == "resume") m.pedals.emplace_back(cursor, 127);
        if (type == "stop" || type == "discontinue") m.pedals.emplace_back(cursor, 0);
        if (type == "change") {
          m.pedals.emplace_back(cursor, 0);
          m.pedals.emplace_back(cursor + 1e-3, 127);
        }
      }
    }
    if (pugi::xml_node s = d.child("sound")) readSound(s, cursor, st, m);
  }

  void readSound(const pugi::xml_node& s, double cursor, PartState& st, Measure& m) {
    BarForm& f = m.form;
    f.segno = f.segno || s.attribute("segno");
    f.coda = f.coda || s.attribute("coda");
    f.daCapo = f.daCapo || std::string_view(s.attribute("dacapo").value()) == "yes";
    f.dalSegno = f.dalSegno || s.attribute("dalsegno");
    f.fine = f.fine || s.attribute("fine");
    f.toCoda = f.toCoda || s.attribute("tocoda");
    if (pugi::xml_attribute t = s.attribute("tempo")) {
      const std::optional<double> v = parseNumber(t.value());
      if (v && *v > 0 && *v < 10000) {
        m.tempos.emplace_back(cursor, *v);
      } else {
        warn(s, "tempo '" + std::string(t.value()) + "' is not a tempo; it is not used");
      }
    }
    if (pugi::xml_attribute dyn = s.attribute("dynamics")) {
      if (const std::optional<double> v = parseNumber(dyn.value()); v && *v >= 0) {
        st.velocity = velocityOfDynamics(*v);
      }
    }
    if (pugi::xml_attribute dp = s.attribute("damper-pedal")) {
      const std::string_view v = dp.value();
      if (v == "yes") m.pedals.emplace_back(cursor, 127);
      else if (v == "no") m.pedals.emplace_back(cursor, 0);
      else if (const std::optional<double> x = parseNumber(v); x && *x >= 0 && *x <= 100) {
        m.pedals.emplace_back(cursor, static_cast<int>(std::lround(*x * 1.27)));
      }
    }
  }

  void readBarline(const pugi::xml_node& b, BarForm& m) {
    if (pugi::xml_node r = b.child("repeat")) {
      const std::string_view dir = r.attribute("direction").value();
      if (dir == "forward") m.forwardRepeat = true;
      if (dir == "backward") {
        m.backwardRepeat = true;
        if (pugi::xml_attribute t = r.attribute("times")) {
          const std::optional<int> v = parseInt(t.value());
          if (!v || *v < 1) {
            warn(r, "repeat times '" + std::string(t.value()) + "' is not a count; it is played twice");
          } else if (*v > kMaxRepeatTimes) {
            warn(r, "repeat times " + std::to_string(*v) + " is played " + std::to_string(kMaxRepeatTimes) + " times");
            m.repeatTimes = kMaxRepeatTimes;
          } else {
            m.repeatTimes = *v;
          }
        }
      }
    }
    if (pugi::xml_node e = b.child("ending")) {
      const std::string_view type = e.attribute("type").value();
      if (type == "start") {
        m.endingStart = parseEndingNumbers(e.attribute("number").value());
        if (m.endingStart.empty()) warn(e, "an ending with no number; it is played every time");
      }
      if (type == "stop" || type == "discontinue") m.endingStop = true;
    }
  }

  const Lines& lines_;
  const std::string& name_;
  std::vector<std::string>& warnings_;
};

// --- repeats ----------------------------------------------------------------------------------------
// The order the measures are played in: back to the last forward repeat (or the start, or the
// measure after the last repeat played out) at each backward repeat, the endings whose numbers hold
// the current pass, and the others skipped. At the end of a measure marked D.C. (da capo) or D.S.
// (dal segno), the first time it is played, the music goes back to the start or to the segno and
// is played again as a pianist plays it: without its repeats, taking the last ending of each, to
// the Fine (where there is one) or on at the coda from the To Coda.
std::vector<std::size_t> playOrder(const std::vector<BarForm>& ms, std::vector<std::string>& warnings,
                                   const std::string& name) {
  std::vector<std::size_t> order;
  std::vector<int> jumps(ms.size(), 0);
  std::size_t sectionStart = 0;
  int pass = 1;
  std::size_t i = 0;
  bool cameBack = false;
  bool jumped = false;  // after the D.C. or D.S.
  // The measure where the ending starting at measure e ends (or the last measure).
  auto endingEnd = [&](std::size_t e) {
    while (e < ms.size() && !ms[e].endingStop) ++e;
    return e;
  };
  // Whether that ending is the last of its group (no ending starts right after it ends).
  auto lastEnding = [&](std::size_t e) {
    const std::size_t j = endingEnd(e);
    return j + 1 >= ms.size() || ms[j + 1].endingStart.empty();
  };
  while (i < ms.size()) {
    if (order.size() >= kMaxPlayedMeasures) {
      warnings.push_back(name + ": the repeats play more than " + std::to_string(kMaxPlayedMeasures) +
                         " measures; the rest is not played");
      break;
    }
    const BarForm& m = ms[i];
    if (m.forwardRepeat && !cameBack) {
      sectionStart = i;
      pass = 1;
    }
    cameBack = false;
    const bool skipEnding = jumped ? !m.endingStart.empty() && !lastEnding(i)
                                   : !m.endingStart.empty() && std::find(m.endingStart.begin(), m.endingStart.end(), pass) == m.endingStart.end();
    if (skipEnding) {
      i = endingEnd(i) + 1;  // past this ending
      continue;
    }
    order.push_back(i);
    if (jumped && m.fine) break;
    if (jumped && m.toCoda) {
      std::size_t c = i + 1;
      while (c < ms.size() && !ms[c].coda) ++c;
      if (c < ms.size()) {
        i = c;
        continue;
      }
      warnings.push_back(name + ": measure " + std::to_string(i + 1) + " says To Coda, but no coda follows; played on");
    }
    if (!jumped && (m.daCapo || m.dalSegno)) {
      std::size_t to = 0;
      if (m.dalSegno) {
        to = ms.size();
        for (std::size_t k = 0; k <= i; ++k) {
          if (ms[k].segno) to = k;
        }
      }
      if (to < ms.size()) {
        jumped = true;
        i = to;
        pass = 1;
        sectionStart = to;
        cameBack = true;  // (a forward repeat there is not a new section: its repeat is not taken)
        continue;
      }
      warnings.push_back(name + ": measure " + std::to_string(i + 1) + " says D.S., but no segno comes before it; played on");
    }
    if (m.backwardRepeat && !jumped) {
      if (jumps[i] < m.repeatTimes - 1) {
        ++jumps[i];
        ++pass;
        i = sectionStart;
        cameBack = true;
        continue;
      }
      jumps[i] = 0;
      pass = 1;
      sectionStart = i + 1;
    } else if (m.endingStop) {
      pass = 1;
      sectionStart = i + 1;
    }
    ++i;
  }
  return order;
}

// --- the tempo map -----------------------------------------------------------------------------------
class QuarterClock {
 public:
  explicit QuarterClock(std::vector<std::pair<double, double>> tempos) {
    std::stable_sort(tempos.begin(), tempos.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    double q = 0.0, sec = 0.0, bpm = 120.0;
    for (const auto& [atQ, newBpm] : tempos) {
      sec += (std::max(atQ, q) - q) * 60.0 / bpm;
      q = std::max(atQ, q);
      bpm = newBpm;
      marks_.push_back({q, sec, bpm});
    }
  }
  double seconds(double q) const {
    double fromQ = 0.0, fromSec = 0.0, bpm = 120.0;
    auto it = std::upper_bound(marks_.begin(), marks_.end(), q, [](double x, const Mark& m) { return x < m.q; });
    if (it != marks_.begin()) {
      --it;
      fromQ = it->q;
      fromSec = it->sec;
      bpm = it->bpm;
    }
    return fromSec + (q - fromQ) * 60.0 / bpm;
  }

 private:
  struct Mark {
    double q, sec, bpm;
  };
  std::vector<Mark> marks_;
};

// --- the piece ---------------------------------------------------------------------------------------
struct PartIn {
  std::string name;
  std::vector<pugi::xml_node> contents;  // the measures' contents, in document order
};

Piece readDocument(const pugi::xml_document& doc, const Lines& lines, const std::string& name) {
  Piece piece;
  const pugi::xml_node partwise = doc.child("score-partwise");
  const pugi::xml_node timewise = doc.child("score-timewise");
  const pugi::xml_node root = partwise ? partwise : timewise;
  if (!root) {
    const pugi::xml_node first = doc.first_child().type() == pugi::node_element ? doc.first_child() : doc.document_element();
    throw XmlProblem{lines.of(first), std::string("the document is <") + (first ? first.name() : "") +
                                          ">, not a MusicXML <score-partwise> or <score-timewise>"};
  }
  piece.title = trim(root.child("work").child_value("work-title"));
  if (piece.title.empty()) piece.title = trim(root.child_value("movement-title"));

  std::vector<PartIn> parts;
  std::map<std::string, std::size_t> byId;
  for (pugi::xml_node sp : root.child("part-list").children("score-part")) {
    byId[sp.attribute("id").value()] = parts.size();
    parts.push_back({std::string(trim(sp.child_value("part-name"))), {}});
  }
  const auto partFor = [&](const pugi::xml_node& p) -> PartIn& {
    const std::string id = p.attribute("id").value();
    auto it = byId.find(id);
    if (it == byId.end()) {  // a part the part list does not name: read it all the same
      it = byId.emplace(id, parts.size()).first;
      parts.push_back({"", {}});
    }
    return parts[it->second];
  };
  if (partwise) {
    for (pugi::xml_node p : root.children("part")) {
      PartIn& part = partFor(p);
      for (pugi::xml_node m : p.children("measure")) part.contents.push_back(m);
    }
  } else {
    for (pugi::xml_node m : root.children("measure")) {
      for (pugi::xml_node p : m.children("part")) partFor(p).contents.push_back(p);
    }
  }
  parts.erase(std::remove_if(parts.begin(), parts.end(), [](const PartIn& p) { return p.contents.empty(); }),
              parts.end());
  if (parts.empty()) throw XmlProblem{lines.of(root), "the score has no part with measures"};

  // Every part's measures, then one length per measure index (the longest part decides).
  MeasureReader reader(lines, name, piece.warnings);
  std::vector<std::vector<Measure>> measures(parts.size());
  std::vector<int> staves(parts.size(), 1);
  std::size_t count = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    PartState st;
    for (const pugi::xml_node& c : parts[p].contents) measures[p].push_back(reader.read(c, st));
    staves[p] = st.staves;
    count = std::max(count, measures[p].size());
    if (p > 0 && measures[p].size() != measures[0].size()) {
      piece.warnings.push_back(name + ": part '" + parts[p].name + "' has " + std::to_string(measures[p].size()) +
                               " measures, the first part " + std::to_string(measures[0].size()));
    }
  }
  std::vector<double> lengthQ(count, 0.0);
  for (const auto& pm : measures) {
    for (std::size_t i = 0; i < pm.size(); ++i) lengthQ[i] = std::max(lengthQ[i], pm[i].lengthQ);
  }
  // The repeats and time signatures of the first part stand for the score.
  std::vector<BarForm> layout(count);
  for (std::size_t i = 0; i < measures[0].size(); ++i) layout[i] = measures[0][i].form;
  std::vector<std::pair<int, int>> sigAt(count, {4, 4});
  for (std::size_t i = 0; i < count; ++i) {
    sigAt[i] = layout[i].timeSig ? *layout[i].timeSig : (i > 0 ? sigAt[i - 1] : std::make_pair(4, 4));
  }
  const std::vector<std::size_t> order = playOrder(layout, piece.warnings, name);
  std::vector<double> visitStartQ(order.size(), 0.0);
  for (std::size_t k = 1; k < order.size(); ++k) visitStartQ[k] = visitStartQ[k - 1] + lengthQ[order[k - 1]];
  if (!order.empty() && visitStartQ.back() + lengthQ[order.back()] > kMaxScoreQuarters) {
    throw XmlProblem{lines.of(root), "the score played out is longer than a million quarters"};
  }

  // Tempo changes and pedal events of every part, in quarters from the start as played.
  std::vector<std::pair<double, double>> tempos;
  std::vector<std::pair<double, int>> pedalsQ;
  for (const auto& pm : measures) {
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (order[k] >= pm.size()) continue;
      for (const auto& [q, bpm] : pm[order[k]].tempos) tempos.emplace_back(visitStartQ[k] + q, bpm);
      for (const auto& [q, v] : pm[order[k]].pedals) pedalsQ.emplace_back(std::max(0.0, visitStartQ[k] + q), v);
    }
  }
  const QuarterClock clock(std::move(tempos));

  // Notes in playing order, ties joined per part and pitch.
  const bool grandStaff = std::any_of(staves.begin(), staves.end(), [](int s) { return s == 2; });
  for (std::size_t p = 0; p < parts.size(); ++p) {
    piece.trackNames.push_back(parts[p].name);
    std::map<int, std::size_t> openTie;  // pitch -> index into piece.notes
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (order[k] >= measures[p].size()) continue;
      const Measure& m = measures[p][order[k]];
      std::vector<const RawNote*> sorted;
      for (const RawNote& r : m.notes) sorted.push_back(&r);
      std::stable_sort(sorted.begin(), sorted.end(), [](const RawNote* a, const RawNote* b) { return a->posQ < b->posQ; });
      for (const RawNote* r : sorted) {
        const double onQ = std::max(0.0, visitStartQ[k] + r->posQ);
        const double offQ = std::max(onQ, visitStartQ[k] + r->posQ + r->durQ);
        if (r->tieStop) {
          if (auto it = openTie.find(r->pitch); it != openTie.end()) {
            Note& held = piece.notes[it->second];
            held.offsetSec = std::max(held.offsetSec, clock.seconds(offQ));
            if (!r->tieStart) openTie.erase(it);
            continue;
          }
        }
        Note n;
        n.onsetSec = clock.seconds(onQ);
        n.offsetSec = std::max(clock.seconds(offQ), n.onsetSec);
        if (r->arpeggiate != 0) {
          // Its place in the roll: the rolled notes struck with it (both staves of the part) that
          // come before it, from the bottom or the top.
          int step = 0;
          for (const RawNote& o : m.notes) {
            if (&o == r || o.arpeggiate == 0 || std::abs(o.posQ - r->posQ) > 1e-9) continue;
            step += (r->arpeggiate > 0 ? o.pitch < r->pitch : o.pitch > r->pitch) ? 1 : 0;
          }
          const double rolled = n.onsetSec + step * kRollStepSec;
          n.onsetSec = std::max(n.onsetSec, std::min(rolled, n.offsetSec - 0.5 * (n.offsetSec - n.onsetSec)));
        }
        n.pitch = r->pitch;
        n.velocity = r->velocity;
        n.offVelocity = 64;
        n.finger = r->finger;
        n.fingerEnd = r->fingerEnd;
        n.spelling = r->spelling;
        n.track = static_cast<int>(p);
        n.channel = 0;
        if (staves[p] == 2) n.hand = r->staff == 1 ? Hand::Right : Hand::Left;
        if (r->tieStart) openTie[r->pitch] = piece.notes.size();
        piece.notes.push_back(std::move(n));
      }
    }
  }
  // A grand staff decides hands only when it holds every note; else music/hand_split decides.
  if (grandStaff && std::any_of(piece.notes.begin(), piece.notes.end(), [](const Note& n) { return n.hand == Hand::Unknown; })) {
    for (Note& n : piece.notes) n.hand = Hand::Unknown;
  }
  std::stable_sort(piece.notes.begin(), piece.notes.end(), [](const Note& a, const Note& b) {
    return a.onsetSec != b.onsetSec ? a.onsetSec < b.onsetSec : a.pitch < b.pitch;
  });
  // A unison written in two voices (or parts) is one key pressed once: the longer note stays.
  std::vector<Note> merged;
  for (Note& n : piece.notes) {
    Note* same = nullptr;
    for (auto it = merged.rbegin(); it != merged.rend() && it->onsetSec >= n.onsetSec - 1e-9; ++it) {
      if (it->pitch == n.pitch) same = &*it;
    }
    if (!same) {
      merged.push_back(std::move(n));
      continue;
    }
    same->offsetSec = std::max(same->offsetSec, n.offsetSec);
    if (same->finger == 0) {
      same->finger = n.finger;
      same->fingerEnd = n.fingerEnd;
    }
  }
  piece.notes = std::move(merged);

  for (const auto& [q, v] : pedalsQ) piece.pedals.push_back({clock.seconds(q), 64, v, 0, -1});
  std::stable_sort(piece.pedals.begin(), piece.pedals.end(),
                   [](const PedalEvent& a, const PedalEvent& b) { return a.timeSec < b.timeSec; });

  for (std::size_t k = 0; k < order.size(); ++k) {
    const double len = lengthQ[order[k]];
    if (len <= 1e-9) continue;
    const auto [num, den] = sigAt[order[k]];
    const bool compound = num > 3 && num % 3 == 0 && den >= 8;
    const double beatQ = 4.0 / den * (compound ? 3 : 1);
    piece.barStartsSec.push_back(clock.seconds(visitStartQ[k]));
    for (double b = 0.0; b < len - 1e-6 && piece.beatStartsSec.size() < 16 * kMaxPlayedMeasures; b += beatQ) {
      piece.beatStartsSec.push_back(clock.seconds(visitStartQ[k] + b));
    }
  }
  return piece;
}

}  // namespace

// --- files -----------------------------------------------------------------------------------------
Result<Piece> readMusicXml(std::string_view text, const MusicXmlOptions& options) {
  const Lines lines(text);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_auto);
  if (!parsed) {
    LoadError e{options.name, lines.at(parsed.offset), std::nullopt, std::string("not well-formed XML: ") + parsed.description()};
    return e;
  }
  try {
    return readDocument(doc, lines, options.name);
  } catch (const XmlProblem& p) {
    LoadError e{options.name, p.line > 0 ? std::optional<std::int64_t>(p.line) : std::nullopt, std::nullopt, p.message};
    return e;
  }
}

Result<Piece> readMusicXmlBytes(std::string_view bytes, const MusicXmlOptions& options) {
  if (!looksLikeZip(bytes)) return readMusicXml(bytes, options);
  Result<MxlScore> score = readMxlArchive(bytes, options.name);
  if (!score) return score.error();
  MusicXmlOptions inner = options;
  inner.name = options.name + "/" + score->path;
  return readMusicXml(score->text, inner);
}

Result<Piece> readMusicXmlFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return LoadError{path.string(), std::nullopt, std::nullopt, "cannot be opened"};
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  MusicXmlOptions opt;
  opt.name = path.string();
  return readMusicXmlBytes(bytes, opt);
}

}  // namespace kenban::midi
