// kenban_live_figures: the live engine's latency and endurance, measured in process on the
// corpus performances (each replayed against its score).
//
//   kenban_live_figures latency  [--corpus DIR] per played note: the time from its event's stamp to
//                                              the updated snapshot (verdict, fingering window,
//                                              motion), and the fingering window's update alone
//   kenban_live_figures endurance [--corpus DIR] [--minutes N]  the performances in a loop for N
//                                              minutes of performance time (60) through the event
//                                              ring, the take journal and the session, as fast as
//                                              the computer goes: events lost, resident memory
// Exit status: 0 when the figures are met (endurance: nothing lost, resident memory grown by less
// than 5 MB), 1 when not, 2 for bad arguments, 77 when the corpus is absent.
//
// Sections: reading the performances; percentiles; latency; endurance; main.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <malloc.h>
#include <unistd.h>
#include <string>
#include <vector>

#include "fingering/incremental.h"
#include "midi_io/event_ring.h"
#include "midi_io/smf.h"
#include "midi_io/take_journal.h"
#include "music/hand_split.h"
#include "session/session.h"

namespace {

namespace fs = std::filesystem;
using namespace kenban;
using Clock = std::chrono::steady_clock;

// --- reading the performances --------------------------------------------------------------------
struct Performance {
  std::string name;
  Piece score;
  std::vector<midi::MidiEvent> events;  // note-ons and note-offs, stamped from 0 at their file times
  double seconds = 0.0;
};

bool readPiece(const fs::path& p, Piece& out) {
  auto r = midi::readSmfFile(p);
  if (!r.ok()) {
    std::fprintf(stderr, "kenban_live_figures: %s\n", r.error().toString().c_str());
    return false;
  }
  out = midi::smfToPiece(*r);
  assignHands(out);
  return true;
}

std::vector<Performance> performances(const fs::path& corpus) {
  std::vector<Performance> out;
  const fs::path root = corpus / "performances" / "asap";
  if (!fs::exists(root)) return out;
  std::vector<fs::path> scores;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().filename() == "midi_score.mid") scores.push_back(e.path());
  }
  std::sort(scores.begin(), scores.end());
  for (const fs::path& s : scores) {
    for (const auto& e : fs::directory_iterator(s.parent_path())) {
      const fs::path& p = e.path();
      if (p.extension() != ".mid" || p.filename() == "midi_score.mid") continue;
      Performance perf;
      perf.name = s.parent_path().lexically_relative(root).string();
      Piece played;
      if (!readPiece(s, perf.score) || !readPiece(p, played)) continue;
      struct Ev {
        double t;
        bool on;
        int pitch, vel;
      };
      std::vector<Ev> ev;
      for (const Note& n : played.notes) {
        ev.push_back({n.onsetSec, true, n.pitch, n.velocity});
        ev.push_back({n.offsetSec, false, n.pitch, 0});
      }
      std::stable_sort(ev.begin(), ev.end(), [](const Ev& a, const Ev& b) {
        return a.t != b.t ? a.t < b.t : (!a.on && b.on);
      });
      for (const Ev& x : ev) {
        midi::MidiEvent m;
        m.timeNs = static_cast<std::int64_t>(x.t * 1e9);
        m.size = 3;
        m.bytes[0] = x.on ? 0x90 : 0x80;
        m.bytes[1] = static_cast<std::uint8_t>(x.pitch);
        m.bytes[2] = static_cast<std::uint8_t>(x.on ? x.vel : 0);
        m.fullSize = 3;
        perf.events.push_back(m);
        perf.seconds = std::max(perf.seconds, x.t);
      }
      out.push_back(std::move(perf));
      break;  // one performance per score
    }
  }
  return out;
}

session::SessionInput inputOf(const midi::MidiEvent& e, std::int64_t originNs) {
  session::SessionInput in;
  in.timeNs = originNs + e.timeNs;
  in.status = e.bytes[0];
  in.data1 = e.bytes[1];
  in.data2 = e.bytes[2];
  return in;
}

// --- percentiles ---------------------------------------------------------------------------------
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

double micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// The same-process baseline: sorting 20,000 random numbers (a fixed amount of plain work, to read
// the figures against on a machine that may be busy).
double baselineMs() {
  std::vector<double> best;
  for (int rep = 0; rep < 15; ++rep) {
    std::vector<double> v(20000);
    unsigned x = 17;
    for (double& d : v) d = (x = x * 1664525u + 1013904223u) / 4294967296.0;
    const auto t0 = Clock::now();
    std::sort(v.begin(), v.end());
    best.push_back(micros(t0, Clock::now()) / 1000.0);
  }
  return percentile(best, 0.5);
}

// --- latency -------------------------------------------------------------------------------------
int latency(const std::vector<Performance>& perfs) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  std::vector<double> all, fingering;
  for (const Performance& p : perfs) {
    session::SessionSettings st;
    st.follow.mode = follow::FollowMode::Follow;
    session::Session s(p.score, st, kb, hand);
    // The events' stamps are "now" as they are fed: the clock starts at the first event, and each
    // is fed when its time comes (simulated, so that the measurement is of the work alone).
    const std::int64_t origin = Clock::now().time_since_epoch().count();
    std::vector<double> mine;
    for (const midi::MidiEvent& e : p.events) {
      const session::SessionInput in = inputOf(e, origin);
      const auto t0 = Clock::now();
      s.feed(in);
      const session::SessionSnapshot snap = s.snapshot(in.timeNs);
      const auto t1 = Clock::now();
      if (e.isNoteOn()) mine.push_back(micros(t0, t1));
      if (snap.motion.frameTimes.empty() && snap.phase == follow::Phase::Playing) {
        std::fprintf(stderr, "kenban_live_figures: %s: a snapshot without motion\n", p.name.c_str());
        return 1;
      }
    }
    std::printf("%-34s %5zu notes: event to snapshot p50 %.1f us, p99 %.1f us, max %.1f us\n",
                p.name.c_str(), mine.size(), percentile(mine, 0.5), percentile(mine, 0.99),
                percentile(mine, 1.0));
    all.insert(all.end(), mine.begin(), mine.end());

    // The fingering window alone: W = 32 planned from each column as a follower reaches it.
    for (Hand h : {Hand::Right, Hand::Left}) {
      std::vector<LineChord> cols = playableLineChords(p.score, h, kb, hand, PlanOptions{});
      if (cols.empty()) continue;
      IncrementalPlanner inc(cols, hand, PlanOptions{}.speed);
      for (int c = 0; c < static_cast<int>(cols.size()); ++c) {
        const auto t0 = Clock::now();
        inc.commit(c);
        inc.plan(c, 32);
        fingering.push_back(micros(t0, Clock::now()));
      }
    }
  }
  std::printf("all %zu notes: event to updated snapshot p50 %.1f us, p99 %.1f us, max %.1f us\n",
              all.size(), percentile(all, 0.5), percentile(all, 0.99), percentile(all, 1.0));
  std::printf("fingering window (W = 32), %zu column updates: p50 %.1f us, p99 %.1f us, max %.1f us\n",
              fingering.size(), percentile(fingering, 0.5), percentile(fingering, 0.99),
              percentile(fingering, 1.0));
  std::printf("baseline (sorting 20,000 random numbers, same process): %.3f ms\n", baselineMs());
  return 0;
}

// --- endurance -----------------------------------------------------------------------------------
// Resident memory, after handing the allocator's free pages back to the system (what stays
// resident without that depends on where the last free block lies, not on what is in use).
long residentKb() {
  malloc_trim(0);
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

int endurance(const std::vector<Performance>& perfs, double minutes) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const fs::path dir = fs::temp_directory_path() / ("kenban-endurance-" + std::to_string(getpid()));
  fs::create_directories(dir);
  midi::EventRing ring(4096);
  std::vector<midi::MidiEvent> batch(512);
  std::uint64_t produced = 0, drained = 0, fed = 0, takes = 0;
  double played = 0.0;
  long rssAfterFirst = 0, rssPeak = 0;
  const auto start = Clock::now();
  std::int64_t origin = 0;
  while (played < minutes * 60.0) {
    for (const Performance& p : perfs) {
      session::SessionSettings st;
      session::Session s(p.score, st, kb, hand);
      midi::TakeJournal journal;
      if (const midi::Status o = journal.open(dir, origin); !o.ok()) {
        std::fprintf(stderr, "kenban_live_figures: %s\n", o.message().c_str());
        return 2;
      }
      std::size_t next = 0;
      while (next < p.events.size() || ring.sizeApprox() > 0) {
        // The source pushes what fits; the consumer drains, journals and feeds, as the app does.
        for (int k = 0; k < 1024 && next < p.events.size(); ++k) {  // at most a quarter of the ring
          midi::MidiEvent e = p.events[next];
          e.timeNs += origin;
          if (!ring.tryPush(e)) break;
          ++produced;
          ++next;
        }
        const std::size_t n = ring.popInto(batch);
        drained += n;
        if (n) (void)journal.append(std::span(batch).first(n), batch[n - 1].timeNs);
        for (std::size_t i = 0; i < n; ++i) {
          s.feed(inputOf(batch[i], 0));
          ++fed;
          if (i % 8 == 0) (void)s.snapshot(batch[i].timeNs);
        }
      }
      s.finish(origin + static_cast<std::int64_t>(p.seconds * 1e9));
      auto done = journal.finish();
      if (!done.ok()) {
        std::fprintf(stderr, "kenban_live_figures: %s\n", done.error().toString().c_str());
        return 2;
      }
      fs::remove(*done);
      origin += static_cast<std::int64_t>((p.seconds + 1.0) * 1e9);
      played += p.seconds;
      ++takes;
      rssPeak = std::max(rssPeak, residentKb());
    }
    if (rssAfterFirst == 0) rssAfterFirst = residentKb();
    std::printf("  after %.1f min: resident %.1f MB, in use %.1f MB\n", played / 60.0, residentKb() / 1024.0,
                static_cast<double>(mallinfo2().uordblks) / (1024.0 * 1024.0));
  }
  const long rssEnd = residentKb();
  fs::remove_all(dir);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("endurance: %.1f min of performance in %zu takes, %.1f s of computing (%.0fx)\n",
              played / 60.0, static_cast<std::size_t>(takes), wall, played / wall);
  std::printf("events: %llu produced, %llu drained, %llu fed, %llu lost (ring overflow %llu)\n",
              static_cast<unsigned long long>(produced), static_cast<unsigned long long>(drained),
              static_cast<unsigned long long>(fed),
              static_cast<unsigned long long>(produced - fed),
              static_cast<unsigned long long>(ring.overflowCount()));
  std::printf("resident memory: %.1f MB after the first round, %.1f MB at the end (growth %.2f MB), peak %.1f MB\n",
              rssAfterFirst / 1024.0, rssEnd / 1024.0, (rssEnd - rssAfterFirst) / 1024.0, rssPeak / 1024.0);
  // The figures asked of the engine: nothing lost, resident memory grown by less than 5 MB.
  const bool ok = produced == fed && ring.overflowCount() == 0 && rssEnd - rssAfterFirst < 5 * 1024;
  if (!ok) std::printf("endurance: FAILED (events lost, or memory grew by 5 MB or more)\n");
  return ok ? 0 : 1;
}

}  // namespace

// --- main ----------------------------------------------------------------------------------------
int main(int argc, char** argv) {
  auto usage = [] {
    std::fprintf(stderr, "usage: kenban_live_figures latency|endurance [--corpus DIR] [--minutes N]\n");
    return 2;
  };
  if (argc < 2 || (std::string(argv[1]) != "latency" && std::string(argv[1]) != "endurance")) return usage();
  // The corpus: --corpus, else $KENBAN_CORPUS, else the one beside the source tree.
  const char* env = std::getenv("KENBAN_CORPUS");
  fs::path corpus = env && *env ? fs::path(env) : fs::path(KENBAN_CORPUS_DEFAULT);
  double minutes = 60.0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--corpus" && i + 1 < argc) {
      corpus = argv[++i];
    } else if (a == "--minutes" && i + 1 < argc) {
      char* end = nullptr;
      minutes = std::strtod(argv[++i], &end);
      if (!end || *end || !(minutes > 0.0)) {
        std::fprintf(stderr, "kenban_live_figures: --minutes must be a positive number, not '%s'\n", argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "kenban_live_figures: unknown argument '%s'\n", a.c_str());
      return usage();
    }
  }
  if (!fs::exists(corpus)) {
    std::fprintf(stderr, "kenban_live_figures: the corpus %s is absent; nothing to measure\n", corpus.string().c_str());
    return 77;  // "skipped" to ctest
  }
  const std::vector<Performance> perfs = performances(corpus);
  if (perfs.empty()) {
    std::fprintf(stderr, "kenban_live_figures: no performances under %s/performances/asap\n",
                 corpus.string().c_str());
    return 2;
  }
  if (std::string(argv[1]) == "latency") return latency(perfs);
  return endurance(perfs, minutes);
}
