"""Cycles AO bake of the benchmark floor, run inside Blender (3.4):

    blender -b --factory-startup --python bench/blender/bake_ao.py -- \
        --scene bench/out/bake/scene.obj --target vertex|texture --samples 256 \
        --distance 0.5 [--resolution 512 --margin 2] [--seed 0] [--threads 0] \
        --out PREFIX

Imports the OBJ (Y up, as written by bench/bake_vs_cycles.py), selects only the object
"floor" (the other objects still occlude), sets Cycles on the CPU with SAMPLES samples,
no adaptive sampling, no denoising, and bakes ambient occlusion with the AO distance
world.light_settings.distance = DISTANCE (Cycles 3.4 reads the AO pass distance there), either

  vertex   into a float colour attribute on the POINT domain (Cycles bakes every face
           corner at its vertex, with the vertex index as seed, and averages the corners), or
  texture  into a RESOLUTION^2 float image on the floor's UV map, margin MARGIN texels
           (extend).

Only the bpy.ops.object.bake call is timed (time.perf_counter, and time.process_time for the
CPU seconds of all threads; both include Cycles' scene sync and BVH build). Writes
  PREFIX.csv   vertex:  x,y,z,ao  one row per floor vertex, positions back in the OBJ's Y-up
               frame (x, y, z) = (X, Z, -Y) of Blender's world frame
  PREFIX.f32   texture: RESOLUTION^2 little-endian float32 of the R channel, row 0 = top of
               the image (v = 1), like the saved EXR
  PREFIX.exr   texture: the image as Blender saves it (float EXR), for looking at
  PREFIX.json  bake seconds, counts, settings, Blender version
Standard library and bpy only.
"""

import argparse
import array
import hashlib
import json
import os
import sys
import time

import bpy


def parse():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="bake_ao.py")
    p.add_argument("--scene", required=True)
    p.add_argument("--target", choices=("vertex", "texture"), required=True)
    p.add_argument("--samples", type=int, default=256)
    p.add_argument("--distance", type=float, default=0.5)
    p.add_argument("--resolution", type=int, default=512)
    p.add_argument("--margin", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=0, help="0: Blender's automatic count")
    p.add_argument("--domain", choices=("POINT", "CORNER"), default="POINT",
                   help="colour attribute domain for the vertex target (CORNER: one value per face "
                        "corner, for checking that the corners of a vertex agree)")
    p.add_argument("--out", required=True, help="output prefix")
    return p.parse_args(argv)


def setup_scene(a):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.wm.obj_import(filepath=os.path.abspath(a.scene), forward_axis="NEGATIVE_Z", up_axis="Y")
    if "floor" not in bpy.data.objects:
        sys.exit(f"bake_ao.py: {a.scene} has no object named 'floor'")
    world = bpy.data.worlds.new("bench")
    scene.world = world
    world.light_settings.distance = a.distance
    scene.render.engine = "CYCLES"
    cy = scene.cycles
    cy.device = "CPU"
    cy.samples = a.samples
    cy.seed = a.seed
    cy.use_animated_seed = False
    cy.use_adaptive_sampling = False
    cy.use_denoising = False
    cy.bake_type = "AO"
    if a.threads > 0:
        scene.render.threads_mode = "FIXED"
        scene.render.threads = a.threads
    else:
        scene.render.threads_mode = "AUTO"
    return scene, bpy.data.objects["floor"]


def select_only(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def timed_bake(**kw):
    t0, c0 = time.perf_counter(), time.process_time()
    result = bpy.ops.object.bake(type="AO", **kw)
    t1, c1 = time.perf_counter(), time.process_time()
    if "FINISHED" not in result:
        sys.exit(f"bake_ao.py: bake failed: {result}")
    return t1 - t0, c1 - c0


def to_obj_frame(p):
    """Blender world (X, Y, Z) back to the OBJ's Y-up frame (the importer maps (x, y, z) to
    (x, -z, y))."""
    return p[0], p[2], -p[1]


def bake_vertex(a, scene, floor):
    mesh = floor.data
    attr = mesh.color_attributes.new("bake_ao", "FLOAT_COLOR", a.domain)
    mesh.color_attributes.active_color = attr
    select_only(floor)
    seconds, cpu = timed_bake(target="VERTEX_COLORS", use_clear=True)
    n = len(attr.data)
    rgba = array.array("f", bytes(16 * n))
    attr.data.foreach_get("color", rgba)
    mw = floor.matrix_world
    with open(a.out + ".csv", "w") as f:
        f.write("x,y,z,ao\n")
        if a.domain == "POINT":
            for i, v in enumerate(mesh.vertices):
                x, y, z = to_obj_frame(mw @ v.co)
                f.write(f"{x!r},{y!r},{z!r},{rgba[4 * i]!r}\n")
        else:
            for i, loop in enumerate(mesh.loops):
                x, y, z = to_obj_frame(mw @ mesh.vertices[loop.vertex_index].co)
                f.write(f"{x!r},{y!r},{z!r},{rgba[4 * i]!r}\n")
    return {"seconds": seconds, "cpu_seconds": cpu, "elements": len(mesh.vertices), "corners": len(mesh.loops),
            "rays_per_element": a.samples,
            # Cycles traces SAMPLES rays for every face corner, not every vertex.
            "rays_traced": len(mesh.loops) * a.samples}


def bake_texture(a, scene, floor):
    r = a.resolution
    img = bpy.data.images.new("bake_ao", r, r, alpha=False, float_buffer=True)
    img.colorspace_settings.name = "Non-Color"
    mat = bpy.data.materials.new("floor_bake")
    mat.use_nodes = True
    node = mat.node_tree.nodes.new("ShaderNodeTexImage")
    node.image = img
    for n in mat.node_tree.nodes:
        n.select = False
    node.select = True
    mat.node_tree.nodes.active = node
    floor.data.materials.clear()
    floor.data.materials.append(mat)
    if len(floor.data.uv_layers) != 1:
        sys.exit(f"bake_ao.py: the floor has {len(floor.data.uv_layers)} UV maps, expected 1")
    select_only(floor)
    seconds, cpu = timed_bake(target="IMAGE_TEXTURES", margin=a.margin, margin_type="EXTEND", use_clear=True)
    px = array.array("f", bytes(16 * r * r))
    img.pixels.foreach_get(px)
    red = array.array("f", bytes(4 * r * r))
    for y in range(r):  # Blender's pixel rows run bottom-up; write top-down
        src = (r - 1 - y) * r
        red[y * r:(y + 1) * r] = px[4 * src:4 * (src + r):4]
    with open(a.out + ".f32", "wb") as f:
        if sys.byteorder != "little":
            red.byteswap()
        red.tofile(f)
    img.filepath_raw = os.path.abspath(a.out + ".exr")
    img.file_format = "OPEN_EXR"
    img.save()
    return {"seconds": seconds, "cpu_seconds": cpu, "elements": r * r, "resolution": r, "margin": a.margin,
            "rays_per_element": a.samples, "rays_traced": r * r * a.samples}


def main():
    a = parse()
    wall0 = time.perf_counter()
    scene, floor = setup_scene(a)
    info = bake_vertex(a, scene, floor) if a.target == "vertex" else bake_texture(a, scene, floor)
    info.update({"tool": "cycles", "blender": bpy.app.version_string, "target": a.target,
                 "samples": a.samples, "distance": a.distance, "seed": a.seed,
                 "threads": scene.render.threads, "domain": a.domain,
                 "triangles_floor": sum(len(p.vertices) - 2 for p in floor.data.polygons),
                 "sampling_pattern": scene.cycles.sampling_pattern,
                 "scene_sha256": hashlib.sha256(open(a.scene, "rb").read()).hexdigest(),
                 "script_seconds": time.perf_counter() - wall0})
    with open(a.out + ".json", "w") as f:
        json.dump(info, f, indent=1)
    print("bake_ao.py:", json.dumps(info))


main()
