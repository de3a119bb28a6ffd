#include "framefield/field/detail/face_systems.h"

#include <Eigen/OrderingMethods>

namespace framefield::detail {

std::vector<int> constraint_slots(const char* fn, const TriMesh& mesh,
                                  const std::vector<int>& faces, const char* arg) {
  const int nf = mesh.num_faces();
  std::vector<int> slot(nf, -1);
  for (size_t i = 0; i < faces.size(); ++i) {
    const int f = faces[i];
    if (f < 0 || f >= nf)
      throw InvalidInput(std::string(fn) + ": " + arg + "[" + std::to_string(i) + "] = " +
                         std::to_string(f) + " is out of range [0, " + std::to_string(nf) + ")");
    if (slot[f] >= 0)
      throw InvalidInput(std::string(fn) + ": " + arg + "[" + std::to_string(i) +
                         "] = " + std::to_string(f) + " repeats " + arg + "[" +
                         std::to_string(slot[f]) + "]");
    slot[f] = static_cast<int>(i);
  }
  return slot;
}

FreeFaces order_free_faces(const TriMesh& mesh, const std::vector<char>& free, const VecXd& w) {
  const int nf = mesh.num_faces();
  FreeFaces ff;
  ff.w = w;
  std::vector<int> natural(nf, -1);
  int n = 0;
  for (int f = 0; f < nf; ++f)
    if (free[f]) natural[f] = n++;
  ff.count = n;
  ff.index.assign(nf, -1);
  if (n == 0) return ff;

  // Symmetric pattern of the free-face graph, then its AMD ordering.
  std::vector<Triplet> t;
  t.reserve(static_cast<size_t>(n) + 2 * static_cast<size_t>(mesh.num_edges()));
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!couples(mesh, w, e)) continue;
    const int i0 = natural[mesh.EF(e, 0)], i1 = natural[mesh.EF(e, 1)];
    if (i0 < 0 || i1 < 0) continue;
    t.emplace_back(i0, i1, 1.0);
    t.emplace_back(i1, i0, 1.0);
  }
  SpMat pattern(n, n);
  pattern.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(pattern, order);
  // order.indices()(k) is the natural id of the k-th unknown to eliminate.
  std::vector<int> position(n);
  for (int k = 0; k < n; ++k) position[order.indices()(k)] = k;
  for (int f = 0; f < nf; ++f)
    if (natural[f] >= 0) ff.index[f] = position[natural[f]];
  return ff;
}

}  // namespace framefield::detail
