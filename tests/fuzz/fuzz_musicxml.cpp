// libFuzzer target for the MusicXML reader, plain or .mxl (zip) archives: any bytes; what reads must be a sound Piece (notes in
// onset order, offsets not before onsets, pitches MIDI, fingers 0..5, finite times).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "midi_io/musicxml.h"

namespace {

// A broken invariant must be a crash the fuzzer records, in any build type.
void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  kenban::Result<kenban::Piece> r = kenban::midi::readMusicXmlBytes(text);
  if (!r.ok()) {
    require(!r.error().message.empty());
    return 0;
  }
  double last = 0.0;
  for (const kenban::Note& n : r->notes) {
    require(std::isfinite(n.onsetSec) && std::isfinite(n.offsetSec));
    require(n.onsetSec >= last && n.offsetSec >= n.onsetSec);
    require(n.pitch >= 0 && n.pitch <= 127 && n.finger >= 0 && n.finger <= 5);
    last = n.onsetSec;
  }
  for (double b : r->barStartsSec) require(std::isfinite(b));
  return 0;
}
