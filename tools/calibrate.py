#!/usr/bin/env python3
"""Calibrates plumb compare's default thresholds (docs/VERDICTS.md "Verdicts fail closed").

Run outside CI (about 25 minutes on 2 shared, busy cores at the default size, 192 wide):

    tools/calibrate.py [--size W|WxH] [--out docs/CALIBRATION.md] [--build build/release]
                       [--work DIR] [--jobs N] [--reuse]

What it measures, on whatever GL plumb finds (llvmpipe in CI):
  1. every reference program (--shader) x bundled scene x profile x texture format through
     `plumb check --no-path` at the stated size (ssaa 4, the default): the per-region figures of
     `interior`, `all` and every `object:N` (rell1, pixelError percentiles, coverage share,
     nonFinite, relmse, failed share), and the failed share at a grid of candidate tolerances
     (`plumb compare DIR/raster.exr DIR/reference.exr --tolerance T` on the kept EXRs, only
     where some judged pixel's error exceeds T: below that the share is the one already known);
  2. the defaults, per texture format, from the correct programs' worst figures with a margin and
     a floor for what a GPU adds (see choose());
  3. every surface mutation of the catalogue (`plumb check --list-mutations`) on its own scene,
     both formats, through `plumb check --plant ID [--variant V]` held to those defaults, and
     its visibility: all.rell1 of its raster image against the correct program's
     (`plumb compare mutated/raster.exr correct/raster.exr`).
It writes the method, the machine, the tables and the chosen values to --out, and prints the
constants to put into compareDefaults (src/compare/comparison.cpp). Python standard library only.
"""

import argparse
import concurrent.futures
import datetime
import json
import math
import os
import shutil
import subprocess
import sys
import time

SHADERS = ["unlit-texture", "phong-normalmap", "skybox", "mirror", "pbr-direct", "pbr-ibl"]
SCENES = [
    "scenes/default/default.json",
    "scenes/metal_rough_spheres.json",
    "scenes/normal_map_plane.json",
    "scenes/sphere_grid.json",
    "scenes/diagnose/materials.json",
    "scenes/diagnose/lights.json",
    "scenes/diagnose/tangent.json",
]
PROFILES = ["learnopengl", "gltf"]
FORMATS = ["float", "native"]
# Candidate per-pixel tolerances (pixelError = max over RGB of |t - r| / (r + 0.01)).
TOLERANCES = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3]
# A mutation is visible when its raster image differs from the correct one's by more than this
# relative L1 over all pixels.
VISIBLE = 0.005
# The margin over the worst correct program's figure.
MARGIN = 3.0
# What a GPU adds to llvmpipe's figures is not measured here (no GPU took part). The estimate
# (docs/CALIBRATION.md, "What a GPU adds"): GPUs filter every texture, float or 8-bit, with
# 8-bit sub-texel weights (CUDA C Programming Guide, "Texture Fetching": 9-bit fixed point, 8
# bits of fraction); llvmpipe does so only on its native (8-bit) path and filters float textures
# in fp32, which is why its float figures are near 1e-5. So a GPU's float path is taken to be as
# noisy as llvmpipe's native path: the native cases' worst figures are the GPU estimate, a floor
# of both formats' values (without margin: the native path also carries llvmpipe's own 8-bit
# sRGB decode, which GPUs do at higher precision).
# No share is judged finer than this: a couple of pixels of the smallest objects at 256 wide.
MIN_FAILED = 0.002
# The coverage share's floor: llvmpipe against Embree disagrees on about 0.3% of the silhouette
# pixels (edge sub-samples within a sub-pixel snapping step); a GPU snaps with its own rounding.
MIN_COVERAGE = 0.002


def nice_ceil(x):
    """The smallest 1, 1.5, 2, 3, 5 or 7 x 10^k at or above x (x > 0): a round constant that
    adds at most half again to the margin."""
    if x <= 0:
        return 0.0
    e = math.floor(math.log10(x))
    for m in (1, 1.5, 2, 3, 5, 7, 10):
        v = m * 10.0 ** e
        if v >= x * (1 - 1e-12):
            return float("%.3g" % v)
    return float("%.3g" % (10.0 ** (e + 1)))


def fmt(v, digits=3):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    if v == 0:
        return "0"
    if math.isinf(v):
        return "inf"
    return "%.*g" % (digits, v)


class Runner:
    def __init__(self, plumb, root, quiet=False):
        self.plumb, self.root, self.quiet = plumb, root, quiet
        self.log = []

    def run(self, args, timeout=900, quiet=True):
        cmd = [self.plumb] + (["-q"] if quiet else []) + args
        t0 = time.time()
        p = subprocess.run(cmd, cwd=self.root, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, timeout=timeout)
        dt = time.time() - t0
        self.log.append((" ".join(cmd), p.returncode, dt))
        return p.returncode, p.stdout, p.stderr, dt


def scene_size(root, scene, size):
    """(width, height) at the stated size: W keeps the scene's aspect, WxH is taken as is."""
    if "x" in size:
        w, h = size.split("x")
        return int(w), int(h)
    w = int(size)
    with open(os.path.join(root, scene)) as f:
        image = json.load(f).get("image", {})
    sw, sh = image.get("width", 512), image.get("height", 512)
    return w, max(8, int(round(w * sh / sw)))


def judged_regions(j):
    """interior and every object:N of a compare JSON (what the defaults judge, with `all`);
    `all` alone where the reference shows no geometry (the skybox: environmentOnly)."""
    if j.get("environmentOnly"):
        return ["all"]
    return ["interior"] + sorted((r for r in j["regions"] if r.startswith("object:")),
                                 key=lambda r: int(r.split(":")[1]))


def num(v):
    if v is None:
        return None
    if v == "inf":
        return math.inf
    return float(v)


def region_figures(j, name):
    r = j["regions"].get(name)
    if r is None:
        return None
    pe = r.get("pixelError") or {}
    n = r["pixels"]
    return {
        "pixels": n,
        "referencePixels": r.get("referencePixels"),
        "rell1": num(r.get("rell1")),
        "relmse": num(r.get("relmse")),
        "p50": num(pe.get("p50")), "p90": num(pe.get("p90")), "p99": num(pe.get("p99")),
        "p999": num(pe.get("p999")), "max": num(pe.get("max")),
        "nonFinite": r.get("nonFinite", 0),
        "coverageFailed": r.get("coverageFailed", 0),
        "coverage": (r.get("coverageFailed", 0) / n) if n else None,
        "nonFiniteShare": (r.get("nonFinite", 0) / n) if n else None,
        "failed": num(r.get("failed")),
    }


def case_figures(j):
    out = {"all": region_figures(j, "all"), "silhouette": region_figures(j, "silhouette"),
           "regions": {}}
    for name in judged_regions(j):
        out["regions"][name] = region_figures(j, name)
    out["gl"] = j.get("settings", {}).get("test", {}).get("gl", "")
    out["tolerance"] = j.get("tolerance")
    out["verdict"] = j.get("verdict")
    out["reasons"] = j.get("reasons", [])
    out["width"], out["height"] = j.get("width"), j.get("height")
    return out


def failed_at(case, t, runner, work, reuse):
    """Failed share per judged region at tolerance t: from the check run when no judged pixel's
    error exceeds t (then only nonFinite and coverage failures count, as in the run), else from
    `plumb compare --tolerance t` on the kept EXRs."""
    fig = case["figures"]
    run_t = fig["tolerance"]
    regions = fig["regions"]
    known = t == run_t or all(r["max"] is None or (r["max"] <= t and r["max"] <= run_t)
                              for r in regions.values() if r)
    if known:
        return {name: r["failed"] for name, r in regions.items() if r}, False
    d = case["dir"]
    jpath = "%s.tol%g.json" % (d, t)
    if not (reuse and os.path.exists(jpath)):
        tmp = "%s.tol%g.report" % (d, t)
        shutil.rmtree(tmp, ignore_errors=True)
        code, _, err, _ = runner.run(["compare", d + "/raster.exr", d + "/reference.exr",
                                      "-o", tmp, "--tolerance", "%g" % t, "--json", jpath,
                                      "--quiet"])
        shutil.rmtree(tmp, ignore_errors=True)
        if code not in (0, 1):
            raise RuntimeError("compare at tolerance %g failed: %s" % (t, err.strip()))
    with open(jpath) as f:
        j = json.load(f)
    return {name: num(j["regions"][name]["failed"]) for name in judged_regions(j)}, True


def run_check(runner, work, key, args, reuse, quiet=True):
    d = os.path.join(work, key)
    jpath = d + ".json"
    meta = d + ".run.json"
    m = None
    if reuse and os.path.exists(jpath) and os.path.exists(meta):
        with open(meta) as f:
            m = json.load(f)
    if m is not None and m.get("args") == args:  # the same run (thresholds included)
        with open(jpath) as f:
            j = json.load(f)
        return {"dir": d, "code": m["code"], "seconds": m["seconds"], "stderr": m["stderr"],
                "figures": case_figures(j), "json": j, "reused": True}
    shutil.rmtree(d, ignore_errors=True)
    if os.path.exists(jpath):
        os.remove(jpath)
    os.makedirs(os.path.dirname(d), exist_ok=True)
    code, _, err, dt = runner.run(["check"] + args + ["-o", d, "--json", jpath], quiet=quiet)
    with open(meta, "w") as f:
        json.dump({"code": code, "seconds": dt, "stderr": err[-20000:], "args": args}, f)
    if code not in (0, 1):
        return {"dir": d, "code": code, "seconds": dt, "stderr": err, "figures": None,
                "json": None}
    with open(jpath) as f:
        j = json.load(f)
    return {"dir": d, "code": code, "seconds": dt, "stderr": err, "figures": case_figures(j),
            "json": j}


def worst(values):
    vals = [v for v in values if v is not None and not math.isnan(v)]
    return max(vals) if vals else 0.0


def worst_figures(cases, fmt_name):
    """The worst figures of a format's included correct cases over interior and every object
    (coverage: `all` and every object), each with where it was seen."""
    rows = [c for c in cases if c["format"] == fmt_name and c["included"]]

    def worst_of(getter, with_all=False):
        best = (0.0, None)
        for c in rows:
            regions = list(c["figures"]["regions"].items())
            if with_all:
                regions = [("all", c["figures"]["all"])] + [x for x in regions
                                                           if x[0] != "interior"]
            for name, r in regions:
                v = getter(c, name, r) if r else None
                if v is not None and not math.isnan(v) and v > best[0]:
                    best = (v, "%s %s %s %s" % (c["shader"], short(c["scene"]), c["profile"],
                                                name))
        return best

    w = {"cases": len(rows),
         "p99": worst_of(lambda c, n, r: r["p99"]),
         "p999": worst_of(lambda c, n, r: r["p999"]),
         "rell1": worst_of(lambda c, n, r: r["rell1"]),
         "coverage": worst_of(lambda c, n, r: r["coverage"], with_all=True),
         "nonFinite": worst(c["figures"]["all"]["nonFinite"] for c in rows),
         "failedAt": {}}
    for t in TOLERANCES:
        w["failedAt"][str(t)] = worst_of(lambda c, n, r: c["failedAt"][str(t)].get(n))
    return w


def choose(cases):
    """The defaults of both texture formats. Per format, from its own worst correct figures
    (margin MARGIN) and the GPU estimate (the native format's worst figures, see above):
      tolerance T = the smallest candidate >= max(MARGIN x worst p99 of e, GPU p99);
      failed F = nice_ceil(max(MARGIN x worst failed share at T, GPU failed share at T,
                               MIN_FAILED));
      rell1 R = nice_ceil(max(MARGIN x worst rell1, GPU rell1));
      coverage C = nice_ceil(max(MARGIN x worst coverage share of either format,
                                 MIN_COVERAGE)), one value for both.
    Each value says which term set it."""
    worsts = {f: worst_figures(cases, f) for f in FORMATS}
    gpu = worsts["native"]
    cov = max(worsts[f]["coverage"][0] for f in FORMATS)
    cov_at = max((worsts[f]["coverage"] for f in FORMATS), key=lambda x: x[0])[1]
    chosen = {}
    for f in FORMATS:
        w = worsts[f]

        def pick(own, est, minimum=0.0):
            terms = [(MARGIN * own, "%gx the worst" % MARGIN), (est, "GPU estimate"),
                     (minimum, "minimum")]
            v, why = max(terms, key=lambda x: x[0])
            return v, why

        need, t_why = pick(w["p99"][0], gpu["p99"][0])
        T = next((t for t in TOLERANCES if t >= need * (1 - 1e-12)), None)
        if T is None:
            T, t_why = TOLERANCES[-1], t_why + " (past the grid: its largest)"
        fv, f_why = pick(w["failedAt"][str(T)][0], gpu["failedAt"][str(T)][0], MIN_FAILED)
        rv, r_why = pick(w["rell1"][0], gpu["rell1"][0])
        cv, c_why = max((MARGIN * cov, "%gx the worst" % MARGIN), (MIN_COVERAGE, "minimum"),
                        key=lambda x: x[0])
        chosen[f] = {
            "tolerance": T, "failed": nice_ceil(fv), "rell1": nice_ceil(rv),
            "coverage": nice_ceil(cv),
            "why": {"tolerance": t_why, "failed": f_why, "rell1": r_why, "coverage": c_why},
            "worst": {"p99": w["p99"], "p999": w["p999"], "failed": w["failedAt"][str(T)],
                      "rell1": w["rell1"], "coverage": (cov, cov_at),
                      "nonFinite": w["nonFinite"]},
            "gpu": {"p99": gpu["p99"][0], "failed": gpu["failedAt"][str(T)][0],
                    "rell1": gpu["rell1"][0]},
            "cases": w["cases"],
        }
    return chosen


def verdict_at(c, ch):
    """The verdict of a correct case under chosen values `ch`, exactly, from its figures (rell1,
    coverage and nonFinite do not depend on the tolerance; the failed share at ch's tolerance
    is in failedAt): "pass", or the first reason it fails."""
    fg = c["figures"]
    if fg is None:
        return "not judged"
    if fg["all"]["nonFinite"]:
        return "fail: all.nonFinite"
    if fg["all"]["coverage"] > ch["coverage"]:
        return "fail: all.coverage %s" % fmt(fg["all"]["coverage"])
    shares = c.get("failedAt", {}).get(str(ch["tolerance"]), {})
    for name, r in fg["regions"].items():
        if not r or not r["pixels"]:
            return "cannot judge: %s empty" % name
        if name != "interior" and r["coverage"] > ch["coverage"]:
            return "fail: %s.coverage %s" % (name, fmt(r["coverage"]))
        if shares.get(name) is not None and shares[name] > ch["failed"]:
            return "fail: %s.failed %s" % (name, fmt(shares[name]))
        if r["rell1"] is not None and r["rell1"] > ch["rell1"]:
            return "fail: %s.rell1 %s" % (name, fmt(r["rell1"]))
    return "pass"


def thresholds_of(ch):
    return ["all.nonFinite=0", "all.coverage=%g" % ch["coverage"],
            "object:*.coverage=%g" % ch["coverage"], "interior.failed=%g" % ch["failed"],
            "object:*.failed=%g" % ch["failed"], "interior.rell1=%g" % ch["rell1"],
            "object:*.rell1=%g" % ch["rell1"]]


def worst_object(regions, key):
    best = (None, None)
    for name, r in regions.items():
        if not name.startswith("object:") or not r or r.get(key) is None:
            continue
        if best[0] is None or r[key] > best[0]:
            best = (r[key], name.split(":")[1])
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", default="192",
                    help="W (height from each scene's aspect) or WxH; default 192")
    ap.add_argument("--out", default="docs/CALIBRATION.md")
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--work", default=None, help="working folder (default BUILD/calibrate)")
    ap.add_argument("--jobs", type=int, default=2, help="plumb runs at once (default 2)")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse the figures a previous run left in the working folder")
    ap.add_argument("--shaders", help="only these programs (comma-separated; a partial run, "
                    "to try the tool: its choice is then not the calibration)")
    ap.add_argument("--scenes", help="only these scenes (comma-separated, as listed in SCENES)")
    ap.add_argument("--mutations", help="only these mutation ids (comma-separated)")
    args = ap.parse_args()
    global SHADERS, SCENES
    if args.shaders:
        SHADERS = args.shaders.split(",")
    if args.scenes:
        SCENES = args.scenes.split(",")

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    build = os.path.join(root, args.build) if not os.path.isabs(args.build) else args.build
    plumb = os.path.join(build, "plumb")
    if not os.access(plumb, os.X_OK):
        sys.exit("calibrate: no plumb at %s (build it first)" % plumb)
    work = args.work or os.path.join(build, "calibrate")
    work = os.path.abspath(work)
    os.makedirs(work, exist_ok=True)
    # A copy of the binary: a rebuild during the run (the tree is shared) must not change it.
    snapshot = os.path.join(work, "plumb")
    shutil.copy2(plumb, snapshot)
    runner = Runner(snapshot, root)
    started = time.time()
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs))

    def progress(msg):
        print("[%5.0f s] %s" % (time.time() - started, msg), flush=True)

    # ---- 1. The correct programs --------------------------------------------------------------
    jobs = []
    for fmt_name in FORMATS:
        for profile in PROFILES:
            for scene in SCENES:
                w, h = scene_size(root, scene, args.size)
                for shader in SHADERS:
                    key = "correct/%s/%s/%s/%s" % (fmt_name, profile, shader,
                                                   scene.replace("/", "_")[:-5])
                    cargs = [scene, "--no-path", "--shader", shader, "--profile", profile,
                             "--texture-format", fmt_name, "--width", str(w), "--height",
                             str(h), "--tolerance", "%g" % TOLERANCES[-1]]
                    case = {"kind": "correct", "shader": shader, "scene": scene,
                            "profile": profile, "format": fmt_name, "width": w, "height": h,
                            "key": key}
                    jobs.append((case, pool.submit(run_check, runner, work, key, cargs,
                                                   args.reuse)))
    cases = []
    for i, (case, fut) in enumerate(jobs):
        r = fut.result()
        case.update(r)
        cases.append(case)
        if i % 12 == 11 or i == len(jobs) - 1:
            progress("correct programs: %d / %d" % (i + 1, len(jobs)))
    for c in cases:
        # The skybox program draws the environment only: plumb check renders its reference with
        # `--no-objects` and the defaults judge every pixel (`all`, the JSON's environmentOnly).
        c["included"] = c["figures"] is not None
        if c["figures"] is None:
            c["excludedWhy"] = "plumb check exit %d: %s" % (c["code"], c["stderr"].strip()[-300:])

    # ---- 2. Failed share at the candidate tolerances ------------------------------------------
    reruns = 0
    futs = []
    for c in cases:
        if not c["included"]:
            continue
        for t in TOLERANCES:
            futs.append((c, t, pool.submit(failed_at, c, t, runner, work, args.reuse)))
    for c, t, fut in futs:
        shares, rerun = fut.result()
        c.setdefault("failedAt", {})[str(t)] = shares
        reruns += rerun
    progress("tolerance grid: %d compare re-runs" % reruns)

    # ---- 3. The defaults ----------------------------------------------------------------------
    chosen = choose(cases)
    for c in cases:
        c["atChosen"] = verdict_at(c, chosen[c["format"]]) if c["included"] else "left out"

    # ---- 4. The mutations, held to the chosen defaults ----------------------------------------
    code, out, err, _ = runner.run(["check", "--list-mutations"])
    if code != 0:
        sys.exit("calibrate: plumb check --list-mutations failed: " + err)
    muts = []
    for line in out.splitlines():
        f = line.split("\t")
        if len(f) < 6 or f[4] != "surface":
            continue
        if args.mutations and f[0] not in args.mutations.split(","):
            continue
        if f[3] not in SCENES:
            continue
        muts.append({"id": f[0], "variant": "" if f[1] == "-" else f[1], "shader": f[2],
                     "scene": f[3], "encoding": f[5]})
    skipped_precompute = [line.split("\t")[0] for line in out.splitlines()
                          if line.split("\t")[4:5] == ["precompute"]]
    correct_by = {(c["shader"], c["scene"], c["profile"], c["format"]): c for c in cases}
    mjobs = []
    for fmt_name in FORMATS:
        ch = chosen[fmt_name]
        for m in muts:
            w, h = scene_size(root, m["scene"], args.size)
            tag = m["id"] + ("-" + m["variant"] if m["variant"] else "")
            key = "mutation/%s/%s" % (fmt_name, tag)
            cargs = [m["scene"], "--no-path", "--plant", m["id"], "--texture-format", fmt_name,
                     "--width", str(w), "--height", str(h), "--tolerance",
                     "%g" % ch["tolerance"]]
            if m["variant"]:
                cargs += ["--variant", m["variant"]]
            for t in thresholds_of(ch):
                cargs += ["--threshold", t]
            case = {"kind": "mutation", "id": m["id"], "variant": m["variant"],
                    "shader": m["shader"], "scene": m["scene"], "format": fmt_name,
                    "encoding": m["encoding"], "key": key, "width": w, "height": h}
            # Not quiet: plumb check then says which inputs the reference left out.
            mjobs.append((case, pool.submit(run_check, runner, work, key, cargs, args.reuse,
                                            False)))
    mcases = []
    for i, (case, fut) in enumerate(mjobs):
        case.update(fut.result())
        mcases.append(case)
        if i % 10 == 9 or i == len(mjobs) - 1:
            progress("mutations: %d / %d" % (i + 1, len(mjobs)))

    def visibility(mc):
        with open(os.path.join(root, mc["scene"])) as f:
            profile = json.load(f).get("profile", "learnopengl")
        c = correct_by.get((mc["shader"], mc["scene"], profile, mc["format"]))
        if c is None or c["figures"] is None or mc["figures"] is None:
            return None
        jpath = mc["dir"] + ".visibility.json"
        if not (args.reuse and os.path.exists(jpath)):
            tmp = mc["dir"] + ".visibility.report"
            shutil.rmtree(tmp, ignore_errors=True)
            code, _, err, _ = runner.run(["compare", mc["dir"] + "/raster.exr",
                                          c["dir"] + "/raster.exr", "-o", tmp, "--json",
                                          jpath, "--quiet"])
            shutil.rmtree(tmp, ignore_errors=True)
            if code not in (0, 1):
                return None
        with open(jpath) as f:
            return num(json.load(f)["regions"]["all"]["rell1"])

    vis = [pool.submit(visibility, mc) for mc in mcases]
    for mc, fut in zip(mcases, vis):
        mc["visibility"] = fut.result()
    progress("visibility: done")
    pool.shutdown()
    elapsed = time.time() - started

    # ---- 5. Report ----------------------------------------------------------------------------
    for c in cases + mcases:
        c.pop("json", None)
    with open(os.path.join(work, "calibration.json"), "w") as f:
        json.dump({"cases": cases, "mutations": mcases, "chosen": chosen}, f, indent=1,
                  default=str)
    gl = next((c["figures"]["gl"] for c in cases if c["figures"]), "")
    md = write_markdown(args, cases, mcases, chosen, gl, elapsed, reruns, skipped_precompute,
                        runner)
    out_path = os.path.join(root, args.out) if not os.path.isabs(args.out) else args.out
    with open(out_path, "w") as f:
        f.write(md)
    print()
    print("Constants for compareDefaults (src/compare/comparison.cpp):")
    print(constants_block(chosen))
    print()
    bad = [c for c in cases if c["included"] and c["atChosen"] != "pass"]
    vis_pass = [m for m in mcases if m["visibility"] is not None and m["visibility"] > VISIBLE
                and m["code"] == 0]
    print("correct programs (included) not passing the chosen values: %d" % len(bad))
    print("visible mutations passing the chosen defaults: %d" % len(vis_pass))
    print("wrote %s (%.0f s)" % (out_path, elapsed))


def constants_block(chosen):
    f, n = chosen["float"], chosen["native"]
    return ("constexpr double kFloatTolerance = %g, kNativeTolerance = %g;\n"
            "constexpr double kCoverageShare = %g;\n"
            "constexpr double kFloatFailedShare = %g, kNativeFailedShare = %g;\n"
            "constexpr double kFloatRell1 = %g, kNativeRell1 = %g;"
            % (f["tolerance"], n["tolerance"], f["coverage"], f["failed"], n["failed"],
               f["rell1"], n["rell1"]))


def write_markdown(args, cases, mcases, chosen, gl, elapsed, reruns, skipped_precompute,
                   runner):
    L = []
    A = L.append
    size_words = ("%s pixels wide, the height from each scene's aspect" % args.size
                  if "x" not in args.size else args.size)
    A("# Calibration of plumb compare's default thresholds")
    A("")
    A("Generated by `tools/calibrate.py --size %s` on %s (%.0f minutes, %d plumb runs, %d "
      "of them compare re-runs at other tolerances). Do not edit by hand: rerun the tool."
      % (args.size, datetime.date.today().isoformat(), elapsed / 60, len(runner.log), reruns))
    A("")
    A("```")
    A("tools/calibrate.py --size %s --out %s --build %s" % (args.size, args.out, args.build))
    A("```")
    A("")
    A("## Machine")
    A("")
    A("`%s` (the `plumb/gl` metadata of the raster EXRs), %d CPU cores shared with other "
      "builds; images %s, ssaa 4 (plumb check's default)." % (gl, os.cpu_count() or 0,
                                                               size_words))
    A("")
    A("## Method")
    A("")
    A("1. **Correct programs.** Every reference program (`--shader`) x bundled scene x profile "
      "(learnopengl, gltf) x texture format (float, native) through `plumb check --no-path` "
      "(the raster image against `raster-equivalent` at the same sub-samples). Figures per "
      "region (regions.h): `interior`, `all` and every `object:N` (interior pixels of that "
      "object): `rell1` = sum|t - r| / sum|r|, the per-pixel error e = max over RGB of "
      "|t - r| / (r + 0.01) and its percentiles, the coverage share (pixels whose covered "
      "sub-sample counts differ / region pixels), nonFinite, relmse.")
    A("2. **Tolerance grid.** The failed share (pixels with e > T, or nonFinite, or coverage "
      "failed, / region pixels) at T in %s: `plumb compare DIR/raster.exr DIR/reference.exr "
      "--tolerance T` on the EXRs check kept, run only where some judged pixel has e > T "
      "(elsewhere the share is the run's, exactly)." % ", ".join("%g" % t for t in TOLERANCES))
    A("3. **Choice, per texture format**, from its worst correct figure over every included "
      "case, interior and every object (margin %gx), and the GPU estimate (below: the native "
      "cases' worst figure, for both formats), each rounded up to 1, 1.5, 2, 3, 5 or 7 x "
      "10^k:" % MARGIN)
    A("   - tolerance T = the smallest candidate >= max(%gx the worst p99 of e, GPU p99): the "
      "bulk of a correct image's pixels stays well inside T, and the few beyond it are the "
      "failed share's to allow;" % MARGIN)
    A("   - failed share F = max(%gx the worst failed share at T, the GPU's at T, %g);"
      % (MARGIN, MIN_FAILED))
    A("   - rell1 bound R = max(%gx the worst rell1, GPU rell1);" % MARGIN)
    A("   - coverage share C = max(%gx the worst coverage share of `all` and every object, of "
      "either format, %g), one value for both formats;" % (MARGIN, MIN_COVERAGE))
    A("   - nonFinite: 0 (a NaN, Inf or negative pixel is a bug, never noise).")
    A("4. **Mutations.** Every surface mutation of the catalogue (`plumb check "
      "--list-mutations`: id, variant, shader, scene, stage, output encoding) on its own scene "
      "(with the scene's profile), both formats: `plumb check --plant ID [--variant V]` (the "
      "planted program checked as a user's program: its model and inputs from what it reads, "
      "its declared output encoding) held to the chosen values (`--tolerance T --threshold "
      "...`), and its **visibility**: `all.rell1` of its raster image against the correct "
      "program's (`plumb compare mutated/raster.exr correct/raster.exr`). A mutation with "
      "visibility > %g%% must fail. The precompute mutations (%s) are not surface programs: "
      "`plumb check --plant` refuses them (plumb diagnose and the table checks of plumb raster "
      "--gpu-precompute judge them)." % (VISIBLE * 100, ", ".join(skipped_precompute)))
    A("")
    A("## What a GPU adds")
    A("")
    A("No GPU took part in this run: the GPU terms are an estimate, not a measurement. GPUs "
      "(NVIDIA's documented in the CUDA C Programming Guide, \"Texture Fetching\": weights in "
      "9-bit fixed point with 8 bits of fraction) filter every texture, float or 8-bit, with "
      "8-bit sub-texel weights: an error up to |texel step| / 512 per lookup, which a normal "
      "map turns into a tilted normal and a sharp lobe or a bright environment into a large "
      "pixel error. llvmpipe filters float textures in fp32 (hence float figures near 1e-5) "
      "and only its native path (8-bit textures) with 8-bit weights. So a GPU's float path is "
      "taken to be as noisy as llvmpipe's native path: the native cases' worst figures (p99 "
      "%s, rell1 %s) are a floor of both formats' values. They over-estimate in one way (they "
      "carry llvmpipe's own 8-bit sRGB decode, which GPUs do more finely) and under-estimate "
      "in another (a GPU filters the environment and the split-sum tables with 8-bit weights "
      "too; llvmpipe filters them in fp32 in both modes), which is why the native values keep "
      "a %gx margin over their own figures." % (
          fmt(chosen["float"]["gpu"]["p99"]), fmt(chosen["float"]["gpu"]["rell1"]), MARGIN))
    A("")
    A("Coverage: GL leaves the sub-pixel precision of rasterization to the implementation. "
      "llvmpipe against Embree's ray casts at the same sub-sample positions disagrees on a "
      "few edge sub-samples (the coverage shares below); a GPU snaps with its own rounding. "
      "The share is held at least at %g of the region's pixels (silhouettes are up to %s of "
      "`all` at this size)." % (MIN_COVERAGE, fmt_share(max((c["figures"]["silhouette"]["pixels"] / c["figures"]["all"]["pixels"])
                     for c in cases if c["included"]))))
    A("")
    A("## Chosen values")
    A("")
    A("| format | cases | tolerance | failed share | rell1 | coverage share | nonFinite |")
    A("| --- | --- | --- | --- | --- | --- | --- |")
    for f in FORMATS:
        ch = chosen[f]
        A("| %s | %d | %g | %g | %g | %g | 0 |" % (f, ch["cases"], ch["tolerance"],
                                                  ch["failed"], ch["rell1"], ch["coverage"]))
    A("")
    inc = [c for c in cases if c["included"]]
    notpass = [c for c in inc if c["atChosen"] != "pass"]
    A("Correct programs at the chosen values: %d of %d included cases pass%s" % (
        len(inc) - len(notpass), len(inc), "." if not notpass else "; these do not:"))
    for c in notpass:
        A("- %s %s %s %s: %s" % (c["shader"], c["scene"], c["profile"], c["format"],
                                 c["atChosen"]))
    A("")
    A("Margins: the worst correct figure of the format, where it was seen, the GPU estimate, "
      "the chosen value, which term set it, and the margin over the worst correct figure.")
    A("")
    A("| format | figure | worst correct | seen on | GPU estimate | chosen | set by | margin |")
    A("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for f in FORMATS:
        ch = chosen[f]
        wst = ch["worst"]
        for label, key, val, gpu in [
                ("p99 of e (-> tolerance)", "p99", ch["tolerance"], ch["gpu"]["p99"]),
                ("failed share at T", "failed", ch["failed"], ch["gpu"]["failed"]),
                ("rell1", "rell1", ch["rell1"], ch["gpu"]["rell1"]),
                ("coverage share", "coverage", ch["coverage"], None)]:
            v, at = wst[key]
            A("| %s | %s | %s | %s | %s | %g | %s | %s |" % (
                f, label, fmt(v), at or "-", fmt(gpu), val,
                ch["why"]["tolerance" if key == "p99" else key],
                ("%.0fx" % (val / v)) if v else "no correct case has any"))
        v, at = wst["p999"]
        A("| %s | (p99.9 of e) | %s | %s | | | | %.1fx under T |" % (
            f, fmt(v), at or "-", ch["tolerance"] / v if v else 0))
        A("| %s | nonFinite pixels | %d | | | 0 | | |" % (f, wst["nonFinite"]))
    A("")
    A("Constants (src/compare/comparison.cpp, compareDefaults):")
    A("")
    A("```cpp")
    A(constants_block(chosen))
    A("```")
    A("")
    # Mutation summary.
    A("## Mutations at the chosen defaults")
    A("")
    vis_fail = [m for m in mcases if m["visibility"] is not None and m["visibility"] > VISIBLE
                and m["code"] == 1]
    vis_pass = [m for m in mcases if m["visibility"] is not None and m["visibility"] > VISIBLE
                and m["code"] == 0]
    invisible = [m for m in mcases if m["visibility"] is not None and m["visibility"] <= VISIBLE]
    errors = [m for m in mcases if m["visibility"] is None]
    A("%d mutation cases (%d surface mutations x 2 formats): %d visible (> %g%%) and failing, "
      "%d visible and passing, %d invisible (<= %g%%), %d not judged." % (
          len(mcases), len(mcases) // 2, len(vis_fail), VISIBLE * 100, len(vis_pass),
          len(invisible), VISIBLE * 100, len(errors)))
    A("")
    A("**Visible mutations that pass** (the defaults miss them):")
    A("")
    if vis_pass:
        for m in vis_pass:
            A("- %s (%s): visibility %s; %s. %s" % (mut_name(m), m["format"],
                                                    fmt_share(m["visibility"]),
                                                    mut_summary(m), reads_line(m)))
    else:
        A("- none.")
    A("")
    A("**Invisible at the defaults** (visibility <= %g%%):" % (VISIBLE * 100))
    A("")
    if invisible:
        for m in invisible:
            A("- %s (%s): visibility %s, verdict %s; %s" % (
                mut_name(m), m["format"], fmt_share(m["visibility"]),
                "fail" if m["code"] == 1 else "pass", mut_summary(m)))
    else:
        A("- none.")
    A("")
    if errors:
        A("**Not judged** (plumb check did not judge, or no correct image to compare with):")
        A("")
        for m in errors:
            A("- %s (%s): exit %s %s" % (mut_name(m), m["format"], m["code"],
                                          m["stderr"].strip()[-200:].replace("\n", " ")))
        A("")
    A("## Left out")
    A("")
    left = [c for c in cases if not c["included"]]
    for c in left:
        A("- %s %s %s %s: %s" % (c["shader"], c["scene"], c["profile"], c["format"],
                                 c.get("excludedWhy", "")))
    if not left:
        A("- none. (The `skybox` program draws the environment alone: its reference is "
          "`plumb render --no-objects`, and with no geometry in the reference the defaults "
          "judge `all`; its rows show the `all` figures.)")
    A("")
    # Full tables.
    A("## Correct programs, one row per case")
    A("")
    A("Figures of `interior` and of the worst object (its id in brackets); e = the per-pixel "
      "error; cov = coverage share (all / worst object); verdict = under the chosen values of "
      "its format, exactly, from these figures. `failed @T` columns: the worst failed share "
      "over interior and every object at that tolerance. Every object's figures are in "
      "BUILD/calibrate/calibration.json, which the tool writes beside its working files.")
    A("")
    head = ("| format | profile | shader | scene | size | verdict | interior px | rell1 | relmse | "
            "e p50 | e p99 | e p99.9 | e max | obj rell1 | obj e p99.9 | cov all | cov obj | "
            "nonFinite | " + " | ".join("failed @%g" % t for t in TOLERANCES) + " |")
    A(head)
    A("|" + " --- |" * (head.count("|") - 1))
    for c in cases:
        fg = c["figures"]
        if fg is None:
            A("| %s | %s | %s | %s | %dx%d | %d | (no figures: %s) |" % (
                c["format"], c["profile"], c["shader"], short(c["scene"]), c["width"],
                c["height"], c["code"], c.get("excludedWhy", "")))
            continue
        it = judged_figures(fg)
        orl, orl_id = worst_object(fg["regions"], "rell1")
        op9, op9_id = worst_object(fg["regions"], "p999")
        ocv, ocv_id = worst_object(fg["regions"], "coverage")
        fails = [] if c["included"] else ["-"] * len(TOLERANCES)
        for t in (TOLERANCES if c["included"] else []):
            shares = c.get("failedAt", {}).get(str(t), {})
            fails.append(fmt(worst(shares.values())))
        A("| %s | %s | %s | %s | %dx%d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | "
          "%s | %d | %s |" % (
              c["format"], c["profile"], c["shader"] + ("" if c["included"] else " (left out)"),
              short(c["scene"]), c["width"], c["height"], c["atChosen"], it.get("pixels", 0),
              fmt(it.get("rell1")), fmt(it.get("relmse")), fmt(it.get("p50")),
              fmt(it.get("p99")), fmt(it.get("p999")), fmt(it.get("max")),
              with_id(orl, orl_id), with_id(op9, op9_id), fmt(fg["all"]["coverage"]),
              with_id(ocv, ocv_id), fg["all"]["nonFinite"], " | ".join(fails)))
    A("")
    A("## Mutations, one row per case")
    A("")
    A("Held to the chosen defaults of the format (failed at its tolerance). vis = visibility "
      "(all.rell1 against the correct program's raster image).")
    A("")
    head = ("| format | mutation | shader | scene | exit | vis | interior rell1 | relmse | "
            "e p50 | e p99 | e p99.9 | e max | failed | obj rell1 | obj failed | cov all | "
            "nonFinite | first reason |")
    A(head)
    A("|" + " --- |" * (head.count("|") - 1))
    for m in mcases:
        fg = m["figures"]
        if fg is None:
            A("| %s | %s | %s | %s | %d | - | (not judged: %s) |" % (
                m["format"], mut_name(m), m["shader"], short(m["scene"]), m["code"],
                m["stderr"].strip()[-150:].replace("\n", " ").replace("|", "/")))
            continue
        it = judged_figures(fg)
        orl, orl_id = worst_object(fg["regions"], "rell1")
        ofl, ofl_id = worst_object(fg["regions"], "failed")
        reason = (fg["reasons"][0] if fg["reasons"] else "").replace("|", "/")
        A("| %s | %s | %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | "
          "%d | %s |" % (
              m["format"], mut_name(m), m["shader"], short(m["scene"]), m["code"],
              fmt(m["visibility"]), fmt(it.get("rell1")), fmt(it.get("relmse")),
              fmt(it.get("p50")), fmt(it.get("p99")), fmt(it.get("p999")), fmt(it.get("max")),
              fmt(it.get("failed")), with_id(orl, orl_id), with_id(ofl, ofl_id),
              fmt(fg["all"]["coverage"]), fg["all"]["nonFinite"], reason))
    A("")
    A("## Hold-out")
    A("")
    A("`tests/heldout_test.cpp` (ctest labels `gl`, `slow`) checks the defaults, with no "
      "`--threshold` or `--tolerance`, on what this calibration never saw: the course programs "
      "of `examples/course` (must pass), a course report's own shaders (`tests/data/seed/`: "
      "her reflection must pass, her Blinn-Phong, which deviates from the course's model, must "
      "fail) and scenes on the real models of `../shared/assets` (plumb's pbr-ibl must pass, a "
      "planted mutation must fail).")
    A("")
    A("## Run time")
    A("")
    total = sum(x[2] for x in runner.log)
    checks = [x for x in runner.log if " check " in x[0]]
    reused = [c for c in cases + mcases if c.get("reused")]
    A("This invocation: %.0f s wall, %d plumb runs, %.0f s of plumb time at --jobs %d (plumb "
      "check %.1f s on average, on a machine shared with other builds and tests)." % (
          elapsed, len(runner.log), total, args.jobs,
          (sum(x[2] for x in checks) / len(checks)) if checks else 0))
    if reused:
        A("")
        A("%d plumb check runs were reused from an earlier invocation (--reuse): %.0f s of "
          "plumb time more." % (len(reused), sum(c["seconds"] for c in reused)))
    A("")
    return "\n".join(L)


def judged_figures(fg):
    """The region a case's table row shows: interior, or `all` with no geometry (skybox)."""
    r = fg["regions"]
    return (r["interior"] if "interior" in r else r.get("all")) or {}


def short(scene):
    return scene.replace("scenes/", "").replace(".json", "")


def with_id(v, i):
    return "-" if v is None else "%s [%s]" % (fmt(v), i)


def fmt_share(v):
    return "-" if v is None else "%.3g%%" % (100 * v)


def mut_name(m):
    return "`%s`%s" % (m["id"], " (%s)" % m["variant"] if m["variant"] else "")


def reads_line(m):
    """plumb check's line on what the planted program reads and the reference left out."""
    for line in (m.get("stderr") or "").splitlines():
        if line.startswith("plumb check: your program implements"):
            return "plumb check: \"%s\"" % line[len("plumb check: "):].strip()
    return ""


def mut_summary(m):
    fg = m["figures"]
    if fg is None:
        return "not judged"
    it = fg["regions"]["interior"] or {}
    orl, orl_id = worst_object(fg["regions"], "rell1")
    ofl, ofl_id = worst_object(fg["regions"], "failed")
    return ("interior rell1 %s, failed %s, e p99.9 %s; worst object rell1 %s, failed %s" % (
        fmt(it.get("rell1")), fmt(it.get("failed")), fmt(it.get("p999")),
        with_id(orl, orl_id), with_id(ofl, ofl_id)))


if __name__ == "__main__":
    main()
