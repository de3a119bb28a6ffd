#include "framefield/surface/constraint_margin.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "framefield/core/error.h"

namespace framefield {

std::vector<int> faces_beyond_margin(const TriMesh& mesh, const std::vector<int>& constrained,
                                     double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw InvalidInput("faces_beyond_margin: margin must be finite and >= 0, got " +
                       std::to_string(margin));
  const int nf = mesh.num_faces();
  std::vector<char> in(nf, 0);
  for (size_t i = 0; i < constrained.size(); ++i) {
    const int f = constrained[i];
    if (f < 0 || f >= nf)
      throw InvalidInput("faces_beyond_margin: constrained[" + std::to_string(i) + "] = " +
                         std::to_string(f) + " is not a face of the " + std::to_string(nf) +
                         "-face mesh");
    in[f] = 1;
  }
  if (margin > 0.0) {
    // Dijkstra from every unconstrained face, cut off at `margin`.
    MatXd C(nf, 3);
    for (int f = 0; f < nf; ++f)
      C.row(f) = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) /
                 3.0;
    std::vector<double> dist(nf, std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (int f = 0; f < nf; ++f)
      if (!in[f]) {
        dist[f] = 0.0;
        queue.push({0.0, f});
      }
    while (!queue.empty()) {
      const auto [d, f] = queue.top();
      queue.pop();
      if (d > dist[f]) continue;
      for (int k = 0; k < 3; ++k) {
        const int g = mesh.TT(f, k);
        if (g < 0) continue;
        const double dg = d + (C.row(f) - C.row(g)).norm();
        if (dg < dist[g] && dg <= margin) {
          dist[g] = dg;
          queue.push({dg, g});
        }
      }
    }
    for (int f = 0; f < nf; ++f)
      if (in[f] && dist[f] <= margin) in[f] = 0;
  }
  std::vector<int> kept;
  for (int f = 0; f < nf; ++f)
    if (in[f]) kept.push_back(f);
  return kept;
}

}  // namespace framefield
