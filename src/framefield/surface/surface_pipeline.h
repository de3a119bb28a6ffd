#pragma once
/// \file surface_pipeline.h
/// The surface pipeline of framequad (paper §5, §6, §7), shared by the command line and
/// any other front end: interpolate a frame field on a triangle mesh from sparse per-face
/// constraints, find the singularities of its cross part, deform the mesh so that the
/// field becomes (nearly) a cross field, and draw cross-hatching pictures of both. It has
/// the shape of the 2D pipeline (warp2d/frame_warp.h): options with validate(), one solve
/// function returning a solution, the pictures and the --stats writer on the solution,
/// stages reported through an optional callback. The quad remesher adds its stages
/// (parametrise, extract, map back) after "deform".
///
/// Where the constraints come from (a file, principal curvature, a UV map) is chosen
/// before: field/constraint_sources.h.

#include <string>

#include "framefield/core/frame_field.h"
#include "framefield/core/image.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/tri_mesh.h"
#include "framefield/core/types.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/singularities.h"
#include "framefield/render/hatch_render.h"

namespace framefield {

/// Options of every stage; the defaults are those of framequad (the paper's energy:
/// fidelity 1, the local/global iteration, solved again fold-free where it folds).
struct SurfaceOptions {
  InterpolationOptions interpolation;
  DeformOptions deform;
  /// Camera, size and hatching of the pictures (render_surface_hatching).
  HatchRenderOptions render;
  /// Optional stage report (the library never prints): called with (stage, 0) as each
  /// stage starts, with fractions in between where the stage measures them (the
  /// deformation, once per iteration, as a fraction of the iteration cap), and with
  /// (stage, 1) as it ends. Stages, in order: "interpolate", "deform" (solve_surface),
  /// "hatch" (render_surface_hatching). Unless `deform.progress` is set, the deformation
  /// reports through this callback.
  ProgressCallback progress = nullptr;
  void* progress_user = nullptr;  ///< passed to `progress`
  /// With deform.prevent_flips false: when the paper's local/global iteration leaves a
  /// flipped triangle or a newly folded edge (DeformResult::flipped_triangles,
  /// folded_edges), the vertices near the folds are solved again fold-free with the
  /// rest of that result held (repair_folds_locally, deform/fold_repair.h), or, where
  /// that fails, the whole mesh (prevent_flips, from the rest shape); the repaired
  /// result is kept (SurfaceSolution::fold_repair says what it repaired). A mesh the
  /// paper's iteration does not fold costs nothing more. false:
  /// the paper's result as it is (framequad --allow-flips).
  bool repair_folds = true;
  /// Skip the deformation (uniform remeshing, surface_remesh.h): deformation.V is the
  /// input V, E_d that of the input field on it, no "deform" stage is reported.
  bool skip_deform = false;

  /// Checks the options of every stage before any runs: InterpolationOptions::validate(),
  /// DeformOptions::validate() and HatchRenderOptions::validate() of `render` (its fields
  /// named "render.<field>"). solve_surface calls it first.
  /// \throw InvalidOption naming the first field out of range.
  void validate() const;
};

/// Seconds spent in each stage.
struct SurfaceTimings {
  double interpolate = 0.0;
  double deform = 0.0;
  double hatch = 0.0;  ///< render_surface_hatching, when called
};

/// Everything the surface pipeline computed on one mesh.
struct SurfaceSolution {
  TriMesh mesh;                  ///< the input mesh (a copy)
  FrameConstraints constraints;  ///< the constraints the field interpolates (face bases)
  FrameField field;              ///< #F interpolated frames on `mesh` (face bases)
  /// Of the field's cross part: the index of every vertex, the counts and the sum
  /// over interior vertices.
  Singularities singularities;
  int euler_characteristic = 0;  ///< of `mesh` (the index sum on a closed mesh)
  int boundary_loops = 0;        ///< of `mesh`
  /// The deformation: `V` the #V x 3 deformed positions (the faces are mesh.F), E_d,
  /// flipped triangles, folded edges, iterations and why it stopped (`status`).
  DeformResult deformation;
  /// What SurfaceOptions::repair_folds did: `ran` when the first deformation folded,
  /// with that deformation's counts and iterations (deformation.iterations are the
  /// fold-free solve's); `error` the fold-free solver's message if it failed, in which
  /// case `deformation` is the first, folded result.
  struct FoldRepair {
    bool ran = false;
    int flipped_triangles = 0;  ///< of the first deformation
    int folded_edges = 0;       ///< of the first deformation
    int iterations = 0;         ///< of the first deformation
    /// The local repair (deform/fold_repair.h) succeeded: `deformation` is the first
    /// result outside a region of `region_faces` faces. false: the whole mesh was
    /// solved fold-free.
    bool local = false;
    int region_faces = 0;  ///< faces whose vertices the local repair moved (last attempt)
    std::string error;
  } fold_repair;
  SurfaceTimings timings;
};

/// Interpolates the frame field of `constraints` on `mesh` (paper §5), finds its
/// singularities and deforms the mesh towards it (paper §6) with the constrained faces
/// weighted by options.deform.fidelity and no pin.
/// \param mesh a validated mesh (core/mesh_io.h, make_tri_mesh), any number of components.
/// \param constraints at least one constrained face; frames in face bases (a frame with
///   det < 0 has its second vector negated, Lemma 3.1).
/// \throw InvalidInput on bad options (validate()), no constraint, or constraints the
///   interpolation refuses (sizes, face ids, repeated faces, non-finite frames, parallel
///   vectors; the message names the constraint); SolverError if a stage's solver fails.
SurfaceSolution solve_surface(const TriMesh& mesh, const FrameConstraints& constraints,
                              const SurfaceOptions& options = {});

/// The two pictures of framequad --hatch (paper §4), RGB u8, options.width square.
struct SurfacePictures {
  Image field;     ///< the input field hatched on the input mesh
  Image deformed;  ///< the deformed mesh with the carried field (render_hatched_deformation)
};

/// Draws both pictures of a solution; adds the time to solution.timings.hatch and
/// reports the stage "hatch" (0, then 1) through `progress` if given.
/// \throw InvalidInput on bad options (HatchRenderOptions::validate) or if the deformed mesh
///   has a degenerate face (named "deformed mesh: face f").
SurfacePictures render_surface_hatching(SurfaceSolution& solution,
                                        const HatchRenderOptions& options = {},
                                        ProgressCallback progress = nullptr,
                                        void* progress_user = nullptr);

/// Writes the deformed mesh (solution.deformation.V with mesh.F): OFF if the name ends
/// in ".off", PLY if in ".ply", OBJ otherwise. \throw IoError
void write_surface_deformed_mesh(const std::string& path, const SurfaceSolution& solution);

/// Writes the interpolated field, one line per face: `v1x v1y v1z v2x v2y v2z`, the two
/// frame vectors in world coordinates (9 significant digits). \throw IoError
void write_surface_field(const std::string& path, const SurfaceSolution& solution);

/// Writes the --stats JSON: `faces`, `vertices`, `constrained_faces`, `E_d`,
/// `flipped_triangles`, `iterations`, `converged`, `status` (to_string(DeformStatus)),
/// `folded_edges`, `refactorisations`, `fold_repair` (null, or the first deformation's
/// `flipped_triangles`, `folded_edges`, `iterations`, `local`, `region_faces` [and `error`] when
/// SurfaceOptions::repair_folds solved again), `singularities` {`positive`, `negative`,
/// `index_sum`}, `euler_characteristic`, `boundary_loops`, `repairs` (from the reader's
/// `report`: `unused_vertices_removed`, `polygons_split`, `components_dropped`) and
/// `timings` (seconds: `interpolate`, `deform`, `hatch`). \throw IoError
void write_surface_stats(const std::string& path, const SurfaceSolution& solution,
                         const MeshReport& report);

}  // namespace framefield
