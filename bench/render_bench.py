#!/usr/bin/env python3
"""Render benchmark: `obscura render` at the dissertation's settings (800x600, 8 spp, 5 obscurance
rays per hit = 40 obscurance rays per pixel) on the Cornell box and the shared interiors, next to
the Embree ray-throughput probe (bench/ray_probe.cpp) on the same scene and the same kind of rays.

Prints a markdown table: scene, triangles, settings, seconds, rays, Mrays/s, peak memory, and the
ratio of obscura's estimator (estimate_many, the path render and bake use) to the probe's best
Embree method (the limit on this machine).
The probe validates as it times (W rebuilt from Embree's hits must equal the estimator's).

    bench/render_bench.py [--build build/release] [--scenes cornell,sibenik,living_room,kitchen]
                          [--width 800 --height 600 --spp 8 --obs-rays 5] [--quick]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENES = {
    "cornell": "builtin:cornell-box",
    "sibenik": os.path.join(HERE, "scenes", "sibenik.json"),
    "living_room": os.path.join(HERE, "scenes", "living_room.json"),
    "kitchen": os.path.join(HERE, "scenes", "kitchen.json"),
}


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def probe(build, scene, args):
    out = run([os.path.join(build, "bench", "obscura_ray_probe"), scene, "--width", str(args.width),
               "--height", str(args.height), "--rays", str(args.obs_rays), "--repeat", "3"])
    if out.returncode != 0:
        sys.exit(f"probe failed on {scene}:\n{out.stdout}\n{out.stderr}")
    rows = {}
    for line in out.stdout.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 6 and re.match(r"^[0-9.]+$", cells[5]):
            rows[cells[2]] = float(cells[5])
    best = max(v for k, v in rows.items() if k.startswith("Embree rtcIntersect"))
    # The estimator path `render` and `bake` use (many points per call, streams of rays).
    estimator = next(v for k, v in rows.items() if k.startswith("obscura estimate_many"))
    return best, estimator, rows


def render(build, scene, args, workdir):
    stats = os.path.join(workdir, "stats.json")
    cmd = ["/usr/bin/time", "-f", "%M", os.path.join(build, "obscura"), "render", scene, "--width", str(args.width),
           "--height", str(args.height), "--spp", str(args.spp), "--obs-rays", str(args.obs_rays),
           "-o", os.path.join(workdir, "out.exr"), "--stats-json", stats]
    out = run(cmd)
    if out.returncode != 0:
        sys.exit(f"render failed on {scene}:\n{out.stderr}")
    peak_kb = int(out.stderr.strip().splitlines()[-1])
    with open(stats) as f:
        return json.load(f), peak_kb


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--scenes", default="cornell,sibenik,living_room,kitchen")
    ap.add_argument("--width", type=int, default=800)
    ap.add_argument("--height", type=int, default=600)
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--obs-rays", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="200x150, Cornell box only: a smoke run")
    args = ap.parse_args()
    if args.quick:
        args.width, args.height, args.scenes = 200, 150, "cornell"
    commit = run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).stdout.strip()
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print(f"commit {commit}, {time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} cores ({cpu})")
    print(f"settings: {args.width}x{args.height}, {args.spp} spp, {args.obs_rays} obscurance rays per hit, "
          "sqrt rho, colour bleeding, halton, all threads\n")
    print("| scene | triangles | seconds | BVH s | rays | Mrays/s | peak MB | probe best Embree Mrays/s "
          "| estimator Mrays/s | estimator / probe |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as workdir:
        for name in args.scenes.split(","):
            scene = SCENES[name]
            if not scene.startswith("builtin:") and not os.path.exists(scene):
                print(f"| {name} | missing | | | | | | | | |")
                continue
            best, estimator, _ = probe(args.build, scene, args)
            stats, peak_kb = render(args.build, scene, args, workdir)
            print(f"| {name} | {stats['triangles']} | {stats['seconds']:.2f} | {stats['build_seconds']:.2f} "
                  f"| {stats['rays']['total'] / 1e6:.1f}M | {stats['mrays_per_s']:.1f} | {peak_kb / 1024:.0f} "
                  f"| {best:.1f} | {estimator:.1f} | {100 * estimator / best:.0f}% |", flush=True)


if __name__ == "__main__":
    main()
