"""The floor-with-occluders scene of the Cycles bake benchmark (bench/bake_vs_cycles.py).

A 4 x 4 floor in the y = 0 plane (x, z in [-2, 2]) as a 100 x 100 quad grid, i.e. 101 x 101 =
10,201 vertices, normal +y, one UV set with u = (x + 2) / 4, v = (2 - z) / 4 (so that seen from
above in Blender, Z up, the texture is upright). On it, in OBJ object order:
  box_a     0.74 x 0.74 x 0.6 box standing on the floor (no bottom face)
  box_b     0.5 x 0.5 x 0.3 box standing on the floor, turned 30 degrees about y (no bottom face)
  wall      3.06 x 1.0 high x 0.1 thick slab standing on the floor (no bottom face)
  table     1.0 x 0.05 x 0.6 closed slab floating 0.35 above the floor
  ball      sphere of radius 0.4 whose lowest point is 0.05 above the floor (smooth normals)
Every occluder face has UVs in the square OCCLUDER_UV outside [0, 1]^2 (for bake tools that need
a UV set on every object; Cycles bakes only the floor). Their edges are kept off the grid lines and off the 512^2 texel centres, so no floor vertex or
texel centre lies on an occluder's face. The standing boxes hide the floor under them: those
vertices and texels are "hidden" (see hidden_vertex / hidden_texel) and left out of the
visible-only error.

write_scene(dir) writes dir/scene.obj (all objects: what Blender imports), dir/floor.obj and
dir/occluders.obj (the same geometry split in two) and dir/scene.json (an obscura scene naming
the two). Standard library only.
"""

import json
import math
import os

N = 100                 # floor quads per side
HALF = 2.0              # floor half extent
STEP = 2 * HALF / N     # vertex spacing 0.04


def _box(lo, hi, bottom=True, angle=0.0, centre=(0.0, 0.0)):
    """Faces of an axis-aligned box [lo, hi] (in its own frame, then turned by `angle` degrees about
    y around the box's xz centre and moved so that centre is at `centre`), each as 4 corners and a
    flat normal, counter-clockwise seen from outside."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    cx, cz = (x0 + x1) / 2, (z0 + z1) / 2
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))

    def xf(p):
        x, y, z = p[0] - cx, p[1], p[2] - cz
        return (c * x + s * z + centre[0], y, -s * x + c * z + centre[1])

    def rot(n):
        return (c * n[0] + s * n[2], n[1], -s * n[0] + c * n[2])

    faces = [
        ([(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)], (0, 1, 0)),   # top
        ([(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, 1)),   # +z
        ([(x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0)], (0, 0, -1)),  # -z
        ([(x1, y0, z1), (x1, y0, z0), (x1, y1, z0), (x1, y1, z1)], (1, 0, 0)),   # +x
        ([(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)], (-1, 0, 0)),  # -x
    ]
    if bottom:
        faces.append(([(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)], (0, -1, 0)))
    return [([xf(p) for p in quad], rot(n)) for quad, n in faces]


def _footprint(lo, hi, angle=0.0, centre=(0.0, 0.0)):
    """The box's xz footprint as 4 corners (counter-clockwise seen from +y)."""
    top = _box((lo[0], 0, lo[2]), (hi[0], 1, hi[2]), angle=angle, centre=centre)[0][0]
    return [(p[0], p[2]) for p in top]


# Standing boxes: (name, lo, hi, angle, centre); lo/hi in the box's own frame.
STANDING = [
    ("box_a", (-1.37, 0.0, -1.21), (-0.63, 0.6, -0.47), 0.0, (-1.0, -0.84)),
    ("box_b", (-0.25, 0.0, -0.25), (0.25, 0.3, 0.25), 30.0, (0.91, 0.87)),
    ("wall", (-1.83, 0.0, 1.51), (1.23, 1.0, 1.61), 0.0, (-0.30, 1.56)),
]
TABLE = ("table", (-1.1, 0.35, 0.3), (-0.1, 0.40, 0.9))
BALL = ("ball", (0.73, 0.45, -0.87), 0.4, 48, 24)  # centre, radius, segments, rings

# Every occluder face has UVs, all in this square outside the floor's [0, 1]^2: a bake tool that
# needs one UV set on every object (obscura --uv-set 0) finds it, and their texels fall outside
# the floor's texture.
OCCLUDER_UV = (1.5, 1.9)

FOOTPRINTS = [_footprint(lo, hi, ang, ctr) for _, lo, hi, ang, ctr in STANDING]


def _inside(poly, x, z, margin):
    """Is (x, z) inside the convex polygon grown by `margin`, i.e. does the axis-aligned square of
    half size `margin` around the point touch the polygon? (Tested against each edge's line moved
    out by the square's support: exact for these boxes' footprints up to the corner regions.)"""
    n = len(poly)
    mx, mz = sum(p[0] for p in poly) / n, sum(p[1] for p in poly) / n
    for i in range(n):
        ax, az = poly[i]
        bx, bz = poly[(i + 1) % n]
        ex, ez = bx - ax, bz - az
        length = math.hypot(ex, ez)
        nx, nz = -ez / length, ex / length
        if (mx - ax) * nx + (mz - az) * nz > 0:  # make the normal point outwards
            nx, nz = -nx, -nz
        reach = margin * (abs(nx) + abs(nz))
        if (x - ax) * nx + (z - az) * nz > reach:
            return False
    return True


def hidden_vertex(x, z):
    """Floor vertex under a standing box (its rays start enclosed)."""
    return any(_inside(p, x, z, 1e-6) for p in FOOTPRINTS)


def hidden_texel(tx, ty, res):
    """Texel (row 0 at the top) whose square touches a standing box's footprint."""
    u, v = (tx + 0.5) / res, 1 - (ty + 0.5) / res
    x, z = u * 2 * HALF - HALF, HALF - v * 2 * HALF
    return any(_inside(p, x, z, HALF / res) for p in FOOTPRINTS)


def texel_xz(tx, ty, res):
    u, v = (tx + 0.5) / res, 1 - (ty + 0.5) / res
    return u * 2 * HALF - HALF, HALF - v * 2 * HALF


class _Obj:
    def __init__(self):
        self.lines, self.nv, self.nt, self.nn = [], 0, 0, 0

    def obj(self, name):
        self.lines.append(f"o {name}")

    def quads(self, faces):
        """Flat-shaded quads: [(4 corners, normal)], each with the UV square OCCLUDER_UV."""
        for quad, n in faces:
            base, tbase = self.nv, self.nt
            self.lines += [f"v {p[0]!r} {p[1]!r} {p[2]!r}" for p in quad]
            u0, u1 = OCCLUDER_UV
            self.lines += [f"vt {u!r} {v!r}" for u, v in ((u0, u0), (u1, u0), (u1, u1), (u0, u1))]
            self.lines.append(f"vn {n[0]!r} {n[1]!r} {n[2]!r}")
            self.nv += 4
            self.nt += 4
            self.nn += 1
            k = self.nn
            self.lines.append("f " + " ".join(f"{base + i + 1}/{tbase + i + 1}/{k}" for i in range(4)))

    def floor(self):
        base, tbase = self.nv, self.nt
        for j in range(N + 1):          # rows along z
            for i in range(N + 1):      # columns along x
                x, z = -HALF + i * STEP, -HALF + j * STEP
                self.lines.append(f"v {x!r} 0.0 {z!r}")
                self.lines.append(f"vt {(x + HALF) / (2 * HALF)!r} {(HALF - z) / (2 * HALF)!r}")
        self.lines.append("vn 0.0 1.0 0.0")
        self.nv += (N + 1) ** 2
        self.nt += (N + 1) ** 2
        self.nn += 1
        k = self.nn
        for j in range(N):
            for i in range(N):
                a = j * (N + 1) + i
                # counter-clockwise seen from +y: (i,j) -> (i,j+1) -> (i+1,j+1) -> (i+1,j)
                idx = [a, a + N + 1, a + N + 2, a + 1]
                self.lines.append("f " + " ".join(f"{base + q + 1}/{tbase + q + 1}/{k}" for q in idx))

    def sphere(self, centre, radius, segments, rings):
        base, nbase, tbase = self.nv, self.nn, self.nt
        cx, cy, cz = centre
        # Vertices: one at each pole, `segments` on each inner ring.
        verts = [(0.0, 1.0, 0.0)]
        for r in range(1, rings):
            th = math.pi * r / rings
            for s in range(segments):
                ph = 2 * math.pi * s / segments
                verts.append((math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)))
        verts.append((0.0, -1.0, 0.0))
        u0, u1 = OCCLUDER_UV
        for n in verts:
            self.lines.append(f"v {cx + radius * n[0]!r} {cy + radius * n[1]!r} {cz + radius * n[2]!r}")
            self.lines.append(f"vt {u0 + (u1 - u0) * (0.5 + 0.5 * n[0])!r} {u0 + (u1 - u0) * (0.5 + 0.5 * n[2])!r}")
            self.lines.append(f"vn {n[0]!r} {n[1]!r} {n[2]!r}")
        self.nv += len(verts)
        self.nt += len(verts)
        self.nn += len(verts)

        def ring(r, s):
            return 1 + (r - 1) * segments + s % segments

        def f(*ids):
            self.lines.append("f " + " ".join(f"{base + q + 1}/{tbase + q + 1}/{nbase + q + 1}" for q in ids))

        last = len(verts) - 1
        for s in range(segments):
            # Counter-clockwise seen from outside.
            f(0, ring(1, s + 1), ring(1, s))
            for r in range(1, rings - 1):
                f(ring(r, s), ring(r, s + 1), ring(r + 1, s + 1), ring(r + 1, s))
            f(ring(rings - 1, s), ring(rings - 1, s + 1), last)

    def text(self, header):
        return "\n".join([header] + self.lines) + "\n"


def _occluders(o):
    for name, lo, hi, ang, ctr in STANDING:
        o.obj(name)
        o.quads(_box(lo, hi, bottom=False, angle=ang, centre=ctr))
    name, lo, hi = TABLE
    o.obj(name)
    o.quads(_box(lo, hi, bottom=True, centre=((lo[0] + hi[0]) / 2, (lo[2] + hi[2]) / 2)))
    name, centre, radius, seg, rings = BALL
    o.obj(name)
    o.sphere(centre, radius, seg, rings)


def write_scene(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    head = "# obscura bench/bake_scene.py: 4 x 4 floor (101 x 101 vertices) with occluders, y up"
    every = _Obj()
    every.obj("floor")
    every.floor()
    _occluders(every)
    floor = _Obj()
    floor.obj("floor")
    floor.floor()
    occ = _Obj()
    _occluders(occ)
    paths = {}
    for name, o in (("scene", every), ("floor", floor), ("occluders", occ)):
        paths[name] = os.path.join(out_dir, name + ".obj")
        with open(paths[name], "w") as f:
            f.write(o.text(head))
    scene = {
        "version": 1,
        "camera": {"position": [0.0, 5.5, 4.5], "look_at": [0.0, 0.0, 0.0], "fov": 50},
        "objects": [{"name": "floor", "mesh": "floor.obj"},
                    {"name": "occluders", "mesh": "occluders.obj"}],
        "obscurance": {"dmax": 0.5, "rho": "step", "color_bleeding": False},
    }
    paths["json"] = os.path.join(out_dir, "scene.json")
    with open(paths["json"], "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    return paths


if __name__ == "__main__":
    import sys
    print(json.dumps(write_scene(sys.argv[1] if len(sys.argv) > 1 else "bench/out/bake"), indent=1))
