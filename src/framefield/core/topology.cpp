#include "framefield/core/topology.h"

#include <string>

#include "framefield/core/error.h"

namespace framefield {

FaceComponents face_components(const TriMesh& mesh) {
  const int nf = mesh.num_faces();
  FaceComponents out;
  out.label.assign(nf, -1);
  std::vector<int> stack;
  for (int s = 0; s < nf; ++s) {
    if (out.label[s] >= 0) continue;
    const int c = out.count();
    out.size.push_back(0);
    out.label[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      ++out.size[c];
      for (int i = 0; i < 3; ++i) {
        const int g = mesh.TT(f, i);
        if (g >= 0 && out.label[g] < 0) {
          out.label[g] = c;
          stack.push_back(g);
        }
      }
    }
  }
  return out;
}

std::vector<int> vertex_components(const TriMesh& mesh, const FaceComponents& faces) {
  if (static_cast<int>(faces.label.size()) != mesh.num_faces())
    throw InvalidInput("vertex_components: faces.label has " + std::to_string(faces.label.size()) +
                       " entries, the mesh " + std::to_string(mesh.num_faces()) + " faces");
  std::vector<int> label(mesh.num_vertices(), -1);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) label[mesh.F(f, i)] = faces.label[f];
  return label;
}

std::vector<int> vertex_components(const TriMesh& mesh) {
  return vertex_components(mesh, face_components(mesh));
}

}  // namespace framefield
