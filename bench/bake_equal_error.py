#!/usr/bin/env python3
"""obscura's texture bake at the error of Cycles' 256-sample bake: the speed ratio at equal error.

Run after bench/bake_vs_cycles.py, whose cached Cycles bakes it reads from --out (default
bench/out/bake): the 4,096-sample reference texture and the timed 256-sample runs. It bakes the
floor atlas with obscura at each of --rays-list for each of --seeds, measures the RMSE against the
same reference over the same visible texels (bake_vs_cycles.Floor.texel_mask) and the CPU seconds
of the whole obscura process (user + sys: load, BVH, atlas layout and EXR writing included), then
interpolates (log-log in RMSE, linear in CPU) the ray count and CPU time at which obscura's RMSE
equals Cycles' mean 256-sample RMSE. Ratio = Cycles' CPU seconds (its bake call, fastest run) /
obscura's CPU seconds at equal error. Standard library only; timings from a shared machine are
comparable within one run.

    bench/bake_equal_error.py [--obscura PATH] [--rays-list 160,192,224,256] [--seeds 1,101]
                              [--sampler S] [--repeats 2]
"""

import argparse
import glob
import json
import math
import os
import sys

BENCH = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(BENCH)
sys.path.insert(0, BENCH)
import bake_scene  # noqa: E402
import bake_vs_cycles as bvc  # noqa: E402
from report import fmt, load_avg, machine, table  # noqa: E402



def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--obscura", help="obscura binary (default build/release/obscura)")
    p.add_argument("--out", default=os.path.join(REPO, "bench", "out", "bake"))
    p.add_argument("--rays-list", default="160,192,224,256")
    p.add_argument("--seeds", default="1,101")
    p.add_argument("--sampler", help="obscura --sampler (default: the command's own)")
    p.add_argument("--repeats", type=int, default=2, help="timed runs per ray count and seed (fastest kept)")
    p.add_argument("--resolution", type=int, default=512)
    a = p.parse_args()
    cdir = os.path.join(a.out, "cycles")
    ref_path = os.path.join(cdir, f"ref_texture_r{a.resolution}_s4096_seed1.f32")
    runs = sorted(glob.glob(os.path.join(cdir, f"texture_r{a.resolution}_s256_run*.json")))
    if not os.path.exists(ref_path) or not runs:
        sys.exit(f"bake_equal_error.py: run bench/bake_vs_cycles.py first (no {ref_path} or 256-sample runs)")
    ref = bvc.read_f32(ref_path)
    mask = bvc.Floor.texel_mask(a.resolution)
    cycles_rmse, cycles_cpu = [], []
    for r in runs:
        with open(r) as f:
            info = json.load(f)
        cycles_rmse.append(bvc.errors(bvc.read_f32(r[:-5] + ".f32"), ref, mask)[0])
        cycles_cpu.append(info["cpu_seconds"])
    target = sum(cycles_rmse) / len(cycles_rmse)
    c_cpu = min(cycles_cpu)

    ns = argparse.Namespace(obscura=a.obscura, out=a.out, distance=0.5, resolution=a.resolution, uv_set="0",
                            padding=2, threads=0, scene=bake_scene.write_scene(a.out)["scene"])
    ob = bvc.Obscura(ns)
    rows, points = [], []
    for rays in [int(x) for x in a.rays_list.split(",")]:
        rmses, cpus = [], []
        for seed in [int(x) for x in a.seeds.split(",")]:
            best = None
            for k in range(a.repeats):
                info = ob.bake_floor("atlas", rays, seed, f"eq_atlas_r{rays}_seed{seed}", sampler=a.sampler)
                best = info if best is None or info["process_cpu"] < best["process_cpu"] else best
            rmses.append(bvc.errors(best["values"], ref, mask)[0])
            cpus.append(best["process_cpu"])
        rmse, cpu = sum(rmses) / len(rmses), sum(cpus) / len(cpus)
        points.append((rays, rmse, cpu))
        rows.append([rays, " / ".join(fmt(e, 5) for e in rmses), fmt(rmse, 5), fmt(cpu, 2), f"{c_cpu / cpu:.1f}x"])
    print(f"commit {bvc.commit()}, {machine()}, load {load_avg()}; sampler {a.sampler or 'default'}")
    print(f"Cycles 256 samples: RMSE {' / '.join(fmt(e, 5) for e in cycles_rmse)} (mean {fmt(target, 5)}), "
          f"fastest bake call {fmt(c_cpu, 2)} CPU-s\n")
    print(table(["obscura rays", "RMSE per seed", "RMSE mean", "CPU s (mean of seeds)", "Cycles CPU / obscura CPU"], rows))
    points.sort()
    for (r0, e0, c0), (r1, e1, c1) in zip(points, points[1:]):
        if (e0 - target) * (e1 - target) <= 0 and e0 != e1:
            t = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            rays = math.exp(math.log(r0) + t * (math.log(r1) - math.log(r0)))
            cpu = c0 + (rays - r0) / (r1 - r0) * (c1 - c0)
            print(f"\nAt Cycles' error: ~{rays:.0f} rays, {cpu:.2f} CPU-s: {c_cpu / cpu:.1f}x Cycles in CPU time")
            return
    print("\nCycles' error lies outside the measured range: widen --rays-list")


if __name__ == "__main__":
    main()
