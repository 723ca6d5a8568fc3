// Camera: the view of the keyboard (pure GLM, no GL). Each preset frames the keyboard and the bar
// field behind it; the distance is worked out for the aspect ratio of every frame, so that a
// resize never cuts off keys. The user may orbit and zoom from there, and reset.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace kenban {
class Keyboard;
}

namespace kenban::render {

enum class CameraPreset { Player, Top, Side };

class Camera {
 public:
  // `keyboardWidthMm`: x extent of the keys (0..width); `barFieldMm`: depth of the bar field
  // behind the keys (y from 150 to 150 + barFieldMm), framed with them.
  explicit Camera(float keyboardWidthMm = 1222.0f, float barFieldMm = 480.0f,
                  CameraPreset preset = CameraPreset::Player);
  // The keys' x extent from the geometry; the bar field from the scene's defaults (4 s at 120 mm/s).
  static Camera forKeyboard(const Keyboard& keyboard, float barFieldMm = 480.0f,
                            CameraPreset preset = CameraPreset::Player);
  static float keyboardWidthMm(const Keyboard& keyboard);

  void setPreset(CameraPreset preset);  // and reset
  CameraPreset preset() const { return preset_; }
  void orbit(float dxPx, float dyPx);   // a mouse drag: right turns the view around, down raises it
  void zoom(float wheelSteps);          // positive: closer
  void reset();                         // back to the preset's view
  void setAspect(float aspect) { aspect_ = aspect > 0 ? aspect : 1.0f; }  // for view() below

  glm::mat4 view(float aspect) const;
  glm::mat4 view() const { return view(aspect_); }
  glm::mat4 projection(float aspect) const;
  // A point of the keyboard frame in pixels of a w x h image: x, y from the top, and the depth
  // (0 near .. 1 far; outside that range the point is not in front of the camera's range).
  glm::vec3 project(glm::vec3 pointMm, int widthPx, int heightPx) const;
  glm::vec3 eye(float aspect) const;

  float keyboardWidth() const { return widthMm_; }
  float barField() const { return barFieldMm_; }

 private:
  struct Frame {
    glm::vec3 eye, target, forward, right, up;
    float distance;
  };
  Frame frame(float aspect) const;
  float fovYDeg() const;

  float widthMm_, barFieldMm_;
  CameraPreset preset_;
  float azimuthDeg_ = 0, elevationDeg_ = 0, zoom_ = 1;
  float aspect_ = 16.0f / 9.0f;
};

}  // namespace kenban::render
