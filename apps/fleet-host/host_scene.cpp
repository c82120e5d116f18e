#include "host_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace fleet::host {
namespace {

// Position, normal and colour per vertex; lit with one directional light (Lambert) when the
// normal is non-zero, flat otherwise (grid lines).
const char* kVertex = R"(#version 150
in vec3 pos;
in vec3 normal;
in vec3 color;
uniform mat4 view_projection;
uniform mat4 model;
out vec3 v_normal;
out vec3 v_color;
void main() {
  gl_Position = view_projection * model * vec4(pos, 1.0);
  v_normal = mat3(model) * normal;
  v_color = color;
}
)";
const char* kFragment = R"(#version 150
in vec3 v_normal;
in vec3 v_color;
uniform vec3 towards_light;
out vec4 frag;
void main() {
  float shade = 1.0;
  if (dot(v_normal, v_normal) > 0.0) {
    shade = 0.25 + 0.75 * max(dot(normalize(v_normal), normalize(towards_light)), 0.0);
  }
  frag = vec4(v_color * shade, 1.0);
}
)";

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    glGetShaderInfoLog(s, sizeof log - 1, nullptr, log);
    glDeleteShader(s);
    throw fleet::error(std::string("fleet-host: shader does not compile: ") + log);
  }
  return s;
}

void upload(GLuint vao, GLuint vbo, const std::vector<float>& v) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  const GLsizei stride = 9 * sizeof(float);
  for (GLuint a = 0; a < 3; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(std::uintptr_t(a * 3 * sizeof(float))));
  }
  glBindVertexArray(0);
}

void push(std::vector<float>& v, float x, float y, float z, float nx, float ny, float nz, float r,
          float g, float b) {
  v.insert(v.end(), {x, y, z, nx, ny, nz, r, g, b});
}

}  // namespace

host_scene::host_scene(float floor_y, float extent, float cell) {
  GLuint vs = compile(GL_VERTEX_SHADER, kVertex);
  GLuint fs = compile(GL_FRAGMENT_SHADER, kFragment);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glBindAttribLocation(program_, 0, "pos");
  glBindAttribLocation(program_, 1, "normal");
  glBindAttribLocation(program_, 2, "color");
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    throw fleet::error("fleet-host: the scene's program does not link");
  }
  glGenVertexArrays(2, vao_);
  glGenBuffers(2, vbo_);

  std::vector<float> grid;
  const int n = std::max(1, int(std::lround(extent / cell)));
  for (int i = -n; i <= n; ++i) {
    const float t = float(i) * cell;
    const float c = (i == 0) ? 0.75f : 0.45f;
    push(grid, t, floor_y, -extent, 0, 0, 0, c, c, c);
    push(grid, t, floor_y, extent, 0, 0, 0, c, c, c);
    push(grid, -extent, floor_y, t, 0, 0, 0, c, c, c);
    push(grid, extent, floor_y, t, 0, 0, 0, c, c, c);
  }
  grid_vertices_ = int(grid.size() / 9);
  upload(vao_[0], vbo_[0], grid);

  // A unit box (edge 1, centred on the origin): six faces of two triangles, blue-grey, with a
  // red front face (-z) so its orientation shows, like a controller's tip.
  std::vector<float> box;
  const float h = 0.5f;
  struct face {
    float n[3], u[3], v[3];
    float rgb[3];
  };
  const face faces[] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}, {0.4f, 0.5f, 0.8f}},
                        {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0.4f, 0.5f, 0.8f}},
                        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {0.4f, 0.5f, 0.8f}},
                        {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {0.4f, 0.5f, 0.8f}},
                        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0.4f, 0.5f, 0.8f}},
                        {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {0.9f, 0.2f, 0.2f}}};
  for (const face& f : faces) {
    auto corner = [&](float su, float sv) {
      push(box, h * f.n[0] + su * h * f.u[0] + sv * h * f.v[0],
           h * f.n[1] + su * h * f.u[1] + sv * h * f.v[1],
           h * f.n[2] + su * h * f.u[2] + sv * h * f.v[2], f.n[0], f.n[1], f.n[2], f.rgb[0],
           f.rgb[1], f.rgb[2]);
    };
    corner(-1, -1), corner(1, -1), corner(1, 1);
    corner(-1, -1), corner(1, 1), corner(-1, 1);
  }
  marker_vertices_ = int(box.size() / 9);
  upload(vao_[1], vbo_[1], box);
  set_marker({0, 0, 0}, 0.1f, 0);
}

host_scene::~host_scene() {
  glDeleteBuffers(2, vbo_);
  glDeleteVertexArrays(2, vao_);
  glDeleteProgram(program_);
}

void host_scene::set_marker(const std::array<float, 3>& c, float size, float yaw) {
  const float cs = std::cos(yaw) * size, sn = std::sin(yaw) * size;
  // Column-major: rotation about y, scaled, then translated.
  marker_model_ = {cs, 0, -sn, 0, 0, size, 0, 0, sn, 0, cs, 0, c[0], c[1], c[2], 1};
}

void host_scene::set_light_direction(const std::array<float, 3>& towards_light) {
  light_ = towards_light;
}

void host_scene::draw(const fleet::render::mat4& vp) const {
  float m[16];
  for (int i = 0; i < 16; ++i) m[i] = float(vp[i]);
  static const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  glUseProgram(program_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glUniformMatrix4fv(glGetUniformLocation(program_, "view_projection"), 1, GL_FALSE, m);
  glUniform3fv(glGetUniformLocation(program_, "towards_light"), 1, light_.data());
  glUniformMatrix4fv(glGetUniformLocation(program_, "model"), 1, GL_FALSE, identity);
  glBindVertexArray(vao_[0]);
  glDrawArrays(GL_LINES, 0, grid_vertices_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "model"), 1, GL_FALSE, marker_model_.data());
  glBindVertexArray(vao_[1]);
  glDrawArrays(GL_TRIANGLES, 0, marker_vertices_);
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace fleet::host
