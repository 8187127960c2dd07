#!/usr/bin/env python3
"""The runner of bench/gltf_peers.sh (stdlib only): converts each mesh to
aamopt's plain .glb, encodes it with aamopt (--draco, --meshopt) and the peers
(glTF-Transform's draco, draco_transcoder, gltfpack -cc), times every encode as
the best of --repeat runs of the whole process (wall time, process start
included, for every tool), decodes every output with `aamopt compare
ORIGINAL.aam OUTPUT` (aamopt's glTF reader, Draco and meshopt included) and
prints one Markdown table. See bench/README.md, "gltf_peers.sh"."""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import time

SCANS = {
    "bunny": "draco/testdata/bun_zipper.ply",
    "nefertiti": "common-3d-test-models/data/nefertiti.obj",
    "igea": "common-3d-test-models/data/igea.ply",  # a triangle-strip PLY
}

# (column key, title) in table order
TOOLS = [
    ("aamopt_draco", "aamopt --draco"),
    ("gt_draco", "glTF-Transform draco"),
    ("gt_draco_stripped", "glTF-Transform draco, no _AAM_*"),
    ("transcoder", "draco_transcoder"),
    ("aamopt_meshopt", "aamopt --meshopt"),
    ("gltfpack", "gltfpack -cc"),
    ("aamopt_reorder_meshopt", "aamopt optimize --reorder + --meshopt"),
]


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def first_error(p):
    lines = [l for l in (p.stderr + p.stdout).splitlines() if l.strip()]
    err = [l for l in lines if "error" in l.lower()]
    return (err or lines or ["exit %d" % p.returncode])[0][:160]


def timed(cmds, repeat):
    """Runs the command list (one or more processes in a row) repeat times;
    returns (best wall seconds, None) or (None, error)."""
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        for c in cmds:
            p = run(c)
            if p.returncode != 0:
                return None, first_error(p)
        dt = time.perf_counter() - t0
        best = dt if best is None else min(best, dt)
    return best, None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--aamopt", required=True)
    ap.add_argument("--peers", required=True, help="bench/peers/gltf (with node_modules)")
    ap.add_argument("--transcoder", default="draco_transcoder")
    ap.add_argument("--raw", required=True)
    ap.add_argument("--real", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--bits", default="14,12,10", help="position,uv,normal")
    ap.add_argument("--hausdorff-error", default="1e-6")
    ap.add_argument("--meshes", default="", help="comma-separated names (default: the scans and every real file)")
    ap.add_argument("--table-only", action="store_true", help="print the table of OUT/results.json again")
    a = ap.parse_args()
    if a.table_only:
        with open(os.path.join(a.out, "results.json")) as f:
            print_table(json.load(f), a, load=None)
        return
    qp, qt, qn = a.bits.split(",")
    os.makedirs(a.out, exist_ok=True)
    bin_dir = os.path.join(a.peers, "node_modules", ".bin")
    gt = os.path.join(bin_dir, "gltf-transform")
    gp = os.path.join(bin_dir, "gltfpack")
    strip = ["node", os.path.join(a.peers, "strip_custom.mjs")]
    aam = a.aamopt
    bits = "position=%s,uv=%s,normal=%s" % (qp, qt, qn)

    meshes = []  # (name, source file, is_scan)
    for name, rel in SCANS.items():
        meshes.append((name, os.path.join(a.raw, rel), True))
    for path in sorted(glob.glob(os.path.join(a.real, "*")), key=str.lower):
        if path.lower().endswith(".aam"):
            meshes.append((os.path.splitext(os.path.basename(path))[0], path, False))
    if a.meshes:
        keep = set(a.meshes.split(","))
        meshes = [m for m in meshes if m[0] in keep]

    results = []
    for name, src, is_scan in meshes:
        d = os.path.join(a.out, name)
        os.makedirs(d, exist_ok=True)
        row = {"name": name, "scan": is_scan, "cells": {}}
        results.append(row)
        if is_scan:
            orig = os.path.join(d, name + ".aam")
            p = run([aam, "convert", src, orig, "-q"])
            if p.returncode != 0:
                row["error"] = "to AAM: " + first_error(p)
                continue
        else:
            orig = src
        row["aam_bytes"] = os.path.getsize(orig)
        plain = os.path.join(d, "plain.glb")
        p = run([aam, "convert", orig, plain, "-q"])
        if p.returncode != 0:
            row["error"] = "plain glb: " + first_error(p)
            continue
        stripped = os.path.join(d, "plain_no_aam_attributes.glb")
        p = run(strip + [plain, stripped])
        if p.returncode != 0:
            stripped = None
        reordered = os.path.join(d, "reordered.aam")
        o = lambda k: os.path.join(d, k + ".glb")
        cmds = {
            "aamopt_draco": [[aam, "convert", orig, o("aamopt_draco"), "--draco", "--bits", bits, "-q"]],
            "gt_draco": [[gt, "draco", plain, o("gt_draco"), "--quantize-position", qp,
                          "--quantize-texcoord", qt, "--quantize-normal", qn]],
            "gt_draco_stripped": [[gt, "draco", stripped, o("gt_draco_stripped"), "--quantize-position", qp,
                                   "--quantize-texcoord", qt, "--quantize-normal", qn]] if stripped else None,
            "transcoder": [[a.transcoder, "-i", plain, "-o", o("transcoder"), "-qp", qp, "-qt", qt, "-qn", qn]],
            "aamopt_meshopt": [[aam, "convert", orig, o("aamopt_meshopt"), "--meshopt", "--bits", bits, "-q"]],
            "gltfpack": [[gp, "-i", plain, "-o", o("gltfpack"), "-cc", "-vp", qp, "-vt", qt, "-vn", qn, "-kv"]],
            "aamopt_reorder_meshopt": [[aam, "optimize", orig, "--reorder", "-o", reordered, "-q"],
                                       [aam, "convert", reordered, o("aamopt_reorder_meshopt"), "--meshopt",
                                        "--bits", bits, "-q"]],
        }
        for key, _title in TOOLS:
            cell = {}
            row["cells"][key] = cell
            if cmds[key] is None:
                cell["error"] = "no stripped input"
                continue
            secs, err = timed(cmds[key], a.repeat)
            if err:
                cell["error"] = "encode failed: " + err
                continue
            cell["seconds"] = secs
            cell["bytes"] = os.path.getsize(o(key))
            p = run([aam, "compare", orig, o(key), "--json", "--hausdorff-error", a.hausdorff_error])
            if p.returncode != 0:
                cell["read_error"] = first_error(p)
                continue
            c = json.loads(p.stdout)
            cell["hausdorff"] = c["fraction"]["symmetric"]["hausdorff"]
            cell["mean"] = c["fraction"]["symmetric"]["mean"]
            cell["tris"] = (c["a"]["triangle_count"], c["b"]["triangle_count"])
        print("gltf_peers: %s done" % name, file=sys.stderr, flush=True)

    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    print_table(results, a)


def fmt_cell(c):
    if "error" in c:
        return "FAILED (%s)" % c["error"]
    s = "%s, %.2f s" % (fmt_bytes(c["bytes"]), c["seconds"])
    if "read_error" in c:
        return s + ", READER FAILED (%s)" % c["read_error"]
    s += ", %.1e" % c["hausdorff"]
    if c["tris"][0] != c["tris"][1]:
        s += " (%d of %d tris)" % (c["tris"][1], c["tris"][0])
    return s


def fmt_bytes(n):
    return "%d" % n if n < 10000 else "%.1fk" % (n / 1000.0)


def ratio(x, y):
    return "%.2f" % (x / y) if x and y else "-"


PEER_NAMES = {"gt_draco": "glTF-Transform", "transcoder": "draco_transcoder"}


def print_table(results, a, load=()):
    if load == ():
        load = open("/proc/loadavg").read().split()[:3]
        with open(os.path.join(a.out, "loadavg.txt"), "w") as f:
            f.write(" ".join(load))
    else:
        try:
            load = open(os.path.join(a.out, "loadavg.txt")).read().split()
        except OSError:
            load = ["?"]
    print("gltf_peers: bits position,uv,normal = %s; each cell: bytes, encode seconds (best of %d, whole process "
          "incl. start), symmetric Hausdorff / bounding-box diagonal of the decoded mesh (aamopt compare); "
          "load average %s" % (a.bits, a.repeat, " ".join(load)))
    print()
    print("| file (AAM text bytes) | " + " | ".join(t for _, t in TOOLS) + " |")
    print("|---" * (len(TOOLS) + 1) + "|")
    for r in results:
        if "error" in r:
            print("| %s | FAILED: %s |" % (r["name"], r["error"]))
            continue
        print("| %s (%s) | " % (r["name"], fmt_bytes(r["aam_bytes"])) +
              " | ".join(fmt_cell(r["cells"][k]) for k, _ in TOOLS) + " |")
    print()
    print("Ratios of bytes (x / y: how many times larger x is) and of encode seconds:")
    print()
    print("| file | AAM text / aamopt --draco | AAM text / best Draco peer | AAM text / aamopt --meshopt | "
          "--draco / best Draco peer (which) | --draco / glTF-Transform | --meshopt / gltfpack | "
          "reorder+meshopt / gltfpack | glTF-Transform s / aamopt --draco s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        if "error" in r:
            continue
        c = r["cells"]
        b = lambda k: c[k].get("bytes")
        peers = [(b(k), k) for k in ("gt_draco", "transcoder") if b(k)]
        best = min(peers) if peers else (None, "-")
        print("| %s | %s | %s | %s | %s (%s) | %s | %s | %s | %s |" % (
            r["name"], ratio(r["aam_bytes"], b("aamopt_draco")), ratio(r["aam_bytes"], best[0]),
            ratio(r["aam_bytes"], b("aamopt_meshopt")),
            ratio(b("aamopt_draco"), best[0]), PEER_NAMES.get(best[1], best[1]), ratio(b("aamopt_draco"), b("gt_draco")),
            ratio(b("aamopt_meshopt"), b("gltfpack")), ratio(b("aamopt_reorder_meshopt"), b("gltfpack")),
            ratio(c["gt_draco"].get("seconds"), c["aamopt_draco"].get("seconds"))))


if __name__ == "__main__":
    main()
