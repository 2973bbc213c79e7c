#!/usr/bin/env python3
"""obscura's ambient-occlusion render vs Blender Cycles 3.4's, same scene and camera (issue 10).

    python3 bench/ao_vs_cycles.py [--rounds 3] [--threads 2] [--quick] [--markdown FILE]

Standard library only; needs a built obscura (``scripts/build``: build/release/obscura and
build/release/bench/obscura_ao_probe; ``--obscura``, ``--probe``) and Blender (``--blender``,
default `blender` on PATH; Debian bookworm: ``apt-get install -y blender``, 3.4.1). Nothing in the
build or the tests needs this script, Blender or ../shared.

Scene
-----
The 20k-triangle Cornell box of the shared Blender harness (``--harness``, default
../shared/tools/blender_cornell.py beside the repository): its ``--mode export`` writes the scene
Cycles renders as OBJ (Z up, unit box), and obscura reads that OBJ inside a JSON scene with
Cycles' camera (position (0.5, -1.35, 0.5), looking along +y, up +z, 40 degrees across the
shorter, vertical side). Written once into ``--out`` (bench/out/ao, gitignored).

Settings (defaults: the issue's)
--------------------------------
``--res`` 400x300, ``--spp`` 64 camera samples per pixel, ``--ao-rays`` 16 AO rays per sample,
``--distance`` 0.5, ``--threads`` 2 for both tools.

* Cycles: ``--mode ao --samples SPP --ao-samples N --ao-dist D --no-ao-pass --threads T`` (every
  surface emits the AO node's value; no AO pass). Seconds: the harness's ``ao_render_seconds``
  (the render call: scene sync and BVH build included); CPU: its ``render_cpu_seconds``.
* obscura ``ao``: ``render --integrator ao --spp SPP --obs-rays N --ao-distance D`` (pbrt's
  ambientocclusion: cosine rays about the shading normal, 1 per unoccluded ray). Seconds: the
  render's own (``--stats-json`` seconds; loading the OBJ and the 0.02 s BVH build excluded); CPU:
  the whole process (user + sys, loading included).
* obscura obscurances as AO: ``render --rho step --color-bleeding off --dmax D --obs-rays N``;
  its ``obscurance`` AOV is the same AO (the obscurance integrator also evaluates direct light,
  of which this scene has none).

The three run interleaved, ``--rounds`` times (Cycles, obscura ao, obscura obscurance, Cycles,
...), so drifting load on a shared machine hits them alike; each row shows the fastest round, every
round's seconds, and the load average (``uptime``) next to each measurement. Speed ratios compare
Cycles' fastest round with obscura's.

Errors
------
Both images are linear EXRs of the unoccluded fraction (Cycles' Combined pass, the AO node's
emission; obscura's final / obscurance AOV). Each is compared with Cycles' image and with a
reference: obscura ``--sampler random --seed 12345`` at ``--ref-spp`` (1024) samples per pixel x N,
an independent estimate with 16x less variance, cached in ``--out``. Columns: the image's mean
(and its difference from the reference's mean), RMSE vs Cycles, RMSE vs the reference, and the
RMSE two independent estimates would show from noise alone, sqrt(mean p(1 - p) (1/n1 + 1/n2))
with p the reference and n the rays per pixel (an upper bound: both tools stratify their samples).
An RMSE at or below it means the images agree up to noise.

Rays
----
``build/release/bench/obscura_ao_probe`` on the same scene and settings (``--probe-tile-stride``
4: every 4th tile) times Embree alone on exactly the AO rays obscura traces, by every method it
offers (rtcOccluded1, rtcOccluded1M streams, packets of 8 and 16, sorted or not), validates them
against rtcOccluded1, and times obscura's renders between its passes. Its table is appended, and
the summary gives obscura's AO rays per second against Embree's best method on those rays (per
CPU second: the threads' CPU time, which a loaded machine's preemption does not inflate).

``--quick``: 1 round, 16 spp, a 256-spp reference, probe on every 16th tile (a smoke run).
To rerun the quoted numbers on a quieter machine: ``scripts/build && python3 bench/ao_vs_cycles.py``.
"""

import argparse
import datetime
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

BENCH = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(BENCH)
sys.path.insert(0, BENCH)
import report  # noqa: E402
from exr import read_exr  # noqa: E402
from report import fmt, load_avg, machine, table  # noqa: E402

T0 = time.time()
CAMERA = {"position": [0.5, -1.35, 0.5], "look_at": [0.5, 0.0, 0.5], "up": [0, 0, 1], "fov": 40}


def log(msg):
    print(f"[{time.time() - T0:7.1f} s] {msg}", file=sys.stderr, flush=True)


def run_measured(cmd):
    """(returncode, stdout, stderr, wall seconds, CPU seconds of the child)."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err)
        _, status, ru = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        out.seek(0)
        err.seek(0)
        return (os.waitstatus_to_exitcode(status), out.read().decode(errors="replace"),
                err.read().decode(errors="replace"), wall, ru.ru_utime + ru.ru_stime)


def find_binary(path, candidates, what):
    if path:
        return path
    for cand in candidates:
        full = os.path.join(REPO, cand)
        if os.path.isfile(full) and os.access(full, os.X_OK):
            return full
    sys.exit(f"ao_vs_cycles.py: no {what} in {', '.join(candidates)}; run scripts/build or pass its path")


def find_harness(path):
    if path:
        return path
    d = REPO
    while True:
        cand = os.path.join(d, "shared", "tools", "blender_cornell.py")
        if os.path.isfile(cand):
            return cand
        if os.path.dirname(d) == d:
            sys.exit("ao_vs_cycles.py: ../shared/tools/blender_cornell.py not found; pass --harness")
        d = os.path.dirname(d)


def channel(channels, suffixes, path):
    for s in suffixes:
        for name in sorted(channels):
            if name == s or name.endswith("." + s) or name.endswith(s):
                return channels[name]
    sys.exit(f"ao_vs_cycles.py: {path}: none of the channels {suffixes} (has {sorted(channels)})")


class Cycles:
    def __init__(self, a):
        self.a = a
        self.exe = a.blender or shutil.which("blender")
        if not self.exe:
            sys.exit("ao_vs_cycles.py: Blender not found. Install it for this benchmark with\n"
                     "    apt-get install -y blender     (Debian bookworm: Blender 3.4.1)\n"
                     "or pass --blender PATH.")
        r = subprocess.run([self.exe, "-b", "--factory-startup", "--version"], capture_output=True, text=True)
        self.version = (r.stdout.strip().splitlines() or ["unknown"])[0]
        self.dir = os.path.join(a.out, "cycles")
        os.makedirs(self.dir, exist_ok=True)

    def harness(self, mode_args):
        cmd = [self.exe, "-b", "--factory-startup", "-t", str(self.a.threads), "--python", self.a.harness, "--",
               "--out", self.dir, "--threads", str(self.a.threads)] + mode_args
        rc, out, err, wall, cpu = run_measured(cmd)
        if rc != 0 or "RESULT" not in out:
            sys.exit(f"ao_vs_cycles.py: Blender failed ({rc}): {' '.join(cmd)}\n{out[-3000:]}\n{err[-3000:]}")
        return out, wall, cpu

    def export(self):
        obj = os.path.join(self.dir, "cornell.obj")
        if not os.path.exists(obj) or os.path.getmtime(obj) < os.path.getmtime(self.a.harness):
            log("cycles: exporting the scene")
            self.harness(["--mode", "export"])
        return obj

    def render(self, i):
        a = self.a
        load = load_avg()
        out, wall, cpu = self.harness(["--mode", "ao", "--samples", str(a.spp), "--ao-samples", str(a.ao_rays),
                                       "--ao-dist", str(a.distance), "--no-ao-pass", "--res", a.res,
                                       "--tag", f"_round{i}"])
        m = re.search(r"RESULT ao_render_seconds ([0-9.]+)", out)
        c = re.search(r"RESULT render_cpu_seconds ([0-9.]+)", out)
        images = re.search(r"RESULT images (\S+) (\S+)", out)
        tris = re.search(r"RESULT scene_triangles (\d+)", out)
        if not (m and c and images):
            sys.exit(f"ao_vs_cycles.py: unexpected Blender output:\n{out[-3000:]}")
        w, h, ch = read_exr(images.group(2))
        log(f"cycles round {i}: {float(m.group(1)):.2f} s (load {load})")
        return {"seconds": float(m.group(1)), "cpu": float(c.group(1)), "wall": wall, "load": load,
                "image": list(channel(ch, ["Combined.R", "R"], images.group(2))), "size": (w, h),
                "triangles": int(tris.group(1)) if tris else None}


class Obscura:
    def __init__(self, a, scene):
        self.a = a
        self.exe = find_binary(a.obscura, ["build/release/obscura", "build/main/obscura"], "obscura binary")
        self.scene = scene
        self.dir = os.path.join(a.out, "obscura")
        os.makedirs(self.dir, exist_ok=True)

    def common(self, spp):
        w, h = self.a.res.split("x")
        return ["--spp", str(spp), "--obs-rays", str(self.a.ao_rays), "--width", w, "--height", h,
                "--threads", str(self.a.threads)]

    def render(self, kind, name, spp=None, extra=()):
        a = self.a
        spp = spp or a.spp
        exr, stats = os.path.join(self.dir, name + ".exr"), os.path.join(self.dir, name + ".json")
        if kind == "ao":
            cmd = [self.exe, "render", self.scene, "--integrator", "ao", "--ao-distance", str(a.distance)]
            layer = "final"
        else:
            cmd = [self.exe, "render", self.scene, "--rho", "step", "--color-bleeding", "off",
                   "--dmax", str(a.distance)]
            layer = "obscurance"
        cmd += self.common(spp) + list(extra) + ["-o", exr, "--stats-json", stats]
        load = load_avg()
        rc, out, err, wall, cpu = run_measured(cmd)
        if rc != 0:
            sys.exit(f"ao_vs_cycles.py: obscura failed ({rc}): {' '.join(cmd)}\n{out[-3000:]}\n{err[-3000:]}")
        with open(stats) as f:
            s = json.load(f)
        w, h, ch = read_exr(exr)
        log(f"obscura {name}: {float(s['seconds']):.2f} s (load {load})")
        return {"seconds": float(s["seconds"]), "cpu": cpu, "wall": wall, "load": load, "stats": s,
                "ao_rays": int(s["rays"]["obscurance"]), "image": list(channel(ch, [layer + ".R"], exr)),
                "size": (w, h), "command": cmd}


def compare(img, ref):
    n = len(ref)
    d = [a - b for a, b in zip(img, ref)]
    return math.sqrt(sum(x * x for x in d) / n), sum(d) / n


def noise_rmse(ref, n1, n2):
    return math.sqrt(sum(min(max(p, 0.0), 1.0) * (1 - min(max(p, 0.0), 1.0)) for p in ref) / len(ref)
                     * (1 / n1 + 1 / n2))


def probe(a, scene):
    exe = find_binary(a.probe, ["build/release/bench/obscura_ao_probe"], "obscura_ao_probe")
    w, h = a.res.split("x")
    cmd = [exe, scene, "--width", w, "--height", h, "--spp", str(a.spp), "--ao-rays", str(a.ao_rays),
           "--distance", str(a.distance), "--threads", str(a.threads), "--repeat", str(a.probe_rounds),
           "--tile-stride", str(a.probe_tile_stride)]
    load = load_avg()
    rc, out, err, wall, cpu = run_measured(cmd)
    log(f"probe: {wall:.0f} s, exit {rc} (load {load} at the start, {load_avg()} at the end)")
    if rc not in (0, 1) or "| method |" not in out:
        sys.exit(f"ao_vs_cycles.py: the probe failed ({rc}): {' '.join(cmd)}\n{out[-3000:]}\n{err[-3000:]}")
    rows = {}
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 5 and re.match(r"^[0-9.]+$", cells[3]):
            rows[cells[0]] = {"cpu_rate": float(cells[3]), "vs_best": cells[4]}
    return {"text": out.strip(), "rows": rows, "passed": "validation passed" in out, "command": cmd, "load": load}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--obscura", help="obscura binary (default build/release/obscura)")
    p.add_argument("--probe", help="obscura_ao_probe binary (default build/release/bench/obscura_ao_probe)")
    p.add_argument("--blender", help="blender binary (default: blender on PATH)")
    p.add_argument("--harness", help="blender_cornell.py (default: ../shared/tools/blender_cornell.py)")
    p.add_argument("--res", default="400x300")
    p.add_argument("--spp", type=int, default=64, help="camera samples per pixel (Cycles AA samples)")
    p.add_argument("--ao-rays", type=int, default=16, help="AO rays per sample (Cycles AO node samples)")
    p.add_argument("--distance", type=float, default=0.5, help="AO distance (obscura --ao-distance / --dmax)")
    p.add_argument("--threads", type=int, default=2, help="threads for both tools (default 2)")
    p.add_argument("--rounds", type=int, default=3, help="interleaved timed rounds (default 3)")
    p.add_argument("--ref-spp", type=int, default=1024, help="samples per pixel of the reference (default 1024)")
    p.add_argument("--probe-tile-stride", type=int, default=4, help="the probe's tile stride (default 4)")
    p.add_argument("--probe-rounds", type=int, default=2, help="the probe's rounds (default 2)")
    p.add_argument("--no-probe", action="store_true", help="skip the Embree probe")
    p.add_argument("--out", default=os.path.join(REPO, "bench", "out", "ao"), help="output folder (gitignored)")
    p.add_argument("--markdown", help="also write the report to this file")
    p.add_argument("--quick", action="store_true", help="smoke run: 1 round, 16 spp, 256-spp reference")
    a = p.parse_args()
    if a.quick:
        a.rounds, a.spp, a.ref_spp, a.probe_tile_stride, a.probe_rounds = 1, 16, 256, 16, 1
        if a.out == p.get_default("out"):
            a.out += "-quick"
    a.harness = find_harness(a.harness)
    os.makedirs(a.out, exist_ok=True)
    date = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    load0, rev = load_avg(), report.commit(REPO)

    cy = Cycles(a)
    obj = cy.export()
    scene = os.path.join(a.out, "cornell_cycles.json")
    with open(scene, "w") as f:
        json.dump({"version": 1, "camera": CAMERA, "objects": [{"name": "cornell", "mesh": obj}]}, f, indent=1)
    ob = Obscura(a, scene)
    log(f"blender: {cy.version}; obscura: {ob.exe}; output in {a.out}")

    # The reference: independent (random sampler, its own seed), ref-spp samples per pixel.
    ref_name = f"reference_random_spp{a.ref_spp}_r{a.ao_rays}_d{a.distance}_{a.res}"
    ref_meta = os.path.join(ob.dir, ref_name + ".meta.json")
    ref_key = {"obj_mtime": os.path.getmtime(obj), "spp": a.ref_spp, "rays": a.ao_rays, "distance": a.distance,
               "res": a.res}
    ref = None
    if os.path.exists(ref_meta):
        with open(ref_meta) as f:
            if json.load(f) == ref_key:
                w, h, ch = read_exr(os.path.join(ob.dir, ref_name + ".exr"))
                ref = {"image": list(channel(ch, ["final.R"], ref_name)), "size": (w, h), "reused": True}
                log(f"reference: reusing {ref_name}")
    if ref is None:
        log(f"reference: obscura ao, random sampler, {a.ref_spp} spp")
        ref = ob.render("ao", ref_name, spp=a.ref_spp, extra=["--sampler", "random", "--seed", "12345"])
        with open(ref_meta, "w") as f:
            json.dump(ref_key, f)

    # Timed rounds, interleaved.
    runs = {"cycles": [], "ao": [], "obscurance": []}
    for i in range(a.rounds):
        runs["cycles"].append(cy.render(i))
        runs["ao"].append(ob.render("ao", f"ao_round{i}"))
        runs["obscurance"].append(ob.render("obscurance", f"obscurance_round{i}"))
    pr = None if a.no_probe else probe(a, scene)
    load1 = load_avg()

    # ---- Report ----
    for k, rs in runs.items():
        for r in rs:
            if r["size"] != ref["size"]:
                sys.exit(f"ao_vs_cycles.py: {k} image is {r['size']}, the reference {ref['size']}")
    best = {k: min(rs, key=lambda r: r["seconds"]) for k, rs in runs.items()}
    cyc = best["cycles"]
    rays_per_pixel = a.spp * a.ao_rays
    noise = noise_rmse(ref["image"], rays_per_pixel, rays_per_pixel)
    noise_ref = noise_rmse(ref["image"], rays_per_pixel, a.ref_spp * a.ao_rays)
    ref_mean = sum(ref["image"]) / len(ref["image"])
    w, h = ref["size"]
    ao_rays = best["ao"]["ao_rays"]
    md = [f"### Run of {date}, commit {rev}", ""]
    md.append(f"- Machine: {machine()}, shared with other jobs; load average {load0} at the start, {load1} at the end")
    md.append(f"- {cy.version} (`{cy.exe}`), Cycles CPU; obscura `{os.path.relpath(ob.exe, REPO)}`; both "
              f"{a.threads} threads")
    md.append(f"- Scene: the harness's Cornell box ({cyc.get('triangles') or 'n/a'} triangles, "
              f"`{os.path.relpath(a.harness, REPO)} --mode export`), Cycles' camera; {w}x{h}, {a.spp} spp x "
              f"{a.ao_rays} AO rays, distance {a.distance}; {a.rounds} interleaved round(s), fastest shown")
    md.append(f"- Reference: obscura ao, random sampler, {a.ref_spp} spp x {a.ao_rays} rays, mean {ref_mean:.5f}")
    md += [""]
    labels = {"cycles": ("Cycles 3.4", f"AO node, {a.ao_rays} samples, distance {a.distance}, {a.spp} spp"),
              "ao": ("obscura", f"`--integrator ao --obs-rays {a.ao_rays} --ao-distance {a.distance}`"),
              "obscurance": ("obscura", f"`--rho step --color-bleeding off --dmax {a.distance}`, obscurance AOV")}
    rows = []
    for k in ("cycles", "ao", "obscurance"):
        b = best[k]
        rm_c, bias_c = compare(b["image"], cyc["image"]) if k != "cycles" else (None, None)
        rm_r, bias_r = compare(b["image"], ref["image"])
        mean = sum(b["image"]) / len(b["image"])
        rays = b.get("ao_rays") or ao_rays  # Cycles traces the same AO rays per hit as obscura's ao
        speed = cyc["seconds"] / b["seconds"]
        cpu_speed = cyc["cpu"] / b["cpu"]
        rows.append([labels[k][0], labels[k][1], f"{b['seconds']:.2f}",
                     " / ".join(f"{r['seconds']:.2f}" for r in runs[k]), f"{b['cpu']:.2f}", f"{b['wall']:.2f}",
                     fmt(rays / b["seconds"] / 1e6, 3), f"{speed:.2f}x" if k != "cycles" else "1",
                     f"{cpu_speed:.2f}x" if k != "cycles" else "1", f"{mean:.5f}", f"{bias_r:+.5f}",
                     fmt(rm_c), fmt(rm_r), " / ".join(r["load"].split()[0] for r in runs[k])])
    md.append(table(["tool", "settings", "seconds", "all rounds (s)", "CPU s", "wall s", "M AO rays/s",
                     "speed vs Cycles", "CPU vs Cycles", "mean AO", "mean - reference", "RMSE vs Cycles",
                     "RMSE vs reference", "load (1 min) per round"], rows))
    md += ["", f"seconds: Cycles' render call (scene sync and BVH build included) / obscura's render "
           f"(`--stats-json` seconds; loading the OBJ and the BVH build excluded); CPU s: Cycles' render call / "
           f"the whole obscura process; wall s: the whole process. M AO rays/s: obscura's AO rays "
           f"({ao_rays:,}: {a.ao_rays} per camera sample that hits) over the seconds, for Cycles the same rays "
           f"(its AO node traces {a.ao_rays} per shading point). RMSE from noise alone: {noise:.5f} between two "
           f"{rays_per_pixel}-ray images, {noise_ref:.5f} against the reference (upper bounds; both tools "
           f"stratify)."]
    if pr:
        rate = {k: v["cpu_rate"] for k, v in pr["rows"].items()}
        best_embree = max(v for k, v in rate.items() if k.startswith("rtc"))
        best_name = max((k for k in rate if k.startswith("rtc")), key=lambda k: rate[k])
        ao_row = next((v for k, v in rate.items() if k.startswith("obscura render --integrator ao")), None)
        obs_row = next((v for k, v in rate.items() if k.startswith("obscura render --rho step")), None)
        md += ["", "#### AO rays against Embree alone on the same rays (bench/ao_probe.cpp)", "",
               f"`{' '.join(os.path.relpath(c, REPO) if os.path.isabs(c) and c.startswith(REPO) else c for c in pr['command'])}`"
               f" (load {pr['load']} at its start; validation {'passed' if pr['passed'] else 'FAILED'}):", "",
               pr["text"], "",
               f"**obscura's AO rays: {ao_row / best_embree:.0%} (`ao`) and {obs_row / best_embree:.0%} "
               f"(obscurances as AO) of Embree's best method on the same rays** ({best_name}, "
               f"{best_embree:.1f} M rays per CPU second of {a.threads} threads)." if ao_row and obs_row else ""]
    md += ["", f"Total script time {time.time() - T0:.0f} s; files in `{os.path.relpath(a.out, REPO)}/`."]
    text = "\n".join(md)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
