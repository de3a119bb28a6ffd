// The OBJ, OFF and PLY writers, each through write_file_atomically().
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/mesh_io.h"

namespace framefield {
// ---------------------------------------------------------------------------------------------
// Writers

namespace {

void check_for_writing(const std::string& path, const MatXd& V, const MatXi& F, int max_cols) {
  if (V.cols() != 3 && V.cols() != 2)
    throw InvalidInput(path + ": vertex array must be #V x 3 (or #V x 2), got " +
                       std::to_string(V.rows()) + " x " + std::to_string(V.cols()));
  if (F.rows() > 0 && (F.cols() < 3 || F.cols() > max_cols))
    throw InvalidInput(path + ": face array must have 3 to " + std::to_string(max_cols) +
                       " columns, got " + std::to_string(F.cols()));
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < F.cols(); ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        throw InvalidInput(path + ": face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(F(f, k)) + ", out of range [0, " +
                           std::to_string(V.rows()) + ")");
}

// Writes through `body` into a buffer, then into `path` via write_file_atomically.
template <class Body>
void write_atomically(const std::string& path, const Body& body) {
  std::ostringstream out(std::ios::binary);
  body(out);
  write_file_atomically(path, out.str());
}

double z_of(const MatXd& V, int i) {
  return V.cols() > 2 ? V(i, 2) : 0.0;
}

void put_le(std::ostream& out, uint64_t bits, int bytes) {
  char b[8];
  for (int i = 0; i < bytes; ++i) b[i] = static_cast<char>((bits >> (8 * i)) & 0xff);
  out.write(b, bytes);
}

void put_double(std::ostream& out, double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, 8);
  put_le(out, bits, 8);
}

}  // namespace

void write_obj(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC,
               const std::string& mtllib, const std::string& material) {
  check_for_writing(path, V, F, std::numeric_limits<int>::max());
  write_atomically(path, [&](std::ostream& out) {
    // Round-trip precision: a nearly collapsed triangle must keep its orientation.
    out.precision(std::numeric_limits<double>::max_digits10);
    if (!mtllib.empty()) out << "mtllib " << mtllib << "\n";
    for (int i = 0; i < V.rows(); ++i)
      out << "v " << V(i, 0) << ' ' << V(i, 1) << ' ' << z_of(V, i) << '\n';
    const bool tc = TC.rows() == V.rows() && TC.cols() == 2;
    if (tc)
      for (int i = 0; i < TC.rows(); ++i) out << "vt " << TC(i, 0) << ' ' << TC(i, 1) << '\n';
    if (!material.empty()) out << "usemtl " << material << "\n";
    for (int f = 0; f < F.rows(); ++f) {
      out << 'f';
      for (int k = 0; k < F.cols(); ++k) {
        out << ' ' << F(f, k) + 1;
        if (tc) out << '/' << F(f, k) + 1;
      }
      out << '\n';
    }
  });
}

void write_off(const std::string& path, const MatXd& V, const MatXi& F) {
  check_for_writing(path, V, F, std::numeric_limits<int>::max());
  write_atomically(path, [&](std::ostream& out) {
    out.precision(std::numeric_limits<double>::max_digits10);
    out << "OFF\n" << V.rows() << ' ' << F.rows() << " 0\n";
    for (int i = 0; i < V.rows(); ++i)
      out << V(i, 0) << ' ' << V(i, 1) << ' ' << z_of(V, i) << '\n';
    for (int f = 0; f < F.rows(); ++f) {
      out << F.cols();
      for (int k = 0; k < F.cols(); ++k) out << ' ' << F(f, k);
      out << '\n';
    }
  });
}

void write_ply(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC) {
  check_for_writing(path, V, F, 255);
  const bool tc = TC.size() > 0;
  if (tc && (TC.rows() != V.rows() || TC.cols() != 2))
    throw InvalidInput(path + ": texture coordinates must be #V x 2 (" + std::to_string(V.rows()) +
                       " x 2), got " + std::to_string(TC.rows()) + " x " +
                       std::to_string(TC.cols()));
  write_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment written by framefield\n";
    out << "element vertex " << V.rows() << "\n";
    out << "property double x\nproperty double y\nproperty double z\n";
    if (tc) out << "property double u\nproperty double v\n";
    out << "element face " << F.rows() << "\n";
    out << "property list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < V.rows(); ++i) {
      put_double(out, V(i, 0));
      put_double(out, V(i, 1));
      put_double(out, z_of(V, i));
      if (tc) {
        put_double(out, TC(i, 0));
        put_double(out, TC(i, 1));
      }
    }
    for (int f = 0; f < F.rows(); ++f) {
      put_le(out, static_cast<uint64_t>(F.cols()), 1);
      for (int k = 0; k < F.cols(); ++k) put_le(out, static_cast<uint32_t>(F(f, k)), 4);
    }
  });
}

}  // namespace framefield
