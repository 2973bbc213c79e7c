#!/usr/bin/env python3
"""Writes the seed corpus in fuzz/corpus/<reader>/ and the files fuzzed scenes refer to in
fuzz/scene_files/. Small valid and near-valid inputs, made by hand (PNG, PLY, glTF, HDR, BMP, TGA)
or by the project's own EXR writer (pass the obscura binary: make_corpus.py build/release/obscura).
Run from anywhere; rerunning rewrites the same files."""
import base64, json, os, struct, subprocess, sys, tempfile, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
C = os.path.join(HERE, "corpus")


def put(reader, name, data):
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(C, reader, name), "wb") as f:
        f.write(data)


def png(width, height, colour_type, bit_depth, rows, extra_chunks=()):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + r for r in rows)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0))
    for kind, body in extra_chunks:
        out += chunk(kind, body)
    return out + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


pngs = {
    "rgb8_2x2.png": png(2, 2, 2, 8, [bytes([255, 0, 0, 0, 255, 0]), bytes([0, 0, 255, 255, 255, 255])]),
    "rgba8_2x1.png": png(2, 1, 6, 8, [bytes([10, 20, 30, 0, 200, 100, 50, 255])]),
    "grey16_2x2.png": png(2, 2, 0, 16, [b"\x00\x00\xff\xff", b"\x80\x00\x12\x34"]),
    "grey1_8x1.png": png(8, 1, 0, 1, [b"\xa5"]),
    "palette_2x2.png": png(2, 2, 3, 8, [b"\x00\x01", b"\x01\x00"],
                           [(b"PLTE", bytes([255, 0, 0, 0, 0, 255])), (b"tRNS", b"\x80")]),
    "greyalpha8_1x1.png": png(1, 1, 4, 8, [b"\x7f\x40"]),
}
truncated = pngs["rgb8_2x2.png"][:-20]

# ---- texture: PNG, BMP, TGA, Radiance HDR, plus a damaged PNG
for name, data in pngs.items():
    put("texture", name, data)
put("texture", "truncated.png", truncated)
bmp_pixels = bytes([0, 0, 255, 0, 255, 0, 0, 0]) + bytes([255, 0, 0, 255, 255, 255, 0, 0])  # BGR rows padded to 4
put("texture", "rgb_2x2.bmp", b"BM" + struct.pack("<IHHI", 54 + len(bmp_pixels), 0, 0, 54) +
    struct.pack("<IiiHHIIiiII", 40, 2, 2, 1, 24, 0, len(bmp_pixels), 2835, 2835, 0, 0) + bmp_pixels)
put("texture", "rgba_2x1.tga", struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, 2, 1, 32, 8) +
    bytes([255, 0, 0, 255, 0, 255, 0, 128]))
put("texture", "rgbe_2x2.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n" +
    bytes([128, 64, 32, 129, 10, 20, 30, 128, 255, 255, 255, 127, 1, 2, 3, 140]))

# ---- image (read_image: PNG and EXR by signature)
for name in ("rgb8_2x2.png", "grey16_2x2.png", "palette_2x2.png", "rgba8_2x1.png"):
    put("image", name, pngs[name])
put("image", "truncated.png", truncated)
if len(sys.argv) > 1:  # EXR files from the project's own writer: 3x2 render, every AOV layer
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "render.exr")
        subprocess.run([sys.argv[1], "render", "builtin:cornell-box", "--width", "3", "--height", "2", "--spp", "1",
                        "-o", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        data = open(out, "rb").read()
        put("image", "obscura_3x2.exr", data)
        put("image", "obscura_truncated.exr", data[: len(data) * 2 // 3])

# ---- files the fuzzed scenes refer to (relative to fuzz/scene_files)
S = os.path.join(HERE, "scene_files")
open(os.path.join(S, "checker.png"), "wb").write(pngs["rgb8_2x2.png"])
open(os.path.join(S, "tri.obj"), "w").write(
    "mtllib tri.mtl\no tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl paint\nf 1/1 2/2 3/3\n")
open(os.path.join(S, "tri.mtl"), "w").write("newmtl paint\nKd 0.5 0.4 0.3\nmap_Kd checker.png\n")

# ---- scene_json
quad = {"corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1]}
scenes = {
    "minimal.json": {"version": 1, "objects": [{"quad": quad}]},
    "full.json": {
        "version": 1,
        "camera": {"position": [0, 1, 3], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov": 40},
        "materials": {
            "red": {"color": [0.6, 0.1, 0.1], "two_sided": True},
            "tex": {"texture": "checker.png", "diffuse": 0.5, "specular": 0.5, "specular_color": [1, 1, 1]},
            "glass": {"transparent": 1, "ior": 1.5, "transmission_color": [0.9, 1, 0.9]},
            "lamp": {"color": [0, 0, 0], "emission": [5, 5, 5], "translucent": 0.0},
        },
        "objects": [
            {"name": "floor", "material": "red", "quad": quad,
             "transform": [{"scale": 2}, {"rotate": [{"angle": 90, "axis": [0, 1, 0]}], "translate": [0, 0, 0]}]},
            {"material": "tex", "box": {"min": [-0.2, 0, -0.2], "max": [0.2, 0.4, 0.2]},
             "transform": {"matrix": [1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0]}},
            {"material": "glass", "sphere": {"center": [0, 0.7, 0], "radius": 0.2, "segments": 8, "inward": False}},
            {"name": "model", "mesh": "tri.obj", "transform": {"scale": [1, 2, 1]}},
            {"mesh": "tri.obj", "material": "lamp"},
        ],
        "lights": [
            {"type": "point", "position": [0, 2, 0], "intensity": [1, 1, 1]},
            {"type": "directional", "direction": [0, -1, 0], "irradiance": [0.5, 0.5, 0.5]},
            {"type": "area", "name": "sky", "quad": {"corner": [0, 2, 0], "edge_u": [0.1, 0, 0], "edge_v": [0, 0, 0.1]},
             "emission": [10, 10, 10], "color": [0.1, 0.1, 0.1]},
        ],
        "render": {"spp": 4},
        "obscurance": {"dmax": 0.5},
    },
    "matrix16.json": {"version": 1, "objects": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]},
                                                  "transform": {"matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]}}]},
}
for name, doc in scenes.items():
    put("scene_json", name, json.dumps(doc, indent=1))
put("scene_json", "duplicate_key.json", '{"version": 1, "version": 1, "objects": []}')
put("scene_json", "syntax_error.json", '{"version": 1,\n "objects": [{"quad": {"corner": [0, 0, 0e]}}]')
put("scene_json", "bad_values.json", json.dumps({"version": 1, "materials": {"m": {"color": [-1, 0, 0]}},
    "objects": [{"sphere": {"center": [0, 0, 0], "radius": -1, "segments": 3.5}, "material": "n"}]}))
put("scene_json", "huge_numbers.json", '{"version": 18446744073709551616, "objects": [{"box": {"min": [1e308, -1e400, 0], "max": [1, 1, 1]}}]}')

# ---- mesh_import: first byte picks the format ('o' OBJ, 'p' PLY, 'g' glTF, 'b' GLB)
put("mesh_import", "quad_mtl.obj", "o" + "mtllib fuzz.mtl\no floor\nv 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 1 0\nusemtl red\nf -4/-4/-1 -3/-3/-1 -2/-2/-1 -1/-1/-1\n"
    "#mtl\nnewmtl red\nKd 0.6 0.1 0.1\nKe 1 1 1\nd 0.4\nNi 1.3\nmap_Kd missing.png\n")
put("mesh_import", "tris.obj", "o" + "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\ng a\nf 1 2 3\nf 1 2 4\nl 1 2\np 3\n"
    "g b\nf 1 1 2\nf 1 2 9\n")
put("mesh_import", "ascii.ply", "p" + "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n"
    "property list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n3 0 1 7\n")
verts = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
put("mesh_import", "binary.ply", b"p" + b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
    b"property float y\nproperty float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n" +
    verts + struct.pack("<B3I", 3, 0, 1, 2))

positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
buffer = positions + indices
def gltf(uri):
    return {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [0, 1, 0], "children": [1]}, {"mesh": 0, "scale": [2, 2, 2]}],
        "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [{"name": "glow", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.2, 1],
                                                                 "metallicFactor": 1, "roughnessFactor": 0.1},
                       "emissiveFactor": [1, 1, 1],
                       "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 3}}}],
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "buffers": [dict({"byteLength": len(buffer)}, **({"uri": uri} if uri else {}))],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    }
put("mesh_import", "tri.gltf", "g" + json.dumps(gltf("data:application/octet-stream;base64," +
                                                     base64.b64encode(buffer).decode())))
js = json.dumps(gltf(None)).encode()
js += b" " * (-len(js) % 4)
glb = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(buffer), b"BIN\0") + buffer
put("mesh_import", "tri.glb", b"b" + struct.pack("<III", 0x46546C67, 2, 12 + len(glb)) + glb)
