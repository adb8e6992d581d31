"""Writes the hostile inputs of the resource-limit matrix (tests/cli/CMakeLists.txt, issue #17)
into DIR: small files whose headers declare sizes far beyond what they hold or than any limit
allows, and calibration files nested 50,000 levels deep. Every tool that reads such a file must
refuse it at once with a message (exit 1 or 2), within 300 MB of address space, writing nothing.

usage: make_hostile_inputs.py DIR
"""
import os
import struct
import sys
import zlib


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def main():
    d = sys.argv[1]
    os.makedirs(os.path.join(d, "out"), exist_ok=True)  # where the tools are told to write (nothing may appear)
    files = {
        # Images declaring 100000 x 100000 (JPEG: 65500 x 65500, its largest) in a few bytes.
        "big.png": b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 0, 0, 0, 0))
                   + png_chunk(b"IDAT", zlib.compress(b"\x00" * 64)) + png_chunk(b"IEND", b""),
        "big.pgm": b"P5\n100000 100000\n255\n" + b"\x00" * 64,
        "big.pfm": b"Pf\n100000 100000\n-1.0\n" + b"\x00" * 64,
        "big.jpg": b"\xff\xd8" + b"\xff\xc0" + struct.pack(">HBHHB", 11, 8, 65500, 65500, 1) + b"\x01\x11\x00"
                   + b"\xff\xda" + struct.pack(">HBBBBBB", 8, 1, 1, 0, 0, 63, 0) + b"\xff\xd9",
        # Map files (--remap) declaring 100000 x 100000 positions.
        "big_map.pfm": b"PF\n100000 100000\n-1.0\n" + b"\x00" * 64,
        "big_map.npy": (lambda h: b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h)(
            (b"{'descr': '<f4', 'fortran_order': False, 'shape': (100000, 100000, 2), }").ljust(117) + b"\n")
                       + b"\x00" * 64,
        # Calibrations nested 50,000 levels deep (YAML flow sequences, JSON arrays).
        "deep.yml": b"%YAML:1.0\na: " + b"[" * 50000 + b"\n",
        "deep.json": b'{"a": ' + b"[" * 50000 + b"\n",
        # A Y4M stream declaring 16384 x 16384 frames (the reader's largest sides; 268M pixels, over
        # the default pixel limit of 200M).
        "big.y4m": b"YUV4MPEG2 W16384 H16384 F30:1 Ip Cmono\nFRAME\n" + b"\x00" * 64,
        # A binary STL declaring 4294967295 triangles in 84 bytes.
        "big.stl": b"\x00" * 80 + struct.pack("<I", 0xFFFFFFFF),
        # Tet meshes (--check, meshfix-check, meshfix-vol-apps) with counts near INT64_MAX.
        "big.vtk": b"# vtk DataFile Version 2.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
                   b"0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 9223372036854775807 9223372036854775807\n4 0 1 2 3\n",
        "big.node": b"9223372036854775807 3 0 0\n1 0 0 0\n",
        "big.ele": b"1 4 0\n1 1 1 1 1\n",  # the .node above is the point
        "big.mesh": b"MeshVersionFormatted 1\nDimension 3\nVertices\n9223372036854775807\n0 0 0 0\n",
        "small.pgm": b"P5\n8 8\n255\n" + b"\x40" * 64,
        "big.msh": b"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n9223372036854775807\n1 0 0 0\n$EndNodes\n",
    }
    for name, data in files.items():
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)
    print("wrote %d hostile inputs into %s" % (len(files), d))


if __name__ == "__main__":
    main()
