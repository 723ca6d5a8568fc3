// Screen labels drawn with Dear ImGui: one backing rectangle and the text per label, all in the
// draw list's current command (one draw call for any number of labels).
#include "render/gl/labels.h"

#include <imgui.h>

namespace kenban::render {

void drawLabels(ImDrawList* drawList, std::span<const ScreenLabel> labels) {
  if (!drawList) return;
  for (const ScreenLabel& l : labels) {
    if (l.text.empty()) continue;
    const ImVec2 size = ImGui::CalcTextSize(l.text.c_str());
    const ImVec2 at(l.xPx - size.x * 0.5f, l.yPx - size.y * 0.5f);
    const unsigned alpha = (l.rgba >> 24) & 0xffu;
    const ImU32 backing = IM_COL32(16, 18, 22, alpha * 3 / 4);
    drawList->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + size.x + 3, at.y + size.y + 1), backing);
    drawList->AddText(at, l.rgba, l.text.c_str());
  }
}

}  // namespace kenban::render
