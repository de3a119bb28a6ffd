#include "gl_view.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

#include "framefield/core/error.h"

namespace framefield::view {
namespace {

// Vertex layout: position (2), texture coordinate (2), colour (3), hatch coordinates (2).
constexpr int kFloats = 9;

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 position;
layout(location = 1) in vec2 uv;
layout(location = 2) in vec3 colour;
layout(location = 3) in vec2 hatch;
uniform float scale;  // window pixels per image pixel
uniform vec2 offset;
uniform vec2 window;
out vec2 v_uv;
out vec3 v_colour;
out vec2 v_hatch;
void main() {
  vec2 w = offset + scale * position;
  gl_Position = vec4(2.0 * w.x / window.x - 1.0, 1.0 - 2.0 * w.y / window.y, 0.0, 1.0);
  v_uv = uv;
  v_colour = colour;
  v_hatch = hatch;
})";

const char* const kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec3 v_colour;
in vec2 v_hatch;
uniform sampler2D image;
uniform int mode;      // 0 texture, 1 per-face colour, 2 one colour, 3 texture + hatching
uniform float alpha;
uniform vec4 colour;
out vec4 out_colour;
// Coverage of the iso-lines of both hatch coordinates at integers, `width` window
// pixels wide, anti-aliased over one pixel; zero where lines would be closer than
// `min_gap` pixels (they would blur into a tone).
float lines(vec2 h, float width, float min_gap) {
  vec2 fw = max(fwidth(h), vec2(1e-6));
  vec2 d = abs(fract(h + 0.5) - 0.5) / fw;  // window pixels to the nearest line
  vec2 c = clamp(0.5 * width + 0.5 - d, 0.0, 1.0);
  c *= clamp(1.0 / fw - min_gap, 0.0, 1.0);
  return max(c.x, c.y);
}
void main() {
  if (mode == 0) out_colour = texture(image, v_uv);
  else if (mode == 1) out_colour = vec4(v_colour, alpha);
  else if (mode == 2) out_colour = colour;
  else {
    // Paper 4: a thick black layer and a thin light-blue one at 0.2x the spacing.
    float thick = lines(v_hatch, 1.6, 3.0);
    float thin = lines(5.0 * v_hatch, 0.8, 4.0);
    vec3 ink = mix(vec3(0.353, 0.627, 0.902), vec3(0.0), thick);
    float a = alpha * max(thick, 0.85 * thin);
    vec4 t = texture(image, v_uv);  // one pass for the picture and its hatching
    out_colour = vec4(mix(t.rgb, ink, a), t.a);
  }
})";

unsigned compile(GLenum type, const char* text, const char* name) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw IoError(std::string("OpenGL refused the ") + name + " shader: " + log);
  }
  return s;
}

void setup_attributes() {
  const GLsizei stride = kFloats * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(2 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(4 * sizeof(float)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(7 * sizeof(float)));
}

std::uint8_t encode_srgb(float linear) {
  if (!(linear > 0.0f)) return 0;
  if (linear >= 1.0f) return 255;
  const float v = linear <= 0.0031308f ? 12.92f * linear
                                       : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(v * 255.0f));
}

}  // namespace

std::vector<std::uint8_t> to_rgba8(const Image& image) {
  const std::size_t n = image.pixel_count();
  std::vector<std::uint8_t> out(n * 4, 255);
  const int c = image.channels;
  visit_pixel_type(image.type, [&](auto zero) {
    using T = decltype(zero);
    const T* p = image.pixels<T>();
    const auto byte = [](T v, bool colour) -> std::uint8_t {
      if constexpr (std::is_same_v<T, std::uint8_t>) {
        return v;
      } else if constexpr (std::is_same_v<T, std::uint16_t>) {
        return static_cast<std::uint8_t>((static_cast<unsigned>(v) * 255u + 32767u) / 65535u);
      } else {
        if (colour) return encode_srgb(v);
        return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
      }
    };
    for (std::size_t i = 0; i < n; ++i) {
      const T* s = p + i * c;
      std::uint8_t* d = out.data() + i * 4;
      if (c <= 2) {
        d[0] = d[1] = d[2] = byte(s[0], true);
        if (c == 2) d[3] = byte(s[1], false);
      } else {
        for (int k = 0; k < 3; ++k) d[k] = byte(s[k], true);
        if (c == 4) d[3] = byte(s[3], false);
      }
    }
  });
  return out;
}

GlView::GlView() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, "vertex");
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader, "fragment");
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw IoError("OpenGL refused to link the shaders");
  u_scale_ = glGetUniformLocation(program_, "scale");
  u_offset_ = glGetUniformLocation(program_, "offset");
  u_window_ = glGetUniformLocation(program_, "window");
  u_mode_ = glGetUniformLocation(program_, "mode");
  u_alpha_ = glGetUniformLocation(program_, "alpha");
  u_colour_ = glGetUniformLocation(program_, "colour");
  glGenVertexArrays(1, &quad_vao_);
  glGenVertexArrays(2, mesh_vao_);
  glGenBuffers(1, &quad_vbo_);
  glGenBuffers(2, mesh_vbo_);
  for (auto [vao, vbo] : {std::pair{quad_vao_, quad_vbo_}, std::pair{mesh_vao_[0], mesh_vbo_[0]},
                          std::pair{mesh_vao_[1], mesh_vbo_[1]}}) {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    setup_attributes();
  }
  glBindVertexArray(0);
}

GlView::~GlView() {
  if (texture_) glDeleteTextures(1, &texture_);
  glDeleteBuffers(1, &quad_vbo_);
  glDeleteBuffers(2, mesh_vbo_);
  glDeleteVertexArrays(1, &quad_vao_);
  glDeleteVertexArrays(2, mesh_vao_);
  glDeleteProgram(program_);
}

void GlView::set_image(const Image& image) {
  const std::vector<std::uint8_t> rgba = to_rgba8(image);
  if (!texture_) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(image.width),
               static_cast<GLsizei>(image.height), 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  // Trilinear, so regions the warp shrinks do not alias.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  const float w = static_cast<float>(image.width), h = static_cast<float>(image.height);
  const float quad[6][kFloats] = {{0, 0, 0, 0}, {w, 0, 1, 0}, {w, h, 1, 1},
                                  {0, 0, 0, 0}, {w, h, 1, 1}, {0, h, 0, 1}};
  glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  mesh_vertices_[0] = mesh_vertices_[1] = 0;
}

void GlView::set_mesh(int slot, const MatXd& positions, const MatXd& rest, const MatXi& F, double width,
                      double height, const MatXd* face_rgb, const MatXd* hatch) {
  const bool hatched = hatch && hatch->rows() == F.rows() && hatch->cols() == 6;
  std::vector<float> data(static_cast<std::size_t>(F.rows()) * 3 * kFloats);
  float* d = data.data();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      *d++ = static_cast<float>(positions(v, 0));
      *d++ = static_cast<float>(positions(v, 1));
      *d++ = static_cast<float>(rest(v, 0) / width);
      *d++ = static_cast<float>(rest(v, 1) / height);
      for (int c = 0; c < 3; ++c) *d++ = face_rgb ? static_cast<float>((*face_rgb)(f, c)) : 0.0f;
      *d++ = hatched ? static_cast<float>((*hatch)(f, 2 * k)) : 0.0f;
      *d++ = hatched ? static_cast<float>((*hatch)(f, 2 * k + 1)) : 0.0f;
    }
  mesh_hatched_[slot] = hatched;
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_[slot]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
               data.data(), GL_DYNAMIC_DRAW);
  mesh_vertices_[slot] = static_cast<int>(F.rows() * 3);
}

void GlView::clear(int width, int height) {
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, width, height);
  glClearColor(0.18f, 0.18f, 0.20f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void GlView::bind_view(const Viewport& v, int window_w, int window_h, int mode, float alpha,
                       const float* rgba) {
  glViewport(0, 0, window_w, window_h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(static_cast<GLint>(v.x0), static_cast<GLint>(window_h - (v.y0 + v.h)),
            static_cast<GLsizei>(v.w), static_cast<GLsizei>(v.h));
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(program_);
  glUniform1f(u_scale_, static_cast<float>(v.scale));
  glUniform2f(u_offset_, static_cast<float>(v.ox), static_cast<float>(v.oy));
  glUniform2f(u_window_, static_cast<float>(window_w), static_cast<float>(window_h));
  glUniform1i(u_mode_, mode);
  glUniform1f(u_alpha_, alpha);
  if (rgba) glUniform4f(u_colour_, rgba[0], rgba[1], rgba[2], rgba[3]);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
}

void GlView::draw_buffer(unsigned vao, int count) {
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, count);
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
}

void GlView::draw_image(const Viewport& v, int window_w, int window_h, double, double) {
  if (!texture_) return;
  bind_view(v, window_w, window_h, 0, 1.0f, nullptr);
  draw_buffer(quad_vao_, 6);
}

void GlView::draw_warp(int slot, const Viewport& v, int window_w, int window_h, float hatch_alpha) {
  if (!texture_ || !mesh_vertices_[slot]) return;
  const bool hatch = hatch_alpha > 0.0f && mesh_hatched_[slot];
  bind_view(v, window_w, window_h, hatch ? 3 : 0, hatch ? hatch_alpha : 1.0f, nullptr);
  draw_buffer(mesh_vao_[slot], mesh_vertices_[slot]);
}

void GlView::draw_colours(int slot, const Viewport& v, int window_w, int window_h, float alpha) {
  if (!mesh_vertices_[slot]) return;
  bind_view(v, window_w, window_h, 1, alpha, nullptr);
  draw_buffer(mesh_vao_[slot], mesh_vertices_[slot]);
}

void GlView::draw_edges(int slot, const Viewport& v, int window_w, int window_h,
                        const float rgba[4]) {
  if (!mesh_vertices_[slot]) return;
  bind_view(v, window_w, window_h, 2, 1.0f, rgba);
  glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
  draw_buffer(mesh_vao_[slot], mesh_vertices_[slot]);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

Image GlView::read_window(int width, int height) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  Image out(width, height, 3, PixelType::u8);
  std::uint8_t* d = out.pixels<std::uint8_t>();
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = rgba.data() + static_cast<std::size_t>(height - 1 - y) * width * 4;
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) *d++ = row[x * 4 + c];
  }
  return out;
}

}  // namespace framefield::view
