#!/usr/bin/env python3
"""Sparse sampling benchmark (issue 5, dissertation 8.3.1): `obscura render --sparse` and
`obscura bake --target atlas --sparse` against the dense run of the same seed, on the Cornell box
and a shared interior. For each: seconds, obscurance rays, the error the sparse run reports (RMSE
of the interpolated pixels or texels from its validation sample, with its standard error) and the
error it actually has against the dense result over the same pixels or texels (from the EXRs'
`sparse` layer: 2 = interpolated).

Validates as it times: the actual RMSE must lie within 4 reported standard errors of the reported
one (else it fails); the worst difference at the pixels or texels the sparse run estimated, which
should be 0 (float rounding in the render's per-pixel mean), is reported and warned about.

    bench/sparse_bench.py [--build build/release] [--scenes cornell,living_room] [--width 400 --height 300]
                          [--spp 8 --obs-rays 5,20] [--resolution 1024 --rays 64] [--threads 2] [--repeat 3]
                          [--out DIR]

Seconds are the median of --repeat runs, dense and sparse interleaved (the machine is shared);
errors and rays come from the first run (every run gives the same result).
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from exr import read_exr  # noqa: E402
from report import commit, fmt, load_avg, machine, table  # noqa: E402

SCENES = {
    "cornell": "builtin:cornell-box",
    "living_room": os.path.join(HERE, "scenes", "living_room.json"),
    "kitchen": os.path.join(HERE, "scenes", "kitchen.json"),
}


def scene_path(name, out):
    """A bench scene whose mesh paths resolve from this checkout: a worktree is one level deeper
    than the main checkout that bench/scenes' relative paths assume, so a copy with absolute paths
    goes to `out` when needed."""
    path = SCENES.get(name, name)
    if not path.endswith(".json"):
        return path
    with open(path) as f:
        scene = json.load(f)
    changed = False
    for obj in scene.get("objects", []):
        mesh = obj.get("mesh", "")
        if os.path.exists(os.path.join(os.path.dirname(path), mesh)) or "shared/" not in mesh:
            continue
        tail = mesh[mesh.index("shared/"):]
        for base in (os.path.dirname(os.path.dirname(ROOT)), os.path.dirname(ROOT), "/work"):
            if os.path.exists(os.path.join(base, tail)):
                obj["mesh"] = os.path.join(base, tail)
                changed = True
                break
    if not changed:
        return path
    copy = os.path.join(out, os.path.basename(path))
    with open(copy, "w") as f:
        json.dump(scene, f, indent=2)
    return copy


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{out.stdout}\n{out.stderr}")
    return out


def layer(channels, name):
    """The three channels of layer `name` (or the plain R, G, B of the first layer)."""
    for keys in ([f"{name}.{c}" for c in "RGB"], list("RGB")):
        if all(k in channels for k in keys):
            return [channels[k] for k in keys]
    sys.exit(f"no layer {name} in the EXR (channels: {sorted(channels)[:12]} ...)")


def compare(dense_exr, sparse_exr, name):
    """RMSE (mean over RGB) of layer `name` over the interpolated points, their count, and the
    worst difference (any channel) at points the sparse run estimated."""
    _, _, d = read_exr(dense_exr)
    _, _, s = read_exr(sparse_exr)
    dl, sl, kind = layer(d, name), layer(s, name), s["sparse.R"]
    total, n, worst_estimated = 0.0, 0, 0.0
    for i, k in enumerate(kind):
        e2 = sum((sl[c][i] - dl[c][i]) ** 2 for c in range(3)) / 3
        if k == 2:
            total += e2
            n += 1
        elif k in (1, 3):
            worst_estimated = max(worst_estimated, max(abs(sl[c][i] - dl[c][i]) for c in range(3)))
    return (math.sqrt(total / n) if n else 0.0), n, worst_estimated


def render(args, scene, out, tag, sparse, rays):
    stats = os.path.join(out, f"{tag}_render.json")
    cmd = [os.path.join(args.build, "obscura"), "render", scene, "--width", str(args.width), "--height",
           str(args.height), "--spp", str(args.spp), "--obs-rays", str(rays), "--threads", str(args.threads),
           "-o", os.path.join(out, f"{tag}_render.exr"), "-o", os.path.join(out, f"{tag}_render.png"),
           "--stats-json", stats]
    if sparse:
        cmd.append("--sparse")
    run(cmd)
    with open(stats) as f:
        return json.load(f)


def bake(args, scene, out, tag, sparse, rays):
    summary = os.path.join(out, f"{tag}_atlas.json")
    cmd = [os.path.join(args.build, "obscura"), "bake", scene, "--target", "atlas", "--resolution",
           str(args.resolution), "--rays", str(rays), "--threads", str(args.threads),
           "-o", os.path.join(out, f"{tag}_atlas.exr"), "-o", os.path.join(out, f"{tag}_atlas.png"), "-o", summary]
    if sparse:
        cmd.append("--sparse")
    run(cmd)
    with open(summary) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--scenes", default="cornell,living_room")
    ap.add_argument("--width", type=int, default=400)
    ap.add_argument("--height", type=int, default=300)
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--obs-rays", default="5,20", help="obscurance rays per hit, one render row each")
    ap.add_argument("--resolution", type=int, default=1024)
    ap.add_argument("--rays", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "obscura_sparse_bench"),
                    help="where the EXRs, PNGs and JSONs go (default: a temporary folder)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    print(f"Run of {started}, commit {commit(ROOT)}, {machine()}, load average before {load_avg()}, "
          f"--threads {args.threads}\n")
    rows, failures = [], []
    for name in args.scenes.split(","):
        scene = scene_path(name, args.out)
        runs = [("render", int(r)) for r in args.obs_rays.split(",")] + [("atlas", args.rays)]
        for what, rays in runs:
            tag = f"{name}_{what}_{rays}"
            job = render if what == "render" else bake
            times = {False: [], True: []}
            for rep in range(args.repeat):
                for sparse_run in (False, True):
                    res = job(args, scene, args.out, f"{name}_{'sparse' if sparse_run else 'dense'}", sparse_run, rays)
                    times[sparse_run].append(res["seconds"])
                    if rep == 0:
                        if sparse_run:
                            sparse = res
                        else:
                            dense = res
                if rep == 0:
                    ex = lambda t: os.path.join(args.out, f"{name}_{t}_{what}.exr")
                    actual, n, worst = compare(ex("dense"), ex("sparse"), "obscurance")
                    for t in ("dense", "sparse"):  # keep the first run's pictures
                        for ext in ("exr", "png"):
                            os.replace(os.path.join(args.out, f"{name}_{t}_{what}.{ext}"),
                                       os.path.join(args.out, f"{name}_{t}_{what}_{rays}.{ext}"))
            sp = sparse["sparse"]
            if what == "render":
                d_rays, s_rays = dense["rays"]["obscurance"], sparse["rays"]["obscurance"]
                points, settings = "pixels", f"{args.width}x{args.height}, {args.spp} spp, {rays} rays/hit"
            else:
                d_rays, s_rays = dense["rays"], sparse["rays"]
                points, settings = "texels", f"atlas {args.resolution}, {rays} rays/texel"
            d_s, s_s = statistics.median(times[False]), statistics.median(times[True])
            ok = abs(actual - sp["rmse"]) <= 4 * sp["rmse_stderr"]
            if not ok:
                failures.append(tag)
            if worst >= 1e-4:
                print(f"warning: {tag}: estimated {points} differ from the dense run by up to {worst:.2g} "
                      "(estimate_many grouping: see RESULTS.md)", file=sys.stderr)
            rows.append([name, what, settings, fmt(d_s, 3), fmt(s_s, 3), fmt(s_s / d_s, 3),
                         f"{d_rays / 1e6:.2f}M / {s_rays / 1e6:.2f}M ({100 * s_rays / d_rays:.1f} %)",
                         f"{sp['estimated']} + {sp['validation']} of {sp['points']} {points} "
                         f"({100 * (sp['estimated'] + sp['validation']) / max(1, sp['points']):.1f} %)",
                         f"{sp['rmse']:.4f} ± {sp['rmse_stderr']:.4f}", f"{actual:.4f}", f"{worst:.1g}",
                         "ok" if ok else "FAIL"])
            print(f"{tag}: done", file=sys.stderr)
    print(table(["scene", "run", "settings", "dense s", "sparse s", "time ratio", "rays dense / sparse (render: obscurance)",
                 "estimated", "RMSE reported", "RMSE actual", "estimated vs dense, worst", "check"], rows))
    print(f"\nload average after {load_avg()}; outputs in {args.out}")
    if failures:
        sys.exit(f"sparse results outside their reported error or estimated points differing: {failures}")


if __name__ == "__main__":
    main()
