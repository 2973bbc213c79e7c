#!/usr/bin/env python3
"""The ambient term against converged path tracing (issue 11): every `--ambient` mode's indirect light.

For each scene (the Cornell box, the aimed Cornell box, the kitchen-vase scenes, a shared interior
with a point light) at ``--width`` x ``--height``:

1. Two path-traced references ``ref_a``/``ref_b`` (``--ref-spp`` each, different seeds); the
   reference is their mean. The path tracer's ``indirect`` AOV holds the light of paths with two or
   more bounces, what obscurances' R(P) IA W(P) stands for.
2. The obscurance integrator with its default settings (``--spp`` samples, 5 obscurance rays) and
   each ambient mode: ``analytic``, ``lightshot``, ``local``; the light-shot path count is left to
   the default target error.
3. For each: the ``indirect`` AOV's mean over the reference's (RGB and per channel), its mean
   relative error (per pixel |obs - ref| / ref, channels averaged, over pixels whose reference is
   above 1 % of the image mean), the same for ``ref_a`` against ``ref_b`` divided by 2 (the
   reference's own noise floor: its two halves differ by twice the mean's error, roughly), the
   render's seconds and the part of them the ambient term took (light shooting and the field).
4. The cost at the renderer's defaults (800x600, 8 spp): ``local`` against ``analytic``, the
   fastest of ``--rounds`` interleaved runs each.

Standard library only; timings come from a shared machine: compare ratios within one run.
"""

import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from exr import read_exr  # noqa: E402
import report  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = ["builtin:cornell-box", "builtin:cornell-aimed", "builtin:kitchen-vase", "builtin:kitchen-vase-mixed",
          os.path.join(HERE, "scenes", "sibenik.json")]
MODES = ["analytic", "lightshot", "local"]


def run(exe, scene, out, stats, extra):
    cmd = [exe, "render", scene, "-o", out, "--stats-json", stats] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with open(stats) as f:
        return json.load(f)


def indirect(path):
    w, h, c = read_exr(path)
    return [c["indirect." + k] for k in "RGB"]


def compare(obs, ref):
    n = len(ref[0])
    lum_ref = [(ref[0][i] + ref[1][i] + ref[2][i]) / 3 for i in range(n)]
    lum_obs = [(obs[0][i] + obs[1][i] + obs[2][i]) / 3 for i in range(n)]
    mean_ref = sum(lum_ref) / n
    ratio = (sum(lum_obs) / n) / mean_ref
    channels = [sum(obs[k]) / max(sum(ref[k]), 1e-30) for k in range(3)]
    floor = 0.01 * mean_ref
    rel = [abs(o - r) / r for o, r in zip(lum_obs, lum_ref) if r > floor]
    return ratio, channels, sum(rel) / len(rel)


def name_of(scene):
    return scene.split(":", 1)[1] if scene.startswith("builtin:") else os.path.splitext(os.path.basename(scene))[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--obscura", default=os.path.join(HERE, "..", "build", "release", "obscura"))
    ap.add_argument("--width", type=int, default=200)
    ap.add_argument("--height", type=int, default=150)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--scenes", nargs="*", default=SCENES)
    ap.add_argument("--out", default=os.path.join(HERE, "out", "ambient"))
    ap.add_argument("--reuse-references", action="store_true",
                    help="keep path-traced references already in --out (same size and spp) instead of rendering them")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.abspath(args.obscura)
    size = ["--width", str(args.width), "--height", str(args.height)]
    started = time.time()
    print(f"#### Run of {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit {report.commit(HERE)}\n")
    print(f"- Machine: {report.machine()}; load {report.load_avg()} at the start")
    print(f"- {args.width}x{args.height}; obscurances {args.spp} spp with default settings; reference: the path "
          f"tracer, two {args.ref_spp}-spp halves (seeds 101, 102)\n")
    rows = []
    for scene in args.scenes:
        name = name_of(scene)
        halves = []
        for seed in (101, 102):
            exr = os.path.join(args.out, f"{name}_ref{seed}_{args.width}x{args.height}_{args.ref_spp}.exr")
            if not (args.reuse_references and os.path.exists(exr)):
                run(exe, scene, exr, exr + ".json", size + ["--integrator", "pathtrace", "--spp", str(args.ref_spp),
                                                           "--seed", str(seed)])
            halves.append(indirect(exr))
        ref = [[(a + b) / 2 for a, b in zip(halves[0][k], halves[1][k])] for k in range(3)]
        floor = compare(halves[0], halves[1])[2] / 2
        for mode in MODES:
            exr = os.path.join(args.out, f"{name}_{mode}.exr")
            stats = run(exe, scene, exr, exr + ".json", size + ["--spp", str(args.spp), "--ambient", mode])
            ratio, channels, mre = compare(indirect(exr), ref)
            paths = stats.get("lightshot", {}).get("paths", "")
            ambient_s = stats.get("ambient_seconds", 0.0)
            rows.append([name, mode, f"{ratio:.3f}", " / ".join(f"{c:.2f}" for c in channels), f"{mre:.3f}",
                         f"{floor:.3f}", str(paths), f"{stats['seconds']:.2f}", f"{ambient_s:.2f}",
                         f"{100 * ambient_s / stats['seconds']:.0f} %"])
            print("  " + " | ".join(rows[-1]), file=sys.stderr)
    print(report.table(["scene", "ambient", "indirect mean / PT", "per channel (R / G / B)", "mean rel. error",
                        "PT reference's own error", "light paths", "render s", "ambient s", "ambient share"], rows))

    # Cost at the defaults: local against analytic, interleaved rounds, fastest of each.
    print("\nCost of the local term at the renderer's defaults (800x600, 8 spp, 5 obscurance rays), fastest of "
          f"{args.rounds} interleaved rounds:\n")
    cost_rows = []
    for scene in args.scenes:
        name = name_of(scene)
        best = {}
        for _ in range(args.rounds):
            for mode in ("analytic", "local"):
                exr = os.path.join(args.out, f"{name}_default_{mode}.exr")
                s = run(exe, scene, exr, exr + ".json", ["--ambient", mode])
                if mode not in best or s["seconds"] < best[mode]["seconds"]:
                    best[mode] = s
        a, l = best["analytic"]["seconds"], best["local"]["seconds"]
        cost_rows.append([name, f"{a:.2f}", f"{l:.2f}", f"{best['local'].get('ambient_seconds', 0):.2f}",
                          f"{100 * (l - a) / a:+.1f} %"])
    print(report.table(["scene", "analytic s", "local s", "of which ambient s", "local vs analytic"], cost_rows))
    print(f"\nTotal script time {time.time() - started:.0f} s; load {report.load_avg()} at the end.")


if __name__ == "__main__":
    main()
