#pragma once
/// \file hatch_render.h
/// Cross-hatching pictures of a frame field on a surface (paper §4): a small CPU
/// z-buffer rasteriser with a perspective camera, Lambert shading of a light grey
/// surface and the two hatching layers of hatch_uv.h drawn with the stroke texture
/// (or lines) of hatch.h at both scales.

#include <array>
#include <cstdint>

#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/render/hatch.h"

namespace framefield {

/// The hatching defaults for surfaces: HatchOptions with `spacing` = 6 (mean edge
/// lengths, see HatchRenderOptions::hatch) and the 2D widths and colours.
HatchOptions default_surface_hatch_options();

struct HatchRenderOptions {
  int width = 1024;         ///< picture width and height in pixels, in [16, 16384]
  double yaw_deg = 30.0;    ///< camera around the vertical (+y) axis of the model, degrees
  double pitch_deg = 20.0;  ///< camera elevation, degrees, in (-90, 90)
  /// Distance of the camera from the bounding-box centre, mesh units. 0: frame the
  /// bounding sphere (centre = bounding-box centre) automatically, so that it fills
  /// `1 - 2 margin` of the picture. Otherwise it must exceed the sphere's radius.
  double distance = 0.0;
  double fov_deg = 30.0;  ///< field of view (horizontal = vertical), degrees, in [1, 120]
  double margin =
      0.04;  ///< automatic framing: free border per side, fraction of the width, [0, 0.4]
  /// Samples per pixel along each axis (n x n per pixel, box filter), in [1, 8].
  /// Every pixel shades each face that covers some of its samples once, at the
  /// centroid of those samples, and weights it by their number (multisampling);
  /// the hatching itself is anti-aliased analytically by the shader.
  int supersampling = 3;
  /// Hatching. `hatch.spacing` means, on a surface: the coarse lines of a frame
  /// whose size sqrt(det W) equals the field's mean size (area-weighted mean of
  /// sqrt(det W_t)) are `spacing` mean edge lengths apart; a frame k times larger
  /// gets lines k times farther apart. So the picture shows the field's relative
  /// sizes and directions at a density tied to the mesh's resolution, whatever the
  /// units of the frames (see hatch_unit_length). Widths stay in pixels; the fine
  /// layer is at `hatch.fine_ratio` of the coarse spacing.
  HatchOptions hatch = default_surface_hatch_options();
  bool draw_hatch = true;  ///< false: shading only
  /// Direction towards the light in camera coordinates (x right, y up, z towards
  /// the viewer); need not be unit, must be non-zero.
  std::array<double, 3> light{-0.4, 0.6, 1.0};
  double ambient = 0.3;  ///< Lambert: colour = base * (ambient + (1 - ambient) max(0, n.l)), [0, 1]
  std::array<std::uint8_t, 3> base_color{225, 225, 225};  ///< RGB of the surface
  std::array<std::uint8_t, 3> background{255, 255, 255};  ///< RGB where no face is seen

  /// Checks every option against the range documented on it (`hatch` by
  /// HatchOptions::validate, named "hatch.<field>"); whether `distance` exceeds the
  /// bounding sphere depends on the mesh and is checked by make_render_camera. Every
  /// function taking these options calls it at entry, the command lines after parsing.
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// The perspective camera of a picture.
struct RenderCamera {
  Vec3 eye;            ///< position, mesh units
  Vec3 right;          ///< unit, picture x
  Vec3 up;             ///< unit, picture -y
  Vec3 forward;        ///< unit, viewing direction (towards the bounding-box centre)
  double focal = 1.0;  ///< pixels per unit of tan(angle from the axis)
  int width = 0;       ///< picture width and height, pixels

  /// Pixel coordinates (x right, y down, pixel centres at integer + 0.5) of `p`;
  /// `depth` (optional) receives its distance along `forward`.
  Vec2 project(const Vec3& p, double* depth = nullptr) const;
};

/// The camera render_hatched_mesh uses: it looks at the bounding-box centre from
/// direction (cos(pitch) sin(yaw), sin(pitch), cos(pitch) cos(yaw)), up = +y.
/// \throw InvalidInput on an empty or non-finite mesh or bad camera options.
RenderCamera make_render_camera(const TriMesh& mesh, const HatchRenderOptions& options);

/// Mesh units of one hatch unit for a unit frame (the scale passed to hatch_uv):
/// spacing * (mean edge length) / (area-weighted mean of sqrt(det W_t)).
/// \throw InvalidInput as render_hatched_mesh.
double hatch_unit_length(const TriMesh& mesh, const FrameField& field, double spacing);

/// Renders the mesh with Lambert shading and the cross-hatching of `field` (faces'
/// bases) to an RGB u8 image of options.width x options.width pixels. Faces are
/// two-sided (open meshes show their inside).
/// \throw InvalidInput on mismatched sizes (field not #F, stale mesh arrays), NaN
///   (vertices, field), a non-SPD tensor, an empty mesh or bad options; the message
///   names the argument (`options.width`, `field`, `mesh`, ...).
Image render_hatched_mesh(const TriMesh& mesh, const FrameField& field,
                          const HatchRenderOptions& options = {});

}  // namespace framefield
