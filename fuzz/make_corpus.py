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
    os.makedirs(os.path.join(C, reader), exist_ok=True)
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

# PLY beyond the basics: big-endian with normals and a tristrip, per-face texcoords with a texture
# comment, an element obscura skips, a quad and a two-vertex face
put("mesh_import", "big_endian_strip.ply", b"p" + b"ply\nformat binary_big_endian 1.0\ncomment made by hand\n"
    b"element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty short nx\n"
    b"property short ny\nproperty short nz\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n" +
    b"".join(struct.pack(">3d3h", *v) for v in [(0, 0, 0, 0, 0, 1), (1, 0, 0, 0, 0, 1), (0, 1, 0, 0, 0, 1), (1, 1, 0, 0, 0, 1)]) +
    struct.pack(">i5i", 5, 0, 1, 2, -1, 3))
put("mesh_import", "texcoords_quad.ply", "p" + "ply\nformat ascii 1.0\ncomment TextureFile checker.png\n"
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float s\nproperty float t\n"
    "element face 2\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3 8 0 0 1 0 1 1 0 1\n2 0 1 0\n0 1\n")

# FBX: the smallest files assimp reads a triangle from, binary (zlib and raw arrays) and ascii
def fbx_binary(compress):
    def prop(t, v):
        if t == "L": return b"L" + struct.pack("<q", v)
        if t == "I": return b"I" + struct.pack("<i", v)
        if t == "S": return b"S" + struct.pack("<I", len(v)) + v
        raw = struct.pack("<%d%s" % (len(v), t), *v)
        data = zlib.compress(raw) if compress else raw
        return t.encode() + struct.pack("<III", len(v), 1 if compress else 0, len(data)) + data
    def node(n, offset):
        name, props, children = n
        p = b"".join(prop(*x) for x in props)
        pos = offset + 13 + len(name) + len(p)
        body = b""
        for c in children:
            b = node(c, pos)
            body += b
            pos += len(b)
        if children:
            body += b"\0" * 13
        return struct.pack("<IIIB", offset + 13 + len(name) + len(p) + len(body), len(props), len(p), len(name)) + \
            name.encode() + p + body
    top = [("FBXHeaderExtension", [], [("FBXHeaderVersion", [("I", 1003)], []), ("FBXVersion", [("I", 7400)], [])]),
           ("Objects", [], [("Geometry", [("L", 100), ("S", b"tri\0\1Geometry"), ("S", b"Mesh")],
                             [("Vertices", [("d", [0, 0, 0, 1, 0, 0, 0, 1, 0])], []),
                              ("PolygonVertexIndex", [("i", [0, 1, -3])], [])]),
                            ("Model", [("L", 200), ("S", b"tri\0\1Model"), ("S", b"Mesh")], [("Version", [("I", 232)], [])])]),
           ("Connections", [], [("C", [("S", b"OO"), ("L", 200), ("L", 0)], []),
                                ("C", [("S", b"OO"), ("L", 100), ("L", 200)], [])])]
    out = b"Kaydara FBX Binary  \0\x1a\0" + struct.pack("<I", 7400)
    for n in top:
        out += node(n, len(out))
    return out + b"\0" * 13
put("mesh_import", "tri_zlib.fbx", b"f" + fbx_binary(True))
put("mesh_import", "tri_raw.fbx", b"f" + fbx_binary(False))
put("mesh_import", "tri_ascii.fbx", "f" + "; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n"
    "\tFBXVersion: 7400\n}\nObjects:  {\n\tGeometry: 100, \"Geometry::tri\", \"Mesh\" {\n\t\tVertices: *9 {\n"
    "\t\t\ta: 0,0,0,1,0,0,0,1,0\n\t\t}\n\t\tPolygonVertexIndex: *3 {\n\t\t\ta: 0,1,-3\n\t\t}\n\t}\n"
    "\tModel: 200, \"Model::tri\", \"Mesh\" {\n\t\tVersion: 232\n\t}\n}\nConnections:  {\n\tC: \"OO\",200,0\n"
    "\tC: \"OO\",100,200\n}\n")

# ---- settings: a scene's "render" and "obscurance" blocks (and a sparse block)
put("settings", "defaults.json", "{}")
put("settings", "full.json", json.dumps({
    "render": {"integrator": "pathtrace", "width": 64, "height": 48, "spp": 4, "sampler": "sobol", "seed": 7,
               "threads": 2, "max_depth": 3, "max_path_length": 64, "ao_distance": 0.5},
    "obscurance": {"rays": 8, "dmax": 0.4, "rho": "exp", "color_bleeding": False, "average_reflectivity": [0.5, 0.4, 0.3],
                   "ambient_intensity": 0.5, "nondiffuse": "ambient", "translucent_occluder": 0.25, "ambient": "lightshot",
                   "lightshot_paths": 1000, "expand_direct": True, "vpls": 16, "vpl_samples": 4, "target_error": 0.01,
                   "max_rays": 64, "sparse": {"spacing": 4, "normal_tolerance": 0.1, "distance_tolerance": 0.2,
                                              "value_tolerance": 0.05, "validation": 10}},
    "sparse": {"spacing": 16}}, indent=1))
put("settings", "wrong_types.json", '{"render": {"spp": -3, "seed": 1.5, "width": 1e12}, "obscurance": {"rays": "five", "sparse": true}}')
put("settings", "misspelt.json", '{"render": {"sampler": "halton", "sampels": 4}, "obscurance": {"dmaxx": 1}}')

# ---- checkpoint (see fuzz_targets.h): 's' a saved checkpoint of fuzzed values (undamaged and
# unchanged, then changed, flipped, truncated, extended); 'r' raw bytes as a checkpoint file
put("checkpoint", "saved.bin", b"s" + bytes([10, 3, 1, 9, 0, 0, 0, 0, 0]) + bytes([0b1011]) + bytes(range(200)))
put("checkpoint", "saved_no_ao.bin", b"s" + bytes([40, 15, 0, 2, 0, 0, 0, 0, 0]) + bytes([0xff, 0x0f]) + bytes(range(256)) * 3)
put("checkpoint", "other_bake.bin", b"s" + bytes([10, 3, 1, 9, 0b0110, 0, 0, 0, 0]) + bytes([0b1011]) + bytes(range(200)))
put("checkpoint", "flipped.bin", b"s" + bytes([10, 3, 1, 9, 0, 1, 40, 0, 0x10]) + bytes([0b1011]) + bytes(range(200)))
put("checkpoint", "truncated.bin", b"s" + bytes([10, 3, 0, 9, 0, 2, 60, 0, 0]) + bytes([0b1111]) + bytes(range(200)))
put("checkpoint", "appended.bin", b"s" + bytes([5, 5, 0, 9, 0, 3, 0, 0, 7]) + bytes([1]) + bytes(range(100)))
put("checkpoint", "raw_magic.bin", b"r" + bytes([10, 3, 1, 9, 0, 0, 0, 0, 0]) + b"obscura-bake-2\n\0" + bytes(64))
put("checkpoint", "raw_garbage.bin", b"r" + bytes([0, 1, 0, 0, 0, 0, 0, 0, 0]) + b"not a checkpoint")
