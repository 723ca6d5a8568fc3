// The parts of live input that need no device: port matching and stable names, the API setting,
// USB MIDI naming (no USB device here: an empty list; the class filter on synthetic descriptors),
// XDG folders and the remembered port.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "midi_io/midi_ports.h"
#include "midi_io/usb_devices.h"
#include "midi_io/user_dirs.h"
#include "jack_server.h"

namespace kenban::midi {
namespace {

namespace fs = std::filesystem;

TEST(Ports, MatchByNumberNameOrPartOfName) {
  const std::vector<std::string> names = {"Midi Through:Midi Through Port-0 14:0",
                                          "Digital Piano:Digital Piano MIDI 1 24:0", "kenban-send:out",
                                          "piano"};
  EXPECT_EQ(matchPort(names, "1"), 1u);
  EXPECT_EQ(matchPort(names, "3"), 3u);
  EXPECT_FALSE(matchPort(names, "4"));
  EXPECT_EQ(matchPort(names, "piano"), 3u);       // exact beats part
  EXPECT_EQ(matchPort(names, "digital"), 1u);     // start of the name, any case
  EXPECT_EQ(matchPort(names, "PIANO MIDI"), 1u);  // part of the name, any case
  EXPECT_EQ(matchPort(names, "kenban-send"), 2u);
  EXPECT_FALSE(matchPort(names, "organ"));
  EXPECT_FALSE(matchPort(names, ""));
  EXPECT_FALSE(matchPort({}, "0"));
}

TEST(Ports, StableNameDropsAlsaClientNumbers) {
  EXPECT_EQ(stablePortName("Digital Piano:Digital Piano MIDI 1 24:0"), "Digital Piano:Digital Piano MIDI 1");
  EXPECT_EQ(stablePortName("Digital Piano:Digital Piano MIDI 1 28:0"), "Digital Piano:Digital Piano MIDI 1");
  EXPECT_EQ(stablePortName("kenban-send:out"), "kenban-send:out");
  EXPECT_EQ(stablePortName("a2j:Piano [24] (capture): Piano MIDI 1"),
            "a2j:Piano [24] (capture): Piano MIDI 1");
  EXPECT_EQ(stablePortName("x 1:"), "x 1:");
  EXPECT_EQ(stablePortName(":3"), ":3");
}

TEST(Ports, ApiSetting) {
  EXPECT_EQ(parseMidiApi("alsa"), MidiApi::Alsa);
  EXPECT_EQ(parseMidiApi("JACK"), MidiApi::Jack);
  EXPECT_EQ(parseMidiApi("default"), MidiApi::Default);
  EXPECT_FALSE(parseMidiApi("coreaudio"));
  EXPECT_STREQ(midiApiName(MidiApi::Jack), "JACK");
}

TEST(Usb, NoDeviceHereGivesAnEmptyList) {
  const UsbScan scan = listUsbMidiDevices();
  EXPECT_TRUE(scan.devices.empty());
  std::cout << "[ measured ] USB MIDI devices: " << scan.devices.size()
            << (scan.supported ? " (libusb)" : " (no USB support built)")
            << (scan.status ? std::string() : " (" + scan.status.message() + ")") << "\n";
}

TEST(Usb, MidiStreamingInterfacesAreRecognised) {
  const std::vector<UsbInterfaceClass> piano = {{1, 1}, {1, 3}};      // audio control + MIDI streaming
  const std::vector<UsbInterfaceClass> soundCard = {{1, 1}, {1, 2}};  // audio control + streaming
  const std::vector<UsbInterfaceClass> hid = {{3, 0}};
  const std::vector<UsbInterfaceClass> vendorMidi = {{0xFF, 3}};  // vendor class, not class MIDI
  EXPECT_TRUE(isUsbMidi(piano));
  EXPECT_FALSE(isUsbMidi(soundCard));
  EXPECT_FALSE(isUsbMidi(hid));
  EXPECT_FALSE(isUsbMidi(vendorMidi));
  EXPECT_FALSE(isUsbMidi({}));
}

TEST(Usb, DeviceLabels) {
  UsbMidiDevice d;
  d.vendorId = 0x0582;
  d.productId = 0x012a;
  EXPECT_EQ(d.label(), "0582:012a");
  d.product = "FP-30";
  EXPECT_EQ(d.label(), "FP-30");
  d.vendor = "Roland";
  EXPECT_EQ(d.label(), "Roland FP-30");
}

TEST(Usb, HotplugWatchStartsOrSaysWhy) {
  UsbHotplugWatch w;
  const Status s = w.start();
  EXPECT_EQ(w.running(), s.ok());
  std::cout << "[ measured ] USB hot-plug watch: " << (s ? std::string("running") : s.message()) << "\n";
  if (!s) {
    EXPECT_FALSE(s.message().empty());
  }
  w.stop();
  EXPECT_FALSE(w.running());
}

TEST(UserDirs, XdgRules) {
  UserDirs d = userDirsFrom("/x/config", "/x/data", "/home/u");
  EXPECT_EQ(d.config, fs::path("/x/config/kenban"));
  EXPECT_EQ(d.data, fs::path("/x/data/kenban"));
  EXPECT_EQ(d.takes(), fs::path("/x/data/kenban/takes"));
  d = userDirsFrom(nullptr, "", "/home/u");
  EXPECT_EQ(d.config, fs::path("/home/u/.config/kenban"));
  EXPECT_EQ(d.takes(), fs::path("/home/u/.local/share/kenban/takes"));
  d = userDirsFrom("relative/dir", nullptr, "/home/u");  // not absolute: ignored
  EXPECT_EQ(d.config, fs::path("/home/u/.config/kenban"));
}

TEST(UserDirs, LastPortIsRemembered) {
  const fs::path root = test::freshTempDir("dirs");
  const UserDirs d = userDirsFrom((root / "config").c_str(), (root / "data").c_str(), "/nonexistent");
  EXPECT_FALSE(loadLastPort(d));
  ASSERT_TRUE(saveLastPort(d, "Digital Piano:Digital Piano MIDI 1 \"quoted\""));
  EXPECT_EQ(loadLastPort(d), "Digital Piano:Digital Piano MIDI 1 \"quoted\"");
  ASSERT_TRUE(saveLastPort(d, "kenban-send:out"));
  EXPECT_EQ(loadLastPort(d), "kenban-send:out");
  std::ofstream(midiConfigFile(d)) << "last_port = [broken";
  EXPECT_FALSE(loadLastPort(d));  // a damaged file is the same as none
  fs::remove_all(root);
}

}  // namespace
}  // namespace kenban::midi
