#include "framefield/quad/quad_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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

// Directed edges of the faces as out-lists per vertex (CSR); faces with bad indices or
// repeated vertices are counted and left out.
struct EdgeCount {
  std::vector<int> begin, to;
  int degenerate = 0;
  std::string first_degenerate;
  int uses(int a, int b) const {
    int n = 0;
    for (int i = begin[a]; i < begin[a + 1]; ++i) n += to[i] == b;
    return n;
  }
};

bool good_face(const std::vector<int>& c, int nv) {
  if (c.size() < 3) return false;
  for (size_t i = 0; i < c.size(); ++i) {
    if (c[i] < 0 || c[i] >= nv) return false;
    for (size_t j = 0; j < i; ++j)
      if (c[i] == c[j]) return false;
  }
  return true;
}

EdgeCount count_edges(const QuadMesh& q) {
  EdgeCount out;
  const int nv = q.num_vertices();
  out.begin.assign(nv + 1, 0);
  int face = 0;
  for_each_face(q, [&](const std::vector<int>& c) {
    if (good_face(c, nv)) {
      for (int v : c) ++out.begin[v + 1];
    } else if (out.degenerate++ == 0) {
      out.first_degenerate =
          "face " + std::to_string(face) + " repeats a vertex or names one out of range";
    }
    ++face;
  });
  for (int v = 0; v < nv; ++v) out.begin[v + 1] += out.begin[v];
  out.to.resize(out.begin[nv]);
  std::vector<int> fill(out.begin.begin(), out.begin.end() - 1);
  for_each_face(q, [&](const std::vector<int>& c) {
    if (!good_face(c, nv)) return;
    for (size_t i = 0; i < c.size(); ++i) out.to[fill[c[i]]++] = c[(i + 1) % c.size()];
  });
  return out;
}

// Calls fn(a, b, uses) once per distinct directed edge a -> b.
template <class Fn>
void for_each_directed(const EdgeCount& ec, const Fn& fn) {
  for (int a = 0; a + 1 < static_cast<int>(ec.begin.size()); ++a)
    for (int i = ec.begin[a]; i < ec.begin[a + 1]; ++i) {
      const int b = ec.to[i];
      bool first = true;
      for (int j = ec.begin[a]; j < i && first; ++j) first = ec.to[j] != b;
      if (first) fn(a, b, ec.uses(a, b));
    }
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
  for_each_directed(ec, [&](int a, int b, int count) {
    used[a] = used[b] = 1;
    if (count > 1) {
      if (out.non_manifold_edges++ == 0 && out.first_problem.empty())
        out.first_problem = "edge " + std::to_string(a) + "-" + std::to_string(b) + " is used " +
                            std::to_string(count) + " times in the same direction";
      return;
    }
    if (ec.uses(b, a) == 0)
      ++out.boundary_edges;
    else if (a < b)
      ++out.interior_edges;
  });
  for (char u : used) out.unreferenced_vertices += !u;
  if (out.first_problem.empty()) {
    if (ec.degenerate > 0)
      out.first_problem = ec.first_degenerate;
    else if (out.non_quads > 0)
      out.first_problem = std::to_string(out.non_quads) + " faces are not quads";
    else if (out.unreferenced_vertices > 0)
      out.first_problem = std::to_string(out.unreferenced_vertices) + " vertices are in no face";
  }
  return out;
}

int count_irregular_vertices(const QuadMesh& q) {
  const EdgeCount ec = count_edges(q);
  std::vector<int> valence(q.num_vertices(), 0);
  std::vector<char> boundary(q.num_vertices(), 0);
  for_each_directed(ec, [&](int a, int b, int) {
    const bool has_twin = ec.uses(b, a) > 0;
    if (!has_twin) boundary[a] = boundary[b] = 1;
    if (!has_twin || a < b) {
      ++valence[a];
      ++valence[b];
    }
  });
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
