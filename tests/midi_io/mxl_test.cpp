// Compressed MusicXML (.mxl): archives written here with libzip, and the corpus's .mxl score.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <zip.h>

#include "midi_io/musicxml.h"
#include "midi_io/mxl_archive.h"
#include "test_support.h"

namespace kenban::midi {
namespace {

const std::string kScore =
    "<?xml version=\"1.0\"?>\n<score-partwise version=\"4.0\">\n"
    "<part-list><score-part id=\"P1\"><part-name>Piano</part-name></score-part></part-list>\n"
    "<part id=\"P1\"><measure number=\"1\"><attributes><divisions>1</divisions></attributes>\n"
    "<note><pitch><step>C</step><octave>4</octave></pitch><duration>1</duration></note>\n"
    "<note><pitch><step>E</step><octave>4</octave></pitch><duration>1</duration></note>\n"
    "<note><pitch><step>G</step><octave>4</octave></pitch><duration>2</duration></note>\n"
    "</measure></part></score-partwise>\n";

std::string container(const std::string& rootfiles) {
  return "<?xml version=\"1.0\"?>\n<container><rootfiles>" + rootfiles + "</rootfiles></container>\n";
}

// The bytes of a zip archive holding `entries` (name, contents), deflated, written by libzip.
std::string zipOf(const std::vector<std::pair<std::string, std::string>>& entries) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("kenban-mxl-test-" + std::to_string(::getpid()) + ".zip");
  std::filesystem::remove(p);
  int err = 0;
  zip_t* z = zip_open(p.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  EXPECT_NE(z, nullptr);
  if (!z) return {};
  for (const auto& [name, data] : entries) {
    zip_source_t* s = zip_source_buffer(z, data.data(), data.size(), 0);
    EXPECT_GE(zip_file_add(z, name.c_str(), s, ZIP_FL_OVERWRITE), 0) << zip_strerror(z);
  }
  EXPECT_EQ(zip_close(z), 0);
  std::string bytes = test::readText(p);
  std::filesystem::remove(p);
  return bytes;
}

Result<Piece> readBytes(const std::string& bytes) { return readMusicXmlBytes(bytes, MusicXmlOptions{"a.mxl"}); }

std::vector<int> pitches(const Piece& p) {
  std::vector<int> v;
  for (const Note& n : p.notes) v.push_back(n.pitch);
  return v;
}

TEST(Mxl, TheContainerNamesTheScoreThatIsRead) {
  const std::string other = kScore.substr(0, kScore.find("<note>")) + "<note><pitch><step>A</step><octave>5</octave>"
                            "</pitch><duration>1</duration></note></measure></part></score-partwise>\n";
  // The container's first MusicXML rootfile is the score; another score and a PDF are not.
  const std::string bytes = zipOf({{"META-INF/container.xml",
                                    container("<rootfile full-path=\"print.pdf\" media-type=\"application/pdf\"/>"
                                              "<rootfile full-path=\"music/piece.musicxml\" "
                                              "media-type=\"application/vnd.recordare.musicxml+xml\"/>")},
                                   {"print.pdf", "%PDF-1.4"},
                                   {"other.xml", other},
                                   {"music/piece.musicxml", kScore}});
  ASSERT_TRUE(looksLikeZip(bytes));
  Result<Piece> r = readBytes(bytes);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  Result<Piece> plain = readMusicXml(kScore);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(pitches(r.value()), pitches(plain.value()));
  EXPECT_EQ(pitches(r.value()), (std::vector<int>{60, 64, 67}));
  EXPECT_DOUBLE_EQ(r->notes.back().offsetSec, plain->notes.back().offsetSec);
}

TEST(Mxl, WithoutAContainerTheOnlyScoreIsRead) {
  Result<Piece> r = readBytes(zipOf({{"piece.xml", kScore}, {"META-INF/manifest.xml", "<manifest/>"}}));
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->notes.size(), 3u);
  // Two candidates and no container: which one is the score is not guessed.
  Result<Piece> two = readBytes(zipOf({{"a.xml", kScore}, {"b.xml", kScore}}));
  ASSERT_FALSE(two.ok());
  EXPECT_NE(two.error().toString().find("a.mxl: has no META-INF/container.xml and 2 MusicXML files"), std::string::npos)
      << two.error().toString();
}

TEST(Mxl, BadArchivesNameTheEntryAndTheProblem) {
  struct Case {
    std::string bytes, says;
  };
  std::string badScore = kScore;
  badScore.replace(badScore.find("<octave>4</octave>"), 18, "<octave>x</octave>");
  const Case cases[] = {
      {zipOf({{"META-INF/container.xml", container("<rootfile full-path=\"gone.xml\"/>")}}),
       "a.mxl/gone.xml: is named by the container but is not in the archive"},
      {zipOf({{"META-INF/container.xml", "<container><rootfiles>"}, {"s.xml", kScore}}),
       "a.mxl/META-INF/container.xml: is not well-formed XML"},
      {zipOf({{"META-INF/container.xml", container("")}, {"s.xml", kScore}}),
       "a.mxl/META-INF/container.xml: names no MusicXML score"},
      {zipOf({{"META-INF/container.xml", container("<rootfile full-path=\"s.xml\"/>")}, {"s.xml", badScore}}),
       "a.mxl/s.xml:5: <octave> 'x'"},
      {std::string("PK\x03\x04", 4) + "not an archive", "a.mxl: is not a readable .mxl archive"},
  };
  for (const Case& c : cases) {
    Result<Piece> r = readBytes(c.bytes);
    ASSERT_FALSE(r.ok()) << c.says;
    EXPECT_NE(r.error().toString().find(c.says), std::string::npos) << r.error().toString();
  }
}

TEST(Mxl, AScoreThatInflatesPastTheLimitIsRefusedUnread) {
  // 65 MB of spaces deflates to a few tens of kilobytes.
  std::string huge = kScore;
  huge.append(kMaxMxlScoreBytes + 1024, ' ');
  const std::string bytes = zipOf({{"s.xml", huge}});
  EXPECT_LT(bytes.size(), 1u << 20);
  Result<Piece> r = readBytes(bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().toString().find("a.mxl/s.xml: is " + std::to_string(huge.size()) +
                                      " bytes uncompressed, over the limit"),
            std::string::npos)
      << r.error().toString();
}

TEST(MxlCorpus, TheMozartArchiveReadsAndEveryCutOfItFailsCleanly) {
  const std::optional<std::filesystem::path> corpus = test::corpusDir();
  if (!corpus) GTEST_SKIP() << test::corpusMissingMessage();
  const std::filesystem::path file = *corpus / "scores/pianoplayer-musicxml/mozart_sonfacile.mxl";
  Result<Piece> r = readMusicXmlFile(file);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  // The archive's score is read whole: its two parts, its 1,288 pitched notes (none tied, no
  // grace notes) and its 73 measures (no repeats).
  EXPECT_EQ(r->trackNames.size(), 2u);
  EXPECT_EQ(r->notes.size(), 1288u);
  EXPECT_EQ(r->barStartsSec.size(), 73u);
  const std::string bytes = test::readText(file);
  for (std::size_t cut = 4; cut < bytes.size(); cut += 1499) {
    Result<Piece> c = readMusicXmlBytes(std::string_view(bytes).substr(0, cut), MusicXmlOptions{"cut.mxl"});
    ASSERT_FALSE(c.ok()) << cut;
    EXPECT_EQ(c.error().file.substr(0, 7), "cut.mxl") << c.error().toString();
  }
}

}  // namespace
}  // namespace kenban::midi
