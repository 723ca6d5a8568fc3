// MusicXML reading (partwise and timewise, plain or compressed .mxl) into a Piece, on pugixml.
// Sections: options, reading.
//
// What is read, and how it sounds:
//  - pitched notes with their written spelling; rests, <backup> and <forward> move the time;
//    <chord/> notes start with the note before them; cue notes are not played.
//  - ties join their notes into one held note; a unison of two voices is one note; tuplets are in the
//    durations already; staccato sounds half the written length, staccatissimo a quarter.
//  - repeats (forward and backward barlines, times="N") and first/second endings are played out as a
//    pianist plays them. D.C. and D.S. (<sound dacapo="yes">, dalsegno, with segno, fine, tocoda
//    and coda) are taken once, at the end of their measure: the music played again keeps no repeats
//    and takes the last ending of each, to the Fine, or on at the coda from the To Coda. Words alone
//    ("D.C. al Fine" with no <sound>) are not read as jumps.
//  - a rolled chord (<arpeggiate>, on the notes of both staves where both are marked) is struck
//    note by note, 40 ms apart, from the bottom (from the top where direction="down"), each held
//    to the chord's end (at most half its length late). Trills and other ornaments are played as
//    their written note.
//  - grace notes are played on the beat, a thirty-second note each (together at most half the note
//    they lead to), and that note starts after them, as the classical style and score players do.
//  - tempo from <sound tempo>, 120 quarters a minute until the first; velocity from the note's
//    dynamics attribute (a percentage of forte, MIDI 90), else the part's last <sound dynamics>, else 64.
//  - the damper pedal from <pedal type="start|stop|change"> and <sound damper-pedal>.
//  - written fingerings (<technical><fingering>, 1..5; a second one marked substitution="yes" is a
//    change on the held key) become the notes' fixed fingers.
//  - hands: a part written on two staves (a grand staff) gives staff 1 to the right hand and staff 2 to
//    the left; otherwise the parts are tracks named after their part names, for music/hand_split.
//  - bars and beats from the measures and their time signatures.
// The reader takes text, never a path; errors name the line and the problem.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "config/result.h"
#include "music/piece.h"

namespace kenban::midi {

// --- options ------------------------------------------------------------------------------------
struct MusicXmlOptions {
  std::string name = "<memory>";  // the file name used in errors and warnings
};

// --- reading ------------------------------------------------------------------------------------
// Parses a MusicXML document. A problem the music cannot be read past (not XML, not a score, a note
// without a pitch it can name, a duration before <divisions>) is an error naming its line; what can
// be read past (a tie that ends nothing, a fingering outside 1..5) becomes a warning in the Piece.
Result<Piece> readMusicXml(std::string_view text, const MusicXmlOptions& options = {});
// The bytes of a file: a MusicXML document, or a compressed .mxl archive (a zip, told by its first
// bytes, not its name) whose main score is read; errors in it name "NAME/PATH-IN-ARCHIVE".
Result<Piece> readMusicXmlBytes(std::string_view bytes, const MusicXmlOptions& options = {});
// Reads a file from disk as readMusicXmlBytes does; errors name the path.
Result<Piece> readMusicXmlFile(const std::filesystem::path& path);

}  // namespace kenban::midi
