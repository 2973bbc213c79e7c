#!/usr/bin/env python3
"""Obscurances vs path tracing on the Cornell box at equal time.

Runs the obscura binary (``--obscura PATH``; default build/release/obscura, then
build/main/obscura) and prints markdown tables. Standard library only.

Method
------
1. PT reference. The path-tracer rate is measured with a short probe render
   (16 spp), and the reference spp is chosen so that the two reference halves
   together take about ``--ref-seconds`` (default 400 s). Two references ``ref_a``
   and ``ref_b`` are rendered with different seeds at that spp each. ``ref_a`` is
   the reference (no averaging); its own noise is
   ``noise_ref = RMSE(ref_a, ref_b) / sqrt(2)``.
2. Converged obscurances, the same way: two images ``obs_a``/``obs_b`` with
   ``--obs-rays`` rays per hit and different seeds, sized to take about
   ``--obs-conv-seconds`` together; ``noise_obs_conv = RMSE(obs_a, obs_b)/sqrt(2)``.
3. Sweep spp in {1, 2, 4, ...} for both integrators (PT up to ``--pt-max-spp``,
   obscurances up to ``--obs-max-spp``, extended by doublings while their noise is
   still above the PT noise at 1024 spp and the converged image allows it), with
   seeds different from the references. PT and obscurance points are interleaved
   so that both see the same machine load. For each point: ``seconds`` from
   ``--stats-json`` (render time, BVH build excluded), the CPU time of the process
   (user+sys, includes start-up and BVH build; less sensitive to a loaded
   machine), ``RMSE vs PT ref`` (the total error; for obscurances it includes
   their bias) and ``RMSE vs own converged`` (``ref_a`` for PT, ``obs_a`` for
   obscurances). ``noise`` is the latter with the converged image's own noise
   removed: ``sqrt(RMSE^2 - noise_conv^2)`` (independent errors add in
   quadrature); RMSE is over the "final" layer, all pixels, RGB.
4. Report
   (a) the sweep table;
   (b) equal time: for each obscurance point, the PT RMSE vs the reference
       interpolated log-log in (seconds, RMSE) at the same seconds;
   (c) PT noise at 1024 spp (measured when the sweep reaches 1024 spp, else
       extrapolated as noise ~ 1/sqrt(spp) from the largest measured point), the
       time obscurances need to reach that noise against their own converged
       image (log-log interpolation, or extrapolation along the log-log slope of
       the last three points, stated in the output), and the ratio of times;
   (d) the obscurance bias = RMSE(obs_a, ref_a), the floor of its total error
       (also with both images' noise removed), and the time at which PT's RMSE
       falls below it.

Timings come from a shared machine: compare numbers within one run; the ratios
are what count. ``--quick`` is a ~1-minute smoke run (64x48, few spp).
"""

import argparse
import datetime
import json
import math
import os
import platform
import resource
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = "builtin:cornell-box"
T0 = time.time()


def log(msg):
    print(f"[{time.time() - T0:7.1f} s] {msg}", file=sys.stderr, flush=True)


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
        self.out = args.out
        os.makedirs(self.out, exist_ok=True)

    def render(self, name, integrator, spp, seed, png=False):
        """Render one image; returns dict with seconds, cpu, rays, exr path."""
        a = self.args
        exr = os.path.join(self.out, name + ".exr")
        stats = os.path.join(self.out, name + ".json")
        cmd = [self.exe, "render", SCENE, "--integrator", integrator,
               "--spp", str(spp), "--width", str(a.width), "--height", str(a.height),
               "--seed", str(seed), "-o", exr, "--stats-json", stats]
        if integrator == "obscurance":
            cmd += ["--obs-rays", str(a.obs_rays)]
        if a.threads:
            cmd += ["--threads", str(a.threads)]
        if png:
            cmd += ["-o", os.path.join(self.out, name + ".png")]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if proc.returncode != 0:
            sys.exit(f"compare_pt.py: render failed ({proc.returncode}): {' '.join(cmd)}\n"
                     f"{proc.stderr}")
        with open(stats) as f:
            s = json.load(f)
        if s.get("dropped_samples", 0):
            log(f"warning: {name}: {s['dropped_samples']} dropped samples")
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return {"name": name, "integrator": integrator, "spp": spp, "seed": seed,
                "seconds": float(s["seconds"]), "build_seconds": float(s.get("build_seconds", 0)),
                "cpu": cpu, "rays": int(s["rays"]["total"]), "mrays_per_s": float(s["mrays_per_s"]),
                "dropped": int(s.get("dropped_samples", 0)), "exr": exr}

    def rmse(self, a, b):
        """RMSE of image a against reference b, layer "final"."""
        proc = subprocess.run([self.exe, "diff", a, b, "--json"], capture_output=True, text=True)
        if proc.returncode != 0:
            sys.exit(f"compare_pt.py: diff failed: {a} {b}\n{proc.stderr}")
        for layer in json.loads(proc.stdout):
            if layer["layer"] == "final":
                if layer.get("nonfinite", 0):
                    log(f"warning: {a}: {layer['nonfinite']} non-finite pixels")
                return float(layer["rmse"])
        sys.exit(f"compare_pt.py: no 'final' layer in diff of {a} {b}")


def remove_noise(rmse, noise):
    """sqrt(rmse^2 - noise^2), or None when the noise explains it all."""
    d = rmse * rmse - noise * noise
    return math.sqrt(d) if d > 0 else None


def loglog(xs, ys, x, tail=3):
    """Piecewise log-log interpolation of y(x); outside the range, extrapolate
    along the least-squares log-log slope of the nearest `tail` points.
    Returns (y, how) where how is 'interpolated' or 'extrapolated (slope s)'."""
    pts = sorted((a, b) for a, b in zip(xs, ys) if a and b and a > 0 and b > 0)
    if len(pts) < 2:
        return None, "n/a"
    lx = [math.log(p[0]) for p in pts]
    ly = [math.log(p[1]) for p in pts]
    t = math.log(x)
    if lx[0] <= t <= lx[-1]:
        for i in range(len(pts) - 1):
            if lx[i] <= t <= lx[i + 1]:
                f = 0.0 if lx[i + 1] == lx[i] else (t - lx[i]) / (lx[i + 1] - lx[i])
                return math.exp(ly[i] + f * (ly[i + 1] - ly[i])), "interpolated"
    sel = slice(0, tail) if t < lx[0] else slice(-tail, None)
    sx, sy = lx[sel], ly[sel]
    mx, my = sum(sx) / len(sx), sum(sy) / len(sy)
    den = sum((a - mx) ** 2 for a in sx)
    slope = sum((a - mx) * (b - my) for a, b in zip(sx, sy)) / den if den else -0.5
    return math.exp(my + slope * (t - mx)), f"extrapolated (log-log slope {slope:.2f})"


def inverse_loglog(xs, ys, y, tail=3):
    """x at which the (decreasing) y(x) reaches y: interpolate along the sweep
    order, else extrapolate along the log-log slope of the last `tail` points."""
    pts = [(a, b) for a, b in zip(xs, ys) if a and b and a > 0 and b > 0]
    if len(pts) < 2:
        return None, "n/a"
    ly_t = math.log(y)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if min(y0, y1) <= y <= max(y0, y1) and y0 != y1:
            f = (ly_t - math.log(y0)) / (math.log(y1) - math.log(y0))
            return math.exp(math.log(x0) + f * (math.log(x1) - math.log(x0))), "interpolated"
    sel = pts[-tail:] if y < pts[-1][1] else pts[:tail]
    sx = [math.log(p[0]) for p in sel]
    sy = [math.log(p[1]) for p in sel]
    mx, my = sum(sx) / len(sx), sum(sy) / len(sy)
    den = sum((a - mx) ** 2 for a in sx)
    slope = sum((a - mx) * (b - my) for a, b in zip(sx, sy)) / den if den else 0.0
    if slope >= 0:
        return None, f"not reached (log-log slope {slope:.2f})"
    return math.exp(mx + (ly_t - my) / slope), f"extrapolated (log-log slope {slope:.2f})"


def fmt(x, digits=4):
    if x is None:
        return "n/a"
    if isinstance(x, int):
        return str(x)
    if x == 0:
        return "0"
    if abs(x) >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def table(head, rows):
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def machine():
    model = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return f"{os.cpu_count()} cores (nproc), {model}, load average at start {load}"


def commit():
    def git(*a):
        r = subprocess.run(["git", "-C", REPO] + list(a), capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else ""
    head = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return head + (" (working tree has uncommitted changes)" if dirty else "")


def powers(lo, hi):
    out, n = [], lo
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
    p.add_argument("--ref-seconds", type=float, default=400,
                   help="target time of both PT reference halves together (default 400)")
    p.add_argument("--ref-spp", type=int, default=0, help="spp of each PT reference half (overrides --ref-seconds)")
    p.add_argument("--obs-conv-seconds", type=float, default=100,
                   help="target time of both converged obscurance images together (default 100)")
    p.add_argument("--obs-conv-spp", type=int, default=0, help="spp of each converged obscurance image")
    p.add_argument("--pt-max-spp", type=int, default=1024)
    p.add_argument("--obs-max-spp", type=int, default=256)
    p.add_argument("--probe-spp", type=int, default=16)
    p.add_argument("--out", default=os.path.join(REPO, "bench", "out", "compare_pt"),
                   help="folder for images and stats (default bench/out/compare_pt, gitignored)")
    p.add_argument("--markdown", help="also write the markdown report to this file")
    p.add_argument("--quick", action="store_true", help="~1-minute smoke run: 64x48, few spp")
    a = p.parse_args()
    if a.quick:
        a.width, a.height = 64, 48
        a.ref_seconds, a.obs_conv_seconds = 16, 8
        a.pt_max_spp, a.obs_max_spp, a.probe_spp = 64, 32, 4
        if a.out == p.get_default("out"):
            a.out += "-quick"

    r = Runner(a)
    date = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    mach, rev = machine(), commit()
    log(f"obscura: {r.exe}; output in {a.out}")

    # Rates, to size the converged images.
    pt_probe = r.render("probe_pt", "pathtrace", a.probe_spp, 9001)
    ob_probe = r.render("probe_obs", "obscurance", a.probe_spp, 9002)
    pt_rate = a.probe_spp / max(pt_probe["seconds"], 1e-6)
    ob_rate = a.probe_spp / max(ob_probe["seconds"], 1e-6)
    log(f"probe rates: PT {pt_rate:.1f} spp/s, obscurance {ob_rate:.1f} spp/s")
    ref_spp = a.ref_spp or max(64, int(pt_rate * a.ref_seconds / 2) // 64 * 64)
    conv_spp = a.obs_conv_spp or max(64, int(ob_rate * a.obs_conv_seconds / 2) // 64 * 64)

    # 1. PT reference halves.
    log(f"PT reference: 2 x {ref_spp} spp (~{2 * ref_spp / pt_rate:.0f} s)")
    ref_a = r.render("ref_pt_a", "pathtrace", ref_spp, 1001, png=True)
    ref_b = r.render("ref_pt_b", "pathtrace", ref_spp, 1002, png=True)
    rmse_ref_ab = r.rmse(ref_a["exr"], ref_b["exr"])
    noise_ref = rmse_ref_ab / math.sqrt(2)

    # 2. Converged obscurances.
    log(f"converged obscurances: 2 x {conv_spp} spp x {a.obs_rays} rays")
    conv_a = r.render("conv_obs_a", "obscurance", conv_spp, 2001, png=True)
    conv_b = r.render("conv_obs_b", "obscurance", conv_spp, 2002, png=True)
    rmse_conv_ab = r.rmse(conv_a["exr"], conv_b["exr"])
    noise_conv = rmse_conv_ab / math.sqrt(2)

    # 3. Interleaved sweep.
    def point(integrator, spp, seed):
        tag = "pt" if integrator == "pathtrace" else "obs"
        res = r.render(f"sweep_{tag}_{spp:05d}", integrator, spp, seed, png=True)
        res["rmse_ref"] = r.rmse(res["exr"], ref_a["exr"])
        if integrator == "pathtrace":
            res["rmse_own"], res["noise"] = res["rmse_ref"], remove_noise(res["rmse_ref"], noise_ref)
        else:
            res["rmse_own"] = r.rmse(res["exr"], conv_a["exr"])
            res["noise"] = remove_noise(res["rmse_own"], noise_conv)
        log(f"{integrator:10s} {spp:5d} spp: {res['seconds']:.3f} s, RMSE vs ref {res['rmse_ref']:.5f}, "
            f"noise {fmt(res['noise'])}")
        return res

    pt, ob = [], []
    pt_list, ob_list = powers(1, a.pt_max_spp), powers(1, a.obs_max_spp)
    for i, spp in enumerate(sorted(set(pt_list) | set(ob_list))):
        if spp in pt_list:
            pt.append(point("pathtrace", spp, 101 + i))
        if spp in ob_list:
            ob.append(point("obscurance", spp, 201 + i))

    # PT noise at 1024 spp.
    big = max((x for x in pt if x["noise"]), key=lambda x: x["spp"])
    pt1024 = next((x for x in pt if x["spp"] == 1024), None)
    if pt1024 and pt1024["noise"]:
        target, target_how, t_pt1024 = pt1024["noise"], "measured at 1024 spp", pt1024["seconds"]
    else:
        target = big["noise"] * math.sqrt(big["spp"] / 1024)
        t_pt1024 = big["seconds"] * 1024 / big["spp"]
        target_how = (f"extrapolated from {big['spp']} spp as noise ~ 1/sqrt(spp); "
                      f"time extrapolated linearly in spp")

    # Extend the obscurance sweep while its noise is above the target and the
    # converged image is still at least 2x the spp.
    i = len(ob_list) + len(pt_list)
    while ob[-1]["noise"] and ob[-1]["noise"] > target and ob[-1]["spp"] * 4 <= conv_spp:
        i += 1
        ob.append(point("obscurance", ob[-1]["spp"] * 2, 201 + i))

    # ---- Report ------------------------------------------------------------
    md = []
    md.append(f"### Run of {date}, commit {rev}")
    md.append("")
    md.append(f"- Machine: {mach}")
    md.append(f"- Binary: `{os.path.relpath(r.exe, REPO)}`; scene `{SCENE}`, {a.width}x{a.height}, "
              f"obscurances with {a.obs_rays} rays per hit, default sampler (halton) and settings, "
              f"threads {'default (all cores)' if not a.threads else a.threads}"
              + (", **--quick smoke run**" if a.quick else ""))
    md.append(f"- PT reference: 2 x {ref_spp} spp (seeds 1001/1002), {ref_a['seconds']:.1f} s + "
              f"{ref_b['seconds']:.1f} s; RMSE(ref_a, ref_b) = {fmt(rmse_ref_ab)}, "
              f"noise_ref = {fmt(noise_ref)} (ref_a is the reference)")
    md.append(f"- Converged obscurances: 2 x {conv_spp} spp (seeds 2001/2002), {conv_a['seconds']:.1f} s + "
              f"{conv_b['seconds']:.1f} s; RMSE(obs_a, obs_b) = {fmt(rmse_conv_ab)}, "
              f"noise_conv = {fmt(noise_conv)}")
    md.append(f"- Seconds: render time from `--stats-json` (BVH build excluded); cpu s: user+sys of "
              f"the process. Shared machine: compare within this run.")
    md.append("")
    md.append("#### (a) Sweep")
    md.append("")
    rows = []
    for x in sorted(pt + ob, key=lambda x: (x["integrator"] != "pathtrace", x["spp"])):
        rows.append(["PT" if x["integrator"] == "pathtrace" else "obscurance", x["spp"],
                     f"{x['seconds']:.3f}", f"{x['cpu']:.2f}", f"{x['mrays_per_s']:.2f}",
                     fmt(x["rmse_ref"]), fmt(x["rmse_own"]), fmt(x["noise"])])
    md.append(table(["integrator", "spp", "seconds", "cpu s", "Mrays/s", "RMSE vs PT ref",
                     "RMSE vs own converged", "noise"], rows))
    md.append("")
    md.append("noise = sqrt(RMSE vs own converged^2 - noise of that converged image^2); "
              "for PT the own converged image is the PT reference.")
    md.append("")

    md.append("#### (b) Equal time: total error vs the PT reference")
    md.append("")
    pts_t, pts_e = [x["seconds"] for x in pt], [x["rmse_ref"] for x in pt]
    rows = []
    for x in ob:
        e_pt, how = loglog(pts_t, pts_e, x["seconds"])
        rows.append([x["spp"], f"{x['seconds']:.3f}", fmt(x["rmse_ref"]), fmt(e_pt),
                     fmt(x["rmse_ref"] / e_pt if e_pt else None), how])
    md.append(table(["obscurance spp", "seconds", "obscurance RMSE", "PT RMSE at same time",
                     "ratio obs/PT", "PT value"], rows))
    md.append("")

    md.append("#### (c) Time to PT-1024 noise")
    md.append("")
    t_ob, how_ob = inverse_loglog([x["seconds"] for x in ob], [x["noise"] for x in ob], target)
    spp_ob, _ = inverse_loglog([x["spp"] for x in ob], [x["noise"] for x in ob], target)
    rows = [["PT noise at 1024 spp", fmt(target), target_how],
            ["PT time for 1024 spp", f"{t_pt1024:.2f} s", "measured" if pt1024 else "extrapolated"],
            ["obscurance time to the same noise (vs own converged)",
             f"{t_ob:.3f} s (~{spp_ob:.0f} spp)" if t_ob else "n/a", how_ob],
            ["time ratio PT / obscurances", fmt(t_pt1024 / t_ob if t_ob else None), ""]]
    md.append(table(["quantity", "value", "how"], rows))
    md.append("")

    md.append("#### (d) Obscurance bias (floor of its total error)")
    md.append("")
    bias = r.rmse(conv_a["exr"], ref_a["exr"])
    bias_clean = remove_noise(bias, math.hypot(noise_ref, noise_conv))
    t_cross, how_cross = inverse_loglog(pts_t, pts_e, bias)
    spp_cross, _ = inverse_loglog([x["spp"] for x in pt], pts_e, bias)
    rows = [["RMSE(obs_a, ref_a)", fmt(bias), f"converged obscurances ({conv_spp} spp) vs PT reference"],
            ["bias with both noises removed", fmt(bias_clean),
             "sqrt(RMSE^2 - noise_ref^2 - noise_conv^2)"],
            ["PT time to reach that RMSE",
             f"{t_cross:.3f} s (~{spp_cross:.0f} spp)" if t_cross else "n/a", how_cross]]
    md.append(table(["quantity", "value", "note"], rows))
    md.append("")
    md.append(f"Images: `{os.path.relpath(a.out, REPO)}/` (EXR + PNG for references, converged "
              f"obscurances and every sweep point). Total script time {time.time() - T0:.0f} s.")
    text = "\n".join(md)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")
    log("done")


if __name__ == "__main__":
    main()
