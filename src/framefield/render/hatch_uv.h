#pragma once
/// \file hatch_uv.h
/// Hatching coordinates of a frame field (paper §4): per face the affine map
/// u = (s F_t)^{-1} (p - p_0) + t_t from the face's frame F_t = [v w], so that the
/// iso-lines of u(1) run along v, spaced by s times the part of w normal to v, and
/// the iso-lines of u(0) run along w, spaced by s times the part of v normal to w.
///
/// The field is combed once for both layers: over a spanning tree grown smoothest
/// edge first (Prim's order), every face takes the quarter turn of its frame that
/// best matches its parent's (after transport). Both layers use these combed frames
/// [v w], so in every face layer 0 runs along v and layer 1 along w: each face shows
/// both families. Each layer then joins the translations over its own spanning tree
/// of the edges across which the combed frames match, preferring edges that cross
/// its lines (edges near-perpendicular to the lines in texture space), so that its
/// seams run along its lines, where a mismatch only changes one spacing and breaks
/// no line. Non-tree edges where the two sides disagree are seams (they include the
/// edges where the combing jumps by a quarter turn).

#include "framefield/core/frame_field.h"
#include "framefield/core/tri_mesh.h"

namespace framefield {

/// Coordinates of one hatching layer.
struct HatchLayerUV {
  MatXd UV;     ///< #F x 6: (u0, u1) of corners 0, 1, 2 of every face, in hatch units
  VecXi turns;  ///< #F quarter turns k applied to the canonical frame: F_t R(k pi / 2) (the
                ///< same in both layers)
  VecXi tree;   ///< #E: 1 on the edges of the spanning tree (the sides share the edge's mid-point)
  VecXi seam;   ///< #E: 1 on interior non-tree edges where the two sides disagree, else 0
  int num_seams = 0;
};

/// Both layers. Layer 0 draws the iso-lines of u(1) (along the first combed frame
/// vector), layer 1 the iso-lines of u(0) (along the second); they share the quarter
/// turns and each has its own tree.
struct HatchUV {
  HatchLayerUV layer[2];
};

/// Builds the two hatching layers of `field` on `mesh`.
/// \param scale length in mesh units of one hatch unit for a unit frame (the line
///   spacing of an identity frame).
/// \throw InvalidInput if the field size is not #F, a frame is not finite, its
///   tensor is not SPD, or scale is not a positive finite number (the message
///   names the argument and the first bad face).
HatchUV hatch_uv(const TriMesh& mesh, const FrameField& field, double scale);

/// Checks `field` against `mesh` for the hatching functions: size #F, finite angles,
/// finite SPD tensors. `who` names the calling function in the message.
/// \throw InvalidInput naming the first bad face.
void check_hatch_field(const TriMesh& mesh, const FrameField& field, const char* who);

}  // namespace framefield
