#!/usr/bin/env python3
"""obscura bake vs Blender Cycles 3.4 AO bake, side by side (issue 3).

Runs `obscura bake` (``--obscura PATH``; default build/release/obscura, then build/main/obscura)
and Blender (``--blender``; default `blender` on PATH, headless with -b) and prints markdown
tables. Standard library only. Blender is only needed for this benchmark:
``apt-get install -y blender`` (Debian bookworm ships 3.4.1).

Scene
-----
bench/bake_scene.py writes bench/out/bake/scene.obj: a 4 x 4 floor of 101 x 101 = 10,201
vertices with UVs 0..1, and five occluders on it (two boxes and a wall standing on the floor, a
floating slab and a sphere). Both tools read that OBJ. Only the floor is baked in Cycles (it is
the only selected object; the others still occlude); obscura bakes it alone with ``--objects
floor`` where the command has that option (else everything); either way the floor's vertices are
picked out by position (y = 0, normal +y, on the grid) and matched to the grid, so
importer reordering does not matter. Texels are compared directly (row 0 = top, v = 1).

Settings
--------
Cycles: CPU, ``--rays`` samples (256), no adaptive sampling or denoising, bake type AO with the
AO distance ``world.light_settings.distance`` = ``--distance`` (0.5); vertex target: a float
colour attribute on the POINT domain; texture target: a 512^2 float image of the floor's UV
map, margin ``--padding`` (extend). obscura: ``--rho step --color-bleeding off --dmax 0.5``
(AO: the unoccluded cosine-weighted fraction, as Cycles), ``--rays`` per vertex / texel,
``--sampler`` (default: the command's own default), atlas ``--uv-set 0 --resolution 512``.

Cycles 3.4 bakes a vertex colour by baking every face corner at its vertex with its own
random sequence and averaging the corners: 40,000 corners for 10,201 vertices, so an inner
vertex of the quad grid gets 4 x 256 independent rays. The table shows both "rays/element"
(the setting, as the issue counts it) and the rays actually traced. The equal-traced-rays rows
(Cycles at rays/4 samples, obscura at rays x corners/vertices) make the comparison at equal
work.

Reference
---------
The error is measured against an independent high-sample Cycles bake of the same vertices
(``--ref-samples`` 4096, seed 1) and texels (``--ref-texture-samples``, 4096, seed 1), and is
cross-checked against an obscura bake with ``--sampler random --rays 8192`` (vertices; 4096 for
texels, ``--obscura-ref-atlas-rays``) (seed 9001)
(RMSE and mean difference between the two references). The timed runs use other seeds
(Cycles 0, obscura 1). The references are cached in bench/out/bake/ and reused when the scene
file and settings are unchanged (``--fresh-reference`` recomputes them).
Error columns: RMSE and mean bias (tool - reference) over the *visible* floor elements:
vertices under a standing box and texels whose square touches a standing box's footprint are
left out (their rays start enclosed, where a lightmap's value is never seen; obscura marks such
texels invalid and fills them from neighbours, Cycles bakes the enclosed AO); "RMSE all" keeps
them. The reference's own noise (1/16 of the 256-sample variance) is included in the RMSE.

Timing
------
``seconds``: the bake alone (Cycles: the bpy.ops.object.bake call, which includes Cycles'
scene sync and BVH build, see the 1-sample row; obscura: "seconds" of --stats-json, load and
BVH build excluded). ``cpu s``: CPU seconds of the bake (Cycles: process_time around the bake
call) or of the whole obscura process (user+sys, load and build included). ``wall s``: the whole
process. Each timed configuration runs ``--repeats`` times (default 2), Cycles and obscura
interleaved so both see the same load; the fastest run is reported, and its error. M rays/s =
elements x rays/element / seconds (the issue's definition). Speed ratio = Cycles seconds /
obscura seconds for the same target at the same rays/element.

Shared scenes
-------------
bench/scenes/{sibenik,living_room,kitchen}.json are baked with obscura alone (their own
estimator settings: dmax from the scene, default rho and colour bleeding), vertex target at
``--shared-rays`` (256) and atlas target (generated charts, ``--shared-resolution`` 1024) at
``--shared-atlas-rays`` (64), recording bake seconds, wall seconds and the peak resident memory
of the process (os.wait4's ru_maxrss). Their mesh paths are resolved against the repository's
parents (the JSON files name ../../../shared/scenes/...) and rewritten as absolute paths in
bench/out/bake/shared/.

Timings come from a shared 2-core machine: compare numbers within one run.
``--cycles-only`` runs the Blender side alone (no obscura binary needed); ``--quick`` is a
smoke run (64 rays, 128^2, 256-sample references, 1 repeat, no shared scenes).
After the timed runs, obscura bakes the floor once with each sampler of ``--sampler-sweep`` at
``--rays`` (error only; the timed runs use ``--sampler``, default the command's own).
"""

import argparse
import array
import csv
import datetime
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import report
from exr import read_exr
from report import fmt, load_avg, machine, table

BENCH = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(BENCH)
sys.path.insert(0, BENCH)
import bake_scene  # noqa: E402

T0 = time.time()
SHARED = ("sibenik", "living_room", "kitchen")


def log(msg):
    print(f"[{time.time() - T0:7.1f} s] {msg}", file=sys.stderr, flush=True)


# ---- A minimal EXR reader (scanline; NONE, ZIPS, ZIP; half/float/uint) ---------------

# ---- Runs ----------------------------------------------------------------------------

def run_measured(cmd, cwd=None):
    """Runs cmd; returns (returncode, stdout, stderr, wall seconds, cpu seconds, peak RSS MiB).
    os.wait4 gives this child's own rusage (RUSAGE_CHILDREN's maxrss is a maximum over all)."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, cwd=cwd)
        _, status, ru = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return (proc.returncode, out.read().decode(errors="replace"), err.read().decode(errors="replace"),
                wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024)


def read_f32(path):
    """A raw little-endian float32 file (the Cycles bake script's texture values) as a list."""
    vals = array.array("f")
    with open(path, "rb") as f:
        vals.frombytes(f.read())
    if sys.byteorder != "little":
        vals.byteswap()
    return list(vals)


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class Floor:
    """Floor element values: vertices on the (N+1)^2 grid, texels R x R."""

    @staticmethod
    def grid_index(x, y, z):
        i = (x + bake_scene.HALF) / bake_scene.STEP
        j = (z + bake_scene.HALF) / bake_scene.STEP
        ri, rj = round(i), round(j)
        if abs(y) > 1e-5 or abs(i - ri) > 1e-3 or abs(j - rj) > 1e-3 or not (0 <= ri <= bake_scene.N) \
                or not (0 <= rj <= bake_scene.N):
            return None
        return rj * (bake_scene.N + 1) + ri

    @staticmethod
    def vertex_mask():
        n = bake_scene.N + 1
        return [not bake_scene.hidden_vertex(-bake_scene.HALF + (k % n) * bake_scene.STEP,
                                             -bake_scene.HALF + (k // n) * bake_scene.STEP)
                for k in range(n * n)]

    @staticmethod
    def texel_mask(res):
        return [not bake_scene.hidden_texel(k % res, k // res, res) for k in range(res * res)]


def floor_values_from_rows(rows, label, value_key, normal=True):
    """Grid-ordered values from CSV rows (dicts); rows off the floor are skipped. Duplicate rows of
    one grid vertex (split vertices) keep the first and are counted."""
    n = (bake_scene.N + 1) ** 2
    vals, dup = [None] * n, 0
    for r in rows:
        x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
        if normal and float(r["ny"]) < 0.99:
            continue
        k = Floor.grid_index(x, y, z)
        if k is None:
            continue
        if vals[k] is not None:
            dup += 1
            continue
        vals[k] = float(r[value_key])
    missing = sum(v is None for v in vals)
    if missing:
        sys.exit(f"bake_vs_cycles.py: {label}: {missing} of {n} floor vertices missing")
    return vals, dup


class Cycles:
    def __init__(self, a):
        self.a = a
        self.exe = a.blender or shutil.which("blender")
        if not self.exe:
            sys.exit("bake_vs_cycles.py: Blender not found. Install it for this benchmark with\n"
                     "    apt-get install -y blender     (Debian bookworm: Blender 3.4.1)\n"
                     "or pass --blender PATH.")
        self.script = os.path.join(BENCH, "blender", "bake_ao.py")
        self.dir = os.path.join(a.out, "cycles")
        os.makedirs(self.dir, exist_ok=True)
        r = subprocess.run([self.exe, "-b", "--factory-startup", "--version"], capture_output=True, text=True)
        self.version = (r.stdout.strip().splitlines() or ["unknown"])[0]

    def bake(self, target, samples, seed, name, reuse=False, domain="POINT"):
        a = self.a
        prefix = os.path.join(self.dir, name)
        meta = prefix + ".json"
        want = {"target": target, "samples": samples, "seed": seed, "distance": a.distance,
                "scene_sha256": sha256(a.scene), "domain": domain}
        if target == "texture":
            want.update(resolution=a.resolution, margin=a.padding)
        if reuse and os.path.exists(meta):
            with open(meta) as f:
                info = json.load(f)
            if all(info.get(k) == v for k, v in want.items()):
                log(f"cycles {name}: reusing {os.path.relpath(meta, REPO)}")
                info["reused"] = True
                return self.load(info, prefix)
        cmd = [self.exe, "-b", "--factory-startup", "--python", self.script, "--", "--scene", a.scene,
               "--target", target, "--samples", str(samples), "--seed", str(seed), "--distance",
               str(a.distance), "--resolution", str(a.resolution), "--margin", str(a.padding),
               "--domain", domain, "--out", prefix]
        if a.threads:
            cmd += ["--threads", str(a.threads)]
        rc, out, err, wall, cpu, rss = run_measured(cmd)
        if rc != 0 or not os.path.exists(meta):
            sys.exit(f"bake_vs_cycles.py: Blender failed ({rc}): {' '.join(cmd)}\n{out[-3000:]}\n{err[-3000:]}")
        with open(meta) as f:
            info = json.load(f)
        if info.get("scene_sha256") != want["scene_sha256"]:
            sys.exit(f"bake_vs_cycles.py: {meta}: scene changed during the run")
        info.update(wall=wall, process_cpu=cpu, rss_mib=rss)
        with open(meta, "w") as f:
            json.dump(info, f, indent=1)
        log(f"cycles {name}: bake {info['seconds']:.2f} s (cpu {info['cpu_seconds']:.2f} s), "
            f"process {wall:.2f} s")
        return self.load(info, prefix)

    def load(self, info, prefix):
        if info["target"] == "vertex":
            with open(prefix + ".csv") as f:
                vals, dup = floor_values_from_rows(csv.DictReader(f), prefix, "ao", normal=False)
        else:
            vals = read_f32(prefix + ".f32")
        info["values"] = vals
        return info


def find_obscura(path):
    if path:
        return path
    for cand in ("build/release/obscura", "build/main/obscura"):
        full = os.path.join(REPO, cand)
        if os.path.isfile(full) and os.access(full, os.X_OK):
            return full
    sys.exit("bake_vs_cycles.py: no obscura binary in build/release or build/main; pass --obscura PATH "
             "(or --cycles-only)")


class Obscura:
    def __init__(self, a):
        self.a = a
        self.exe = find_obscura(a.obscura)
        self.dir = os.path.join(a.out, "obscura")
        os.makedirs(self.dir, exist_ok=True)
        self.mtime = os.path.getmtime(self.exe)
        h = subprocess.run([self.exe, "bake", "--help"], capture_output=True, text=True)
        if h.returncode != 0:
            sys.exit(f"bake_vs_cycles.py: {self.exe} has no bake command:\n{h.stderr}")
        self.help = h.stdout
        # Bake only the floor where the command can (it could not before b830182): the same
        # elements as Cycles, the occluders still occlude.
        self.objects = ["--objects", "floor"] if "--objects" in self.help else []

    def cmd(self, scene, target, out_files, rays, seed, sampler, stats, extra=()):
        c = [self.exe, "bake", scene, "--target", target, "--rays", str(rays), "--seed", str(seed),
             "--stats-json", stats]
        for o in out_files:
            c += ["-o", o]
        if sampler:
            c += ["--sampler", sampler]
        if self.a.threads:
            c += ["--threads", str(self.a.threads)]
        return c + list(extra)

    def bake_floor(self, target, rays, seed, name, sampler=None, reuse=False):
        a = self.a
        prefix = os.path.join(self.dir, name)
        meta = prefix + ".meta.json"
        want = {"target": target, "rays": rays, "seed": seed, "sampler": sampler, "distance": a.distance,
                "scene_sha256": sha256(a.scene), "resolution": a.resolution if target == "atlas" else None,
                "binary_mtime": self.mtime, "objects": self.objects}
        if reuse and os.path.exists(meta):
            with open(meta) as f:
                info = json.load(f)
            if all(info.get(k) == v for k, v in want.items()):
                log(f"obscura {name}: reusing {os.path.relpath(meta, REPO)}")
                info["reused"] = True
                return self.load(info, prefix)
        out = prefix + (".csv" if target == "vertex" else ".exr")
        extra = ["--dmax", str(a.distance), "--rho", "step", "--color-bleeding", "off"] + self.objects
        if target == "atlas":
            extra += ["--resolution", str(a.resolution), "--uv-set", a.uv_set, "--padding", str(a.padding)]
        cmd = self.cmd(a.scene, target, [out], rays, seed, sampler, prefix + ".stats.json", extra)
        rc, so, se, wall, cpu, rss = run_measured(cmd)
        if rc != 0:
            sys.exit(f"bake_vs_cycles.py: obscura bake failed ({rc}): {' '.join(cmd)}\n{so[-3000:]}\n{se[-3000:]}")
        with open(prefix + ".stats.json") as f:
            stats = json.load(f)
        info = dict(want)
        info.update(seconds=float(stats["seconds"]), rays_traced_total=stats.get("rays"),
                    elements_total=stats.get("elements"), wall=wall, process_cpu=cpu, rss_mib=rss,
                    stderr_tail=se[-2000:], command=cmd, stats=stats)
        with open(meta, "w") as f:
            json.dump(info, f, indent=1)
        log(f"obscura {name}: bake {info['seconds']:.2f} s, process {wall:.2f} s")
        return self.load(info, prefix)

    def load(self, info, prefix):
        if info["target"] == "vertex":
            with open(prefix + ".csv") as f:
                rows = list(csv.DictReader(f))
            vals, dup = floor_values_from_rows(rows, prefix, "r")
            info["duplicates"] = dup
            # r = g = b is the AO for step rho without colour bleeding; check it.
            spread = max(abs(float(r["r"]) - float(r["g"])) + abs(float(r["r"]) - float(r["b"])) for r in rows)
            info["rgb_spread"] = spread
            info["floor_rows"] = sum(1 for r in rows if float(r["ny"]) >= 0.99 and
                                     Floor.grid_index(float(r["x"]), float(r["y"]), float(r["z"])) is not None)
            info["rows"] = len(rows)
        else:
            w, h, ch = read_exr(prefix + ".exr")
            if (w, h) != (self.a.resolution, self.a.resolution):
                sys.exit(f"bake_vs_cycles.py: {prefix}.exr is {w}x{h}, expected {self.a.resolution}^2")
            vals = list(ch["R"])
            info["channels"] = sorted(ch)
        info["values"] = vals
        return info


# ---- Errors --------------------------------------------------------------------------

def errors(vals, ref, mask):
    """(RMSE visible, mean bias visible, RMSE all)."""
    se = sb = 0.0
    n = 0
    se_all = 0.0
    for v, r, m in zip(vals, ref, mask):
        d = v - r
        se_all += d * d
        if m:
            se += d * d
            sb += d
            n += 1
    return math.sqrt(se / n), sb / n, math.sqrt(se_all / len(vals))


def corners_per_vertex():
    """Face corners of each grid vertex of the quad floor: 4 inside, 2 on an edge, 1 at a corner."""
    n = bake_scene.N
    return [(1 if i in (0, n) else 2) * (1 if j in (0, n) else 2) for j in range(n + 1) for i in range(n + 1)]


def binomial_rmse(p_ref, counts_a, counts_b, mask):
    """RMSE expected between two independent estimates of the unoccluded fraction p made of
    counts_a and counts_b independent cosine-distributed rays (each a 0/1 sample):
    sqrt(mean p (1 - p) (1/n_a + 1/n_b)) over the mask. Stratified sequences have less variance,
    so for them this is an upper bound."""
    tot, n = 0.0, 0
    for p, na, nb, m in zip(p_ref, counts_a, counts_b, mask):
        if m:
            q = min(max(p, 0.0), 1.0)
            tot += q * (1 - q) * (1 / na + 1 / nb)
            n += 1
    return math.sqrt(tot / n)


# ---- Report helpers ------------------------------------------------------------------

def commit():
    return report.commit(REPO)


# ---- Shared scenes -------------------------------------------------------------------

def shared_scene(name, out_dir):
    """bench/scenes/NAME.json with its mesh paths made absolute (found under a 'shared' folder
    beside the repository or one of its parents when the relative path does not resolve)."""
    src = os.path.join(BENCH, "scenes", name + ".json")
    with open(src) as f:
        scene = json.load(f)
    for obj in scene.get("objects", []):
        rel = obj.get("mesh")
        if not rel:
            continue
        path = os.path.normpath(os.path.join(os.path.dirname(src), rel))
        if not os.path.exists(path) and "shared/" in rel:
            tail = rel[rel.index("shared/"):]
            d = REPO
            while True:
                cand = os.path.join(d, tail)
                if os.path.exists(cand):
                    path = cand
                    break
                if os.path.dirname(d) == d:
                    sys.exit(f"bake_vs_cycles.py: {src}: mesh {rel} not found")
                d = os.path.dirname(d)
        obj["mesh"] = path
    os.makedirs(out_dir, exist_ok=True)
    dst = os.path.join(out_dir, name + ".json")
    with open(dst, "w") as f:
        json.dump(scene, f, indent=1)
    return dst, scene


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--obscura", help="obscura binary (default build/release/obscura, then build/main/obscura)")
    p.add_argument("--blender", help="blender binary (default: blender on PATH)")
    p.add_argument("--rays", type=int, default=256, help="rays (obscura) / samples (Cycles) per element")
    p.add_argument("--distance", type=float, default=0.5, help="AO distance / dmax (default 0.5)")
    p.add_argument("--resolution", type=int, default=512, help="texture / atlas size (default 512)")
    p.add_argument("--padding", type=int, default=2, help="obscura --padding and Cycles margin (default 2)")
    p.add_argument("--uv-set", default="0", help="obscura --uv-set for the floor atlas (default 0)")
    p.add_argument("--sampler", help="obscura --sampler for the timed runs (default: its own default)")
    p.add_argument("--threads", type=int, default=0, help="threads for both tools (0: their defaults)")
    p.add_argument("--repeats", type=int, default=2, help="timed runs per configuration (default 2)")
    p.add_argument("--ref-samples", type=int, default=4096, help="Cycles vertex reference samples")
    p.add_argument("--ref-texture-samples", type=int, default=4096, help="Cycles texture reference samples")
    p.add_argument("--obscura-ref-rays", type=int, default=8192, help="obscura cross-check reference rays (vertices)")
    p.add_argument("--obscura-ref-atlas-rays", type=int, default=4096,
                   help="obscura cross-check reference rays (atlas texels)")
    p.add_argument("--fresh-reference", action="store_true", help="recompute cached references")
    p.add_argument("--sampler-sweep", default="halton,stratified,systematic,random",
                   help="obscura samplers compared at --rays after the timed runs, one run each "
                        "(comma-separated; empty: none)")
    p.add_argument("--no-atlas", action="store_true", help="skip the texture / atlas target")
    p.add_argument("--cycles-only", action="store_true", help="run the Blender side alone")
    p.add_argument("--no-shared", action="store_true", help="skip the shared scenes")
    p.add_argument("--shared-rays", type=int, default=256)
    p.add_argument("--shared-atlas-rays", type=int, default=64)
    p.add_argument("--shared-resolution", type=int, default=1024)
    p.add_argument("--out", default=os.path.join(REPO, "bench", "out", "bake"),
                   help="folder for scenes, bakes and stats (default bench/out/bake, gitignored)")
    p.add_argument("--markdown", help="also write the markdown report to this file")
    p.add_argument("--quick", action="store_true", help="smoke run: 64 rays, 128^2, small references")
    a = p.parse_args()
    if a.quick:
        a.rays, a.resolution, a.repeats, a.no_shared = 64, 128, 1, True
        a.ref_samples = a.ref_texture_samples = a.obscura_ref_rays = a.obscura_ref_atlas_rays = 256
        if a.out == p.get_default("out"):
            a.out += "-quick"

    date = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    load0, rev = load_avg(), commit()
    paths = bake_scene.write_scene(a.out)
    a.scene = paths["scene"]
    cy = Cycles(a)
    ob = None if a.cycles_only else Obscura(a)
    log(f"blender: {cy.version}; obscura: {ob.exe if ob else 'not run'}; output in {a.out}")
    vmask = Floor.vertex_mask()
    tmask = Floor.texel_mask(a.resolution)
    n_corners = 4 * bake_scene.N * bake_scene.N
    n_vertices = (bake_scene.N + 1) ** 2
    corner_factor = n_corners / n_vertices

    # ---- References ----
    ref = {"vertex": cy.bake("vertex", a.ref_samples, 1, f"ref_vertex_s{a.ref_samples}_seed1",
                             reuse=not a.fresh_reference)}
    if not a.no_atlas:
        ref["texture"] = cy.bake("texture", a.ref_texture_samples, 1,
                                 f"ref_texture_r{a.resolution}_s{a.ref_texture_samples}_seed1",
                                 reuse=not a.fresh_reference)
    oref = {}
    if ob:
        oref["vertex"] = ob.bake_floor("vertex", a.obscura_ref_rays, 9001, f"ref_vertex_random{a.obscura_ref_rays}",
                                       sampler="random", reuse=not a.fresh_reference)
        if not a.no_atlas:
            oref["texture"] = ob.bake_floor("atlas", a.obscura_ref_atlas_rays, 9001,
                                            f"ref_atlas_r{a.resolution}_random{a.obscura_ref_atlas_rays}",
                                            sampler="random", reuse=not a.fresh_reference)

    # ---- Timed runs, interleaved ----
    configs = []  # (label tool, target key, settings, callable)
    quarter = max(1, a.rays // 4)
    eq_rays = int(round(a.rays * corner_factor))
    configs.append(("Cycles", "vertex", f"{a.rays} samples", a.rays, a.rays * corner_factor,
                    lambda i: cy.bake("vertex", a.rays, 0 + 100 * i, f"vertex_s{a.rays}_run{i}")))
    if ob:
        configs.append(("obscura", "vertex", f"{a.rays} rays, sampler {a.sampler or 'default'}", a.rays, a.rays,
                        lambda i: ob.bake_floor("vertex", a.rays, 1 + 100 * i, f"vertex_r{a.rays}_run{i}",
                                                sampler=a.sampler)))
    configs.append(("Cycles", "vertex", f"{quarter} samples (equal traced rays)", quarter,
                    quarter * corner_factor,
                    lambda i: cy.bake("vertex", quarter, 0 + 100 * i, f"vertex_s{quarter}_run{i}")))
    if ob:
        configs.append(("obscura", "vertex", f"{eq_rays} rays (equal traced rays)", eq_rays, eq_rays,
                        lambda i: ob.bake_floor("vertex", eq_rays, 1 + 100 * i, f"vertex_r{eq_rays}_run{i}",
                                                sampler=a.sampler)))
    configs.append(("Cycles", "vertex", "1 sample (fixed cost of the bake call)", 1, corner_factor,
                    lambda i: cy.bake("vertex", 1, 0 + 100 * i, f"vertex_s1_run{i}")))
    if not a.no_atlas:
        configs.append(("Cycles", "texture", f"{a.rays} samples, {a.resolution}^2", a.rays, a.rays,
                        lambda i: cy.bake("texture", a.rays, 0 + 100 * i, f"texture_r{a.resolution}_s{a.rays}_run{i}")))
        if ob:
            configs.append(("obscura", "texture", f"atlas {a.rays} rays, {a.resolution}^2, uv-set {a.uv_set}",
                            a.rays, a.rays,
                            lambda i: ob.bake_floor("atlas", a.rays, 1 + 100 * i,
                                                    f"atlas_r{a.resolution}_{a.rays}_run{i}", sampler=a.sampler)))
        configs.append(("Cycles", "texture", f"1 sample, {a.resolution}^2 (fixed cost)", 1, 1,
                        lambda i: cy.bake("texture", 1, 0 + 100 * i, f"texture_r{a.resolution}_s1_run{i}")))
    results = []
    for c in configs:
        results.append({"tool": c[0], "target": c[1], "settings": c[2], "rpe": c[3], "traced": c[4], "runs": []})
    for i in range(a.repeats):
        for c, res in zip(configs, results):
            res["runs"].append(c[5](i))
    sweep = []
    if ob:
        for sampler in [x for x in a.sampler_sweep.split(",") if x]:
            for target, key in (("vertex", "vertex"), ("atlas", "texture")):
                if key not in ref:
                    continue
                r = ob.bake_floor(target, a.rays, 5000 + len(sweep), f"sweep_{target}_{sampler}_{a.rays}",
                                  sampler=sampler)
                sweep.append((sampler, key, r))
    load1 = load_avg()

    # ---- Report ----
    md = [f"### Run of {date}, commit {rev}", ""]
    md.append(f"- Machine: {machine()}, shared with other jobs; load average {load0} at the start, "
              f"{load1} at the end")
    md.append(f"- {cy.version} (`{cy.exe}`), Cycles CPU, threads {a.threads or 'automatic'}; obscura "
              + (f"{' '.join(ob.objects)} " if ob and ob.objects else "")
              + (f"`{os.path.relpath(ob.exe, REPO)}` (built "
                 f"{datetime.datetime.fromtimestamp(ob.mtime).astimezone().strftime('%Y-%m-%d %H:%M %Z')})"
                 if ob else "not run (--cycles-only)"))
    md.append(f"- Scene `{os.path.relpath(a.scene, REPO)}` (bench/bake_scene.py): floor of {n_vertices} "
              f"vertices / {n_corners} face corners; AO distance {a.distance}; "
              f"{a.repeats} timed run(s) per row, fastest shown")
    vis_v, vis_t = sum(vmask), sum(tmask)
    md.append(f"- Reference: Cycles {a.ref_samples} samples (vertices; x{corner_factor:.2f} corners per vertex)"
              + (f" and {a.ref_texture_samples} samples (texels)" if not a.no_atlas else "")
              + f", seed 1. Visible elements: {vis_v} of {n_vertices} vertices"
              + (f", {vis_t} of {a.resolution ** 2} texels" if not a.no_atlas else ""))
    if ob and os.path.getmtime(ob.exe) != ob.mtime:
        md.append("- **Warning: the obscura binary was rebuilt during this run.**")
    md += [""]
    rows = []
    cyc_best, cyc_cpu = {}, {}
    for res in results:
        best = min(res["runs"], key=lambda r: r["seconds"])
        res["best"] = best
        key = "vertex" if res["target"] == "vertex" else "texture"
        if res["tool"] == "Cycles" and res["rpe"] == a.rays:
            cyc_best[key] = best["seconds"]
            cyc_cpu[key] = min(r["cpu_seconds"] for r in res["runs"])
    for res in results:
        best = res["best"]
        key = "vertex" if res["target"] == "vertex" else "texture"
        mask = vmask if key == "vertex" else tmask
        rm, bias, rm_all = errors(best["values"], ref[key]["values"], mask)
        if res["tool"] == "obscura":  # without --objects it bakes every vertex of the scene
            n = int(best["elements_total"])
            traced = best["rays_traced_total"] / n
        else:
            n = best["elements"]
            traced = best["rays_traced"] / n
        mrays = n * res["rpe"] / best["seconds"] / 1e6
        cpu = best.get("cpu_seconds") if res["tool"] == "Cycles" else best.get("process_cpu")
        same = res["tool"] == "obscura" and res["rpe"] == a.rays and key in cyc_best
        ratio = cyc_best[key] / best["seconds"] if same else None
        cpu_ratio = cyc_cpu[key] / min(r["process_cpu"] for r in res["runs"]) if same else None
        rows.append([res["tool"], res["target"], res["settings"], n, res["rpe"], fmt(traced, 4),
                     f"{best['seconds']:.2f}", fmt(cpu), f"{best['wall']:.2f}", fmt(mrays, 3),
                     fmt(rm), f"{bias:+.5f}", fmt(rm_all), f"{ratio:.1f}x" if ratio else "",
                     f"{cpu_ratio:.1f}x" if cpu_ratio else "",
                     " / ".join(f"{r['seconds']:.2f}" for r in res["runs"])])
    md.append(table(["tool", "target", "settings", "elements baked", "rays/element", "traced rays/element",
                     "seconds", "cpu s", "wall s", "M rays/s", "RMSE vs ref (visible)", "bias", "RMSE all",
                     "speed ratio", "cpu ratio", "all runs (s)"], rows))
    md += ["", "elements baked: Cycles bakes the floor only; obscura too with `--objects floor` (where the "
           "command has it), otherwise every vertex of the scene (floor and occluders), and for the atlas "
           "every texel of the floor (the occluders' UVs lie outside the atlas). traced rays/element: Cycles traces its samples once per face corner of a "
           "vertex; obscura's atlas adds its inside-geometry probe rays (the \"rays\" of --stats-json). "
           "seconds: bake only (Cycles: the bake call, sync and BVH build included; obscura: "
           "--stats-json seconds); cpu s: Cycles bake call / whole obscura process; wall s: whole process; "
           "M rays/s = elements x rays/element / seconds; speed ratio = Cycles seconds / obscura seconds "
           "at the same rays/element; cpu ratio = Cycles bake-call CPU seconds / obscura whole-process "
           "CPU seconds (fastest of the runs each; less sensitive to the machine's load).", ""]

    # Reference cross-check.
    rows = []
    cpv = corners_per_vertex()
    for key in ref:
        if key in oref:
            mask = vmask if key == "vertex" else tmask
            rm, bias, rm_all = errors(oref[key]["values"], ref[key]["values"], mask)
            n = len(mask)
            cyc_counts = [ref[key]["samples"] * (cpv[k] if key == "vertex" else 1) for k in range(n)]
            expect = binomial_rmse(ref[key]["values"], cyc_counts, [oref[key]["rays"]] * n, mask)
            rows.append([key, f"Cycles {ref[key]['samples']} samples", f"obscura random {oref[key]['rays']} rays",
                         fmt(rm), fmt(expect), f"{bias:+.5f}", fmt(rm_all)])
    if rows:
        md += ["#### References cross-checked (obscura minus Cycles)", ""]
        md.append(table(["target", "reference", "cross-check", "RMSE (visible)",
                         "expected from noise alone", "mean difference", "RMSE all"], rows))
        md += ["", "expected from noise alone: sqrt(mean p(1-p)(1/n_Cycles + 1/n_obscura)) with p the Cycles "
               "reference and n the independent rays per element (Cycles: samples x face corners of the "
               "vertex); an upper bound, since Cycles' PMJ samples are stratified. An RMSE at or below it "
               "means the two tools compute the same AO up to noise.", ""]
        # Every timed run against the obscura reference as well.
        rows = []
        for res in results:
            key = "vertex" if res["target"] == "vertex" else "texture"
            if key not in oref:
                continue
            mask = vmask if key == "vertex" else tmask
            rm, bias, _ = errors(res["best"]["values"], oref[key]["values"], mask)
            rm_c, bias_c, _ = errors(res["best"]["values"], ref[key]["values"], mask)
            rows.append([res["tool"], res["target"], res["settings"], fmt(rm_c), f"{bias_c:+.5f}", fmt(rm),
                         f"{bias:+.5f}"])
        md += ["#### Error of each timed run against both references (visible elements)", ""]
        md.append(table(["tool", "target", "settings", "RMSE vs Cycles ref", "bias vs Cycles ref",
                         "RMSE vs obscura ref", "bias vs obscura ref"], rows))
        md.append("")
        notes = []
        for res in results:
            if res["tool"] == "obscura":
                b = res["best"]
                if b.get("duplicates"):
                    notes.append(f"{res['settings']}: {b['duplicates']} duplicate floor rows in the CSV")
                if b.get("rgb_spread", 0) > 1e-6:
                    notes.append(f"{res['settings']}: r, g, b differ by up to {b['rgb_spread']:.3g}")
                if "rows" in b:
                    notes.append(f"vertex CSV: {b['rows']} rows, {b['floor_rows']} on the floor grid")
                if "channels" in b:
                    notes.append(f"atlas EXR channels: {', '.join(b['channels'])}")
        if notes:
            md += ["Checks: " + "; ".join(sorted(set(notes))) + ".", ""]

    if sweep:
        rows = []
        for sampler, key, r in sweep:
            mask = vmask if key == "vertex" else tmask
            rm, bias, _ = errors(r["values"], ref[key]["values"], mask)
            rm_o, _, _ = errors(r["values"], oref[key]["values"], mask) if key in oref else (None, 0, 0)
            rows.append([sampler, key, a.rays, f"{r['seconds']:.2f}", fmt(rm), f"{bias:+.5f}", fmt(rm_o)])
        md += [f"#### obscura samplers at {a.rays} rays per element (one run each)", ""]
        md.append(table(["sampler", "target", "rays/element", "seconds", "RMSE vs Cycles ref (visible)", "bias",
                         "RMSE vs obscura ref"], rows))
        md.append("")

    # ---- Shared scenes ----
    if ob and not a.no_shared:
        rows = []
        sdir = os.path.join(a.out, "shared")
        for name in SHARED:
            scene_path, scene = shared_scene(name, sdir)
            for target, rays in (("vertex", a.shared_rays), ("atlas", a.shared_atlas_rays)):
                out = os.path.join(sdir, f"{name}_{target}" + (".csv" if target == "vertex" else ".exr"))
                stats = os.path.join(sdir, f"{name}_{target}.stats.json")
                extra = ["--resolution", str(a.shared_resolution)] if target == "atlas" else []
                cmd = ob.cmd(scene_path, target, [out], rays, 1, a.sampler, stats, extra)
                rc, so, se, wall, cpu, rss = run_measured(cmd)
                if rc != 0:
                    log(f"obscura bake {name} {target} failed ({rc}): {se[-1500:]}")
                    rows.append([name, target, rays, "failed", "", "", "", "", f"exit {rc}: "
                                 + (se.strip().splitlines() or [''])[-1][:120]])
                    continue
                with open(stats) as f:
                    s = json.load(f)
                secs, nrays = float(s["seconds"]), s.get("rays")
                log(f"obscura {name} {target}: {secs:.2f} s, {rss:.0f} MiB")
                rows.append([name, target, rays, s.get("elements"), f"{secs:.2f}", f"{wall:.2f}",
                             fmt(nrays / secs / 1e6 if nrays else None, 3), f"{rss:.0f}",
                             f"dmax {scene.get('obscurance', {}).get('dmax', 'default')}"
                             + (f", {a.shared_resolution}^2" if target == "atlas" else "")])
        md += ["#### Shared scenes, obscura alone", ""]
        md.append(table(["scene", "target", "rays/element", "elements", "seconds", "wall s", "M rays/s",
                         "peak RSS MiB", "settings"], rows))
        md.append("")
    md.append(f"Total script time {time.time() - T0:.0f} s; files in `{os.path.relpath(a.out, REPO)}/`.")
    text = "\n".join(md)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")
    log("done")


if __name__ == "__main__":
    main()
