#!/usr/bin/env python3
"""Regenerates the binary test meshes in this folder from the cube below.

Run from this folder: python3 make_binary.py. The ASCII files were written by hand;
the binary ones must hold exactly the same cube (8 vertices, 12 triangles).
"""
import struct

V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
TRIS = [t for q in QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
UV = [(x * 0.5, y * 0.25) for (x, y, _) in V]


def ply(endian, name, vertex_type="float", count_type="uchar", index_type="int",
        index_name="vertex_indices", faces=TRIS, extra=True, vertex_count=None):
    e = "<" if endian == "little" else ">"
    vt = {"float": "f", "double": "d", "short": "h"}[vertex_type]
    ct = {"uchar": "B", "int": "i", "ushort": "H"}[count_type]
    it = {"int": "i", "uint": "I", "ushort": "H"}[index_type]
    head = ["ply", f"format binary_{endian}_endian 1.0", "comment framefield test cube",
            f"element vertex {len(V) if vertex_count is None else vertex_count}",
            f"property {vertex_type} x", f"property {vertex_type} y", f"property {vertex_type} z"]
    if extra:
        head += ["property uchar red", "property float u", "property float v"]
    head += [f"element face {len(faces)}", f"property list {count_type} {index_type} {index_name}"]
    if extra:
        head += ["property int flags", "element material 2", "property list uchar float rgba",
                 "property short id"]
    head += ["end_header"]
    out = ("\n".join(head) + "\n").encode()
    for p, t in zip(V, UV):
        out += struct.pack(e + vt * 3, *p)
        if extra:
            out += struct.pack(e + "Bff", 200, *t)
    for f in faces:
        out += struct.pack(e + ct + it * len(f), len(f), *f)
        if extra:
            out += struct.pack(e + "i", 7)
    if extra:
        for k in range(2):
            out += struct.pack(e + "B4fh", 4, 0.1, 0.2, 0.3, 1.0, k)
    with open(name, "wb") as fh:
        fh.write(out)
    return out


ply("little", "cube_binary_le.ply")
ply("big", "cube_binary_be.ply", vertex_type="double", count_type="int", index_type="uint",
    index_name="vertex_index")
ply("little", "cube_quads_binary_le.ply", vertex_type="short", count_type="ushort",
    index_type="ushort", faces=QUADS, extra=False)
full = ply("little", "truncated_binary.ply", extra=False)
with open("truncated_binary.ply", "wb") as fh:
    fh.write(full[:-7])
# The header promises 10^8 vertices; the reader must refuse without allocating for them.
ply("little", "huge_count_binary.ply", extra=False, vertex_count=100000000)

# Geomview binary OFF: 32-bit big endian counts, float vertices, per face n, ids, colour count.
out = b"OFF BINARY\n" + struct.pack(">3i", len(V), len(TRIS), 0)
for p in V:
    out += struct.pack(">3f", *p)
for k, f in enumerate(TRIS):
    if k == 0:  # one face with a colour index to skip
        out += struct.pack(">5i", 3, *f, 1) + struct.pack(">f", 0.5)
    else:
        out += struct.pack(">5i", 3, *f, 0)
with open("cube_binary.off", "wb") as fh:
    fh.write(out)
