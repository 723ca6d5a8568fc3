// Sections: TOML reading helpers, parseSpeedCostConfig, defaults, file loader.
#include "fingering/speed_model.h"

#include <cassert>
#include <fstream>
#include <iterator>
#include <set>
#include <span>
#include <toml++/toml.h>

namespace kenban {

std::span<const unsigned char> embeddedSpeedCostToml();  // generated from config/costs/speed.toml

namespace {

struct Reader {
  const std::string& name;
  std::optional<LoadError> error;

  std::int64_t lineOf(const toml::node* n) const {
    return n ? static_cast<std::int64_t>(n->source().begin.line) : 0;
  }
  void fail(const toml::node* n, std::string msg) {
    if (error) return;
    LoadError e;
    e.file = name;
    if (n && n->source().begin.line) e.line = lineOf(n);
    e.message = std::move(msg);
    error = std::move(e);
  }

  // Rejects keys of `table` not in `allowed` (a typo must not silently fall back to a default).
  void onlyKeys(const toml::table& table, const std::string& where, std::set<std::string> allowed) {
    for (const auto& [k, v] : table) {
      if (!allowed.count(std::string(k.str()))) {
        fail(&v, "unknown key '" + std::string(k.str()) + "' in [" + where + "]");
      }
    }
  }

  void number(const toml::table& t, const char* key, const std::string& where, double& out,
              double lo, double hi) {
    const toml::node* n = t.get(key);
    if (!n) return;  // optional: the default stays
    std::optional<double> v = n->value<double>();
    if (!v || !(n->is_floating_point() || n->is_integer())) {
      fail(n, where + "." + key + " must be a number");
      return;
    }
    if (!(*v >= lo && *v <= hi)) {
      fail(n, where + "." + key + " = " + std::to_string(*v) + " is out of range [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return;
    }
    out = *v;
  }

  template <std::size_t N>
  void vec(const toml::node* n, const std::string& what, std::array<double, N>& out, double lo,
           double hi) {
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != N) {
      fail(n, what + " must be an array of " + std::to_string(N) + " numbers");
      return;
    }
    for (std::size_t i = 0; i < N; ++i) {
      const toml::node* e = a->get(i);
      std::optional<double> v = e->value<double>();
      if (!v || !(e->is_floating_point() || e->is_integer())) {
        fail(e, what + "[" + std::to_string(i) + "] must be a number");
        return;
      }
      if (!(*v >= lo && *v <= hi)) {
        fail(e, what + "[" + std::to_string(i) + "] = " + std::to_string(*v) + " is out of range");
        return;
      }
      out[i] = *v;
    }
  }

  void matrix(const toml::table& t, const char* key, const std::string& where,
              std::array<std::array<double, 5>, 5>& out) {
    const toml::node* n = t.get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 5) {
      fail(n, where + "." + key + " must be 5 rows of 5 numbers");
      return;
    }
    for (std::size_t r = 0; r < 5; ++r) {
      vec(a->get(r), where + "." + key + "[" + std::to_string(r) + "]", out[r], 0.0, 1e6);
    }
  }
};

}  // namespace

namespace {

Result<SpeedCostConfig> parseOnto(std::string_view text, const std::string& name, SpeedCostConfig c) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    LoadError err;
    err.file = name;
    err.line = static_cast<std::int64_t>(e.source().begin.line);
    err.message = std::string(e.description());
    return err;
  }
  Reader r{name, std::nullopt};
  r.onlyKeys(root, "top level", {"speed", "bias", "keys", "spans"});
  auto section = [&](const char* key) -> const toml::table* {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) {
      r.fail(n, std::string("[") + key + "] must be a table");
      return nullptr;
    }
    return n->as_table();
  };
  if (const toml::table* t = section("speed")) {
    r.onlyKeys(*t, "speed", {"weight", "min_dt_s"});
    r.number(*t, "weight", "speed", c.speedWeight, 0.0, 1e6);
    r.number(*t, "min_dt_s", "speed", c.minDtSec, 1e-4, 10.0);
  }
  if (const toml::table* t = section("bias")) {
    r.onlyKeys(*t, "bias", {"up", "down", "repeat_same_finger", "repeat_other_finger",
                            "same_finger_new_key", "same_finger_in_chords", "full_until_ratio", "phrase_gap_s",
                            "phrase_start", "held_finger", "held_finger_cap_s", "held_crossing",
                            "held_stretch"});
    r.matrix(*t, "up", "bias", c.up);
    r.matrix(*t, "down", "bias", c.down);
    r.number(*t, "repeat_same_finger", "bias", c.repeatSameFinger, 0.0, 1e6);
    r.number(*t, "repeat_other_finger", "bias", c.repeatOtherFinger, 0.0, 1e6);
    r.number(*t, "same_finger_new_key", "bias", c.sameFingerNewKey, 0.0, 1e6);
    r.number(*t, "same_finger_in_chords", "bias", c.sameFingerInChords, 0.0, 1e6);
    r.number(*t, "held_finger", "bias", c.heldFinger, 0.0, 1e6);
    r.number(*t, "held_finger_cap_s", "bias", c.heldFingerCapSec, 0.0, 1e6);
    r.number(*t, "held_crossing", "bias", c.heldCrossing, 0.0, 1e6);
    r.number(*t, "held_stretch", "bias", c.heldStretch, 0.0, 1e6);
    r.number(*t, "full_until_ratio", "bias", c.biasFullRatio, 1.0, 1e6);
    r.number(*t, "phrase_gap_s", "bias", c.phraseGapSec, 0.01, 1e6);
    r.number(*t, "phrase_start", "bias", c.phraseStart, 0.0, 1e6);
  }
  if (const toml::table* t = section("keys")) {
    r.onlyKeys(*t, "keys", {"thumb_on_black", "fifth_on_black", "crossing_white_to_black_thumb",
                            "crossing_across_black", "finger_use", "thumb_on_tonic",
                            "key_window_s"});
    r.number(*t, "thumb_on_black", "keys", c.thumbOnBlack, 0.0, 1e6);
    r.number(*t, "fifth_on_black", "keys", c.fifthOnBlack, 0.0, 1e6);
    r.number(*t, "crossing_white_to_black_thumb", "keys", c.crossingWhiteToBlackThumb, 0.0, 1e6);
    r.number(*t, "crossing_across_black", "keys", c.crossingAcrossBlack, 0.0, 1e6);
    r.number(*t, "thumb_on_tonic", "keys", c.thumbOnTonic, -100.0, 100.0);
    r.number(*t, "key_window_s", "keys", c.keyWindowSec, 0.1, 1e6);
    if (const toml::node* n = t->get("finger_use")) r.vec(n, "keys.finger_use", c.fingerUse, 0.0, 1e6);
  }
  if (const toml::table* t = section("spans")) {
    r.onlyKeys(*t, "spans", {"large_span", "large_span_thumb", "small_span", "stretch_weight",
                             "stretch_beyond_max", "chord_span_weight", "chord_finger_gap", "chord_stretch_weight",
                             "crossing_comfort_mm", "crossing_max_mm"});
    r.number(*t, "large_span", "spans", c.largeSpan, 0.0, 1e6);
    r.number(*t, "large_span_thumb", "spans", c.largeSpanThumb, 0.0, 1e6);
    r.number(*t, "small_span", "spans", c.smallSpan, 0.0, 1e6);
    r.number(*t, "stretch_weight", "spans", c.stretchWeight, 0.0, 1e6);
    r.number(*t, "stretch_beyond_max", "spans", c.stretchBeyondMax, 0.0, 1e6);
    r.number(*t, "chord_span_weight", "spans", c.chordSpanWeight, 0.0, 1e6);
    r.number(*t, "chord_finger_gap", "spans", c.chordFingerGap, 0.0, 1e6);
    r.number(*t, "chord_stretch_weight", "spans", c.chordStretchWeight, 0.0, 1e6);
    if (const toml::node* n = t->get("crossing_comfort_mm")) {
      r.vec(n, "spans.crossing_comfort_mm", c.crossingComfortMm, 0.0, 1000.0);
    }
    r.number(*t, "crossing_max_mm", "spans", c.crossingMaxMm, 1.0, 1000.0);
    if (!r.error) {
      for (int f = 1; f < 5; ++f) {
        if (c.crossingComfortMm[f] >= c.crossingMaxMm) {
          r.fail(t->get("crossing_max_mm") ? t->get("crossing_max_mm") : t,
                 "spans.crossing_max_mm must be greater than every spans.crossing_comfort_mm");
          break;
        }
      }
    }
  }
  if (r.error) return *r.error;
  return c;
}

}  // namespace

Result<SpeedCostConfig> parseSpeedCostConfig(std::string_view text, const std::string& name) {
  return parseOnto(text, name, defaultSpeedCostConfig());
}

SpeedCostConfig defaultSpeedCostConfig() {
  static const SpeedCostConfig kDefault = [] {
    std::span<const unsigned char> bytes = embeddedSpeedCostToml();
    Result<SpeedCostConfig> r = parseOnto(
        std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
        "config/costs/speed.toml", SpeedCostConfig{});
    assert(r.ok() && "the shipped speed.toml must parse");
    return r.ok() ? r.value() : SpeedCostConfig{};
  }();
  return kDefault;
}

Result<SpeedCostConfig> loadSpeedCostConfig(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadError e;
    e.file = path.string();
    e.message = "cannot open the file";
    return e;
  }
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parseSpeedCostConfig(text, path.string());
}

}  // namespace kenban
