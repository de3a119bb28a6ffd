#pragma once
/// \file gl_view.h
/// frameview's OpenGL 3.3 core drawing: the source image as a mipmapped texture, a
/// triangle mesh textured with it (the GPU warp: deformed positions, source texture
/// coordinates), the mesh's edges, per-face colours, hatching (the iso-lines of given
/// per-corner hatch coordinates, paper §4), and reading the window back.
/// It draws meshes and images and knows no algorithm. Needs a current GL 3.3 context.
///
/// Positions are image pixels (x right, y down); a Viewport maps them to the window:
/// window = offset + scale * position, inside the rectangle (x0, y0, w, h) in window
/// pixels (origin top-left), clipped to it.

#include <cstdint>
#include <vector>

#include "framefield/core/image.h"
#include "framefield/core/types.h"

namespace framefield::view {

struct Viewport {
  double x0 = 0, y0 = 0, w = 1, h = 1;  ///< the pane, window pixels
  double scale = 1.0;                   ///< window pixels per image pixel
  double ox = 0, oy = 0;                ///< window position of image (0, 0)
};

/// An image as 8-bit RGBA, display-encoded (float images are sRGB-encoded, 16-bit ones
/// reduced, grey expanded; a missing alpha is opaque).
std::vector<std::uint8_t> to_rgba8(const Image& image);

class GlView {
 public:
  /// Compiles the shaders. \throw IoError naming the stage if GL refuses them.
  GlView();
  ~GlView();
  GlView(const GlView&) = delete;
  GlView& operator=(const GlView&) = delete;

  /// Uploads the source image (mipmapped, trilinear).
  void set_image(const Image& image);
  bool has_image() const { return texture_ != 0; }

  /// Uploads mesh `slot` (0 or 1: e.g. the rest and the deformed mesh): `positions`
  /// #V x 2+ (drawn), `rest` #V x 2+ (texture coordinates rest / (width, height) of the
  /// image), `F` #F x 3. Optional `face_rgb` (#F x 3 in [0, 1]) colours the faces for
  /// draw_colours(); optional `hatch` (#F x 6: two hatch coordinates per corner, in
  /// hatch units, e.g. from render/hatch_uv.h) gives the hatching of draw_warp(): the
  /// iso-lines of both coordinates at integers (black, 1.6 window pixels) and at multiples
  /// of 0.2 (light blue, 0.8 px), each layer left out where its lines come closer than
  /// a few pixels.
  void set_mesh(int slot, const MatXd& positions, const MatXd& rest, const MatXi& F,
                double width, double height, const MatXd* face_rgb = nullptr,
                const MatXd* hatch = nullptr);
  bool has_mesh(int slot) const { return mesh_vertices_[slot] > 0; }

  /// Clears the window (w x h pixels) to the background colour.
  void clear(int width, int height);
  /// The image as a rectangle.
  void draw_image(const Viewport& v, int window_w, int window_h, double width, double height);
  /// Mesh `slot` textured with the image; with `hatch_alpha` > 0 (and hatch coordinates
  /// in set_mesh) its hatching is blended in by the same pass.
  bool has_hatch(int slot) const { return mesh_vertices_[slot] > 0 && mesh_hatched_[slot]; }
  void draw_warp(int slot, const Viewport& v, int window_w, int window_h, float hatch_alpha = 0.0f);
  /// Mesh `slot`'s per-face colours, blended at `alpha`.
  void draw_colours(int slot, const Viewport& v, int window_w, int window_h, float alpha);
  /// Mesh `slot`'s edges in one colour (RGBA in [0, 1]).
  void draw_edges(int slot, const Viewport& v, int window_w, int window_h, const float rgba[4]);

  /// The window's back buffer as an RGB image (top row first).
  static Image read_window(int width, int height);

 private:
  void bind_view(const Viewport& v, int window_w, int window_h, int mode, float alpha,
                 const float* rgba);
  void draw_buffer(unsigned vao, int count);

  unsigned program_ = 0, texture_ = 0;
  unsigned quad_vao_ = 0, quad_vbo_ = 0;
  unsigned mesh_vao_[2] = {0, 0}, mesh_vbo_[2] = {0, 0};
  int mesh_vertices_[2] = {0, 0};
  bool mesh_hatched_[2] = {false, false};
  int u_scale_ = -1, u_offset_ = -1, u_window_ = -1, u_mode_ = -1, u_alpha_ = -1, u_colour_ = -1;
};

}  // namespace framefield::view
