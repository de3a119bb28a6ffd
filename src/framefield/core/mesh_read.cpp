// read_mesh_data() and read_mesh(): parsing, then validation and the documented repairs.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framefield/core/detail/mesh_parse.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/topology.h"

namespace framefield {
namespace {

using detail::number;
using detail::Parsed;
using detail::Tri;

// ---------------------------------------------------------------------------------------------
// Validation

class Namer {
 public:
  Namer(const Parsed& p) : p_(p) {}
  std::string vertex(int v) const {
    std::string s = "vertex " + std::to_string(v);
    if (v >= 0 && v < static_cast<int>(p_.vertex_line.size()))
      s += " (line " + std::to_string(p_.vertex_line[v]) + ")";
    return s;
  }
  std::string face_of_triangle(int t) const {
    const int f = p_.tri_source[t];
    std::string s = "face " + std::to_string(f);
    if (f < static_cast<int>(p_.face_line.size()))
      s += " (line " + std::to_string(p_.face_line[f]) + ")";
    return s;
  }
  // As face_of_triangle, saying which triangle of a split polygon is meant.
  std::string triangle(int t) const {
    if (p_.num_polygons_split == 0) return face_of_triangle(t);
    return "triangle " + std::to_string(t) + " (file " + face_of_triangle(t) + ")";
  }
  // How make_tri_mesh names what it refuses: in the file's terms, from the indices.
  ElementNames element_names() const {
    return {[this](int t) { return triangle(t); }, [this](int v) { return vertex(v); }};
  }

 private:
  const Parsed& p_;
};

}  // namespace

MeshData read_mesh_data(const std::string& path, const MeshReadOptions& options) {
  options.validate();
  return detail::to_mesh_data(detail::parse(path, options));
}

TriMesh read_mesh(const std::string& path, const MeshReadOptions& options, MeshReport* report) {
  options.validate();
  const Parsed p = detail::parse(path, options);
  const Namer name(p);
  MeshReport rep;
  rep.format = p.format;
  rep.num_file_vertices = static_cast<int>(p.V.size());
  rep.num_file_faces = p.num_file_faces;
  rep.num_polygons_split = p.num_polygons_split;
  if (p.F.empty()) throw InvalidInput(path + ": the file has no faces");
  const int nv = static_cast<int>(p.V.size());
  const int nt = static_cast<int>(p.F.size());

  // Coordinates: every vertex, used or not.
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p.V[v](k)))
        throw InvalidInput(path + ": " + name.vertex(v) + " has a non-finite coordinate " +
                           std::string(1, "xyz"[k]) + " = " + number(p.V[v](k)));

  // Face-local checks, named in file terms (the same area threshold as make_tri_mesh).
  Vec3 lo = p.V[0], hi = p.V[0];
  for (const Vec3& x : p.V) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double diag = (hi - lo).norm();
  const double min_area = 1e-14 * diag * diag;
  for (int t = 0; t < nt; ++t) {
    const Tri& f = p.F[t];
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0])
      throw InvalidInput(path + ": " + name.face_of_triangle(t) + " is degenerate: it repeats " +
                         name.vertex(f[0] == f[1] || f[0] == f[2] ? f[0] : f[1]));
    const double area = 0.5 * (p.V[f[1]] - p.V[f[0]]).cross(p.V[f[2]] - p.V[f[0]]).norm();
    if (!(area > min_area))
      throw InvalidInput(path + ": " + name.face_of_triangle(t) + " has zero area (" +
                         number(area) + ", vertices " + std::to_string(f[0]) + ", " +
                         std::to_string(f[1]) + ", " + std::to_string(f[2]) + ")");
  }

  MatXd V(nv, 3);
  for (int v = 0; v < nv; ++v) V.row(v) = p.V[v];
  MatXi F(nt, 3);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) F(t, k) = p.F[t][k];

  // Topology on the file's own numbering (unused vertices do not disturb make_tri_mesh).
  TriMesh full = make_tri_mesh(V, F, path, name.element_names());

  std::vector<int> used(nv, 0);
  for (const Tri& f : p.F)
    for (int v : f) used[v] = 1;
  const int unused = nv - static_cast<int>(std::count(used.begin(), used.end(), 1));
  if (unused > 0 && !options.remove_unused_vertices) {
    const int first = static_cast<int>(std::find(used.begin(), used.end(), 0) - used.begin());
    throw InvalidInput(path + ": " + name.vertex(first) + " is not used by any face (" +
                       std::to_string(unused) +
                       " unused vertices; MeshReadOptions::remove_unused_vertices removes them)");
  }
  rep.num_unused_vertices_removed = unused;

  // Components through shared edges.
  const FaceComponents components = face_components(full);
  const std::vector<int>& comp = components.label;
  const std::vector<int>& sizes = components.size;
  rep.num_components = static_cast<int>(sizes.size());
  rep.component_sizes = sizes;
  std::vector<char> keep_face(nt, 1);
  if (sizes.size() > 1) {
    if (options.components == ComponentMode::refuse) {
      std::vector<int> sorted = sizes;
      std::sort(sorted.rbegin(), sorted.rend());
      std::string list;
      for (size_t i = 0; i < sorted.size() && i < 10; ++i)
        list += (i ? ", " : "") + std::to_string(sorted[i]);
      if (sorted.size() > 10) list += ", ...";
      const int other = static_cast<int>(
          std::find_if(comp.begin(), comp.end(), [](int c) { return c != 0; }) - comp.begin());
      throw InvalidInput(
          path + ": the mesh has " + std::to_string(sizes.size()) +
          " connected components (sizes in triangles: " + list + "); " +
          name.face_of_triangle(other) + " is the first face not connected to " +
          name.face_of_triangle(0) +
          " (ComponentMode::keep_largest keeps only the largest, keep_all keeps all)");
    }
    if (options.components == ComponentMode::keep_largest) {
      const int largest =
          static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
      for (int t = 0; t < nt; ++t) keep_face[t] = comp[t] == largest;
      rep.num_components_dropped = rep.num_components - 1;
      rep.num_faces_dropped = nt - sizes[largest];
    }
  }

  // Compact: kept faces, and the vertices they use, in file order.
  std::vector<int> new_id(nv, -1);
  std::vector<int> tri_keep;
  for (int t = 0; t < nt; ++t)
    if (keep_face[t]) tri_keep.push_back(t);
  std::vector<int> used_kept(nv, 0);
  for (int t : tri_keep)
    for (int v : p.F[t]) used_kept[v] = 1;
  int nk = 0;
  for (int v = 0; v < nv; ++v)
    if (used_kept[v]) new_id[v] = nk++;
  rep.num_vertices_dropped = nv - unused - nk;
  rep.vertex_source.resize(nk);
  for (int v = 0; v < nv; ++v)
    if (new_id[v] >= 0) rep.vertex_source(new_id[v]) = v;
  rep.face_source.resize(static_cast<int>(tri_keep.size()));
  for (size_t i = 0; i < tri_keep.size(); ++i) rep.face_source(i) = p.tri_source[tri_keep[i]];

  TriMesh result;
  if (nk == nv && static_cast<int>(tri_keep.size()) == nt) {
    result = std::move(full);
  } else {
    MatXd V2(nk, 3);
    for (int i = 0; i < nk; ++i) V2.row(i) = V.row(rep.vertex_source(i));
    MatXi F2(static_cast<int>(tri_keep.size()), 3);
    for (size_t i = 0; i < tri_keep.size(); ++i)
      for (int k = 0; k < 3; ++k) F2(i, k) = new_id[p.F[tri_keep[i]][k]];
    result = make_tri_mesh(V2, F2, path);
  }
  if (report) *report = std::move(rep);
  return result;
}

}  // namespace framefield
