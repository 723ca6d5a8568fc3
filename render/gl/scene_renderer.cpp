// SceneRenderer: shaders, meshes (a unit box, a unit capsule) and per-frame instance lists.
// Sections: shaders, meshes, instance lists (keys, bars, hands), drawing, labels.
#include "render/gl/scene_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <glm/vec4.hpp>

#include "render/gl/gl.h"

namespace kenban::render {

glm::vec3 colours::light(KeyLight l) {
  switch (l) {
    case KeyLight::Correct: return kCorrect;
    case KeyLight::Wrong: return kWrong;
    case KeyLight::Timing: return kTiming;
    case KeyLight::Missed: return kMissed;
    case KeyLight::None: break;
  }
  return kWhiteKey;
}

namespace {

constexpr float kKeyLengthMm = 150.0f;
constexpr float kWhiteGapMm = 1.0f;     // between neighbouring white keys
constexpr float kKeyBottomMm = -14.0f;  // white keys' underside (the key bed's top)
constexpr float kBlackBottomMm = -4.0f;
constexpr float kBarLowMm = 1.5f;       // bars float this far above the black-key tops
constexpr float kBarThickMm = 3.0f;

// --- shaders --------------------------------------------------------------------------------

// Shared lighting: a directional light from above, front left, a sky/ground ambient, and a
// Blinn highlight so the black keys read as glossy and raised.
constexpr const char* kLighting = R"(
uniform vec3 uEye;
uniform float uGloss;
vec3 shade(vec3 base, vec3 n, vec3 world) {
  n = normalize(n);
  vec3 l = normalize(vec3(-0.3, -0.35, 0.89));
  float diffuse = max(dot(n, l), 0.0);
  float ambient = mix(0.28, 0.46, n.z * 0.5 + 0.5);
  vec3 v = normalize(uEye - world);
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 48.0) * uGloss;
  return base * (ambient + 0.62 * diffuse) + vec3(spec);
}
)";

constexpr const char* kBoxVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 iMin;
layout(location = 3) in vec3 iSize;
layout(location = 4) in vec4 iColour;
uniform mat4 uViewProj;
out vec3 vNormal;
out vec3 vWorld;
out vec4 vColour;
out vec3 vEdgeMm;
flat out vec3 vSizeMm;
void main() {
  vSizeMm = iSize;
  vec3 w = iMin + aPos * iSize;
  vWorld = w;
  vNormal = aNormal;
  vColour = iColour;
  vEdgeMm = aPos * iSize;
  gl_Position = uViewProj * vec4(w, 1.0);
}
)";

constexpr const char* kBoxFsHead = R"(#version 330 core
in vec3 vNormal;
in vec3 vWorld;
in vec4 vColour;
in vec3 vEdgeMm;
flat in vec3 vSizeMm;
out vec4 fragColour;
)";

// The top faces darken within a millimetre of their side edges: the keys' rounded edges, which
// also keep the gaps between white keys visible from far away.
constexpr const char* kBoxFsMain = R"(
void main() {
  vec3 base = vColour.rgb;
  if (vNormal.z > 0.5) {
    float dx = min(vEdgeMm.x, vSizeMm.x - vEdgeMm.x);
    float dy = min(vEdgeMm.y, vSizeMm.y - vEdgeMm.y);
    base *= mix(0.7, 1.0, smoothstep(0.0, 1.2, min(dx, dy)));
  }
  fragColour = vec4(shade(base, vNormal, vWorld), vColour.a);
}
)";

// Capsules are ray-cast: each instance draws its oriented bounding box (12 triangles, back faces
// culled), and the fragment shader intersects the eye's ray with the capsule, discarding what
// misses and writing the hit's depth. A software rasteriser pays per triangle, so a tessellated
// capsule of hundreds of triangles would cost far more than these few pixels of arithmetic.
constexpr const char* kCapsuleVs = R"(#version 330 core
layout(location = 0) in vec3 aCorner;  // the box corner in the capsule's frame: x, y, z in -1..1
layout(location = 1) in float aEnd;    // 0: the corner lies beyond a, 1: beyond b
layout(location = 2) in vec4 iA;       // a (mm), radius (mm)
layout(location = 3) in vec3 iB;
layout(location = 4) in vec4 iColour;
uniform mat4 uViewProj;
out vec3 vWorld;
flat out vec4 vA;
flat out vec3 vB;
out vec4 vColour;
void main() {
  vec3 axis = iB - iA.xyz;
  float len = length(axis);
  vec3 w = len > 1e-4 ? axis / len : vec3(0.0, 0.0, 1.0);
  vec3 helper = abs(w.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 u = normalize(cross(helper, w));
  vec3 v = cross(w, u);
  // A little larger than the capsule, so that its silhouette never touches the box's edges.
  float r = iA.w * 1.02;
  vec3 p = mix(iA.xyz, iB, aEnd) + r * (aCorner.x * u + aCorner.y * v + aCorner.z * w);
  vWorld = p;
  vA = iA;
  vB = iB;
  vColour = iColour;
  gl_Position = uViewProj * vec4(p, 1.0);
}
)";

constexpr const char* kCapsuleFs = R"(
in vec3 vWorld;
flat in vec4 vA;
flat in vec3 vB;
in vec4 vColour;
uniform mat4 uViewProj;
out vec4 fragColour;
void main() {
  vec3 ro = uEye;
  vec3 rd = normalize(vWorld - uEye);
  vec3 a = vA.xyz;
  float r = vA.w;
  vec3 ba = vB - a;
  vec3 oa = ro - a;
  float baba = dot(ba, ba), bard = dot(ba, rd), baoa = dot(ba, oa), rdoa = dot(rd, oa), oaoa = dot(oa, oa);
  // The infinite cylinder around the axis: A t^2 + 2 B t + C = 0 (scaled by |ba|^2).
  float A = baba - bard * bard;
  float B = baba * rdoa - baoa * bard;
  float C = baba * oaoa - baoa * baoa - r * r * baba;
  float h = B * B - A * C;
  float t = -1.0;
  vec3 n = vec3(0.0, 0.0, 1.0);
  if (h >= 0.0 && A > 1e-6) {
    t = (-B - sqrt(h)) / A;
    float y = baoa + t * bard;
    if (y > 0.0 && y < baba) {
      vec3 q = oa + t * rd;
      n = (q - ba * (y / baba)) / r;
    } else {
      t = -1.0;
      // Past an end: the sphere there (the ray enters the capsule through it, or not at all).
      vec3 c = y <= 0.0 ? a : vB;
      vec3 oc = ro - c;
      float b2 = dot(oc, rd), c2 = dot(oc, oc) - r * r, h2 = b2 * b2 - c2;
      if (h2 >= 0.0) {
        t = -b2 - sqrt(h2);
        n = (oc + t * rd) / r;
      }
    }
  } else {
    // Along the axis (or a zero-length capsule): the nearer sphere.
    for (int k = 0; k < 2; ++k) {
      vec3 c = k == 0 ? a : vB;
      vec3 oc = ro - c;
      float b2 = dot(oc, rd), c2 = dot(oc, oc) - r * r, h2 = b2 * b2 - c2;
      if (h2 >= 0.0) {
        float tk = -b2 - sqrt(h2);
        if (tk > 0.0 && (t < 0.0 || tk < t)) {
          t = tk;
          n = (oc + tk * rd) / r;
        }
      }
    }
  }
  if (t <= 0.0) discard;
  vec3 hit = ro + t * rd;
  vec4 clip = uViewProj * vec4(hit, 1.0);
  gl_FragDepth = clamp(0.5 * clip.z / clip.w + 0.5, 0.0, 1.0);
  fragColour = vec4(shade(vColour.rgb, n, hit), vColour.a);
}
)";

GLuint compile(GLenum type, const std::string& src, const char* name, std::string& error) {
  GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok) return s;
  char log[2048] = {};
  glGetShaderInfoLog(s, sizeof log, nullptr, log);
  glDeleteShader(s);
  error = std::string("the ") + name + " shader does not compile: " + log;
  return 0;
}

GLuint link(const std::string& vs, const std::string& fs, const char* name, std::string& error) {
  const std::string vsName = std::string(name) + " vertex", fsName = std::string(name) + " fragment";
  GLuint v = compile(GL_VERTEX_SHADER, vs, vsName.c_str(), error);
  if (!v) return 0;
  GLuint f = compile(GL_FRAGMENT_SHADER, fs, fsName.c_str(), error);
  if (!f) {
    glDeleteShader(v);
    return 0;
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok) return p;
  char log[2048] = {};
  glGetProgramInfoLog(p, sizeof log, nullptr, log);
  glDeleteProgram(p);
  error = std::string("the ") + name + " program does not link: " + log;
  return 0;
}

// --- meshes ---------------------------------------------------------------------------------

struct BoxInstance {
  glm::vec3 lo, size;
  glm::vec4 colour;
};

struct CapsuleInstance {
  glm::vec4 aRadius;
  glm::vec3 b;
  glm::vec4 colour;
};

// A unit box 0..1 with flat normals: 6 faces x 4 corners, 36 indices.
void boxMesh(std::vector<float>& v, std::vector<unsigned>& idx) {
  const int axes[6][3] = {{0, 1, 2}, {0, 1, 2}, {1, 2, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 1}};
  for (int f = 0; f < 6; ++f) {
    const int n = axes[f][2], a = axes[f][0], b = axes[f][1];
    const float side = (f % 2) ? 1.0f : 0.0f;
    const unsigned base = static_cast<unsigned>(v.size() / 6);
    for (int c = 0; c < 4; ++c) {
      float p[3], nn[3] = {0, 0, 0};
      p[n] = side;
      p[a] = (c == 1 || c == 2) ? 1.0f : 0.0f;
      p[b] = (c >= 2) ? 1.0f : 0.0f;
      nn[n] = side > 0 ? 1.0f : -1.0f;
      v.insert(v.end(), {p[0], p[1], p[2], nn[0], nn[1], nn[2]});
    }
    // Counter-clockwise seen from outside ((a, b, n) is right-handed), so back faces can be culled.
    if (side > 0) idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    else idx.insert(idx.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
  }
}

// The capsule's bounding box in its own frame: corners (x, y, z) in -1..1, z = -1 beyond a
// (end 0) and +1 beyond b (end 1); triangles wound counter-clockwise seen from outside.
// Vertex: corner (3), end (1).
void capsuleMesh(std::vector<float>& v, std::vector<unsigned>& idx) {
  for (int i = 0; i < 8; ++i) {
    const float x = (i & 1) ? 1.0f : -1.0f, y = (i & 2) ? 1.0f : -1.0f, z = (i & 4) ? 1.0f : -1.0f;
    v.insert(v.end(), {x, y, z, z > 0 ? 1.0f : 0.0f});
  }
  // Each face as a quad of corner indices; the winding is fixed from the face's outward normal.
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  auto corner = [&](int i) { return glm::vec3(v[i * 4], v[i * 4 + 1], v[i * 4 + 2]); };
  for (const auto& f : faces) {
    const glm::vec3 p0 = corner(f[0]), p1 = corner(f[1]), p2 = corner(f[2]);
    const glm::vec3 centre = (p0 + p2) * 0.5f;
    const bool outward = glm::dot(glm::cross(p1 - p0, p2 - p0), centre) > 0.0f;
    const unsigned q[4] = {static_cast<unsigned>(f[0]), static_cast<unsigned>(f[1]), static_cast<unsigned>(f[2]),
                           static_cast<unsigned>(f[3])};
    if (outward) idx.insert(idx.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    else idx.insert(idx.end(), {q[0], q[2], q[1], q[0], q[3], q[2]});
  }
}

// One mesh with an instance buffer; attribute locations 0.. are the mesh's, then the instance's.
struct Mesh {
  GLuint vao = 0, vbo = 0, ibo = 0, instances = 0;
  GLsizei indexCount = 0;

  void build(const std::vector<float>& verts, const std::vector<unsigned>& idx, const std::vector<int>& vertexSizes,
             const std::vector<int>& instanceSizes) {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(float)), verts.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(unsigned)), idx.data(),
                 GL_STATIC_DRAW);
    indexCount = static_cast<GLsizei>(idx.size());
    GLuint loc = 0;
    auto attribs = [&](const std::vector<int>& sizes, GLuint divisor) {
      int stride = 0;
      for (int s : sizes) stride += s;
      std::size_t offset = 0;
      for (int s : sizes) {
        glEnableVertexAttribArray(loc);
        glVertexAttribPointer(loc, s, GL_FLOAT, GL_FALSE, stride * static_cast<int>(sizeof(float)),
                              reinterpret_cast<const void*>(offset * sizeof(float)));
        glVertexAttribDivisor(loc, divisor);
        offset += static_cast<std::size_t>(s);
        ++loc;
      }
    };
    attribs(vertexSizes, 0);
    glGenBuffers(1, &instances);
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    attribs(instanceSizes, 1);
    glBindVertexArray(0);
  }
  void release() {
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ibo);
    glDeleteBuffers(1, &instances);
    glDeleteVertexArrays(1, &vao);
  }
  template <class T>
  void upload(const std::vector<T>& data) const {
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), GL_STREAM_DRAW);
  }
};

static_assert(sizeof(BoxInstance) == 10 * sizeof(float));
static_assert(sizeof(CapsuleInstance) == 11 * sizeof(float));

glm::vec4 rgba(glm::vec3 c, float a = 1.0f) { return {c, a}; }

}  // namespace

struct SceneRenderer::Gpu {
  GLuint boxProgram = 0, capsuleProgram = 0;
  Mesh box, capsule;
  std::vector<BoxInstance> keys, bars, late;
  std::vector<CapsuleInstance> solid, translucent;

  ~Gpu() {
    box.release();
    capsule.release();
    glDeleteProgram(boxProgram);
    glDeleteProgram(capsuleProgram);
  }
};

SceneRenderer::SceneRenderer(const Keyboard& keyboard, const HandModel& hand)
    : keyboard_(keyboard), hand_(hand), gpu_(std::make_unique<Gpu>()) {}

SceneRenderer::~SceneRenderer() = default;

std::unique_ptr<SceneRenderer> SceneRenderer::create(const Keyboard& keyboard, const HandModel& hand,
                                                     std::string& error) {
  std::unique_ptr<SceneRenderer> r(new SceneRenderer(keyboard, hand));
  Gpu& g = *r->gpu_;
  g.boxProgram = link(kBoxVs, std::string(kBoxFsHead) + kLighting + kBoxFsMain, "box", error);
  if (!g.boxProgram) return nullptr;
  g.capsuleProgram =
      link(kCapsuleVs, std::string("#version 330 core\n") + kLighting + kCapsuleFs, "capsule", error);
  if (!g.capsuleProgram) return nullptr;
  std::vector<float> v;
  std::vector<unsigned> idx;
  boxMesh(v, idx);
  g.box.build(v, idx, {3, 3}, {3, 3, 4});
  v.clear();
  idx.clear();
  capsuleMesh(v, idx);
  g.capsule.build(v, idx, {3, 1}, {4, 3, 4});
  return r;
}

// --- instance lists -------------------------------------------------------------------------

namespace {

void addBox(std::vector<BoxInstance>& out, glm::vec3 lo, glm::vec3 hi, glm::vec4 colour) {
  out.push_back({lo, hi - lo, colour});
}

// The keys (two boxes per white key: the full-width front and the narrow back), and around them
// the key bed, the cheeks at either end (low, so that a view from the end still sees the first key), the felt strip and the rail behind, and the floor of the
// bar field with a faint line at each C.
const KeyState* keyStateOf(const Scene& scene, int pitch) {
  const int i = pitch - scene.lowestPitch;
  return i >= 0 && i < static_cast<int>(scene.keys.size()) ? &scene.keys[static_cast<std::size_t>(i)] : nullptr;
}

// The colour a key is drawn in.
glm::vec3 keyColour(const KeyGeometry& k, const KeyState* s) {
  glm::vec3 c = k.black ? colours::kBlackKey : colours::kWhiteKey;
  if (!s) return c;
  if (!s->playerDown && s->planDownMm > 0.0f) c = glm::mix(c, k.black ? colours::kPlanTint * 0.45f : colours::kPlanTint, 0.6f);
  if (s->light != KeyLight::None && s->lightAlpha > 0.0f)
    c = glm::mix(c, colours::light(s->light) * (k.black ? 0.85f : 1.0f), std::clamp(s->lightAlpha, 0.0f, 1.0f));
  return c;
}

// One key's boxes (a black key's one; a white key's wide front and narrow back), as deep as
// `placed` has it pressed, in the colour of `coloured`.
void keyBoxes(const Keyboard& kb, int pitch, const KeyState* placed, const KeyState* coloured,
              std::vector<BoxInstance>& out) {
  const KeyboardConfig& cfg = kb.config();
  const KeyGeometry& k = kb.key(pitch);
  float down = 0.0f;
  if (placed) {
    if (placed->playerDown) down = static_cast<float>(k.travelMm);
    else if (placed->planDownMm > 0.0f) down = std::min(placed->planDownMm, static_cast<float>(k.travelMm));
  }
  const glm::vec4 col = rgba(keyColour(k, coloured));
  const auto lat = static_cast<float>(k.lateralMm);
  if (k.black) {
    const float hw = static_cast<float>(k.widthMm) / 2;
    addBox(out, {lat - hw, static_cast<float>(cfg.blackFrontMm), kBlackBottomMm - down},
           {lat + hw, kKeyLengthMm, static_cast<float>(k.topZMm) - down}, col);
  } else {
    const float hw = static_cast<float>(k.widthMm) / 2 - kWhiteGapMm / 2;
    const auto wide = static_cast<float>(k.wideDepthBackMm);
    addBox(out, {lat - hw, 0, kKeyBottomMm - down}, {lat + hw, wide, -down}, col);
    // The narrow part is the strikable range widened by the side clearance, less the gap.
    const float side = static_cast<float>(cfg.sideClearanceMm) - kWhiteGapMm / 2;
    const float nl = std::max(static_cast<float>(k.narrowLeftMm) - side, lat - hw);
    const float nr = std::min(static_cast<float>(k.narrowRightMm) + side, lat + hw);
    addBox(out, {nl, wide, kKeyBottomMm - down}, {nr, kKeyLengthMm - 0.5f, -down}, col);
  }
}

void keyInstances(const Keyboard& kb, const Scene& scene, float barFieldMm, std::vector<BoxInstance>& out) {
  out.clear();
  const KeyboardConfig& cfg = kb.config();
  const float width = Camera::keyboardWidthMm(kb);
  const glm::vec4 lacquer = rgba({0.045f, 0.045f, 0.05f});
  addBox(out, {-18, -4, -26}, {width + 18, kKeyLengthMm + 2, kKeyBottomMm}, rgba({0.06f, 0.055f, 0.055f}));
  addBox(out, {-18, -4, kKeyBottomMm}, {-1.5f, kKeyLengthMm + 20, 1.5f}, lacquer);
  addBox(out, {width + 1.5f, -4, kKeyBottomMm}, {width + 18, kKeyLengthMm + 20, 1.5f}, lacquer);
  addBox(out, {-1.5f, kKeyLengthMm, kKeyBottomMm}, {width + 1.5f, kKeyLengthMm + 4, 1.0f}, rgba({0.42f, 0.06f, 0.09f}));
  addBox(out, {-1.5f, kKeyLengthMm + 4, kKeyBottomMm}, {width + 1.5f, kKeyLengthMm + 20, 6.0f}, lacquer);
  addBox(out, {-18, kKeyLengthMm + 20, -26}, {width + 18, kKeyLengthMm + 20 + barFieldMm, -24},
         rgba({0.085f, 0.09f, 0.105f}));
  for (int p = kb.lowest(); p <= kb.highest(); ++p) {
    if (p % 12 != 0) continue;
    const KeyGeometry& k = kb.key(p);
    const float x = static_cast<float>(k.lateralMm - cfg.whiteKeyPitchMm / 2);
    addBox(out, {x - 0.6f, kKeyLengthMm + 20, -24}, {x + 0.6f, kKeyLengthMm + 20 + barFieldMm, -23.5f},
           rgba({0.16f, 0.17f, 0.2f}));
  }
  for (int p = kb.lowest(); p <= kb.highest(); ++p) {
    const KeyState* s = keyStateOf(scene, p);
    keyBoxes(kb, p, s, s, out);
  }
}

// The capsules of one hand: each finger's three segments, and the palm as capsules from the wrist
// to each finger's base joint, across the knuckles, the thumb's web, and a short forearm.
void handInstances(const HandDraw& h, const HandModel& model, std::vector<CapsuleInstance>& out) {
  const HandGeometry& g = h.geometry;
  const float alpha = std::clamp(h.alpha, 0.0f, 1.0f);
  const glm::vec4 skin = rgba(colours::kSkin, alpha);
  const glm::vec4 palmSkin = rgba(colours::kSkin * 0.96f, alpha);
  auto add = [&](const glm::dvec3& a, const glm::dvec3& b, double r, glm::vec4 c) {
    out.push_back({glm::vec4(glm::vec3(a), static_cast<float>(r)), glm::vec3(b), c});
  };
  for (const FingerGeometry& f : g.fingers)
    for (int s = 0; s < 3; ++s) add(f.jointMm[s], f.jointMm[s + 1], f.radiusMm[s], skin);
  const double palmR = std::clamp(model.handBreadthMm * 0.14, 8.0, 14.0);
  const glm::dvec3 w = g.wristMm;
  for (int f = 0; f < kFingers; ++f) add(w, g.fingers[f].jointMm[0], f == 0 ? palmR * 1.1 : palmR, palmSkin);
  for (int f = 1; f + 1 < kFingers; ++f) add(g.fingers[f].jointMm[0], g.fingers[f + 1].jointMm[0], palmR * 0.95, palmSkin);
  add(g.fingers[0].jointMm[1], g.fingers[1].jointMm[0], palmR * 0.7, palmSkin);
  const glm::dvec3 mid = (g.fingers[1].jointMm[0] + g.fingers[4].jointMm[0]) * 0.5;
  add(w, (w + mid) * 0.5, palmR * 1.45, palmSkin);
  glm::dvec3 back = w - mid;
  const double len = glm::length(back);
  back = len > 1e-6 ? back / len : glm::dvec3(0, -1, 0);
  add(w, w + back * 35.0, palmR * 1.3, palmSkin);
}

}  // namespace

bool SceneRenderer::barBox(const Scene& scene, const NoteBar& bar, glm::vec3& lo, glm::vec3& hi) const {
  if (!keyboard_.contains(bar.pitch) || bar.onsetInSec >= scene.barHorizonSec) return false;
  const float start = std::max(bar.onsetInSec, 0.0f) * scene.barMmPerSec;
  const float end = std::min(bar.onsetInSec + bar.durationSec, scene.barHorizonSec) * scene.barMmPerSec;
  if (end <= start) return false;
  const KeyGeometry& k = keyboard_.key(bar.pitch);
  const float topBlack = static_cast<float>(keyboard_.config().blackHeightMm);
  const float hw = k.black ? static_cast<float>(k.widthMm) / 2 - 0.5f
                           : static_cast<float>(keyboard_.config().whiteKeyPitchMm) / 2 - 2.0f;
  // Bars of black keys lie a little higher, over the white keys' bars beside them.
  const float z = topBlack + kBarLowMm + (k.black ? 1.0f : 0.0f);
  lo = {static_cast<float>(k.lateralMm) - hw, kKeyLengthMm + start, z};
  hi = {static_cast<float>(k.lateralMm) + hw, kKeyLengthMm + end, z + kBarThickMm};
  return true;
}

// --- drawing --------------------------------------------------------------------------------

void SceneRenderer::draw(const Scene& scene, const Camera& camera, int fbWidthPx, int fbHeightPx, int xPx, int yPx) {
  Gpu& g = *gpu_;
  drawCalls_ = 0;
  const float aspect = fbHeightPx > 0 ? static_cast<float>(fbWidthPx) / static_cast<float>(fbHeightPx) : 1.0f;
  const glm::mat4 viewProj = camera.projection(aspect) * camera.view(aspect);
  const glm::vec3 eye = camera.eye(aspect);

  keyInstances(keyboard_, scene, camera.barField(), g.keys);
  g.bars.clear();
  for (const NoteBar& b : scene.bars) {
    glm::vec3 lo, hi;
    if (!barBox(scene, b, lo, hi)) continue;
    const bool black = Keyboard::isBlack(b.pitch);
    glm::vec3 c = b.hand == Hand::Left ? colours::kLeftBar : colours::kRightBar;
    if (black) c *= 0.78f;
    addBox(g.bars, lo, hi, rgba(c, b.expected ? 1.0f : 0.35f));
  }
  g.solid.clear();
  g.translucent.clear();
  for (const auto& pair : scene.hands)
    for (const HandDraw& h : pair)
      if (h.visible && h.alpha > 0.0f) handInstances(h, hand_, h.alpha >= 0.999f ? g.solid : g.translucent);

  glViewport(xPx, yPx, fbWidthPx, fbHeightPx);
  glClearColor(colours::kBackground.r, colours::kBackground.g, colours::kBackground.b, 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_SCISSOR_TEST);  // the clear stays inside the viewport
  glScissor(xPx, yPx, fbWidthPx, fbHeightPx);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  auto useProgram = [&](GLuint p, float gloss) {
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
    glUniform3fv(glGetUniformLocation(p, "uEye"), 1, glm::value_ptr(eye));
    glUniform1f(glGetUniformLocation(p, "uGloss"), gloss);
  };
  auto drawMesh = [&](const Mesh& m, std::size_t count) {
    if (count == 0) return;
    glBindVertexArray(m.vao);
    glDrawElementsInstanced(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(count));
    ++drawCalls_;
  };

  // Keys: opaque, glossy. Back faces culled here and below: half the triangles never reach the
  // rasteriser.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  useProgram(g.boxProgram, 0.22f);
  g.box.upload(g.keys);
  drawMesh(g.box, g.keys.size());
  // Bars: blended (the other hand's part is faded), matte.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  useProgram(g.boxProgram, 0.05f);
  g.box.upload(g.bars);
  drawMesh(g.box, g.bars.size());
  glDisable(GL_BLEND);
  // Hands, solid: the boxes' back faces culled, so each pixel is ray-cast once.
  useProgram(g.capsuleProgram, 0.08f);
  g.capsule.upload(g.solid);
  drawMesh(g.capsule, g.solid.size());
  // Hands, translucent: a depth-only pass first, so that only the nearest surface of the hand
  // is blended (overlapping capsules would otherwise show through each other), then colour.
  if (!g.translucent.empty()) {
    g.capsule.upload(g.translucent);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    drawMesh(g.capsule, g.translucent.size());
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_BLEND);
    drawMesh(g.capsule, g.translucent.size());
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
  }
  glDisable(GL_CULL_FACE);
  glBindVertexArray(0);
  glUseProgram(0);
}

// --- late keys ------------------------------------------------------------------------------

int SceneRenderer::drawKeyColours(const Scene& drawn, const Scene& now, const Camera& camera, int fbWidthPx,
                                  int fbHeightPx, int xPx, int yPx, int clipBottomPx) {
  Gpu& g = *gpu_;
  g.late.clear();
  int keys = 0;
  for (int p = keyboard_.lowest(); p <= keyboard_.highest(); ++p) {
    const KeyState* was = keyStateOf(drawn, p);
    const KeyState* is = keyStateOf(now, p);
    const KeyGeometry& k = keyboard_.key(p);
    if (keyColour(k, was) == keyColour(k, is)) continue;
    keyBoxes(keyboard_, p, was, is, g.late);
    ++keys;
  }
  if (g.late.empty()) return 0;
  const float aspect = fbHeightPx > 0 ? static_cast<float>(fbWidthPx) / static_cast<float>(fbHeightPx) : 1.0f;
  const glm::mat4 viewProj = camera.projection(aspect) * camera.view(aspect);
  const glm::vec3 eye = camera.eye(aspect);
  glViewport(xPx, yPx, fbWidthPx, fbHeightPx);
  glEnable(GL_SCISSOR_TEST);  // over the scene's area only, never over the panels beside it
  const int bottom = std::clamp(clipBottomPx, yPx, yPx + fbHeightPx);
  glScissor(xPx, bottom, fbWidthPx, yPx + fbHeightPx - bottom);
  glEnable(GL_DEPTH_TEST);
  // The same boxes as drawn give the same depths: LEQUAL lets them repaint themselves, and keeps
  // whatever was drawn in front of them (the hands) in front.
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glDisable(GL_BLEND);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glUseProgram(g.boxProgram);
  glUniformMatrix4fv(glGetUniformLocation(g.boxProgram, "uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
  glUniform3fv(glGetUniformLocation(g.boxProgram, "uEye"), 1, glm::value_ptr(eye));
  glUniform1f(glGetUniformLocation(g.boxProgram, "uGloss"), 0.22f);
  g.box.upload(g.late);
  glBindVertexArray(g.box.vao);
  glDrawElementsInstanced(GL_TRIANGLES, g.box.indexCount, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(g.late.size()));
  ++drawCalls_;
  glBindVertexArray(0);
  glUseProgram(0);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  return keys;
}

// --- labels ---------------------------------------------------------------------------------
constexpr float kBarLabelSec = 3.0f;  // bars are labelled with their finger up to this far ahead

std::vector<ScreenLabel> SceneRenderer::labels(const Scene& scene, const Camera& camera, int w, int h) const {
  std::vector<ScreenLabel> out;
  auto put = [&](glm::vec3 p, std::string text, std::uint32_t rgba) {
    const glm::vec3 s = camera.project(p, w, h);
    if (s.z < 0.0f || s.z > 1.0f || s.x < 0.0f || s.y < 0.0f || s.x > static_cast<float>(w) ||
        s.y > static_cast<float>(h))
      return;
    out.push_back({s.x, s.y, std::move(text), rgba});
  };
  if (scene.fingerNumbers) {
    for (const auto& pair : scene.hands) {
      for (const HandDraw& hd : pair) {
        if (!hd.visible || hd.alpha <= 0.0f) continue;
        const auto a = static_cast<std::uint32_t>(std::clamp(hd.alpha, 0.35f, 1.0f) * 255.0f);
        for (int f = 0; f < kFingers; ++f) {
          const FingerGeometry& fg = hd.geometry.fingers[static_cast<std::size_t>(f)];
          // Just beyond the fingertip, so the number does not hide the pad on its key.
          glm::dvec3 dir = fg.jointMm[3] - fg.jointMm[2];
          dir.z = 0;
          const double len = glm::length(dir);
          dir = len > 1e-6 ? dir / len : glm::dvec3(0, 1, 0);
          put(glm::vec3(fg.jointMm[3] + dir * 16.0 + glm::dvec3(0, 0, 8)), std::to_string(f + 1),
              (a << 24) | 0x00ffffffu);
        }
      }
    }
    for (const NoteBar& b : scene.bars) {
      glm::vec3 lo, hi;
      // The fingers of the notes soon due: further away the numbers would only crowd each other.
      if (b.finger <= 0 || b.onsetInSec > kBarLabelSec || !barBox(scene, b, lo, hi)) continue;
      put({(lo.x + hi.x) / 2, lo.y + 7.0f, hi.z}, std::to_string(b.finger), b.expected ? 0xffffffffu : 0x80ffffffu);
    }
  }
  for (const Label3d& l : scene.labels) put({l.xMm, l.yMm, l.zMm}, l.text, l.rgba);
  return out;
}

}  // namespace kenban::render
