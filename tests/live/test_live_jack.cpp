// Live input over JACK, end to end with the real executable: `kenban send` plays a file into
// LiveInput (every message, in order, with its timing); a sender that goes away and comes back
// under the same name is reconnected within 2 s while the take goes on; bad input to `kenban send`
// gets exit status 2 and a message naming the problem. Each test starts its own jackd (dummy
// driver); without jackd the JACK tests skip.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <array>
#include <algorithm>
#include <cstring>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <thread>

#include "jack_server.h"
#include "live_test_util.h"
#include "midi_io/live_input.h"
#include "midi_io/midi_output.h"
#include "midi_io/smf.h"
#include "midi_io/take_journal.h"
#include "test_support.h"

namespace kenban::midi {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string kenbanExe() { return (test::binaryDir() / "kenban").string(); }

// The consumer side, as the app runs it: drains the ring (into the take, if any), polls the input.
class Consumer {
 public:
  Consumer(LiveInput& input, EventRing& ring, TakeJournal* take = nullptr)
      : input_(input), ring_(ring), take_(take), batch_(512) {}

  void step() {
    const std::int64_t now = LiveInput::nowNs();
    const std::size_t n = ring_.popInto(batch_);
    if (n) {
      got.insert(got.end(), batch_.begin(), batch_.begin() + static_cast<std::ptrdiff_t>(n));
      if (take_) {
        EXPECT_TRUE(take_->append(std::span(batch_).first(n), now));
      }
    } else if (take_) {
      EXPECT_TRUE(take_->poll(now));
    }
    for (InputEvent& e : input_.poll(now)) reports.push_back(std::move(e));
  }
  bool runUntil(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      step();
      std::this_thread::sleep_for(2ms);
    }
    return true;
  }
  void runFor(std::chrono::milliseconds d) {
    runUntil([] { return false; }, d);
  }
  std::size_t noteOns(std::size_t from = 0) const {
    std::size_t c = 0;
    for (std::size_t i = from; i < got.size(); ++i) c += got[i].isNoteOn() ? 1 : 0;
    return c;
  }
  const InputEvent* report(InputEvent::Kind k, std::size_t nth = 0) const {
    for (const InputEvent& e : reports) {
      if (e.kind == k && nth-- == 0) return &e;
    }
    return nullptr;
  }

  std::vector<MidiEvent> got;
  std::vector<InputEvent> reports;

 private:
  LiveInput& input_;
  EventRing& ring_;
  TakeJournal* take_;
  std::vector<MidiEvent> batch_;
};

class LiveJack : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::JackServer::installed()) GTEST_SKIP() << test::JackServer::notInstalledMessage();
    std::string error;
    ASSERT_TRUE(server_.start(error)) << error;
    dir_ = test::freshTempDir("live-jack");
  }
  void TearDown() override {
    server_.stop();
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  static LiveInputConfig jackInput(const std::string& client) {
    LiveInputConfig c;
    c.api = MidiApi::Jack;
    c.clientName = client;
    c.usbHotplug = false;
    return c;
  }
  static LiveInputConfig listening(const std::string& client) {
    LiveInputConfig c = jackInput(client);
    c.listen = true;  // `send` connects to us
    return c;
  }
  // A LiveInput listening as `client`, its ring and the consumer that drains it.
  struct Listener {
    explicit Listener(const std::string& client) : input(ring, listening(client)), consumer(input, ring) {}
    EventRing ring{8192};
    LiveInput input;
    Consumer consumer;
  };
  // Starts `l` and plays `file` into it with `kenban send` (and `more` arguments), draining until
  // send has ended (within `limit`) and `settle` after; send must exit with status 0.
  void sendInto(Listener& l, const std::string& client, const fs::path& file, const std::vector<std::string>& more,
                std::chrono::milliseconds limit, std::chrono::milliseconds settle, test::ChildProcess& send) {
    ASSERT_TRUE(l.input.start(LiveInput::nowNs()));
    std::vector<std::string> args{kenbanExe(), "send", file.string(), "--port", client, "--api", "jack"};
    args.insert(args.end(), more.begin(), more.end());
    ASSERT_TRUE(send.start(args, dir_ / "send.out"));
    ASSERT_TRUE(l.consumer.runUntil([&] { return !send.running(); }, limit)) << send.output();
    l.consumer.runFor(settle);
    ASSERT_EQ(send.wait(0ms), 0) << send.output();
  }

  test::JackServer server_;
  fs::path dir_;
};

// --- a generated file, at speed 1: every message, in order, with its timing -------------------------
TEST_F(LiveJack, SendPlaysAFileIntoLiveInputWithItsTiming) {
  const std::vector<test::FileMessage> file = test::writeGeneratedSmf(dir_ / "generated.mid", 50);
  Listener l("kenban-live");
  LiveInput& input = l.input;
  const Consumer& consumer = l.consumer;
  test::ChildProcess send;
  ASSERT_NO_FATAL_FAILURE(sendInto(l, "kenban-live", dir_ / "generated.mid", {}, 30s, 100ms, send));
  EXPECT_NE(send.output().find("kenban-live:in"), std::string::npos) << send.output();

  ASSERT_EQ(consumer.got.size(), file.size()) << send.output();
  std::vector<double> arrived, expected;
  for (std::size_t i = 0; i < file.size(); ++i) {
    const MidiEvent& e = consumer.got[i];
    ASSERT_EQ(e.size, file[i].bytes.size()) << "message " << i;
    for (std::size_t k = 0; k < e.size; ++k) ASSERT_EQ(e.bytes[k], file[i].bytes[k]) << "message " << i;
    if (e.isNoteOn()) {
      arrived.push_back(e.timeNs / 1e9);
      expected.push_back(file[i].timeSec);
    }
  }
  EXPECT_EQ(input.stats().overflow, 0u);
  const test::TimingErrors t = test::timingErrors(arrived, expected);
  std::cout << "[ measured ] kenban send -> JACK -> LiveInput, speed 1: " << arrived.size()
            << " notes, inter-onset error median " << t.medianMs << " ms, 90th percentile " << t.p90Ms
            << " ms, max " << t.maxMs << " ms\n";
  // JACK delivers at its cycle (64 frames at 48 kHz: 1.3 ms); the rest is scheduling.
  EXPECT_LT(t.medianMs, 3.0);
  EXPECT_LT(t.p90Ms, 10.0);
  EXPECT_LT(t.maxMs, 100.0);  // a sanity bound: a loaded machine wakes a thread late now and then
}

// --- a file with an accompaniment: the pianist's part, unless asked for all -------------------------
// Two hand tracks, a strings track that sounds with them and a hi-hat on channel 10: `send` plays
// the hands' eight notes, as a pianist would; with --with-accompaniment all thirteen.
TEST_F(LiveJack, SendPlaysThePianistsPartUnlessAskedForTheAccompaniment) {
  SmfFile f;
  f.format = 1;
  f.division = 480;
  f.tracks.resize(4);
  const std::array<const char*, 4> names{"", "Right Hand", "Left Hand", "Strings"};
  const std::array<int, 4> base{0, 72, 48, 60};
  for (int t = 1; t < 4; ++t) {
    f.tracks[t].name = names[t];
    SmfEvent name;
    name.status = 0xFF;
    name.metaType = 0x03;
    name.data.assign(names[t], names[t] + std::strlen(names[t]));
    f.tracks[t].events.push_back(name);
    for (int k = 0; k < 4; ++k) {
      for (const bool on : {true, false}) {
        SmfEvent e;
        e.tick = static_cast<std::uint64_t>(240 * k + (on ? 0 : 200));
        e.status = static_cast<std::uint8_t>((on ? 0x90 : 0x80) | (t - 1));
        e.data = {static_cast<std::uint8_t>(base[t] + 2 * k), static_cast<std::uint8_t>(on ? 80 : 0)};
        f.tracks[t].events.push_back(e);
      }
    }
  }
  for (const bool on : {true, false}) {  // the hi-hat, in the right hand's track
    SmfEvent e;
    e.tick = on ? 120 : 150;
    e.status = on ? 0x99 : 0x89;
    e.data = {42, static_cast<std::uint8_t>(on ? 80 : 0)};
    f.tracks[1].events.push_back(e);
  }
  std::stable_sort(f.tracks[1].events.begin(), f.tracks[1].events.end(),
                   [](const SmfEvent& a, const SmfEvent& b) { return a.tick < b.tick; });
  const std::vector<std::uint8_t> bytes = writeSmf(f);
  {
    std::ofstream out(dir_ / "band.mid", std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }

  for (const bool all : {false, true}) {
    Listener l("kenban-live");
    test::ChildProcess send;
    ASSERT_NO_FATAL_FAILURE(sendInto(l, "kenban-live", dir_ / "band.mid",
                                     all ? std::vector<std::string>{"--with-accompaniment"} : std::vector<std::string>{},
                                     30s, 100ms, send));
    int notes = 0, drums = 0;
    for (const MidiEvent& e : l.consumer.got) {
      if (!e.isNoteOn()) continue;
      ++notes;
      drums += (e.bytes[0] & 0x0F) == 9;
    }
    EXPECT_EQ(notes, all ? 13 : 8) << send.output();
    EXPECT_EQ(drums, all ? 1 : 0);
    EXPECT_EQ(send.output().find("its accompaniment (5 notes) left out") != std::string::npos, !all) << send.output();
    l.input.stop();
  }
}

// --- a burst: about 1000 notes a second for 10 s, nothing lost ---------------------------------------
TEST_F(LiveJack, ABurstOfAThousandNotesASecondForTenSecondsLosesNothing) {
  // One step a tick (1.04 ms), a chord of two or three now and then: 12,600 notes in about 10 s.
  const std::vector<test::FileMessage> file =
      test::writeGeneratedSmf(dir_ / "burst.mid", 12600, 11, /*minGapTicks=*/1, /*gapSpanTicks=*/1);
  const double spanSec = file.back().timeSec - file.front().timeSec;
  std::size_t fileNoteOns = 0;
  for (const test::FileMessage& m : file) fileNoteOns += (m.bytes[0] & 0xF0) == 0x90 && m.bytes[2] > 0;
  ASSERT_EQ(fileNoteOns, 12600u);
  ASSERT_GE(fileNoteOns / spanSec, 950.0);
  ASSERT_GE(spanSec, 10.0);
  Listener l("kenban-burst");
  const LiveInput& input = l.input;
  const Consumer& consumer = l.consumer;
  test::ChildProcess send;
  ASSERT_NO_FATAL_FAILURE(sendInto(l, "kenban-burst", dir_ / "burst.mid", {}, 60s, 200ms, send));
  std::cout << "[ measured ] burst: " << fileNoteOns << " notes over " << spanSec << " s ("
            << fileNoteOns / spanSec << " a second), " << consumer.noteOns() << " note-ons and "
            << consumer.got.size() << " of " << file.size() << " messages received, ring overflow "
            << input.stats().overflow << "\n";
  EXPECT_EQ(consumer.noteOns(), fileNoteOns);
  EXPECT_EQ(consumer.got.size(), file.size());
  EXPECT_EQ(input.stats().overflow, 0u);
  // Every message, in order.
  ASSERT_EQ(consumer.got.size(), file.size());
  for (std::size_t i = 0; i < file.size(); ++i) {
    ASSERT_EQ(consumer.got[i].bytes[1], file[i].bytes[1]) << "message " << i;
  }
}

// --- bad bytes on the wire: dropped and counted, the notes around them all arrive ------------------
TEST_F(LiveJack, BadBytesOnTheInputAreCountedAndTheNotesAroundThemArrive) {
  EventRing ring(8192);
  LiveInputConfig cfg = jackInput("kenban-bad");
  cfg.listen = true;
  LiveInput input(ring, cfg);
  ASSERT_TRUE(input.start(LiveInput::nowNs()));
  Consumer consumer(input, ring);
  MidiOutput out;
  MidiOutputConfig oc;
  oc.api = MidiApi::Jack;
  oc.clientName = "kenban-bad-bytes";
  oc.destination = "kenban-bad";
  const Status st = out.open(oc);
  ASSERT_TRUE(st.ok()) << st.message();
  consumer.runFor(100ms);

  auto send = [&](std::vector<std::uint8_t> m) { ASSERT_TRUE(out.send(m).ok()); };
  int notes = 0, malformed = 0, sysex = 0, clocks = 0;
  for (int round = 0; round < 40; ++round) {
    const std::uint8_t pitch = static_cast<std::uint8_t>(48 + round);
    send({0x90, pitch, 80});
    ++notes;
    send({0x40});  // a stray data byte
    send({0x90, pitch});  // a truncated note-on
    send({0x80, pitch, 0, 5});  // one byte too many
    send({0xB0, 0x90, 10});  // a status byte where a data byte belongs
    malformed += 4;
    // A SysEx flood: 12 long messages a round (cut to the event's size, flagged).
    for (int k = 0; k < 12; ++k) {
      std::vector<std::uint8_t> x(120, 0x11);
      x.front() = 0xF0;
      x.back() = 0xF7;
      send(x);
      ++sysex;
    }
    // Clock at 24 per quarter at 120 bpm: 48 a second, so 2 in each 40 ms round.
    send({0xF8});
    send({0xF8});
    clocks += 2;
    send({0x80, pitch, 0});
    consumer.runFor(40ms);
  }
  consumer.runFor(300ms);
  out.close();
  const LiveInputStats stats = input.stats();
  std::size_t noteOffs = 0, kept = 0;
  for (const MidiEvent& e : consumer.got) {
    noteOffs += e.isNoteOff() ? 1 : 0;
    kept += e.status() == 0xF0 ? 1 : 0;
  }
  std::cout << "[ measured ] bad bytes: " << consumer.noteOns() << " of " << notes << " notes, "
            << stats.malformed << " of " << malformed << " malformed counted, " << kept << " of " << sysex
            << " SysEx kept (" << stats.truncated << " cut), " << stats.clock << " of " << clocks
            << " clocks counted, ring overflow " << stats.overflow << "\n";
  EXPECT_EQ(consumer.noteOns(), static_cast<std::size_t>(notes));
  EXPECT_EQ(noteOffs, static_cast<std::size_t>(notes));
  EXPECT_EQ(stats.malformed, static_cast<std::uint64_t>(malformed));
  EXPECT_EQ(kept, static_cast<std::size_t>(sysex));
  EXPECT_EQ(stats.truncated, static_cast<std::uint64_t>(sysex));
  EXPECT_EQ(stats.clock, static_cast<std::uint64_t>(clocks));
  EXPECT_EQ(stats.overflow, 0u);
}

// --- kenban ports: the ports there are, by the names the other commands take ----------------------
TEST_F(LiveJack, PortsListsTheInputsAndOutputsThereAre) {
  EventRing ring(64);
  LiveInputConfig cfg = jackInput("kenban-list");
  cfg.listen = true;  // our input port: a destination for senders
  LiveInput input(ring, cfg);
  ASSERT_TRUE(input.start(LiveInput::nowNs()));
  MidiOutput out;
  MidiOutputConfig oc;
  oc.api = MidiApi::Jack;
  oc.clientName = "kenban-lister";
  oc.destination = "kenban-list";
  ASSERT_TRUE(out.open(oc).ok());
  const test::CommandResult r = test::runCommand({kenbanExe(), "ports", "--api", "jack"}, 10s);
  ASSERT_EQ(r.status, 0) << r.output;
  // Our output is an input for follow; our input port an output for send and --sound.
  const std::size_t inputs = r.output.find("MIDI inputs"), outputs = r.output.find("MIDI outputs");
  ASSERT_NE(inputs, std::string::npos) << r.output;
  ASSERT_NE(outputs, std::string::npos) << r.output;
  const std::size_t lister = r.output.find("kenban-lister:out"), list = r.output.find("kenban-list:in");
  EXPECT_TRUE(lister != std::string::npos && lister > inputs && lister < outputs) << r.output;
  EXPECT_TRUE(list != std::string::npos && list > outputs) << r.output;
  EXPECT_NE(r.output.find("USB MIDI devices"), std::string::npos) << r.output;
  const test::CommandResult bad = test::runCommand({kenbanExe(), "ports", "--api", "midi"}, 10s);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("'midi'"), std::string::npos) << bad.output;
  out.close();
}

// --- a corpus file, fast and from an offset: note for note ---------------------------------------------
TEST_F(LiveJack, SendPlaysACorpusFileFastFromAnOffset) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path path = corpus / "smf" / "tonejs" / "bach_format0.mid";
  Result<SmfFile> smf = readSmfFile(path);
  ASSERT_TRUE(smf) << smf.error().toString();
  const double from = 50.0, speed = 6.0;
  struct On {
    double timeSec;
    std::uint8_t status, pitch, velocity;
  };
  std::vector<On> expected;  // the note-ons at or after the offset, in file order per time
  for (const SmfTrack& t : smf->tracks) {
    for (const SmfEvent& e : t.events) {
      if ((e.status & 0xF0) == 0x90 && e.data.size() == 2 && e.data[1] > 0 && e.timeSec >= from) {
        expected.push_back({e.timeSec, e.status, e.data[0], e.data[1]});
      }
    }
  }
  std::stable_sort(expected.begin(), expected.end(),
                   [](const On& a, const On& b) { return a.timeSec < b.timeSec; });
  ASSERT_GT(expected.size(), 50u);

  Listener l("kenban-live");
  const Consumer& consumer = l.consumer;
  test::ChildProcess send;
  ASSERT_NO_FATAL_FAILURE(sendInto(l, "kenban-live", path, {"--speed", "6", "--from", "50"}, 30s, 100ms, send));

  std::vector<const MidiEvent*> ons;
  int offs = 0;
  for (const MidiEvent& e : consumer.got) {
    if (e.isNoteOn()) ons.push_back(&e);
    if (e.isNoteOff()) ++offs;
  }
  std::size_t same = 0;  // where the two sequences part, for the failure message
  while (same < ons.size() && same < expected.size() && ons[same]->bytes[1] == expected[same].pitch) ++same;
  ASSERT_EQ(ons.size(), expected.size()) << "first difference at note " << same << " ("
                                         << (same < expected.size() ? expected[same].timeSec : -1.0) << " s)";
  EXPECT_EQ(static_cast<std::size_t>(offs), ons.size());  // every note sent is released
  std::vector<double> arrived, wanted;
  for (std::size_t i = 0; i < ons.size(); ++i) {
    EXPECT_EQ(ons[i]->bytes[0], expected[i].status) << i;
    EXPECT_EQ(ons[i]->bytes[1], expected[i].pitch) << i;
    EXPECT_EQ(ons[i]->bytes[2], expected[i].velocity) << i;
    arrived.push_back(ons[i]->timeNs / 1e9);
    wanted.push_back((expected[i].timeSec - from) / speed);
  }
  const test::TimingErrors t = test::timingErrors(arrived, wanted);
  std::cout << "[ measured ] corpus bach_format0.mid from 50 s at speed 6: " << ons.size()
            << " notes, inter-onset error median " << t.medianMs << " ms, 90th percentile " << t.p90Ms
            << " ms, max " << t.maxMs << " ms\n";
  // JACK delivers at its cycle (64 frames at 48 kHz: 1.3 ms); the rest is scheduling.
  EXPECT_LT(t.medianMs, 3.0);
  EXPECT_LT(t.p90Ms, 10.0);
  EXPECT_LT(t.maxMs, 100.0);  // a sanity bound: a loaded machine wakes a thread late now and then
}

// --- the sender goes away and comes back ---------------------------------------------------------------
// The input follows the port "kenban-send:out" (not a listening port: the senders play to a sink),
// so only its own rescan can bring the connection back.
TEST_F(LiveJack, ReconnectsWhenTheSendersPortComesBackAndTheTakeGoesOn) {
  // Notes every 40 ms from the first instant, for about 8 s: each sender is still playing when it
  // is stopped, and the sink hears a new sender as soon as its port exists.
  const fs::path file = dir_ / "steady.mid";
  test::writeGeneratedSmf(file, 200, 3, 38, 1, 0);

  EventRing sinkRing(8192);
  LiveInputConfig sinkCfg = jackInput("kenban-sink");
  sinkCfg.listen = true;
  LiveInput sink(sinkRing, sinkCfg);
  ASSERT_TRUE(sink.start(LiveInput::nowNs()));
  Consumer sinkSide(sink, sinkRing);

  EventRing ring(8192);
  LiveInputConfig cfg = jackInput("kenban-live");
  cfg.source = "kenban-send";
  cfg.usbHotplug = true;  // as in the app: no USB events come here, the periodic rescan does it
  LiveInput input(ring, cfg);
  ASSERT_TRUE(input.start(LiveInput::nowNs()));
  EXPECT_EQ(input.state(), InputState::Waiting);
  EXPECT_EQ(input.hotplugActive(), input.hotplugStatus().ok()) << input.hotplugStatus().message();
  TakeJournal take;
  ASSERT_TRUE(take.open(dir_ / "takes", LiveInput::nowNs()));
  Consumer consumer(input, ring, &take);
  auto both = [&] {
    sinkSide.step();
    consumer.step();
  };
  auto runUntil = [&](const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      both();
      std::this_thread::sleep_for(2ms);
    }
    return true;
  };
  const std::vector<std::string> sendArgs = {kenbanExe(),   "send",  file.string(), "--port",
                                             "kenban-sink", "--api", "jack"};

  // First sender: the input finds its port and receives.
  test::ChildProcess first;
  ASSERT_TRUE(first.start(sendArgs, dir_ / "send1.out"));
  ASSERT_TRUE(runUntil([&] { return consumer.noteOns() >= 10; }, 10s)) << first.output();
  ASSERT_NE(consumer.report(InputEvent::Kind::Connected), nullptr);
  EXPECT_EQ(consumer.report(InputEvent::Kind::Connected)->port, "kenban-send:out");
  EXPECT_EQ(input.state(), InputState::Connected);

  // It dies without a word (SIGKILL): its port vanishes; the input says so, the take goes on.
  first.signal(SIGKILL);
  ASSERT_TRUE(first.wait(5s));
  ASSERT_TRUE(runUntil([&] { return consumer.report(InputEvent::Kind::Disconnected) != nullptr; }, 5s));
  EXPECT_EQ(input.state(), InputState::Lost);
  const std::size_t beforeGap = consumer.got.size();
  runUntil([] { return false; }, 300ms);
  EXPECT_TRUE(take.isOpen());
  EXPECT_EQ(consumer.got.size(), beforeGap);

  // A second sender under the same name: the input reconnects by itself within 2 s.
  const std::size_t sinkBefore = sinkSide.got.size();
  test::ChildProcess second;
  const std::int64_t secondStart = LiveInput::nowNs();
  ASSERT_TRUE(second.start(sendArgs, dir_ / "send2.out"));
  ASSERT_TRUE(runUntil([&] { return consumer.report(InputEvent::Kind::Reconnected) != nullptr; }, 5s))
      << second.output();
  const InputEvent& back = *consumer.report(InputEvent::Kind::Reconnected);
  EXPECT_EQ(back.port, "kenban-send:out");
  EXPECT_EQ(input.state(), InputState::Connected);
  EXPECT_EQ(input.stats().reconnects, 1u);
  ASSERT_TRUE(runUntil([&] { return sinkSide.got.size() > sinkBefore; }, 5s));
  // The port appears after the sender starts, so this bounds the reconnection time from above.
  const double sinceStartSec = (back.timeNs - secondStart) / 1e9;
  // The sink hears the new sender's first note a moment after its port appears (negative when the
  // rescan came between the two).
  const double sinceHeardSec = (back.timeNs - sinkSide.got[sinkBefore].timeNs) / 1e9;
  std::cout << "[ measured ] reconnected " << sinceStartSec * 1000.0
            << " ms after the second sender was started (" << sinceHeardSec * 1000.0
            << " ms after its first note reached another port; rescan every 250 ms)\n";
  EXPECT_LT(sinceStartSec, 2.0);

  const std::size_t afterGap = consumer.got.size();
  ASSERT_TRUE(runUntil([&] { return consumer.noteOns(afterGap) >= 10; }, 10s));

  // The second one is stopped politely: it releases its notes and says so.
  second.signal(SIGTERM);
  ASSERT_EQ(second.wait(5s), 130) << second.output();
  EXPECT_NE(second.output().find("stopped by a signal"), std::string::npos) << second.output();
  runUntil([] { return false; }, 150ms);

  // One take holds both halves.
  Result<fs::path> midi = take.finish();
  ASSERT_TRUE(midi) << midi.error().toString();
  Result<SmfFile> f = readSmfFile(midi.value(), SmfMode::Strict);
  ASSERT_TRUE(f) << f.error().toString();
  const Piece p = smfToPiece(f.value());
  EXPECT_EQ(p.notes.size(), consumer.noteOns());
  EXPECT_GE(p.notes.size(), 20u);
  EXPECT_EQ(input.stats().overflow, 0u);
}

TEST_F(LiveJack, SendToAPortThatDoesNotExistIsBadInput) {
  const fs::path file = dir_ / "g.mid";
  test::writeGeneratedSmf(file, 5);
  const auto t0 = std::chrono::steady_clock::now();
  const test::CommandResult r = test::runCommand(
      {kenbanExe(), "send", file.string(), "--port", "no-such-port", "--api", "jack", "--wait", "0.3"}, 20s);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no-such-port"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no MIDI destination port"), std::string::npos) << r.output;
  EXPECT_LT(sec, 10.0);
}

TEST_F(LiveJack, SendWaitsForItsDestination) {
  const fs::path file = dir_ / "g.mid";
  const std::vector<test::FileMessage> msgs = test::writeGeneratedSmf(file, 8);
  test::ChildProcess send;
  ASSERT_TRUE(send.start(
      {kenbanExe(), "send", file.string(), "--port", "kenban-late", "--api", "jack", "--speed", "4"},
      dir_ / "send.out"));
  std::this_thread::sleep_for(500ms);  // the destination appears only now
  EventRing ring(1024);
  LiveInputConfig cfg = jackInput("kenban-late");
  cfg.listen = true;
  LiveInput input(ring, cfg);
  ASSERT_TRUE(input.start(LiveInput::nowNs()));
  Consumer consumer(input, ring);
  ASSERT_TRUE(consumer.runUntil([&] { return !send.running(); }, 20s));
  consumer.runFor(100ms);
  EXPECT_EQ(send.wait(0ms), 0) << send.output();
  EXPECT_EQ(consumer.got.size(), msgs.size());
}

// --- no server, no executable needed ----------------------------------------------------------------------
TEST(LiveInputNoServer, StartSaysThatJackIsNotRunning) {
  ::setenv("JACK_DEFAULT_SERVER", ("kenban-absent-" + std::to_string(::getpid())).c_str(), 1);
  ::setenv("JACK_NO_START_SERVER", "1", 1);
  EventRing ring(64);
  LiveInputConfig cfg;
  cfg.api = MidiApi::Jack;
  cfg.source = "anything";
  cfg.usbHotplug = false;
  LiveInput input(ring, cfg);
  const Status s = input.start(LiveInput::nowNs());
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("JACK"), std::string::npos) << s.message();
  EXPECT_EQ(input.state(), InputState::Closed);
  EXPECT_TRUE(input.poll(LiveInput::nowNs()).empty());
}

TEST(SendCommand, BadInputGetsExitStatus2AndNamesTheProblem) {
  const fs::path dir = test::freshTempDir("send-bad");
  const fs::path garbage = dir / "garbage.mid";
  std::ofstream(garbage, std::ios::binary) << "RIFF but not a MIDI file at all, just words";
  const fs::path good = dir / "good.mid";
  test::writeGeneratedSmf(good, 3);
  struct Case {
    std::vector<std::string> args;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{"send", garbage.string(), "--port", "x", "--api", "jack"}, "garbage.mid"},
      {{"send", (dir / "missing.mid").string(), "--port", "x"}, "missing.mid"},
      {{"send", good.string(), "--port", "x", "--api", "coreaudio"}, "--api"},
      {{"send", good.string(), "--port", "x", "--speed", "0"}, "--speed"},
      {{"send", good.string(), "--port", "x", "--speed", "-2"}, "--speed"},
      {{"send", good.string(), "--port", "x", "--from", "-1"}, "--from"},
      {{"send", good.string()}, "--port"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {kenbanExe()};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const test::CommandResult r = test::runCommand(argv, 20s);
    EXPECT_EQ(r.status, 2) << c.args[1] << ": " << r.output;
    EXPECT_NE(r.output.find(c.mentions), std::string::npos) << r.output;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kenban::midi
