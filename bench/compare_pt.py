#!/usr/bin/env python3
"""Obscurances vs path tracing on the Cornell box at equal time.

Runs the obscura binary (``--obscura PATH``; default build/release/obscura, then
build/main/obscura) and prints markdown tables. Standard library only.

Method
------
1. PT reference. The path-tracer rate is measured with a short probe render
   (16 spp), and the reference spp is chosen so that the two reference halves
   together take about ``--ref-seconds`` (default 360 s). Two references ``ref_a``
   and ``ref_b`` are rendered with different seeds at that spp each. ``ref_a`` is
   the reference (no averaging); its own noise is
   ``noise_ref = RMSE(ref_a, ref_b) / sqrt(2)``.
2. Converged obscurances, the same way: two images ``obs_a``/``obs_b`` with
   ``--obs-rays`` rays per hit and different seeds, sized to take about
   ``--obs-conv-seconds`` together; ``noise_conv = RMSE(obs_a, obs_b) / sqrt(2)``.
3. Sweep spp in {1, 2, 4, ...} for both integrators (PT up to ``--pt-max-spp``,
   obscurances up to ``--obs-max-spp``, extended by doublings while their noise
   is above the PT noise at 1024 spp and the converged image has at least 4x the
   spp), with seeds different from the references. PT and obscurance points are
   interleaved so that both see the same machine load. Cheap points are repeated
   with several seeds (4 up to 64 spp, 2 up to 256 spp): their RMSE is
   sqrt(mean MSE over the seeds) and their time the mean, because one image's
   RMSE varies by +-20% from seed to seed. For each point: ``seconds`` from
   ``--stats-json`` (render time, BVH build excluded), ``cpu s`` (user+sys of the
   process, start-up and BVH build included; less sensitive to a loaded machine),
   ``RMSE vs PT ref`` (total error; for obscurances it includes their bias) and
   ``RMSE vs own converged`` (``ref_a`` for PT, ``obs_a`` for obscurances).
   ``noise`` is the latter with the converged image's own noise removed,
   ``sqrt(RMSE^2 - noise_conv^2)`` (independent errors add in quadrature).
   RMSE is `obscura diff`'s: layer "final", all pixels, RGB.
   The same numbers are also given without the emitter ("no emitter"): pixels
   where ``ref_a`` has a channel above ``--emitter-threshold`` (1.0), dilated by
   one pixel, are left out. The light's edge pixels carry anti-aliasing noise
   of radiance ~17 that is the same for both integrators and dominates the
   all-pixel RMSE at this resolution. These are computed by a small EXR reader
   here, cross-checked against `obscura diff` on every image.
4. Report
   (a) the sweep table;
   (b) equal time: for each obscurance point, the PT RMSE vs the reference
       interpolated log-log in (seconds, RMSE) at the same seconds;
   (c) PT noise at 1024 spp (measured when the sweep reaches 1024 spp, else
       extrapolated as noise ~ 1/sqrt(spp) from the largest measured point), the
       time obscurances need to reach that noise against their own converged
       image (log-log interpolation, or extrapolation along the log-log slope of
       the last three points; the output says which), and the ratio of times;
   (d) the obscurance bias = RMSE(obs_a, ref_a), the floor of its total error
       (also with both images' noise removed), and the PT time to reach it;
   (e) where the bias is: relative difference of the converged obscurances'
       mean luminance against the reference on a 4x3 grid of the image.

Timings come from a shared machine: compare numbers within one run; the ratios
are what count. ``--quick`` is a ~1-minute smoke run (64x48, few spp).
"""

import argparse
import array
import datetime
import json
import math
import os
import resource

import report
from exr import read_exr
from report import fmt, load_avg, machine, table
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = "builtin:cornell-box"
T0 = time.time()


def log(msg):
    print(f"[{time.time() - T0:7.1f} s] {msg}", file=sys.stderr, flush=True)


# ---- A minimal EXR reader (scanline; NONE, ZIPS, ZIP; half/float) ------------

def read_exr_layer(path, layer="final"):
    """Returns (width, height, [R, G, B]) of one layer as float arrays."""
    w, h, channels = read_exr(path)
    return w, h, [channels.get(f"{layer}.{c}", array.array("f", bytes(4 * w * h))) for c in "RGB"]


class Image:
    def __init__(self, path):
        self.w, self.h, self.c = read_exr_layer(path)


def emitter_mask(ref, threshold):
    """Pixels where ref has a channel above threshold, dilated by one pixel."""
    w, h = ref.w, ref.h
    hot = [max(ref.c[0][i], ref.c[1][i], ref.c[2][i]) > threshold for i in range(w * h)]
    mask = [False] * (w * h)
    for i in (i for i, v in enumerate(hot) if v):
        x, y = i % w, i // w
        for yy in range(max(0, y - 1), min(h, y + 2)):
            for xx in range(max(0, x - 1), min(w, x + 2)):
                mask[yy * w + xx] = True
    return mask


def mse_pair(a, b, mask):
    """(MSE over all pixels, MSE over pixels outside mask), RGB averaged."""
    tot = kept = 0.0
    nk = 0
    ar, ag, ab = a.c
    br, bg, bb = b.c
    for i in range(a.w * a.h):
        e = ((ar[i] - br[i]) ** 2 + (ag[i] - bg[i]) ** 2 + (ab[i] - bb[i]) ** 2) / 3
        tot += e
        if not mask[i]:
            kept += e
            nk += 1
    return tot / (a.w * a.h), kept / max(nk, 1)


# ---- Running obscura ------------------------------------------------------------

def find_obscura(path):
    if path:
        return path
    for cand in ("build/release/obscura", "build/main/obscura"):
        full = os.path.join(REPO, cand)
        if os.path.isfile(full) and os.access(full, os.X_OK):
            return full
    sys.exit("compare_pt.py: no obscura binary in build/release or build/main; pass --obscura PATH")


class Runner:
    def __init__(self, args):
        self.exe = find_obscura(args.obscura)
        self.args = args
        os.makedirs(args.out, exist_ok=True)

    def render(self, name, integrator, spp, seed, png=False):
        a = self.args
        exr = os.path.join(a.out, name + ".exr")
        stats = os.path.join(a.out, name + ".json")
        cmd = [self.exe, "render", SCENE, "--integrator", integrator, "--spp", str(spp),
               "--width", str(a.width), "--height", str(a.height), "--seed", str(seed),
               "-o", exr, "--stats-json", stats]
        if integrator == "obscurance":
            cmd += ["--obs-rays", str(a.obs_rays)]
        if a.threads:
            cmd += ["--threads", str(a.threads)]
        if png:
            cmd += ["-o", os.path.join(a.out, name + ".png")]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if proc.returncode != 0:
            sys.exit(f"compare_pt.py: render failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
        with open(stats) as f:
            s = json.load(f)
        if s.get("dropped_samples", 0):
            log(f"warning: {name}: {s['dropped_samples']} dropped samples")
        return {"spp": spp, "seed": seed, "exr": exr, "seconds": float(s["seconds"]),
                "cpu": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                "mrays_per_s": float(s["mrays_per_s"])}

    def diff_rmse(self, a, b):
        proc = subprocess.run([self.exe, "diff", a, b, "--json"], capture_output=True, text=True)
        if proc.returncode != 0:
            sys.exit(f"compare_pt.py: diff failed: {a} {b}\n{proc.stderr}")
        for layer in json.loads(proc.stdout):
            if layer["layer"] == "final":
                if layer.get("nonfinite", 0):
                    log(f"warning: {a}: {layer['nonfinite']} non-finite pixels")
                return float(layer["rmse"])
        sys.exit(f"compare_pt.py: no 'final' layer in diff of {a} {b}")

    def compare(self, a_path, a_img, b_path, b_img, mask):
        """(MSE all pixels from obscura diff, MSE without emitter); checks the two agree."""
        rmse = self.diff_rmse(a_path, b_path)
        mse_all, mse_kept = mse_pair(a_img, b_img, mask)
        if abs(math.sqrt(mse_all) - rmse) > 1e-4 * max(rmse, 1e-3):
            sys.exit(f"compare_pt.py: RMSE mismatch {a_path} vs {b_path}: obscura diff {rmse}, "
                     f"this script {math.sqrt(mse_all)}")
        return rmse * rmse, mse_kept


# ---- Curves ----------------------------------------------------------------------

def remove_noise(rmse, noise):
    """sqrt(rmse^2 - noise^2), or None when the noise explains it all."""
    d = rmse * rmse - noise * noise
    return math.sqrt(d) if d > 0 else None


def _slope(pts):
    sx = [math.log(p[0]) for p in pts]
    sy = [math.log(p[1]) for p in pts]
    mx, my = sum(sx) / len(sx), sum(sy) / len(sy)
    den = sum((a - mx) ** 2 for a in sx)
    return (sum((a - mx) * (b - my) for a, b in zip(sx, sy)) / den if den else 0.0), mx, my


def loglog(xs, ys, x, tail=3):
    """y at x: piecewise log-log interpolation over the points sorted by x;
    outside their range, extrapolation along the log-log slope of the nearest
    `tail` points. Returns (y, how)."""
    pts = sorted((a, b) for a, b in zip(xs, ys) if a and b and a > 0 and b > 0)
    if len(pts) < 2:
        return None, "n/a"
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1:
            f = 0.0 if x1 == x0 else math.log(x / x0) / math.log(x1 / x0)
            return math.exp(math.log(y0) + f * math.log(y1 / y0)), "interpolated"
    sel = pts[:tail] if x < pts[0][0] else pts[-tail:]
    s, mx, my = _slope(sel)
    return math.exp(my + s * (math.log(x) - mx)), f"extrapolated (log-log slope {s:.2f})"


def inverse_loglog(xs, ys, y, tail=3):
    """x at which the decreasing y(x) reaches y: interpolation along the sweep
    order, else extrapolation along the log-log slope of the last `tail` points."""
    pts = [(a, b) for a, b in zip(xs, ys) if a and b and a > 0 and b > 0]
    if len(pts) < 2:
        return None, "n/a"
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if min(y0, y1) <= y <= max(y0, y1) and y0 != y1:
            f = math.log(y / y0) / math.log(y1 / y0)
            return math.exp(math.log(x0) + f * math.log(x1 / x0)), "interpolated"
    sel = pts[-tail:] if y < pts[-1][1] else pts[:tail]
    s, mx, my = _slope(sel)
    if s >= 0:
        return None, f"not reached (log-log slope {s:.2f})"
    return math.exp(mx + (math.log(y) - my) / s), f"extrapolated (log-log slope {s:.2f})"


# ---- Report helpers ----------------------------------------------------------------

def commit():
    return report.commit(REPO)


def powers(hi):
    out, n = [], 1
    while n <= hi:
        out.append(n)
        n *= 2
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--obscura", help="obscura binary (default build/release/obscura, then build/main/obscura)")
    p.add_argument("--width", type=int, default=200)
    p.add_argument("--height", type=int, default=150)
    p.add_argument("--obs-rays", type=int, default=5)
    p.add_argument("--threads", type=int, default=0, help="pass --threads to obscura (0: its default)")
    p.add_argument("--ref-seconds", type=float, default=360,
                   help="target time of both PT reference halves together (default 360)")
    p.add_argument("--ref-spp", type=int, default=0, help="spp of each PT reference half (overrides --ref-seconds)")
    p.add_argument("--obs-conv-seconds", type=float, default=120,
                   help="target time of both converged obscurance images together (default 120)")
    p.add_argument("--obs-conv-spp", type=int, default=0, help="spp of each converged obscurance image")
    p.add_argument("--pt-max-spp", type=int, default=1024)
    p.add_argument("--obs-max-spp", type=int, default=256)
    p.add_argument("--repeat-4-upto", type=int, default=64, help="4 seeds per point up to this spp (default 64)")
    p.add_argument("--repeat-2-upto", type=int, default=256, help="2 seeds per point up to this spp (default 256)")
    p.add_argument("--probe-spp", type=int, default=16)
    p.add_argument("--emitter-threshold", type=float, default=1.0)
    p.add_argument("--out", default=os.path.join(REPO, "bench", "out", "compare_pt"),
                   help="folder for images and stats (default bench/out/compare_pt, gitignored)")
    p.add_argument("--markdown", help="also write the markdown report to this file")
    p.add_argument("--quick", action="store_true", help="~1-minute smoke run: 64x48, few spp")
    a = p.parse_args()
    if a.quick:
        a.width, a.height = 64, 48
        a.ref_seconds, a.obs_conv_seconds = 16, 8
        a.pt_max_spp, a.obs_max_spp, a.probe_spp = 64, 32, 4
        a.repeat_4_upto, a.repeat_2_upto = 8, 32
        if a.out == p.get_default("out"):
            a.out += "-quick"

    r = Runner(a)
    exe_mtime = os.path.getmtime(r.exe)
    date = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    mach, rev = f"{machine()}, load average at start {load_avg()}", commit()
    log(f"obscura: {r.exe}; output in {a.out}")

    # Rates, to size the converged images.
    pt_probe = r.render("probe_pt", "pathtrace", a.probe_spp, 9001)
    ob_probe = r.render("probe_obs", "obscurance", a.probe_spp, 9002)
    pt_rate = a.probe_spp / max(pt_probe["seconds"], 1e-6)
    ob_rate = a.probe_spp / max(ob_probe["seconds"], 1e-6)
    log(f"probe rates: PT {pt_rate:.1f} spp/s, obscurance {ob_rate:.1f} spp/s")
    ref_spp = a.ref_spp or max(64, int(pt_rate * a.ref_seconds / 2) // 64 * 64)
    conv_spp = a.obs_conv_spp or max(64, int(ob_rate * a.obs_conv_seconds / 2) // 64 * 64)

    # 1. PT reference halves; 2. converged obscurances.
    log(f"PT reference: 2 x {ref_spp} spp (~{2 * ref_spp / pt_rate:.0f} s)")
    ref_a = r.render("ref_pt_a", "pathtrace", ref_spp, 1001, png=True)
    ref_b = r.render("ref_pt_b", "pathtrace", ref_spp, 1002, png=True)
    log(f"converged obscurances: 2 x {conv_spp} spp x {a.obs_rays} rays (~{2 * conv_spp / ob_rate:.0f} s)")
    conv_a = r.render("conv_obs_a", "obscurance", conv_spp, 2001, png=True)
    conv_b = r.render("conv_obs_b", "obscurance", conv_spp, 2002, png=True)
    img = {k: Image(v["exr"]) for k, v in
           (("ref_a", ref_a), ("ref_b", ref_b), ("conv_a", conv_a), ("conv_b", conv_b))}
    mask = emitter_mask(img["ref_a"], a.emitter_threshold)
    n_masked = sum(mask)
    m = r.compare(ref_a["exr"], img["ref_a"], ref_b["exr"], img["ref_b"], mask)
    rmse_ref_ab = [math.sqrt(x) for x in m]
    noise_ref = [x / math.sqrt(2) for x in rmse_ref_ab]
    m = r.compare(conv_a["exr"], img["conv_a"], conv_b["exr"], img["conv_b"], mask)
    rmse_conv_ab = [math.sqrt(x) for x in m]
    noise_conv = [x / math.sqrt(2) for x in rmse_conv_ab]
    m = r.compare(conv_a["exr"], img["conv_a"], ref_a["exr"], img["ref_a"], mask)
    bias = [math.sqrt(x) for x in m]
    log(f"noise_ref {noise_ref[0]:.5f}, noise_conv {noise_conv[0]:.5f}, bias {bias[0]:.5f} "
        f"({n_masked} emitter pixels masked)")

    # 3. Interleaved sweep. k = 0: all pixels, k = 1: without the emitter.
    def seeds_for(spp):
        return 4 if spp <= a.repeat_4_upto else 2 if spp <= a.repeat_2_upto else 1

    def point(integrator, spp, seed0):
        pt_ = integrator == "pathtrace"
        tag = "pt" if pt_ else "obs"
        runs, ref_mse, own_mse = [], [0.0, 0.0], [0.0, 0.0]
        for j in range(seeds_for(spp)):
            res = r.render(f"sweep_{tag}_{spp:05d}_{j}", integrator, spp, seed0 + 10000 * j, png=(j == 0))
            im = Image(res["exr"])
            mr = r.compare(res["exr"], im, ref_a["exr"], img["ref_a"], mask)
            mo = mr if pt_ else r.compare(res["exr"], im, conv_a["exr"], img["conv_a"], mask)
            for k in range(2):
                ref_mse[k] += mr[k]
                own_mse[k] += mo[k]
            runs.append(res)
        n = len(runs)
        conv_noise = noise_ref if pt_ else noise_conv
        x = {"integrator": integrator, "spp": spp, "seeds": n,
             "seconds": sum(q["seconds"] for q in runs) / n, "cpu": sum(q["cpu"] for q in runs) / n,
             "mrays_per_s": sum(q["mrays_per_s"] for q in runs) / n,
             "rmse_ref": [math.sqrt(v / n) for v in ref_mse],
             "rmse_own": [math.sqrt(v / n) for v in own_mse]}
        x["noise"] = [remove_noise(x["rmse_own"][k], conv_noise[k]) for k in range(2)]
        log(f"{integrator:10s} {spp:5d} spp x {n} seeds: {x['seconds']:.3f} s, RMSE vs ref "
            f"{x['rmse_ref'][0]:.5f} ({x['rmse_ref'][1]:.5f} no emitter), noise {fmt(x['noise'][0])}")
        return x

    pt, ob = [], []
    pt_list, ob_list = powers(a.pt_max_spp), powers(a.obs_max_spp)
    for i, spp in enumerate(sorted(set(pt_list) | set(ob_list))):
        if spp in pt_list:
            pt.append(point("pathtrace", spp, 101 + i))
        if spp in ob_list:
            ob.append(point("obscurance", spp, 201 + i))

    # PT noise at 1024 spp, per metric.
    pt1024 = next((x for x in pt if x["spp"] == 1024), None)
    targets = []
    for k in range(2):
        if pt1024 and pt1024["noise"][k]:
            targets.append((pt1024["noise"][k], "measured at 1024 spp"))
        else:
            big = max((x for x in pt if x["noise"][k]), key=lambda x: x["spp"])
            targets.append((big["noise"][k] * math.sqrt(big["spp"] / 1024),
                            f"extrapolated from {big['spp']} spp as noise ~ 1/sqrt(spp)"))
    if pt1024:
        t_pt1024, t_how = pt1024["seconds"], "measured"
    else:
        t_pt1024 = pt[-1]["seconds"] * 1024 / pt[-1]["spp"]
        t_how = f"extrapolated linearly in spp from {pt[-1]['spp']} spp"

    # Extend the obscurance sweep while its noise is above a target and the
    # converged image still has at least 4x the spp.
    i = len(pt_list) + len(ob_list)
    while (any(ob[-1]["noise"][k] and ob[-1]["noise"][k] > targets[k][0] for k in range(2))
           and ob[-1]["spp"] * 8 <= conv_spp):
        i += 1
        ob.append(point("obscurance", ob[-1]["spp"] * 2, 201 + i))

    # ---- Report ------------------------------------------------------------------
    md = [f"### Run of {date}, commit {rev}", ""]
    md.append(f"- Machine: {mach}")
    built = datetime.datetime.fromtimestamp(exe_mtime).astimezone().strftime("%Y-%m-%d %H:%M %Z")
    md.append(f"- Binary `{os.path.relpath(r.exe, REPO)}` (built {built}; the commit above is HEAD when the "
              f"run started); scene `{SCENE}`, {a.width}x{a.height}, "
              f"obscurances with {a.obs_rays} rays per hit; default sampler (halton) and settings; "
              f"threads {'default (all cores)' if not a.threads else a.threads}"
              + ("; **--quick smoke run**" if a.quick else ""))
    md.append(f"- PT reference ref_a: {ref_spp} spp (seed 1001, {ref_a['seconds']:.1f} s); second half "
              f"ref_b seed 1002 ({ref_b['seconds']:.1f} s). RMSE(ref_a, ref_b) = {fmt(rmse_ref_ab[0])} "
              f"({fmt(rmse_ref_ab[1])} no emitter); noise_ref = {fmt(noise_ref[0])} ({fmt(noise_ref[1])})")
    md.append(f"- Converged obscurances obs_a: {conv_spp} spp (seed 2001, {conv_a['seconds']:.1f} s); "
              f"obs_b seed 2002 ({conv_b['seconds']:.1f} s). RMSE(obs_a, obs_b) = {fmt(rmse_conv_ab[0])} "
              f"({fmt(rmse_conv_ab[1])} no emitter); noise_conv = {fmt(noise_conv[0])} ({fmt(noise_conv[1])})")
    md.append(f"- \"no emitter\": {n_masked} of {a.width * a.height} pixels left out (ref_a channel > "
              f"{a.emitter_threshold:g}, dilated by 1 pixel). Seconds: render time from `--stats-json` "
              f"(BVH build excluded); cpu s: user+sys of the process. Shared machine: compare within "
              f"this run.")
    if os.path.getmtime(r.exe) != exe_mtime:
        md.append("- **Warning: the binary was rebuilt during this run**; images and times may mix "
                  "two builds.")
        log("warning: the obscura binary changed during the run")
    md += ["", "#### (a) Sweep", ""]
    rows = []
    for x in pt + ob:
        rows.append(["PT" if x["integrator"] == "pathtrace" else "obscurance", x["spp"], x["seeds"],
                     f"{x['seconds']:.3f}", f"{x['cpu']:.2f}", f"{x['mrays_per_s']:.2f}",
                     fmt(x["rmse_ref"][0]), fmt(x["rmse_own"][0]), fmt(x["noise"][0]),
                     fmt(x["rmse_ref"][1]), fmt(x["noise"][1])])
    md.append(table(["integrator", "spp", "seeds", "seconds", "cpu s", "Mrays/s", "RMSE vs PT ref",
                     "RMSE vs own converged", "noise", "RMSE vs PT ref, no emitter",
                     "noise, no emitter"], rows))
    md += ["", "noise = sqrt(RMSE vs own converged^2 - that converged image's noise^2); for PT the "
           "own converged image is the PT reference, so its RMSE columns are the same.", ""]

    md += ["#### (b) Equal time: total error vs the PT reference", ""]
    pts_t = [x["seconds"] for x in pt]
    rows = []
    for x in ob:
        row = [x["spp"], f"{x['seconds']:.3f}"]
        hows = set()
        for k in range(2):
            e_pt, how = loglog(pts_t, [y["rmse_ref"][k] for y in pt], x["seconds"])
            hows.add(how)
            row += [fmt(x["rmse_ref"][k]), fmt(e_pt), fmt(x["rmse_ref"][k] / e_pt if e_pt else None)]
        rows.append(row + ["; ".join(sorted(hows))])
    md.append(table(["obscurance spp", "seconds", "obscurance RMSE", "PT RMSE at same time",
                     "ratio obs/PT", "obs RMSE, no emitter", "PT, no emitter", "ratio, no emitter",
                     "PT value"], rows))
    md += ["", "#### (c) Time to the PT noise at 1024 spp", ""]
    rows = [["PT time for 1024 spp", f"{t_pt1024:.2f} s", t_how]]
    for k, label in ((0, "all pixels"), (1, "no emitter")):
        target, how = targets[k]
        noise_k = [x["noise"][k] for x in ob]
        t_ob, how_ob = inverse_loglog([x["seconds"] for x in ob], noise_k, target)
        spp_ob, _ = inverse_loglog([x["spp"] for x in ob], noise_k, target)
        rows.append([f"PT noise at 1024 spp ({label})", fmt(target), how])
        rows.append([f"obscurance time to that noise vs own converged ({label})",
                     f"{t_ob:.3f} s (~{spp_ob:.0f} spp)" if t_ob and spp_ob else "n/a", how_ob])
        rows.append([f"time ratio PT / obscurances ({label})",
                     fmt(t_pt1024 / t_ob if t_ob else None), ""])
    md.append(table(["quantity", "value", "how"], rows))
    md += ["", "#### (d) Obscurance bias (floor of its total error)", ""]
    rows = []
    for k, label in ((0, "all pixels"), (1, "no emitter")):
        clean = remove_noise(bias[k], math.hypot(noise_ref[k], noise_conv[k]))
        t_x, how_x = inverse_loglog(pts_t, [y["rmse_ref"][k] for y in pt], bias[k])
        spp_x, _ = inverse_loglog([y["spp"] for y in pt], [y["rmse_ref"][k] for y in pt], bias[k])
        rows.append([label, fmt(bias[k]), fmt(clean),
                     f"{t_x:.3f} s (~{spp_x:.0f} spp), {how_x}" if t_x and spp_x else f"n/a, {how_x}"])
    md.append(table(["pixels", "RMSE(obs_a, ref_a)", "with both noises removed",
                     "PT time to reach that RMSE"], rows))
    md += ["", "#### (e) Where the bias is: converged obscurances vs PT reference, mean luminance", ""]
    ra, ca = img["ref_a"], img["conv_a"]
    gx, gy = 4, 3
    sums = [[[0.0, 0.0] for _ in range(gx)] for _ in range(gy)]
    tot = [0.0, 0.0]
    for i in range(ra.w * ra.h):
        if mask[i]:
            continue
        cx, cy = (i % ra.w) * gx // ra.w, (i // ra.w) * gy // ra.h
        lr = sum(ra.c[c][i] for c in range(3)) / 3
        lo = sum(ca.c[c][i] for c in range(3)) / 3
        sums[cy][cx][0] += lr
        sums[cy][cx][1] += lo
        tot[0] += lr
        tot[1] += lo
    rows = [[["top", "middle", "bottom"][y]] +
            [f"{100 * (s[1] / s[0] - 1):+.1f}%" if s[0] > 0 else "n/a" for s in sums[y]] for y in range(gy)]
    md.append(table(["rows \\ columns", "left", "centre-left", "centre-right", "right"], rows))
    md += ["", f"(obscurance / PT - 1 of the mean luminance (R+G+B)/3 in each cell of a {gx}x{gy} "
           f"grid, emitter pixels left out; whole image {100 * (tot[1] / tot[0] - 1):+.1f}%)", ""]
    md.append(f"Images: `{os.path.relpath(a.out, REPO)}/` (EXR + PNG of the references, the converged "
              f"obscurances and the first seed of every sweep point). Total script time "
              f"{time.time() - T0:.0f} s.")
    text = "\n".join(md)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")
    log("done")


if __name__ == "__main__":
    main()
