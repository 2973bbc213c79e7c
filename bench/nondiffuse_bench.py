#!/usr/bin/env python3
"""Obscurances in non-diffuse scenes (dissertation 6.2, 4.4, 4.6) against the path tracer.

For each demo scene (builtin:kitchen-vase, -mirror, -glass, -wax, -mixed, builtin:plant,
builtin:cornell-aimed) at a low resolution:

1. Two path-traced references ``ref_a``/``ref_b`` (``--ref-spp`` each, different seeds). ``ref_a``
   is the reference; its own noise is ``RMSE(ref_a, ref_b) / sqrt(2)`` (column "ref noise").
2. The obscurance render (``--obs-spp``, 5 obscurance rays) for each policy of 6.2.2
   (``--nondiffuse reflect-distance|reflect-sum|ambient``), plus reflect-sum with ``--expand-direct``
   (4.4, analytic ambient term), with the light-shot ambient term (``--ambient lightshot``, 4.6), and
   with both.
3. The path tracer at equal time: spp chosen from the reference's seconds per spp so that it takes
   about as long as the reflect-sum obscurance render; its actual time is reported.

RMSE is over the layer "final", RGB averaged, all pixels (checked against ``obscura diff``) and
without the emitters (pixels where ref_a exceeds 1 in some channel, dilated by one pixel).
"mean rel." is the image's mean luminance (no emitters) relative to ref_a's.

For builtin:cornell-aimed the mean colour of a ceiling patch (rows 2-15 %, columns 30-70 % of the
image) is printed for the reference and each obscurance variant, with its error against the
reference (the 4.4 check: does --expand-direct move the ceiling towards the path tracer?).

Writes ``--png`` (default bench/results/nondiffuse_side_by_side.png): one row per scene, columns
PT reference | reflect-distance | reflect-sum | ambient | reflect-sum + lightshot + expand-direct |
PT at equal time, tone-mapped as the renderer's PNGs (linear, clamped, sRGB).

Standard library only. Timings come from a shared machine: compare within one run.
"""

import argparse
import math
import os
import struct
import subprocess
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_pt as cp  # noqa: E402  (the EXR reader, table helpers)

SCENES = ["kitchen-vase", "kitchen-vase-mirror", "kitchen-vase-glass", "kitchen-vase-wax", "kitchen-vase-mixed",
          "plant", "cornell-aimed"]
VARIANTS = [
    ("reflect-distance", ["--nondiffuse", "reflect-distance"]),
    ("reflect-sum", ["--nondiffuse", "reflect-sum"]),
    ("ambient", ["--nondiffuse", "ambient"]),
    ("reflect-sum + expand-direct", ["--nondiffuse", "reflect-sum", "--expand-direct"]),
    ("reflect-sum + lightshot", ["--nondiffuse", "reflect-sum", "--ambient", "lightshot"]),
    ("reflect-sum + lightshot + expand-direct", ["--nondiffuse", "reflect-sum", "--ambient", "lightshot",
                                                 "--expand-direct"]),
]
PNG_COLUMNS = ["PT ref", "reflect-distance", "reflect-sum", "ambient", "reflect-sum + lightshot + expand-direct",
               "PT equal time"]


def render(args, exe, scene, name, integrator, spp, seed, extra=()):
    exr = os.path.join(args.out, name + ".exr")
    stats = os.path.join(args.out, name + ".json")
    cmd = [exe, "render", "builtin:" + scene, "--integrator", integrator, "--spp", str(spp), "--width",
           str(args.width), "--height", str(args.height), "--seed", str(seed), "-o", exr, "--stats-json", stats]
    cmd += list(extra)
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"nondiffuse_bench.py: render failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
    import json
    with open(stats) as f:
        s = json.load(f)
    return {"exr": exr, "seconds": float(s["seconds"]), "spp": spp, "img": cp.Image(exr), "stats": s}


def luminance_mean(img, mask):
    r, g, b = img.c
    tot = n = 0
    for i in range(img.w * img.h):
        if not mask[i]:
            tot += 0.2126 * r[i] + 0.7152 * g[i] + 0.0722 * b[i]
            n += 1
    return tot / max(n, 1)


def patch_mean(img, rows=(0.02, 0.15), cols=(0.30, 0.70)):
    y0, y1 = int(rows[0] * img.h), max(int(rows[1] * img.h), int(rows[0] * img.h) + 1)
    x0, x1 = int(cols[0] * img.w), max(int(cols[1] * img.w), int(cols[0] * img.w) + 1)
    acc = [0.0, 0.0, 0.0]
    for y in range(y0, y1):
        for x in range(x0, x1):
            for c in range(3):
                acc[c] += img.c[c][y * img.w + x]
    n = (y1 - y0) * (x1 - x0)
    return [a / n for a in acc]


def srgb8(v):
    v = min(max(v, 0.0), 1.0)
    v = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return int(v * 255 + 0.5)


def write_png(path, width, height, rgb_rows):
    raw = b"".join(b"\0" + bytes(row) for row in rgb_rows)

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "wb") as f:
        f.write(png)


def side_by_side(path, grid):
    """grid: rows of images (all the same size), 2-pixel black gutters."""
    w, h, gap = grid[0][0].w, grid[0][0].h, 2
    cols = max(len(r) for r in grid)
    W, H = cols * w + (cols - 1) * gap, len(grid) * h + (len(grid) - 1) * gap
    rows = [bytearray(3 * W) for _ in range(H)]
    for gy, line in enumerate(grid):
        for gx, img in enumerate(line):
            for y in range(h):
                out = rows[gy * (h + gap) + y]
                base = 3 * gx * (w + gap)
                for x in range(w):
                    i = y * w + x
                    out[base + 3 * x:base + 3 * x + 3] = bytes(srgb8(img.c[c][i]) for c in range(3))
    write_png(path, W, H, rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--obscura", default="")
    ap.add_argument("--out", default="/tmp/obscura_nondiffuse_bench")
    ap.add_argument("--width", type=int, default=128)
    ap.add_argument("--height", type=int, default=96)
    ap.add_argument("--ref-spp", type=int, default=256)
    ap.add_argument("--obs-spp", type=int, default=8)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--png", default=os.path.join(cp.REPO, "bench", "results", "nondiffuse_side_by_side.png"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    exe = cp.find_obscura(args.obscura)

    print(f"Machine: {cp.machine()}; commit {cp.commit()}; {args.width}x{args.height}, PT reference "
          f"{args.ref_spp} spp x 2 seeds, obscurances {args.obs_spp} spp x 5 obscurance rays.\n")
    rows, grid, ceiling = [], [], []
    for scene in args.scenes.split(","):
        cp.log(f"{scene}: references")
        ref_a = render(args, exe, scene, f"{scene}_ref_a", "pathtrace", args.ref_spp, 1001)
        ref_b = render(args, exe, scene, f"{scene}_ref_b", "pathtrace", args.ref_spp, 1002)
        mask = cp.emitter_mask(ref_a["img"], 1.0)
        runner = cp.Runner.__new__(cp.Runner)
        runner.exe = exe
        mse_ab, mse_ab_kept = runner.compare(ref_a["exr"], ref_a["img"], ref_b["exr"], ref_b["img"], mask)
        ref_noise = math.sqrt(mse_ab / 2)
        ref_noise_kept = math.sqrt(mse_ab_kept / 2)
        ref_lum = luminance_mean(ref_a["img"], mask)
        rows.append([scene, f"PT reference (ref_a)", args.ref_spp, cp.fmt(ref_a["seconds"]), "0",
                     "0", "1", f"ref noise {cp.fmt(ref_noise)} / {cp.fmt(ref_noise_kept)}"])
        line = {"PT ref": ref_a["img"]}
        results = {}
        for label, extra in VARIANTS:
            cp.log(f"{scene}: obscurances, {label}")
            r = render(args, exe, scene, f"{scene}_obs_{label.replace(' ', '').replace('+', '_')}", "obscurance",
                       args.obs_spp, 1, extra)
            mse, mse_kept = runner.compare(r["exr"], r["img"], ref_a["exr"], ref_a["img"], mask)
            results[label] = r
            ia = r["stats"]["IA"]
            rows.append([scene, f"obscurance {label}", args.obs_spp, cp.fmt(r["seconds"]), cp.fmt(math.sqrt(mse)),
                         cp.fmt(math.sqrt(mse_kept)), cp.fmt(luminance_mean(r["img"], mask) / ref_lum),
                         "IA " + " ".join(f"{v:.3f}" for v in ia)])
            line[label] = r["img"]
        per_spp = ref_a["seconds"] / args.ref_spp
        spp = max(1, round(results["reflect-sum"]["seconds"] / per_spp))
        cp.log(f"{scene}: PT at equal time, {spp} spp")
        pt = render(args, exe, scene, f"{scene}_pt_eq", "pathtrace", spp, 7)
        mse, mse_kept = runner.compare(pt["exr"], pt["img"], ref_a["exr"], ref_a["img"], mask)
        rows.append([scene, "PT at the time of reflect-sum", spp, cp.fmt(pt["seconds"]), cp.fmt(math.sqrt(mse)),
                     cp.fmt(math.sqrt(mse_kept)), cp.fmt(luminance_mean(pt["img"], mask) / ref_lum), ""])
        line["PT equal time"] = pt["img"]
        grid.append([line[c] for c in PNG_COLUMNS])
        if scene == "cornell-aimed":
            ref_patch = patch_mean(ref_a["img"])
            ceiling.append(["PT reference", " ".join(f"{v:.4f}" for v in ref_patch), "", ""])
            for label in [v[0] for v in VARIANTS] + ["PT equal time"]:
                img = pt["img"] if label == "PT equal time" else results[label]["img"]
                p = patch_mean(img)
                err = math.sqrt(sum((a - b) ** 2 for a, b in zip(p, ref_patch)) / 3)
                rel = [a / b - 1 if b > 0 else float("nan") for a, b in zip(p, ref_patch)]
                ceiling.append([label, " ".join(f"{v:.4f}" for v in p), cp.fmt(err),
                                " ".join(f"{100 * v:+.0f}%" for v in rel)])

    print(cp.table(["scene", "method", "spp", "seconds", "RMSE vs PT ref", "RMSE no emitter", "mean rel.",
                    "notes"], rows))
    if ceiling:
        print("\nbuiltin:cornell-aimed, mean colour of the ceiling patch (linear RGB):\n")
        print(cp.table(["image", "ceiling mean (R G B)", "RMSE of the mean vs PT ref", "relative (R G B)"], ceiling))
    side_by_side(args.png, grid)
    print(f"\nSide by side: {os.path.relpath(args.png, cp.REPO)} (rows: {', '.join(args.scenes.split(','))}; "
          f"columns: {' | '.join(PNG_COLUMNS)})")
    cp.log("done")


if __name__ == "__main__":
    main()
