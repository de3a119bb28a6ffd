#include "framefield/quad/quad_mesh.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"

namespace framefield {

namespace {

// Calls fn(face corners) for the quads, then the polygons.
template <class Fn>
void for_each_face(const QuadMesh& q, const Fn& fn) {
  std::vector<int> corners(4);
  for (const auto& quad : q.quads) {
    corners.assign(quad.begin(), quad.end());
    fn(corners);
  }
  for (const auto& poly : q.polygons) fn(poly);
}

uint64_t edge_key(int a, int b) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

// Directed edge -> number of uses; faces with bad indices or repeated vertices counted.
struct EdgeCount {
  std::unordered_map<uint64_t, int> directed;
  int degenerate = 0;
  std::string first_degenerate;
};

EdgeCount count_edges(const QuadMesh& q) {
  EdgeCount out;
  const int nv = q.num_vertices();
  int face = 0;
  for_each_face(q, [&](const std::vector<int>& c) {
    bool bad = c.size() < 3;
    for (size_t i = 0; i < c.size() && !bad; ++i) {
      bad = c[i] < 0 || c[i] >= nv;
      for (size_t j = 0; j < i && !bad; ++j) bad = c[i] == c[j];
    }
    if (bad) {
      if (out.degenerate++ == 0)
        out.first_degenerate = "face " + std::to_string(face) + " repeats a vertex or names one out of range";
    } else {
      for (size_t i = 0; i < c.size(); ++i) ++out.directed[edge_key(c[i], c[(i + 1) % c.size()])];
    }
    ++face;
  });
  return out;
}

}  // namespace

MatXd map_to_mesh(const QuadMesh& quads, const MatXd& V, const MatXi& F) {
  if (V.cols() != 3 && V.cols() != 2)
    throw InvalidInput("map_to_mesh: V must be #V x 3 (or #V x 2), got " +
                       std::to_string(V.rows()) + " x " + std::to_string(V.cols()));
  if (F.rows() > 0 && F.cols() != 3)
    throw InvalidInput("map_to_mesh: F must be #F x 3, got " + std::to_string(F.rows()) + " x " +
                       std::to_string(F.cols()));
  MatXd out = MatXd::Zero(static_cast<Eigen::Index>(quads.location.size()), 3);
  for (size_t i = 0; i < quads.location.size(); ++i) {
    const SurfacePoint& p = quads.location[i];
    if (p.face < 0 || p.face >= F.rows())
      throw InvalidInput("map_to_mesh: quad vertex " + std::to_string(i) + " lies on face " +
                         std::to_string(p.face) + ", but F has " + std::to_string(F.rows()) +
                         " faces");
    for (int k = 0; k < 3; ++k) {
      const int v = F(p.face, k);
      if (v < 0 || v >= V.rows())
        throw InvalidInput("map_to_mesh: F row " + std::to_string(p.face) + " names vertex " +
                           std::to_string(v) + ", out of range [0, " + std::to_string(V.rows()) +
                           ")");
      for (int c = 0; c < V.cols(); ++c) out(i, c) += p.bary(k) * V(v, c);
    }
  }
  return out;
}

QuadMeshCheck check_quad_mesh(const QuadMesh& q) {
  QuadMeshCheck out;
  out.quads = static_cast<int>(q.quads.size());
  out.non_quads = static_cast<int>(q.polygons.size());
  const EdgeCount ec = count_edges(q);
  out.degenerate_faces = ec.degenerate;
  std::vector<char> used(q.num_vertices(), 0);
  for (const auto& [key, count] : ec.directed) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    used[a] = used[b] = 1;
    if (count > 1) {
      if (out.non_manifold_edges++ == 0 && out.first_problem.empty())
        out.first_problem = "edge " + std::to_string(a) + "-" + std::to_string(b) +
                            " is used " + std::to_string(count) + " times in the same direction";
      continue;
    }
    const auto twin = ec.directed.find(edge_key(b, a));
    if (twin == ec.directed.end()) ++out.boundary_edges;
    else if (a < b) ++out.interior_edges;
  }
  for (char u : used) out.unreferenced_vertices += !u;
  if (out.first_problem.empty()) {
    if (out.non_quads > 0)
      out.first_problem = std::to_string(out.non_quads) + " faces are not quads";
    else if (ec.degenerate > 0)
      out.first_problem = ec.first_degenerate;
    else if (out.unreferenced_vertices > 0)
      out.first_problem = std::to_string(out.unreferenced_vertices) + " vertices are in no face";
  }
  return out;
}

int count_irregular_vertices(const QuadMesh& q) {
  const EdgeCount ec = count_edges(q);
  std::vector<int> valence(q.num_vertices(), 0);
  std::vector<char> boundary(q.num_vertices(), 0);
  for (const auto& [key, count] : ec.directed) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    const bool has_twin = ec.directed.count(edge_key(b, a)) > 0;
    if (!has_twin) {
      boundary[a] = boundary[b] = 1;
      ++valence[a];
      ++valence[b];
    } else if (a < b) {
      ++valence[a];
      ++valence[b];
    }
    (void)count;
  }
  int irregular = 0;
  for (int v = 0; v < q.num_vertices(); ++v) irregular += !boundary[v] && valence[v] != 4;
  return irregular;
}

void write_quad_obj(const std::string& path, const QuadMesh& q) {
  const int nv = q.num_vertices();
  if (q.V.cols() != 3 && nv > 0)
    throw InvalidInput(path + ": quad mesh positions must be #V x 3, got " +
                       std::to_string(q.V.rows()) + " x " + std::to_string(q.V.cols()));
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  for (int i = 0; i < nv; ++i) {
    if (!q.V.row(i).allFinite())
      throw InvalidInput(path + ": quad vertex " + std::to_string(i) + " is not finite");
    out << "v " << q.V(i, 0) << ' ' << q.V(i, 1) << ' ' << q.V(i, 2) << '\n';
  }
  int face = 0;
  for_each_face(q, [&](const std::vector<int>& c) {
    out << 'f';
    for (int v : c) {
      if (v < 0 || v >= nv)
        throw InvalidInput(path + ": face " + std::to_string(face) + " refers to vertex " +
                           std::to_string(v) + ", out of range [0, " + std::to_string(nv) + ")");
      out << ' ' << v + 1;
    }
    out << '\n';
    ++face;
  });
  write_file_atomically(path, out.str());
}

}  // namespace framefield
