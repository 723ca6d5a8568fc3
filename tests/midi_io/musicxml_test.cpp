// The MusicXML reader: small scores written here for each rule, bad documents, and the corpus's
// scores against the MIDI files made from the same scores.
// Sections: helpers, pitch and time, voices and hands, ties and unisons, grace notes and staccato,
// repeats, fingerings and pedal, bars, timewise, bad documents, corpus.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <map>
#include <vector>

#include "midi_io/musicxml.h"
#include "midi_io/smf.h"
#include "test_support.h"

namespace kenban::midi {
namespace {

// --- helpers ---------------------------------------------------------------------------------
// A one-part score: `measures` is the inside of the <part> (its <measure> elements).
std::string score(const std::string& measures, const std::string& partName = "Piano") {
  return "<?xml version=\"1.0\"?>\n<score-partwise version=\"4.0\">\n"
         "<work><work-title>Test</work-title></work>\n"
         "<part-list><score-part id=\"P1\"><part-name>" + partName + "</part-name></score-part></part-list>\n"
         "<part id=\"P1\">\n" + measures + "</part>\n</score-partwise>\n";
}

// A note; <grace .../> and <chord/> in `extra` go before the pitch, where MusicXML puts them.
std::string note(const std::string& step, int octave, int duration, const std::string& extra = "",
                 int alter = 0) {
  std::string front, back = extra;
  for (const std::string tag : {"<grace", "<chord"}) {
    const std::size_t at = back.find(tag);
    if (at == std::string::npos) continue;
    const std::size_t end = back.find("/>", at) + 2;
    front += back.substr(at, end - at);
    back.erase(at, end - at);
  }
  std::string s = "<note>" + front + "<pitch><step>" + step + "</step>";
  if (alter) s += "<alter>" + std::to_string(alter) + "</alter>";
  s += "<octave>" + std::to_string(octave) + "</octave></pitch>";
  if (duration != 0) s += "<duration>" + std::to_string(duration) + "</duration>";
  return s + back + "</note>";
}

const std::string kAttr4 = "<attributes><divisions>2</divisions><time><beats>4</beats><beat-type>4</beat-type></time></attributes>";

Piece read(const std::string& text) {
  Result<Piece> r = readMusicXml(text);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().toString());
  return r.ok() ? r.value() : Piece{};
}

LoadError fails(const std::string& text) {
  Result<Piece> r = readMusicXml(text, MusicXmlOptions{"bad.musicxml"});
  EXPECT_FALSE(r.ok());
  return r.ok() ? LoadError{} : r.error();
}

// --- pitch and time -------------------------------------------------------------------------
TEST(MusicXml, PitchesTimesAndSpellingsAreRead) {
  // Divisions 2 per quarter at 60 quarters a minute: a duration of 1 is half a second.
  const Piece p = read(score("<measure number=\"1\">" + kAttr4 +
                             "<sound tempo=\"60\"/>" + note("C", 4, 2) + note("F", 4, 1, "", 1) +
                             note("B", 3, 1, "", -1) + "<note><rest/><duration>2</duration></note>" +
                             note("C", 5, 2, "", -1) + "</measure>"));
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_EQ(p.title, "Test");
  EXPECT_EQ(p.notes[0].pitch, 60);
  EXPECT_EQ(p.notes[0].spelling, "C4");
  EXPECT_DOUBLE_EQ(p.notes[0].onsetSec, 0.0);
  EXPECT_DOUBLE_EQ(p.notes[0].offsetSec, 1.0);
  EXPECT_EQ(p.notes[1].pitch, 66);
  EXPECT_EQ(p.notes[1].spelling, "F#4");
  EXPECT_DOUBLE_EQ(p.notes[1].onsetSec, 1.0);
  EXPECT_EQ(p.notes[2].pitch, 58);
  EXPECT_EQ(p.notes[2].spelling, "Bb3");
  EXPECT_DOUBLE_EQ(p.notes[2].onsetSec, 1.5);
  // Cb5 is B4: the octave belongs to the letter.
  EXPECT_EQ(p.notes[3].pitch, 71);
  EXPECT_EQ(p.notes[3].spelling, "Cb5");
  EXPECT_DOUBLE_EQ(p.notes[3].onsetSec, 3.0);  // after the rest
  EXPECT_DOUBLE_EQ(p.notes[3].offsetSec, 4.0);
}

TEST(MusicXml, TempoChangesApplyFromWhereTheyStand) {
  // 120 until the change (a quarter is 0.5 s), then 60 (1 s).
  const Piece p = read(score("<measure number=\"1\">" + kAttr4 + note("C", 4, 2) +
                             "<direction><direction-type><words>rit.</words></direction-type><sound tempo=\"60\"/></direction>" +
                             note("D", 4, 2) + note("E", 4, 2) + "</measure>"));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_DOUBLE_EQ(p.notes[1].onsetSec, 0.5);
  EXPECT_DOUBLE_EQ(p.notes[2].onsetSec, 1.5);
  EXPECT_DOUBLE_EQ(p.notes[2].offsetSec, 2.5);
}

// --- voices and hands -------------------------------------------------------------------------
TEST(MusicXml, AGrandStaffGivesTheHandsAndBackupStartsTheSecondVoice) {
  const std::string m = "<measure number=\"1\"><attributes><divisions>1</divisions><staves>2</staves></attributes>" +
                        note("E", 5, 2, "<staff>1</staff>") + note("G", 5, 2, "<chord/><staff>1</staff>") +
                        note("D", 5, 2, "<staff>1</staff>") + "<backup><duration>4</duration></backup>" +
                        note("C", 3, 4, "<staff>2</staff>") + "</measure>";
  const Piece p = read(score(m));
  ASSERT_EQ(p.notes.size(), 4u);
  // Sorted by onset, then pitch: C3 and E5 and G5 at 0, D5 at 1 s.
  EXPECT_EQ(p.notes[0].pitch, 48);
  EXPECT_EQ(p.notes[0].hand, Hand::Left);
  EXPECT_DOUBLE_EQ(p.notes[0].offsetSec, 2.0);
  EXPECT_EQ(p.notes[1].pitch, 76);
  EXPECT_EQ(p.notes[1].hand, Hand::Right);
  EXPECT_EQ(p.notes[2].pitch, 79);
  EXPECT_DOUBLE_EQ(p.notes[2].onsetSec, 0.0);  // the chord note starts with the note before it
  EXPECT_EQ(p.notes[2].hand, Hand::Right);
  EXPECT_EQ(p.notes[3].pitch, 74);
  EXPECT_DOUBLE_EQ(p.notes[3].onsetSec, 1.0);
}

TEST(MusicXml, PartsOnOneStaffEachAreTracksNamedForTheirParts) {
  const std::string text =
      "<score-partwise><part-list><score-part id=\"A\"><part-name>one</part-name></score-part>"
      "<score-part id=\"B\"><part-name>two</part-name></score-part></part-list>"
      "<part id=\"A\"><measure number=\"1\"><attributes><divisions>1</divisions></attributes>" + note("C", 5, 1) +
      "</measure></part><part id=\"B\"><measure number=\"1\"><attributes><divisions>1</divisions></attributes>" +
      note("C", 3, 1) + "</measure></part></score-partwise>";
  const Piece p = read(text);
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.trackNames, (std::vector<std::string>{"one", "two"}));
  EXPECT_EQ(p.notes[0].track, 1);  // C3, sorted first
  EXPECT_EQ(p.notes[1].track, 0);
  EXPECT_EQ(p.notes[0].hand, Hand::Unknown);
}

// --- ties and unisons --------------------------------------------------------------------------
TEST(MusicXml, TiesJoinNotesAcrossTheBarAndUnisonsAreOneKey) {
  const std::string m1 = "<measure number=\"1\">" + kAttr4 + note("G", 4, 6) +
                         note("A", 4, 2, "<tie type=\"start\"/>") + "<backup><duration>8</duration></backup>" +
                         note("G", 4, 4) + "</measure>";
  const std::string m2 = "<measure number=\"2\">" + note("A", 4, 4, "<tie type=\"stop\"/><tie type=\"start\"/>") +
                         note("A", 4, 4, "<tie type=\"stop\"/>") + "</measure>";
  const Piece p = read(score(m1 + m2));
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[0].pitch, 67);  // the two voices' G4 at 0 are one note, the longer kept
  EXPECT_DOUBLE_EQ(p.notes[0].offsetSec, 1.5);
  EXPECT_EQ(p.notes[1].pitch, 69);  // A4 from 1.5 s, tied through two notes of bar 2
  EXPECT_DOUBLE_EQ(p.notes[1].onsetSec, 1.5);
  EXPECT_DOUBLE_EQ(p.notes[1].offsetSec, 4.0);
}

// --- grace notes and staccato ------------------------------------------------------------------
TEST(MusicXml, GraceNotesTakeTheBeatAndStaccatoShortensTheWholeChord) {
  const std::string m = "<measure number=\"1\">" + kAttr4 + note("D", 5, 0, "<grace/>") +
                        note("E", 5, 0, "<grace slash=\"yes\"/>") + note("F", 5, 2) +
                        note("C", 5, 2, "<notations><articulations><staccato/></articulations></notations>") +
                        note("E", 5, 2, "<chord/>") + "</measure>";
  const Piece p = read(score(m));
  ASSERT_EQ(p.notes.size(), 5u);
  // Graces at 0 and a thirty-second (0.0625 s at 120) later; F5 after them, to the end of its beat.
  EXPECT_EQ(p.notes[0].pitch, 74);
  EXPECT_DOUBLE_EQ(p.notes[0].onsetSec, 0.0);
  EXPECT_DOUBLE_EQ(p.notes[0].offsetSec, 0.0625);
  EXPECT_EQ(p.notes[1].pitch, 76);
  EXPECT_DOUBLE_EQ(p.notes[1].onsetSec, 0.0625);
  EXPECT_EQ(p.notes[2].pitch, 77);
  EXPECT_DOUBLE_EQ(p.notes[2].onsetSec, 0.125);
  EXPECT_DOUBLE_EQ(p.notes[2].offsetSec, 0.5);
  // The staccato chord sounds half its quarter, both of its notes.
  EXPECT_DOUBLE_EQ(p.notes[3].onsetSec, 0.5);
  EXPECT_DOUBLE_EQ(p.notes[3].offsetSec, 0.75);
  EXPECT_DOUBLE_EQ(p.notes[4].offsetSec, 0.75);
}

// --- repeats -------------------------------------------------------------------------------------
TEST(MusicXml, RepeatsAndEndingsArePlayedOut) {
  // | 1 |: 2 | 3 (ending 1) :| 4 (ending 2) | 5 |: 6 :|x3  ->  1 2 3 2 4 5 6 6 6
  const auto bar = [](int n, const std::string& step, const std::string& left, const std::string& right) {
    return "<measure number=\"" + std::to_string(n) + "\">" + (n == 1 ? std::string("<attributes><divisions>1</divisions></attributes>") : "") +
           left + note(step, 4, 4) + right + "</measure>";
  };
  const std::string m =
      bar(1, "C", "", "") +
      bar(2, "D", "<barline location=\"left\"><repeat direction=\"forward\"/></barline>", "") +
      bar(3, "E", "<barline location=\"left\"><ending number=\"1\" type=\"start\"/></barline>",
          "<barline location=\"right\"><ending number=\"1\" type=\"stop\"/><repeat direction=\"backward\"/></barline>") +
      bar(4, "F", "<barline location=\"left\"><ending number=\"2\" type=\"start\"/></barline>",
          "<barline location=\"right\"><ending number=\"2\" type=\"discontinue\"/></barline>") +
      bar(5, "G", "", "") +
      bar(6, "A", "<barline location=\"left\"><repeat direction=\"forward\"/></barline>",
          "<barline location=\"right\"><repeat direction=\"backward\" times=\"3\"/></barline>");
  const Piece p = read(score(m));
  std::vector<int> pitches;
  for (const Note& n : p.notes) pitches.push_back(n.pitch);
  EXPECT_EQ(pitches, (std::vector<int>{60, 62, 64, 62, 65, 67, 69, 69, 69}));
  ASSERT_EQ(p.barStartsSec.size(), 9u);
  EXPECT_DOUBLE_EQ(p.barStartsSec[8], 16.0);  // nine bars of four quarters at 120
  EXPECT_DOUBLE_EQ(p.notes[8].onsetSec, 16.0);
}

// D.C. al Fine, D.S. al Coda: the jumps are taken once, as a pianist plays them; the music played
// again keeps no repeats and takes the last ending.
TEST(MusicXml, DaCapoAndDalSegnoArePlayedOut) {
  const auto bar = [](int n, const std::string& step, const std::string& inside) {
    return "<measure number=\"" + std::to_string(n) + "\">" + (n == 1 ? std::string("<attributes><divisions>1</divisions></attributes>") : "") +
           inside + note(step, 4, 4) + "</measure>";
  };
  const auto pitches = [](const Piece& p) {
    std::vector<int> v;
    for (const Note& n : p.notes) v.push_back(n.pitch);
    return v;
  };
  const std::string fwd = "<barline location=\"left\"><repeat direction=\"forward\"/></barline>";
  const std::string bwd = "<barline location=\"right\"><repeat direction=\"backward\"/></barline>";
  {  // | 1 |: 2 :| 3 Fine | 4 D.C. al Fine |  ->  1 2 2 3 4 1 2 3
    const std::string m = bar(1, "C", "") + bar(2, "D", fwd + bwd) +
                          bar(3, "E", "<direction><direction-type><words>Fine</words></direction-type><sound fine=\"yes\"/></direction>") +
                          bar(4, "F", "<sound dacapo=\"yes\"/>");
    const Piece p = read(score(m));
    EXPECT_EQ(pitches(p), (std::vector<int>{60, 62, 62, 64, 65, 60, 62, 64}));
    EXPECT_EQ(p.barStartsSec.size(), 8u);
    EXPECT_TRUE(p.warnings.empty());
  }
  {  // | 1 | 2 segno | 3 To Coda | 4 D.S. al Coda | 5 coda | 6 |  ->  1 2 3 4 2 3 5 6
    const std::string m = bar(1, "C", "") + bar(2, "D", "<direction><direction-type><segno/></direction-type></direction>") +
                          bar(3, "E", "<direction><direction-type><coda/></direction-type><sound tocoda=\"c\"/></direction>") +
                          bar(4, "F", "<direction><direction-type><words>D.S. al Coda</words></direction-type><sound dalsegno=\"s\"/></direction>") +
                          bar(5, "G", "<direction><direction-type><coda/></direction-type><sound coda=\"c\"/></direction>") +
                          bar(6, "A", "");
    EXPECT_EQ(pitches(read(score(m))), (std::vector<int>{60, 62, 64, 65, 62, 64, 67, 69}));
  }
  {  // first and second endings before a D.C.: the second is taken after the jump
     // | 1 |: 2 (1.) :| 3 (2.) | 4 D.C. |  ->  1 2 1 3 4 1 3 4
    const std::string m =
        bar(1, "C", fwd) +
        bar(2, "D", "<barline location=\"left\"><ending number=\"1\" type=\"start\"/></barline><barline location=\"right\"><ending number=\"1\" type=\"stop\"/><repeat direction=\"backward\"/></barline>") +
        bar(3, "E", "<barline location=\"left\"><ending number=\"2\" type=\"start\"/></barline><barline location=\"right\"><ending number=\"2\" type=\"discontinue\"/></barline>") +
        bar(4, "F", "<sound dacapo=\"yes\"/>");
    EXPECT_EQ(pitches(read(score(m))), (std::vector<int>{60, 62, 60, 64, 65, 60, 64, 65}));
  }
  {  // D.S. with no segno: a warning, and the music goes on
    const Piece p = read(score(bar(1, "C", "") + bar(2, "D", "<sound dalsegno=\"s\"/>") + bar(3, "E", "")));
    EXPECT_EQ(pitches(p), (std::vector<int>{60, 62, 64}));
    ASSERT_EQ(p.warnings.size(), 1u);
    EXPECT_NE(p.warnings[0].find("no segno"), std::string::npos) << p.warnings[0];
  }
}

// A rolled chord (<arpeggiate>) is struck note by note from the bottom (from the top, rolled
// downward), 40 ms apart, across both staves where both are marked, and held together to its end.
TEST(MusicXml, RolledChordsAreStruckNoteByNote) {
  const std::string arp = "<notations><arpeggiate/></notations>";
  const std::string down = "<notations><arpeggiate direction=\"down\"/></notations>";
  const auto measure = [&](const std::string& mark, bool second) {
    return "<measure number=\"1\">" + kAttr4 + note("C", 4, 8, mark) + note("E", 4, 8, "<chord/>" + mark) +
           note("G", 4, 8, "<chord/>" + mark) + "</measure>" +
           (second ? "<measure number=\"2\">" + note("C", 4, 8) + note("G", 4, 8, "<chord/>") + "</measure>" : "");
  };
  const auto onsets = [](const Piece& p) {
    std::map<int, double> on;
    for (const Note& n : p.notes) {
      if (n.onsetSec < 2.0) on[n.pitch] = n.onsetSec;
    }
    return on;
  };
  {
    const Piece p = read(score(measure(arp, true)));
    const auto on = onsets(p);
    EXPECT_DOUBLE_EQ(on.at(60), 0.0);
    EXPECT_NEAR(on.at(64), 0.04, 1e-9);
    EXPECT_NEAR(on.at(67), 0.08, 1e-9);
    for (const Note& n : p.notes) {
      if (n.onsetSec < 2.0) {
        EXPECT_DOUBLE_EQ(n.offsetSec, 2.0) << n.pitch;
      }
    }
    // The next, unmarked chord is struck together.
    int together = 0;
    for (const Note& n : p.notes) together += n.onsetSec == 2.0 ? 1 : 0;
    EXPECT_EQ(together, 2);
  }
  {
    const auto on = onsets(read(score(measure(down, false))));
    EXPECT_DOUBLE_EQ(on.at(67), 0.0);
    EXPECT_NEAR(on.at(64), 0.04, 1e-9);
    EXPECT_NEAR(on.at(60), 0.08, 1e-9);
  }
  {  // both staves of a grand staff rolled as one: the left hand's notes first
    const std::string m = "<measure number=\"1\"><attributes><divisions>2</divisions><staves>2</staves></attributes>" +
                          note("E", 4, 8, arp + "<staff>1</staff>") + note("C", 5, 8, "<chord/>" + arp + "<staff>1</staff>") +
                          "<backup><duration>8</duration></backup>" + note("C", 3, 8, arp + "<staff>2</staff>") +
                          note("G", 3, 8, "<chord/>" + arp + "<staff>2</staff>") + "</measure>";
    const auto on = onsets(read(score(m)));
    EXPECT_DOUBLE_EQ(on.at(48), 0.0);
    EXPECT_NEAR(on.at(55), 0.04, 1e-9);
    EXPECT_NEAR(on.at(64), 0.08, 1e-9);
    EXPECT_NEAR(on.at(72), 0.12, 1e-9);
  }
}

// --- fingerings and pedal -----------------------------------------------------------------------
TEST(MusicXml, WrittenFingeringsAreFixedAndThePedalIsRead) {
  const std::string m =
      "<measure number=\"1\">" + kAttr4 +
      "<direction><direction-type><pedal type=\"start\"/></direction-type></direction>" +
      note("C", 4, 2, "<notations><technical><fingering>1</fingering></technical></notations>") +
      note("D", 4, 2, "<notations><technical><fingering>3</fingering><fingering substitution=\"yes\">1</fingering></technical></notations>") +
      note("E", 4, 2, "<notations><technical><fingering>7</fingering></technical></notations>") +
      "<direction><direction-type><pedal type=\"stop\"/></direction-type></direction>" + note("F", 4, 2) +
      "</measure>";
  const Piece p = read(score(m));
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_EQ(p.notes[0].finger, 1);
  EXPECT_EQ(p.notes[1].finger, 3);
  EXPECT_EQ(p.notes[1].fingerEnd, 1);
  EXPECT_EQ(p.notes[2].finger, 0);  // "7" is no finger: a warning, not used
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("fingering '7'"), std::string::npos) << p.warnings[0];
  EXPECT_NE(p.warnings[0].find("<memory>:"), std::string::npos) << p.warnings[0];
  ASSERT_EQ(p.pedals.size(), 2u);
  EXPECT_EQ(p.pedals[0].controller, 64);
  EXPECT_EQ(p.pedals[0].value, 127);
  EXPECT_DOUBLE_EQ(p.pedals[0].timeSec, 0.0);
  EXPECT_EQ(p.pedals[1].value, 0);
  EXPECT_DOUBLE_EQ(p.pedals[1].timeSec, 1.5);
}

// --- bars ------------------------------------------------------------------------------------------
TEST(MusicXml, BarsAndBeatsFollowTheTimeSignatures) {
  // A pickup of one eighth, then a bar of 6/8 (two dotted-quarter beats), then 2/4.
  const std::string m =
      "<measure number=\"0\" implicit=\"yes\"><attributes><divisions>2</divisions><time><beats>6</beats><beat-type>8</beat-type></time></attributes>" +
      note("C", 4, 1) + "</measure><measure number=\"1\">" + note("D", 4, 6) + "</measure>" +
      "<measure number=\"2\"><attributes><time><beats>2</beats><beat-type>4</beat-type></time></attributes>" + note("E", 4, 4) +
      "</measure>";
  const Piece p = read(score(m));
  EXPECT_EQ(p.barStartsSec, (std::vector<double>{0.0, 0.25, 1.75}));
  EXPECT_EQ(p.beatStartsSec, (std::vector<double>{0.0, 0.25, 1.0, 1.75, 2.25}));
}

// --- timewise ------------------------------------------------------------------------------------
TEST(MusicXml, ATimewiseScoreReadsAsItsPartwiseTwin) {
  const std::string partwise = score("<measure number=\"1\">" + kAttr4 + note("C", 4, 4) + note("E", 4, 4) +
                                     "</measure><measure number=\"2\">" + note("G", 4, 8) + "</measure>");
  const std::string timewise =
      "<score-timewise><part-list><score-part id=\"P1\"><part-name>Piano</part-name></score-part></part-list>"
      "<measure number=\"1\"><part id=\"P1\">" + kAttr4 + note("C", 4, 4) + note("E", 4, 4) + "</part></measure>"
      "<measure number=\"2\"><part id=\"P1\">" + note("G", 4, 8) + "</part></measure></score-timewise>";
  const Piece a = read(partwise), b = read(timewise);
  ASSERT_EQ(a.notes.size(), 3u);
  ASSERT_EQ(b.notes.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.notes[i].pitch, b.notes[i].pitch);
    EXPECT_DOUBLE_EQ(a.notes[i].onsetSec, b.notes[i].onsetSec);
    EXPECT_DOUBLE_EQ(a.notes[i].offsetSec, b.notes[i].offsetSec);
  }
  EXPECT_EQ(a.barStartsSec, b.barStartsSec);
}

// --- bad documents -----------------------------------------------------------------------------------
TEST(MusicXml, BadDocumentsNameTheLineAndTheProblem) {
  struct Case {
    std::string text;
    std::int64_t line;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"<score-partwise>\n<part id=\"P1\">\n<measure>\n</part>", 4, "not well-formed XML"},
      {"<?xml version=\"1.0\"?>\n<html><body/></html>", 2, "not a MusicXML"},
      {score("<measure number=\"1\">\n" + note("C", 4, 2) + "</measure>"), 7, "before any <divisions>"},
      {score("<measure number=\"1\">" + kAttr4 + "\n" + note("H", 4, 2) + "</measure>"), 7, "<step> 'H'"},
      {score("<measure number=\"1\">" + kAttr4 + "\n" + note("C", 12, 2) + "</measure>"), 7, "<octave> '12'"},
      {score("<measure number=\"1\">" + kAttr4 + "\n<note><duration>2</duration></note></measure>"), 7, "no <pitch>"},
      {score("<measure number=\"1\">" + kAttr4 + "\n" + note("C", 4, -2) + "</measure>"), 7, "is not a length"},
      {score("<measure number=\"1\">" + kAttr4 + "\n<note><pitch><step>C</step><octave>4</octave></pitch></note></measure>"), 7,
       "without a <duration>"},
      {score("<measure number=\"1\">\n<attributes><divisions>0</divisions></attributes></measure>"), 7, "<divisions> '0'"},
      {"<score-partwise><part-list/></score-partwise>", 1, "no part with measures"},
      // Lengths a score cannot mean are refused, so nothing downstream runs for days.
      {score("<measure number=\"1\">" + kAttr4 + "\n" + note("C", 4, 900000000) + "</measure>"), 7, "longer than 10000 quarters"},
      {score("<measure number=\"1\"><attributes><divisions>1</divisions>\n<time><beats>3</beats><beat-type>3</beat-type></time></attributes></measure>"), 7,
       "not a power of two"},
  };
  for (const Case& c : cases) {
    const LoadError e = fails(c.text);
    EXPECT_EQ(e.file, "bad.musicxml");
    EXPECT_EQ(e.line.value_or(-1), c.line) << e.toString();
    EXPECT_NE(e.message.find(c.says), std::string::npos) << e.toString();
  }
}

TEST(MusicXml, EveryCutOfARealScoreReadsOrFailsCleanly) {
  const std::optional<std::filesystem::path> corpus = test::corpusDir();
  if (!corpus) GTEST_SKIP() << test::corpusMissingMessage();
  const std::string text = test::readText(*corpus / "scores/pianoplayer-musicxml/test_scales.xml");
  int failed = 0;
  for (std::size_t cut = 0; cut < text.size(); cut += 997) {
    Result<Piece> r = readMusicXml(std::string_view(text).substr(0, cut));
    if (!r.ok()) {
      ++failed;
      EXPECT_TRUE(r.error().line.has_value()) << r.error().toString();
    }
  }
  EXPECT_GT(failed, 0);  // a cut document is not well-formed
}

// --- corpus ----------------------------------------------------------------------------------------------
// The ASAP scores come as MusicXML and as the MIDI file made from it: both must give the same music,
// to within the MIDI file's rounding of times to its ticks (5 ms; 10 ms for a length).
struct Matched {
  std::size_t matched = 0;
  std::size_t sameLength = 0;
};

Matched matchNotes(const Piece& xml, const Piece& mid) {
  Matched m;
  std::vector<bool> used(mid.notes.size(), false);
  for (const Note& a : xml.notes) {
    for (std::size_t j = 0; j < mid.notes.size(); ++j) {
      const Note& b = mid.notes[j];
      if (used[j] || b.pitch != a.pitch || std::abs(b.onsetSec - a.onsetSec) > 0.005) continue;
      used[j] = true;
      ++m.matched;
      if (std::abs((b.offsetSec - b.onsetSec) - (a.offsetSec - a.onsetSec)) < 0.010) ++m.sameLength;
      break;
    }
  }
  return m;
}

TEST(MusicXmlCorpus, TheBachPreludeScoreIsItsMidiFile) {
  const std::optional<std::filesystem::path> corpus = test::corpusDir();
  if (!corpus) GTEST_SKIP() << test::corpusMissingMessage();
  const std::filesystem::path dir = *corpus / "performances/asap/Bach/Prelude/bwv_846";
  Result<Piece> xml = readMusicXmlFile(dir / "xml_score.musicxml");
  ASSERT_TRUE(xml.ok()) << xml.error().toString();
  Result<SmfFile> smf = readSmfFile(dir / "midi_score.mid");
  ASSERT_TRUE(smf.ok());
  const Piece mid = smfToPiece(smf.value());
  ASSERT_EQ(xml->notes.size(), mid.notes.size());
  const Matched m = matchNotes(xml.value(), mid);
  EXPECT_EQ(m.matched, mid.notes.size());
  EXPECT_EQ(m.sameLength, mid.notes.size());
  EXPECT_EQ(xml->barStartsSec.size(), mid.barStartsSec.size());
  // Both staves give hands.
  EXPECT_TRUE(std::all_of(xml->notes.begin(), xml->notes.end(), [](const Note& n) { return n.hand != Hand::Unknown; }));
}

TEST(MusicXmlCorpus, TheMozartScoreWithRepeatsGraceNotesAndStaccatoIsItsMidiFile) {
  const std::optional<std::filesystem::path> corpus = test::corpusDir();
  if (!corpus) GTEST_SKIP() << test::corpusMissingMessage();
  const std::filesystem::path dir = *corpus / "performances/asap/Mozart/Piano_Sonatas/11-3";
  Result<Piece> xml = readMusicXmlFile(dir / "xml_score.musicxml");
  ASSERT_TRUE(xml.ok()) << xml.error().toString();
  Result<SmfFile> smf = readSmfFile(dir / "midi_score.mid");
  ASSERT_TRUE(smf.ok());
  const Piece mid = smfToPiece(smf.value());
  // The repeats played out give every bar of the MIDI file.
  EXPECT_EQ(xml->barStartsSec.size(), mid.barStartsSec.size());
  EXPECT_NEAR(xml->barStartsSec.back(), mid.barStartsSec.back(), 0.002);
  // All but the rolled chords and the four trills (which the MIDI file plays out) match, with
  // their lengths: grace notes on the beat, staccato halved.
  const Matched m = matchNotes(xml.value(), mid);
  EXPECT_GE(m.matched, mid.notes.size() - 42) << m.matched << " of " << mid.notes.size();
  EXPECT_EQ(m.sameLength, m.matched);
}

TEST(MusicXmlCorpus, TheScoresReadWithTheirHandsAndFingerings) {
  const std::optional<std::filesystem::path> corpus = test::corpusDir();
  if (!corpus) GTEST_SKIP() << test::corpusMissingMessage();
  const std::filesystem::path dir = *corpus / "scores/pianoplayer-musicxml";
  Result<Piece> inv = readMusicXmlFile(dir / "bach_invention4.xml");
  ASSERT_TRUE(inv.ok()) << inv.error().toString();
  EXPECT_EQ(inv->trackNames.size(), 2u);  // two parts, one staff each
  EXPECT_EQ(inv->title, "Invention No. 4 in D minor, BWV 775");
  Result<Piece> scales = readMusicXmlFile(dir / "test_scales.xml");
  ASSERT_TRUE(scales.ok()) << scales.error().toString();
  const auto right = std::count_if(scales->notes.begin(), scales->notes.end(), [](const Note& n) { return n.hand == Hand::Right; });
  EXPECT_EQ(right * 2, static_cast<long>(scales->notes.size()));  // a grand staff, hands in unison
  Result<Piece> keys = readMusicXmlFile(dir / "test_scales_all_keys.xml");
  ASSERT_TRUE(keys.ok()) << keys.error().toString();
  const auto fingered = std::count_if(keys->notes.begin(), keys->notes.end(), [](const Note& n) { return n.finger != 0; });
  EXPECT_EQ(fingered, 24);  // every <fingering> of the file
}

}  // namespace
}  // namespace kenban::midi
