#!/usr/bin/env python3
"""Light-animation reuse benchmark (issue 13 item 1, dissertation 7.3): `obscura animate
--reuse obscurance` against independent frames (`--reuse none`) of the same light animation, in
one run on the same machine. Both give the same frames bit for bit (checked here: every AOV of
every frame both rendered, from the EXRs), so "equal quality" holds by construction and the ratio
of seconds is the speed-up.

    bench/light_animation.py [--build build/release] [--scenes kitchen_vase_lamp,kitchen]
                             [--width 400 --height 300] [--spp 8] [--obs-rays 5,40]
                             [--frames 48] [--none-every 1] [--threads 2] [--ambient local,analytic]
                             [--out DIR]

`--none-every K` renders only every K-th frame independently and scales its seconds to all the
frames (an independent frame's cost does not depend on which frame it is; the table says when
this was done). Seconds are the frames' own (`seconds` of --stats-json), without loading.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from exr import read_exr  # noqa: E402
from report import commit, fmt, load_avg, machine, table  # noqa: E402
from sparse_bench import scene_path  # noqa: E402

SCENES = {
    "kitchen_vase_lamp": "builtin:kitchen-vase-lamp",
    "kitchen": os.path.join(HERE, "scenes", "kitchen_lamp.json"),
}


def animate(obscura, scene, mode, frames, settings, out, extra=()):
    prefix = os.path.join(out, mode)
    stats = prefix + ".json"
    cmd = [obscura, "animate", scene, "--reuse", mode, "--frames", frames, "-o", prefix + "_####.exr",
           "--stats-json", stats] + settings + list(extra)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
    with open(stats) as f:
        return json.load(f), prefix


def frames_of(stats):
    return [f for f in stats["per_frame"] if not f["skipped"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--scenes", default="kitchen_vase_lamp,kitchen")
    ap.add_argument("--width", type=int, default=400)
    ap.add_argument("--height", type=int, default=300)
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--obs-rays", default="5,40")
    ap.add_argument("--frames", type=int, default=48)
    ap.add_argument("--none-every", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--ambient", default="local", help="comma-separated --ambient values to run")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    obscura = os.path.join(a.build, "obscura")
    out_root = a.out or tempfile.mkdtemp(prefix="light_animation_")
    rows = []
    for name in a.scenes.split(","):
        for ambient, rays in [(m, int(x)) for m in a.ambient.split(",") for x in a.obs_rays.split(",")]:
            out = os.path.join(out_root, f"{name}_{ambient}_{rays}")
            os.makedirs(out, exist_ok=True)
            scene = scene_path(SCENES.get(name, name), out)
            settings = ["--width", str(a.width), "--height", str(a.height), "--spp", str(a.spp),
                        "--obs-rays", str(rays), "--threads", str(a.threads), "--ambient", ambient]
            last = a.frames - 1
            reuse, reuse_prefix = animate(obscura, scene, "obscurance", f"0:{last}", settings, out)
            # Independent frames: every K-th frame, each its own run of one frame (the manifest
            # of a shared prefix would skip nothing, but separate runs keep them apart).
            none_frames, seconds_none, rays_none = [], 0.0, 0
            for frame in range(0, a.frames, a.none_every):
                s, none_prefix = animate(obscura, scene, "none", str(frame), settings, out)
                f = frames_of(s)[0]
                none_frames.append(frame)
                seconds_none += f["seconds"]
                rays_none += f["rays"]["total"]
            scale = a.frames / len(none_frames)
            # Equal quality: the same bits in every AOV of every frame both rendered.
            worst = 0.0
            for frame in none_frames:
                ra = read_exr(f"{reuse_prefix}_{frame:04d}.exr")[2]
                rb = read_exr(f"{none_prefix}_{frame:04d}.exr")[2]
                for key in rb:
                    worst = max(worst, max(abs(x - y) for x, y in zip(ra[key], rb[key])))
            per = frames_of(reuse)
            seconds_reuse = sum(f["seconds"] for f in per)
            rays_reuse = sum(f["rays"]["total"] for f in per)
            remembered = sum(f["rays"].get("shadow_remembered", 0) for f in per)
            rows.append([name, ambient, rays, a.frames, fmt(seconds_none * scale) + ("" if scale == 1 else f" (x{scale:g})"),
                         fmt(seconds_reuse), fmt(per[0]["seconds"]),
                         fmt(sum(f["seconds"] for f in per[1:]) / max(1, len(per) - 1)),
                         fmt(seconds_none * scale / seconds_reuse), fmt(rays_none * scale / 1e6),
                         fmt(rays_reuse / 1e6), fmt(remembered / 1e6), fmt(per[-1]["peak_cache_bytes"] / 2**20),
                         fmt(worst)])
            print(rows[-1], flush=True)
    print()
    print(f"commit {commit(ROOT)}; {machine()}; load {load_avg()}; {a.width}x{a.height}, {a.spp} spp, "
          f"{a.threads} threads")
    print()
    print(table(["scene", "ambient", "obs rays", "frames", "independent s", "reuse s", "reuse first frame s",
                 "reuse later frame s", "speed-up", "independent Mrays", "reuse Mrays", "remembered shadow Mrays",
                 "recording MiB", "max |diff| (AOVs)"], rows))


if __name__ == "__main__":
    main()
