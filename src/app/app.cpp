// The kenban command line. Sections: plan, eval, dispatch.
#include "app/app.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/common.h"
#include "app/motion_io.h"
#include "app/follow_cmd.h"
#include "app/ports_cmd.h"
#ifdef KENBAN_HAVE_RENDER
#include "app/render_cmd.h"
#include "app/window_cmd.h"
#endif
#include "app/send_cmd.h"
#include "app/stats_cmd.h"
#include "fingering/match_rates.h"
#include "music/pig.h"
#include "music/pitch.h"

namespace kenban::app {

namespace {

using Clock = std::chrono::steady_clock;

std::string pct(double v) { return std::isnan(v) ? "   -  " : num("%5.1f%%", 100.0 * v); }

// --- plan ------------------------------------------------------------------------------------
struct PlanArgs {
  std::string input;
  std::string hand;
  std::string keyboard;
  std::string cost = "speed";
  std::string costConfig;
  std::string fingeringOut;
  bool strict = false;
  bool noList = false;
  bool json = false;
  std::string motionOut;   // .csv or .json
  double fps = 120.0;
  bool check = false;
  std::string reportOut;   // the check's figures as JSON
};

// The fingering of one hand as lines of "time  pitch:finger ..." (chords joined with '+').
void printHandListing(std::ostream& os, const Piece& piece, const std::vector<int>& finger, Hand h) {
  std::vector<Chord> chords = groupChords(piece, h);
  if (chords.empty()) return;
  int count = 0;
  for (const Note& n : piece.notes) count += n.hand == h ? 1 : 0;
  os << handName(h) << " hand, " << count << " notes:\n";
  const int perLine = 12;
  for (std::size_t i = 0; i < chords.size(); ++i) {
    if (i % perLine == 0) os << (i ? "\n" : "") << num("%9.3f s ", chords[i].onsetSec);
    std::string names, fingers;
    for (std::size_t k = 0; k < chords[i].notes.size(); ++k) {
      const Note& n = piece.notes[chords[i].notes[k]];
      if (k) {
        names += "+";
        fingers += "+";
      }
      names += n.spelling.empty() ? spellPitch(n.pitch) : n.spelling;
      const int f = finger[chords[i].notes[k]];
      fingers += f ? std::to_string(f) : "-";
    }
    os << ' ' << names << ':' << fingers;
  }
  os << "\n";
}

int runPlan(const PlanArgs& a) {
  if (!(a.fps >= 1.0 && a.fps <= 1000.0)) {
    throw InputError("--fps " + num("%g", a.fps) + ": must be between 1 and 1000 frames per second");
  }
  if (!a.motionOut.empty()) {
    const std::string ext = std::filesystem::path(a.motionOut).extension().string();
    if (ext != ".csv" && ext != ".json") {
      throw InputError("--motion " + a.motionOut + ": the file must end in .csv or .json");
    }
  }
  if (!a.reportOut.empty() && !a.check) throw InputError("--report needs --check");
  std::optional<std::filesystem::path> in;
  if (!a.input.empty()) in = a.input;
  LoadedPiece lp = loadPiece(in, a.strict);
  const HandModel hand = loadHand(a.hand);
  const Keyboard keyboard = loadKeyboard(a.keyboard);
  const PlanOptions opt = loadPlanOptions(a.cost, a.costConfig);
  const HandShare share = shareHands(lp, keyboard, hand);
  const std::vector<int>& shared = share.taken;

  const auto t0 = Clock::now();
  PlanResult r = planFingering(lp.piece, keyboard, hand, opt);
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();

  // Motion and its check.
  std::optional<Motion> motion;
  std::optional<MotionCheckReport> report;
  double motionSec = 0.0, checkSec = 0.0;
  if (!a.motionOut.empty() || a.check) {
    MotionConfig mc;
    mc.fps = a.fps;
    const auto m0 = Clock::now();
    motion = planMotion(lp.piece, r.finger, keyboard, hand, mc);
    motionSec = std::chrono::duration<double>(Clock::now() - m0).count();
    if (a.check) {
      const auto c0 = Clock::now();
      report = checkMotion(lp.piece, r.finger, keyboard, hand, *motion);
      checkSec = std::chrono::duration<double>(Clock::now() - c0).count();
    }
  }

  if (!a.fingeringOut.empty()) writeFileAtomic(a.fingeringOut, writePig(lp.piece, r.finger));
  if (motion && !a.motionOut.empty()) {
    const bool csv = std::filesystem::path(a.motionOut).extension() == ".csv";
    writeFileAtomic(a.motionOut, csv ? motionCsv(*motion) : motionJson(*motion));
  }
  if (report && !a.reportOut.empty()) writeFileAtomic(a.reportOut, checkJson(*report).dump(2) + "\n");

  std::ostream& os = std::cout;
  const int total = static_cast<int>(lp.piece.notes.size());
  if (a.json) {
    nlohmann::json j;
    j["piece"] = lp.name;
    j["hands_from"] = lp.handMethod;
    j["taken_by_other_hand"] = shared;
    j["rolled"] = share.rolled;
    j["cost_model"] = a.cost;
    j["hand_model"] = hand.name;
    auto handJson = [](const HandPlanStats& s) {
      return nlohmann::json{{"notes", s.notes}, {"chords", s.chords}, {"cost", s.cost},
                            {"unfingered", s.unfingered}, {"span_violations", s.spanViolations}};
    };
    j["right"] = handJson(r.right);
    j["left"] = handJson(r.left);
    j["notes"] = total;
    j["seconds"] = sec;
    j["fingers"] = r.finger;
    j["concerns"] = r.notesOfConcern;
    j["warnings"] = lp.piece.warnings;
    if (motion) {
      j["motion"] = {{"frames", motion->frameTimes.size()}, {"fps", motion->fps},
                     {"seconds", motionSec}, {"concerns", motion->notesOfConcern},
                     {"held_keys_let_go_early", motion->heldReleasedEarly}};
    }
    if (report) j["check"] = checkJson(*report);
    os << j.dump(2) << "\n";
    return kExitOk;
  }
  os << "kenban plan: " << lp.name << "\n";
  os << "hands assigned from: " << lp.handMethod << "\n";
  // The first ten of a list, one line each, and how many more.
  auto firstTen = [&](std::size_t count, auto&& line) {
    for (std::size_t k = 0; k < std::min<std::size_t>(count, 10); ++k) line(k);
    if (count > 10) os << "  ... and " << count - 10 << " more\n";
  };
  if (!shared.empty()) {
    os << "chords wider than a hand: " << shared.size() << (shared.size() == 1 ? " note" : " notes")
       << " taken by the other hand\n";
    firstTen(shared.size(), [&](std::size_t k) {
      const Note& n = lp.piece.notes[static_cast<std::size_t>(shared[k])];
      os << "  note " << shared[k] << " (" << spellPitch(n.pitch) << " at " << num("%.3f", n.onsetSec) << " s): "
         << handName(n.hand) << " hand\n";
    });
  }
  if (!share.rolled.empty()) {
    os << "chords too wide to hold with a key inside: " << share.rolled.size()
       << (share.rolled.size() == 1 ? " chord" : " chords") << " rolled from the bottom\n";
    firstTen(share.rolled.size(), [&](std::size_t k) {
      const std::vector<int>& c = share.rolled[k];
      const Note& first = lp.piece.notes[static_cast<std::size_t>(c.front())];
      os << "  " << handName(first.hand) << " hand at " << num("%.3f", first.onsetSec) << " s:";
      for (int i : c) os << " " << spellPitch(lp.piece.notes[static_cast<std::size_t>(i)].pitch);
      os << " (notes";
      for (int i : c) os << " " << i;
      os << ")\n";
    });
  }
  os << "\n";
  if (!a.noList) {
    printHandListing(os, lp.piece, r.finger, Hand::Right);
    os << "\n";
    printHandListing(os, lp.piece, r.finger, Hand::Left);
    os << "\n";
  }
  for (const std::string& w : lp.piece.warnings) os << "tolerated: " << w << "\n";
  const std::size_t shown = std::min<std::size_t>(r.notesOfConcern.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) os << "note: " << r.notesOfConcern[i] << "\n";
  if (r.notesOfConcern.size() > shown) {
    os << "note: ... and " << r.notesOfConcern.size() - shown << " more\n";
  }
  os << "summary\n";
  os << "  hand   notes  chords       cost  unfingered  span-limit breaks\n";
  for (Hand h : {Hand::Right, Hand::Left}) {
    const HandPlanStats& s = h == Hand::Right ? r.right : r.left;
    char line[160];
    std::snprintf(line, sizeof line, "  %-5s %6d %7d %10.2f %11d %18d\n", handName(h), s.notes,
                  s.chords, s.cost, s.unfingered, s.spanViolations);
    os << line;
  }
  const int other = total - r.right.notes - r.left.notes;
  if (other > 0) os << "  " << other << " notes in no hand (not planned)\n";
  os << "  cost model: " << a.cost << (a.costConfig.empty() ? "" : " (" + a.costConfig + ")")
     << ", hand: " << hand.name << ", keyboard: " << keyboard.lowest() << ".." << keyboard.highest()
     << "\n";
  os << "  planned " << total << " notes in " << num("%.3f", sec * 1000.0) << " ms";
  if (sec > 0) os << " (" << num("%.0f", total / sec) << " notes/s)";
  os << "\n";
  if (!a.fingeringOut.empty()) os << "  fingering written to " << a.fingeringOut << " (PIG format)\n";
  if (motion) {
    const std::size_t shownM = std::min<std::size_t>(motion->notesOfConcern.size(), 10);
    for (std::size_t i = 0; i < shownM; ++i) os << "motion: " << motion->notesOfConcern[i] << "\n";
    if (motion->notesOfConcern.size() > shownM) {
      os << "motion: ... and " << motion->notesOfConcern.size() - shownM << " more\n";
    }
    os << "  motion: " << motion->frameTimes.size() << " frames at " << num("%g", motion->fps)
       << " fps in " << num("%.3f", motionSec * 1000.0) << " ms";
    if (!a.motionOut.empty()) os << ", written to " << a.motionOut;
    os << "\n";
    if (motion->heldReleasedEarly > 0) {
      os << "  motion: " << motion->heldReleasedEarly
         << " held keys let go before their note-off, where the hand had to move on\n";
    }
  }
  if (report) {
    os << checkText(*report);
    os << "  checked in " << num("%.3f", checkSec * 1000.0) << " ms";
    if (!a.reportOut.empty()) os << ", report written to " << a.reportOut;
    os << "\n";
  }
  return kExitOk;
}

// --- eval ------------------------------------------------------------------------------------
struct EvalArgs {
  std::vector<std::string> files;
  std::string corpus;
  bool json = false;
  std::string hand;
  std::string cost = "speed";
  std::string costConfig;
};

Piece loadPigOrThrow(const std::string& path) {
  Result<Piece> p = loadPig(path);
  if (!p) throw InputError(p.error().toString());
  return std::move(p.value());
}

nlohmann::json ratesJson(const MatchRates& r) {
  auto v = [](double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); };
  return {{"M_gen", v(r.gen)}, {"M_high", v(r.high)}, {"M_soft", v(r.soft)}, {"M_rec", v(r.rec)}};
}

nlohmann::json reportJson(const MatchReport& r) {
  return {{"both", ratesJson(r.both)}, {"right", ratesJson(r.right)}, {"left", ratesJson(r.left)},
          {"notes", r.notes}, {"right_notes", r.rightNotes}, {"left_notes", r.leftNotes},
          {"unfingered", r.unfingered}, {"truths", r.truths}, {"pieces", r.pieces}};
}

void printRatesTable(std::ostream& os, const MatchReport& r) {
  os << "          M_gen   M_high  M_soft  M_rec\n";
  auto row = [&](const char* name, const MatchRates& m) {
    os << "  " << name << "  " << pct(m.gen) << "  " << pct(m.high) << "  " << pct(m.soft) << "  "
       << pct(m.rec) << "\n";
  };
  row("both  ", r.both);
  row("right ", r.right);
  row("left  ", r.left);
}

int runEvalFiles(const EvalArgs& a) {
  if (a.files.size() < 2) {
    throw InputError("eval: give an estimate and at least one ground truth (EST.txt GT1.txt ...), "
                     "or --corpus DIR");
  }
  Piece est = loadPigOrThrow(a.files[0]);
  std::vector<Piece> truths;
  std::vector<std::string> names;
  for (std::size_t i = 1; i < a.files.size(); ++i) {
    truths.push_back(loadPigOrThrow(a.files[i]));
    names.push_back(a.files[i]);
  }
  Result<MatchReport> r = evaluateFingering(est, a.files[0], truths, names);
  if (!r) throw InputError(r.error().toString());
  if (a.json) {
    nlohmann::json j = reportJson(r.value());
    j["estimate"] = a.files[0];
    j["truths"] = names;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "kenban eval: " << a.files[0] << " against " << names.size() << " ground truth"
              << (names.size() > 1 ? "s" : "") << ", " << r->notes << " notes\n";
    printRatesTable(std::cout, r.value());
  }
  return kExitOk;
}

int runEvalCorpus(const EvalArgs& a) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(a.corpus, ec)) throw InputError("--corpus " + a.corpus + ": not a folder");
  const HandModel hand = loadHand(a.hand);
  const Keyboard keyboard;
  const PlanOptions opt = loadPlanOptions(a.cost, a.costConfig);
  const std::string suffix = "-1_fingering.txt";

  std::vector<fs::path> firsts;
  for (auto it = fs::recursive_directory_iterator(a.corpus, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const std::string fn = it->path().filename().string();
    if (it->is_regular_file() && fn.size() > suffix.size() &&
        fn.compare(fn.size() - suffix.size(), suffix.size(), suffix) == 0) {
      firsts.push_back(it->path());
    }
  }
  std::sort(firsts.begin(), firsts.end());
  if (firsts.empty()) throw InputError("--corpus " + a.corpus + ": no NAME-1_fingering.txt files");

  struct Row {
    std::string group, piece;
    MatchReport report;
  };
  std::vector<Row> rows;
  double planSec = 0.0;
  long plannedNotes = 0;
  for (const fs::path& first : firsts) {
    const std::string fn = first.filename().string();
    const std::string stem = fn.substr(0, fn.size() - suffix.size());
    Piece piece = loadPigOrThrow(first.string());
    Piece input = piece;
    for (Note& n : input.notes) n.finger = n.fingerEnd = 0;  // the finger column is ignored
    const auto t0 = Clock::now();
    PlanResult plan = planFingering(input, keyboard, hand, opt);
    planSec += std::chrono::duration<double>(Clock::now() - t0).count();
    plannedNotes += static_cast<long>(input.notes.size());
    Piece est = input;
    for (std::size_t i = 0; i < est.notes.size(); ++i) est.notes[i].finger = plan.finger[i];
    std::vector<Piece> truths;
    std::vector<std::string> names;
    for (int k = 1; k < 100; ++k) {
      const fs::path gt = first.parent_path() / (stem + "-" + std::to_string(k) + "_fingering.txt");
      if (!fs::exists(gt, ec)) break;
      truths.push_back(loadPigOrThrow(gt.string()));
      names.push_back(gt.string());
    }
    Result<MatchReport> r = evaluateFingering(est, first.string(), truths, names);
    if (!r) throw InputError(r.error().toString());
    fs::path rel = fs::relative(first.parent_path(), a.corpus, ec);
    rows.push_back({rel.empty() || rel == "." ? std::string(".") : rel.string(), stem, r.value()});
  }

  std::map<std::string, std::vector<MatchReport>> byGroup;
  std::vector<MatchReport> all;
  for (const Row& row : rows) {
    byGroup[row.group].push_back(row.report);
    all.push_back(row.report);
  }
  const MatchReport overall = meanReport(all);
  if (a.json) {
    nlohmann::json j;
    j["corpus"] = a.corpus;
    j["cost_model"] = a.cost;
    j["hand_model"] = hand.name;
    for (const Row& row : rows) {
      nlohmann::json pj = reportJson(row.report);
      pj["group"] = row.group;
      pj["piece"] = row.piece;
      j["pieces"].push_back(pj);
    }
    for (const auto& [g, reps] : byGroup) j["groups"][g] = reportJson(meanReport(reps));
    j["mean"] = reportJson(overall);
    j["plan_seconds"] = planSec;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::ostream& os = std::cout;
  os << "kenban eval --corpus " << a.corpus << " (cost model " << a.cost << ", hand " << hand.name
     << ")\n";
  os << "  piece                                   truths  notes   M_gen  M_high  M_soft   M_rec\n";
  for (const Row& row : rows) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-40s %5d %6d  %s %s %s %s\n",
                  (row.group + "/" + row.piece).c_str(), row.report.truths, row.report.notes,
                  pct(row.report.both.gen).c_str(), pct(row.report.both.high).c_str(),
                  pct(row.report.both.soft).c_str(), pct(row.report.both.rec).c_str());
    os << line;
  }
  os << "\nmean over pieces, both hands (right / left):\n";
  os << "  group            pieces   M_gen           M_high          M_soft          M_rec\n";
  auto groupLine = [&](const std::string& g, const MatchReport& m) {
    char line[320];
    std::snprintf(line, sizeof line, "  %-16s %6d   %s (%s/%s) %s (%s/%s) %s %s\n", g.c_str(),
                  m.pieces, pct(m.both.gen).c_str(), pct(m.right.gen).c_str(),
                  pct(m.left.gen).c_str(), pct(m.both.high).c_str(), pct(m.right.high).c_str(),
                  pct(m.left.high).c_str(), pct(m.both.soft).c_str(), pct(m.both.rec).c_str());
    os << line;
  };
  for (const auto& [g, reps] : byGroup) groupLine(g, meanReport(reps));
  groupLine("all", overall);
  os << "  planned " << plannedNotes << " notes in " << num("%.1f", planSec * 1000.0) << " ms\n";
  return kExitOk;
}

// --- dispatch ------------------------------------------------------------------------------------
void addPlanOptions(CLI::App* sub, PlanArgs& a) {
  sub->add_option("input", a.input,
                  "Piece to plan: a Standard MIDI File (.mid .midi .kar .rmi), a MusicXML score "
                  "(.musicxml .xml .mxl) or a PIG fingering file (.txt); without it, the built-in default "
                  "piece (Bach, BWV 846)");
  sub->add_option("--hand", a.hand,
                  "Hand model: a preset (adult-large, adult-medium, adult-small, child-8) or a "
                  "hand file (.toml); default adult-medium");
  sub->add_option("--keyboard", a.keyboard, "Keyboard: a preset (88, 76, 61) or a file; default 88");
  sub->add_option("--cost", a.cost, "Cost model: speed (hand speed + transition bias) or parncutt")
      ->check(CLI::IsMember({"speed", "parncutt"}));
  sub->add_option("--cost-config", a.costConfig,
                  "Weights for the speed model (a copy of config/costs/speed.toml)");
  sub->add_option("--fingering", a.fingeringOut, "Write the fingering here in PIG format");
  sub->add_flag("--strict", a.strict, "Reject MIDI files that break the standard in any way");
  sub->add_flag("--no-list", a.noList, "Print only the summary, not the fingering");
  sub->add_flag("--json", a.json, "Print the result as JSON");
  sub->add_option("--motion", a.motionOut,
                  "Write the hand motion (26 parameters per hand per frame) to OUT.csv or OUT.json");
  sub->add_option("--fps", a.fps, "Frames per second of the motion (default 120)");
  sub->add_flag("--check", a.check,
                "Plan the motion and measure it: key-press accuracy, frame F1, joint limits, "
                "finger collisions, accidental presses, hand speed");
  sub->add_option("--report", a.reportOut, "With --check: write the figures to this JSON file");
}

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"kenban: a keyboard companion that plans piano fingering and hand motion.\n"
               "With no command it opens the window (the options below); run `kenban COMMAND --help`\n"
               "for a command's options."};
  app.set_version_flag("--version", std::string("kenban ") + KENBAN_VERSION);
  app.require_subcommand(0, 1);

  PlanArgs planArgs;
  CLI::App* plan = app.add_subcommand(
      "plan", "Plan the fingering of a piece for both hands (optimal over the whole piece) and "
              "print it with a summary; optionally write it as a PIG file");
  addPlanOptions(plan, planArgs);

  EvalArgs evalArgs;
  CLI::App* eval = app.add_subcommand(
      "eval", "Score fingerings against ground truths with the four match rates (M_gen, M_high, "
              "M_soft, M_rec): EST.txt GT1.txt [GT2.txt ...], or plan and score a whole corpus");
  eval->add_option("files", evalArgs.files, "Estimate PIG file, then one or more ground truths");
  eval->add_option("--corpus", evalArgs.corpus,
                   "Plan every NAME-1_fingering.txt under DIR (its fingers ignored) and score it "
                   "against all NAME-k_fingering.txt");
  eval->add_flag("--json", evalArgs.json, "Print the rates as JSON");
  eval->add_option("--hand", evalArgs.hand, "Hand model for --corpus (preset or file)");
  eval->add_option("--cost", evalArgs.cost, "Cost model for --corpus: speed or parncutt")
      ->check(CLI::IsMember({"speed", "parncutt"}));
  eval->add_option("--cost-config", evalArgs.costConfig, "Weights for the speed model (--corpus)");

  SendArgs sendArgs;
  CLI::App* send = addSendCommand(app, sendArgs);
  FollowArgs followArgs;
  CLI::App* followCmd = addFollowCommand(app, followArgs);
  StatsArgs statsArgs;
  CLI::App* stats = addStatsCommand(app, statsArgs);
  PortsArgs portsArgs;
  CLI::App* ports = addPortsCommand(app, portsArgs);
#ifdef KENBAN_HAVE_RENDER
  RenderArgs renderArgs;
  CLI::App* renderCmd = addRenderCommand(app, renderArgs);
  WindowArgs windowArgs;
  addWindowOptions(app, windowArgs);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kenban: " << e.what() << "\n(run `kenban --help` for the commands)\n";
    return kExitBadInput;
  }

  try {
    if (*plan) return runPlan(planArgs);
    if (*send) return runSend(sendArgs);
    if (*followCmd) return runFollow(followArgs);
    if (*stats) return runStats(statsArgs);
    if (*ports) return runPorts(portsArgs);
#ifdef KENBAN_HAVE_RENDER
    if (*renderCmd) return runRender(renderArgs);
#endif
    if (*eval) {
      if (!evalArgs.corpus.empty()) {
        if (!evalArgs.files.empty()) throw InputError("eval: give either files or --corpus, not both");
        return runEvalCorpus(evalArgs);
      }
      return runEvalFiles(evalArgs);
    }
    // No subcommand: the window (without the renderer, the plan of the default piece).
#ifdef KENBAN_HAVE_RENDER
    return runWindow(windowArgs);
#else
    return runPlan(PlanArgs{});
#endif
  } catch (const InputError& e) {
    std::cerr << "kenban: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "kenban: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace kenban::app
