#include "app/motion_io.h"

#include <cstdio>

namespace kenban::app {

namespace {

void appendNumber(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  s += buf;
}

}  // namespace

std::string motionCsv(const Motion& m) {
  std::string s = "time_s,hand";
  for (std::string_view n : poseParamNames()) {
    s += ',';
    s += n;
  }
  s += '\n';
  s.reserve(m.frameTimes.size() * 2 * 26 * 9);
  for (std::size_t f = 0; f < m.frameTimes.size(); ++f) {
    for (const HandMotion* h : {&m.right, &m.left}) {
      if (!h->used) continue;
      appendNumber(s, m.frameTimes[f]);
      s += h->side == Hand::Right ? ",right" : ",left";
      for (double v : h->frames[f]) {
        s += ',';
        appendNumber(s, v);
      }
      s += '\n';
    }
  }
  return s;
}

std::string motionJson(const Motion& m) {
  nlohmann::json j;
  j["fps"] = m.fps;
  j["hand_model"] = m.handModel;
  j["parameters"] = nlohmann::json::array();
  for (std::string_view n : poseParamNames()) j["parameters"].push_back(std::string(n));
  for (const HandMotion* h : {&m.right, &m.left}) {
    if (!h->used) continue;
    nlohmann::json frames = nlohmann::json::array();
    for (std::size_t f = 0; f < m.frameTimes.size(); ++f) {
      nlohmann::json row = nlohmann::json::array();
      row.push_back(m.frameTimes[f]);
      for (double v : h->frames[f]) row.push_back(v);
      frames.push_back(std::move(row));
    }
    j[handName(h->side)] = {{"frames", std::move(frames)}};
  }
  j["concerns"] = m.notesOfConcern;
  return j.dump() + "\n";
}

nlohmann::json checkJson(const MotionCheckReport& r) {
  return {{"notes", r.notes},
          {"key_press_accuracy", r.accuracy()},
          {"notes_inaccurate", r.notes - r.notesAccurate},
          {"inaccurate_examples", r.inaccurate},
          {"frame_f1", r.f1},
          {"frame_f1_bound", r.f1Bound},
          {"frame_precision", r.precision},
          {"frame_recall", r.recall},
          {"frames_scored", r.framesScored},
          {"key_frames_expected", r.keyFramesExpected},
          {"key_frames_missed",
           {{"struck_again", r.missedRestrike},
            {"finger_moves_on", r.missedFingerMoves},
            {"onset_offset_edges", r.missedEdges},
            {"let_go_early", r.missedLetGo}}},
          {"let_go_notes", r.letGoNotes},
          {"nonfinite_frames", r.nonFiniteFrames},
          {"nonfinite_examples", r.nonFiniteExamples},
          {"joint_limit_violations", r.jointViolations},
          {"joint_examples", r.jointExamples},
          {"finger_collisions", r.collisions},
          {"collision_examples", r.collisionExamples},
          {"thumb_under_contacts", r.thumbUnderContacts},
          {"accidental_presses", r.accidentalPresses},
          {"accidental_examples", r.accidentalExamples},
          {"peak_speed_right_mps", r.peakSpeedRightMps},
          {"peak_speed_left_mps", r.peakSpeedLeftMps},
          {"fast_notes", r.fastNotes}};
}

std::string checkText(const MotionCheckReport& r) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "motion check\n"
                "  key-press accuracy   %6.2f %%  (%d of %d notes)\n"
                "  frame key-press F1   %8.4f  (precision %.4f, recall %.4f, %d frames)\n"
                "  ... at most          %8.4f  (each hand holding five keys within its widest span, each until\n"
                "                                it strikes a key beyond that span or the same key again)\n"
                "  non-finite frames    %6ld\n"
                "  joint-limit breaks   %6ld\n"
                "  finger collisions    %6ld  (and %ld thumb-under contacts, not counted)\n"
                "  accidental presses   %6ld\n"
                "  peak hand speed      right %.2f m/s, left %.2f m/s\n",
                100.0 * r.accuracy(), r.notesAccurate, r.notes, r.f1, r.precision, r.recall,
                r.framesScored, r.f1Bound, r.nonFiniteFrames, r.jointViolations, r.collisions, r.thumbUnderContacts,
                r.accidentalPresses, r.peakSpeedRightMps, r.peakSpeedLeftMps);
  std::string s = buf;
  const long missed = r.missedRestrike + r.missedFingerMoves + r.missedEdges + r.missedLetGo;
  std::snprintf(buf, sizeof buf,
                "  keys not down        %6ld key-frames of %ld (%.1f %%): struck again %ld, finger moves on %ld,\n"
                "                       onset/offset edges %ld, let go early %ld\n",
                missed, r.keyFramesExpected, r.keyFramesExpected ? 100.0 * missed / r.keyFramesExpected : 0.0,
                r.missedRestrike, r.missedFingerMoves, r.missedEdges, r.missedLetGo);
  s += buf;
  auto list = [&](const char* what, const std::vector<std::string>& v) {
    for (const std::string& x : v) s += std::string("  ") + what + ": " + x + "\n";
  };
  list("not pressed", r.inaccurate);
  list("non-finite", r.nonFiniteExamples);
  list("joint", r.jointExamples);
  list("collision", r.collisionExamples);
  list("accidental", r.accidentalExamples);
  list("fast", r.fastNotes);
  list("let go early", r.letGoNotes);
  return s;
}

}  // namespace kenban::app
