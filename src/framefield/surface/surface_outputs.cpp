// The files of the surface pipeline: the deformed mesh, the field as vectors, --stats.

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "framefield/core/file_io.h"
#include "framefield/surface/surface_pipeline.h"
#include "framefield/surface/surface_remesh.h"

namespace framefield {
namespace {

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

void write_surface_deformed_mesh(const std::string& path, const SurfaceSolution& s) {
  if (ends_with(path, ".off"))
    write_off(path, s.deformation.V, s.mesh.F);
  else if (ends_with(path, ".ply"))
    write_ply(path, s.deformation.V, s.mesh.F);
  else
    write_obj(path, s.deformation.V, s.mesh.F);
}

void write_surface_field(const std::string& path, const SurfaceSolution& s) {
  MatXd U, V;
  frame_field_to_vectors(s.mesh, s.field, U, V);
  std::ostringstream out;
  out.precision(9);
  for (int f = 0; f < s.mesh.num_faces(); ++f)
    out << U(f, 0) << ' ' << U(f, 1) << ' ' << U(f, 2) << ' ' << V(f, 0) << ' ' << V(f, 1) << ' '
        << V(f, 2) << '\n';
  write_file_atomically(path, out.str());
}

namespace {

nlohmann::json surface_stats(const SurfaceSolution& s, const MeshReport& report) {
  const DeformResult& d = s.deformation;
  nlohmann::json j;
  j["faces"] = s.mesh.num_faces();
  j["vertices"] = s.mesh.num_vertices();
  j["constrained_faces"] = s.constraints.faces.size();
  j["E_d"] = d.E_d;
  j["flipped_triangles"] = d.flipped_triangles;
  j["iterations"] = d.iterations;
  j["converged"] = d.converged;
  j["status"] = to_string(d.status);
  j["folded_edges"] = d.folded_edges;
  j["refactorisations"] = d.refactorisations;
  if (s.fold_repair.ran) {
    // The paper's iteration folded, so the deformation above is the repaired one.
    j["fold_repair"] = {{"flipped_triangles", s.fold_repair.flipped_triangles},
                        {"folded_edges", s.fold_repair.folded_edges},
                        {"iterations", s.fold_repair.iterations},
                        {"local", s.fold_repair.local},
                        {"region_faces", s.fold_repair.region_faces}};
    if (!s.fold_repair.error.empty()) j["fold_repair"]["error"] = s.fold_repair.error;
  } else {
    j["fold_repair"] = nullptr;
  }
  j["singularities"] = {{"positive", s.singularities.positive},
                        {"negative", s.singularities.negative},
                        {"index_sum", s.singularities.index_sum}};
  j["euler_characteristic"] = s.euler_characteristic;
  j["boundary_loops"] = s.boundary_loops;
  j["repairs"] = {{"unused_vertices_removed", report.num_unused_vertices_removed},
                  {"polygons_split", report.num_polygons_split},
                  {"components_dropped", report.num_components_dropped}};
  j["timings"] = {{"interpolate", s.timings.interpolate},
                  {"deform", s.timings.deform},
                  {"hatch", s.timings.hatch}};
  return j;
}

}  // namespace

void write_surface_stats(const std::string& path, const SurfaceSolution& s,
                         const MeshReport& report) {
  write_file_atomically(path, surface_stats(s, report).dump(2) + "\n");
}

void write_remesh_stats(const std::string& path, const SurfaceSolution& s,
                        const MeshReport& report, const RemeshSolution& r,
                        const QuadMetrics& m, const RemeshStatsExtra& extra) {
  nlohmann::json j = surface_stats(s, report);
  j["uniform"] = extra.uniform;
  j["edge_length"] = r.edge_length;
  j["cross_margin"] = r.cross_margin;
  if (!r.margin_fallback_error.empty()) j["cross_margin_fallback"] = r.margin_fallback_error;
  j["quads"] = m.quads;
  j["non_quads"] = m.non_quads;
  j["quad_vertices"] = r.quads.num_vertices();
  j["irregular_vertices"] = m.irregular_vertices;
  j["flipped_uv_triangles"] = r.extraction.flipped_uv_triangles;
  j["hausdorff_percent"] = {{"max", m.hausdorff_max_percent}, {"mean", m.hausdorff_mean_percent}};
  j["min_angle_deg"] = m.min_angle_deg;
  j["frame_fit_error"] = m.frame_fit_error;
  j["frame_fit_scale"] = m.frame_fit_scale;
  j["edge_alignment_deg"] = m.edge_alignment_deg;
  j["param"] = {{"singular_vertices", r.map.singular_vertices.size()},
                {"integer_variables", r.map.num_integer_variables},
                {"stiffening_rounds", r.map.stiffening_rounds},
                {"max_distortion", r.map.max_distortion},
                {"cancelled_singularity_pairs", r.map.cancelled_singularity_pairs},
                {"separated_singularity_pairs", r.map.separated_pairs},
                {"untangled_vertices", r.map.untangled_vertices},
                {"deformed_singularities",
                 {{"positive", r.cross.singularities.positive},
                  {"negative", r.cross.singularities.negative}}}};
  nlohmann::json& t = j["timings"];
  t["cross"] = r.timings.cross;
  t["parametrize"] = r.timings.parametrize;
  t["extract"] = r.timings.extract;
  t["metrics"] = extra.metrics_seconds;
  t["render"] = extra.render_seconds;
  t["total"] = extra.total_seconds;
  t["cpu"] = extra.cpu_seconds;
  write_file_atomically(path, j.dump(2) + "\n");
}

}  // namespace framefield
