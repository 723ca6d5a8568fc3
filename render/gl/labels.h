// Screen labels: text placed at projected scene points (fingertip numbers, bar fingers, the
// scene model's labels), drawn with Dear ImGui over the 3D scene.
#pragma once

#include <cstdint>
#include <span>
#include <string>

struct ImDrawList;

namespace kenban::render {

struct ScreenLabel {
  float xPx = 0, yPx = 0;             // the label's centre, pixels from the top left
  std::string text;
  std::uint32_t rgba = 0xffffffffu;   // 0xAABBGGRR (IM_COL32)
};

// Draws each label centred on its point, on a dark rounded backing so that it reads on any
// colour. Needs a current ImGui context (its font).
void drawLabels(ImDrawList* drawList, std::span<const ScreenLabel> labels);

}  // namespace kenban::render
