// Camera: presets, orbit and zoom, and the framing distance that keeps the keyboard in view.
#include "render/gl/camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include "keyboard/keyboard.h"

namespace kenban::render {
namespace {

constexpr float kKeyLengthMm = 150.0f;
constexpr float kMargin = 0.94f;  // share of the half field of view the framed box may use

struct PresetAngles {
  float azimuthDeg, elevationDeg, fovYDeg;
};

// Azimuth 0 looks from the player's side (-y); -90 from the left end (-x).
PresetAngles anglesOf(CameraPreset p) {
  switch (p) {
    case CameraPreset::Top: return {0.0f, 90.0f, 22.0f};
    case CameraPreset::Side: return {-72.0f, 20.0f, 30.0f};
    case CameraPreset::Player: break;
  }
  return {0.0f, 38.0f, 30.0f};
}

}  // namespace

Camera::Camera(float keyboardWidthMm, float barFieldMm, CameraPreset preset)
    : widthMm_(keyboardWidthMm), barFieldMm_(barFieldMm), preset_(preset) {
  reset();
}

float Camera::keyboardWidthMm(const Keyboard& kb) {
  double w = 0;
  for (int p = kb.lowest(); p <= kb.highest(); ++p) w = std::max(w, kb.key(p).lateralMm + kb.key(p).widthMm / 2);
  return static_cast<float>(w);
}

Camera Camera::forKeyboard(const Keyboard& kb, float barFieldMm, CameraPreset preset) {
  return Camera(keyboardWidthMm(kb), barFieldMm, preset);
}

void Camera::setPreset(CameraPreset preset) {
  preset_ = preset;
  reset();
}

void Camera::reset() {
  const PresetAngles a = anglesOf(preset_);
  azimuthDeg_ = a.azimuthDeg;
  elevationDeg_ = a.elevationDeg;
  zoom_ = 1.0f;
}

void Camera::orbit(float dxPx, float dyPx) {
  constexpr float kDegPerPx = 0.25f;
  azimuthDeg_ = std::fmod(azimuthDeg_ - dxPx * kDegPerPx, 360.0f);
  elevationDeg_ = std::clamp(elevationDeg_ + dyPx * kDegPerPx, 2.0f, 90.0f);
}

void Camera::zoom(float wheelSteps) { zoom_ = std::clamp(zoom_ * std::pow(0.9f, wheelSteps), 0.2f, 4.0f); }

float Camera::fovYDeg() const { return anglesOf(preset_).fovYDeg; }

// The camera looks at the centre of the framed box from the preset's direction, from the least
// distance at which every corner of the box lies inside the field of view (solved per corner:
// |x_c| <= tan(fov_x/2) * depth, the same for y), then the user's zoom.
Camera::Frame Camera::frame(float aspect) const {
  aspect = aspect > 0 ? aspect : 1.0f;
  const float az = glm::radians(azimuthDeg_), el = glm::radians(elevationDeg_);
  Frame f{};
  const glm::vec3 dir(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
  f.forward = -dir;
  f.right = glm::vec3(std::cos(az), std::sin(az), 0.0f);
  f.up = glm::cross(f.right, f.forward);
  // The keys with the hands' room above and before them, the key bed below, and the bar field
  // behind (from the end, only its start: the keys would be lost in it).
  const float field = preset_ == CameraPreset::Side ? std::min(barFieldMm_, 60.0f) : barFieldMm_;
  const glm::vec3 lo(-20.0f, -80.0f, -20.0f), hi(widthMm_ + 20.0f, kKeyLengthMm + field, 40.0f);
  f.target = (lo + hi) * 0.5f;
  const float tanY = std::tan(glm::radians(fovYDeg()) / 2) * kMargin, tanX = tanY * aspect;
  float d = 0.0f;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    const glm::vec3 q = p - f.target;
    const float along = glm::dot(q, f.forward);
    d = std::max({d, std::abs(glm::dot(q, f.right)) / tanX - along, std::abs(glm::dot(q, f.up)) / tanY - along});
  }
  f.distance = d * zoom_;
  f.eye = f.target - f.forward * f.distance;
  return f;
}

glm::mat4 Camera::view(float aspect) const {
  const Frame f = frame(aspect);
  return glm::lookAt(f.eye, f.target, f.up);
}

glm::vec3 Camera::eye(float aspect) const { return frame(aspect).eye; }

glm::mat4 Camera::projection(float aspect) const {
  const Frame f = frame(aspect);
  const float radius = glm::length(glm::vec3(widthMm_ + 40.0f, kKeyLengthMm + barFieldMm_ + 10.0f, 60.0f)) * 0.5f;
  const float nearMm = std::max(10.0f, f.distance - radius - 300.0f);
  const float farMm = f.distance + radius + 300.0f;
  return glm::perspective(glm::radians(fovYDeg()), aspect > 0 ? aspect : 1.0f, nearMm, farMm);
}

glm::vec3 Camera::project(glm::vec3 pointMm, int widthPx, int heightPx) const {
  const float aspect = heightPx > 0 ? static_cast<float>(widthPx) / static_cast<float>(heightPx) : 1.0f;
  const glm::vec4 clip = projection(aspect) * view(aspect) * glm::vec4(pointMm, 1.0f);
  if (clip.w <= 0.0f) return {-1.0f, -1.0f, -1.0f};  // behind the camera
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {(ndc.x * 0.5f + 0.5f) * static_cast<float>(widthPx), (0.5f - ndc.y * 0.5f) * static_cast<float>(heightPx),
          ndc.z * 0.5f + 0.5f};
}

}  // namespace kenban::render
