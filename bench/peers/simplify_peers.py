#!/usr/bin/env python3
"""The simplification peers of bench_simplify: PyMeshLab's quadric edge
collapse and fast-simplification, timed on the same input files and targets.

Run by bench/simplify_peers.sh (which makes the virtualenv, runs this, then
bench_simplify, which measures every output with the same code and prints
the one table). See bench/README.md, "bench_simplify".

For every mesh and target ratio: the input is loaded once with PyMeshLab
(its own PLY/OBJ reader); fast-simplification gets that mesh's vertex and
face arrays (float64 and int32, made before the clock starts), so both peers
simplify the same triangles. The target is round(ratio * input triangles),
the same rule as bench_simplify. Timed: only the simplification call, best
and median of --repeat runs, each on a fresh copy made off the clock:

  PyMeshLab   MeshSet.meshing_decimation_quadric_edge_collapse(targetfacenum=N)
              and every other parameter at its default (printed in the
              manifest: optimalplacement=True, qualitythr=0.3,
              preserveboundary=False, boundaryweight=1, preservenormal=False,
              preservetopology=False, planarquadric=False, planarweight=0.001,
              qualityweight=False, autoclean=True, selected=False)
  fast-simpl. fast_simplification.simplify(points, triangles, target_count=N)
              with its defaults (agg=7, lossless=False, preserve_border=False)

The output of the last run is written as a binary PLY (float32 positions,
unreferenced vertices dropped) to --out, and one line per run goes to the
manifest (--manifest, CSV; '#' lines carry the versions and the load).
One thread: OMP_NUM_THREADS=1 is set before the imports.
"""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import csv  # noqa: E402
import importlib.metadata  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

MESHES = {
    "bunny": "draco/testdata/bun_zipper.ply",
    "nefertiti": "common-3d-test-models/data/nefertiti.obj",
    "igea": "common-3d-test-models/data/igea.ply",
}


def load_average():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def write_ply(path, vertices, faces):
    """Binary little-endian PLY: float32 x y z, uchar/int32 vertex_indices.
    Vertices no face uses are dropped (fast-simplification returns them)."""
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    used = np.zeros(len(vertices), dtype=bool)
    used[faces.ravel()] = True
    remap = np.cumsum(used) - 1
    v = vertices[used].astype("<f4")
    f = remap[faces].astype("<i4")
    rec = np.empty(len(f), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    rec["n"] = 3
    rec["i"] = f
    head = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    tmp = path + ".tmp"
    with open(tmp, "wb") as out:
        out.write(head.encode("ascii"))
        out.write(v.tobytes())
        out.write(rec.tobytes())
    os.replace(tmp, path)
    return len(f)


def time_runs(repeat, prepare, call):
    """Best and median seconds of `call(prepare())`, the result of the last run."""
    times, result = [], None
    for _ in range(repeat):
        arg = prepare()
        t0 = time.perf_counter()
        result = call(arg)
        times.append(time.perf_counter() - t0)
        if _ + 1 < repeat:
            result = None
    return min(times), statistics.median(times), result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=os.environ.get("AAM_RAW_DATA", "/work/shared/data/raw"),
                    help="the raw data directory (default $AAM_RAW_DATA or /work/shared/data/raw)")
    ap.add_argument("--out", required=True, help="directory for the output meshes")
    ap.add_argument("--manifest", help="CSV to write (default OUT/peers.csv)")
    ap.add_argument("--meshes", default=",".join(MESHES), help="comma-separated: " + ",".join(MESHES))
    ap.add_argument("--targets", default="0.1,0.01", help="ratios of the input triangles")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per tool (best and median)")
    ap.add_argument("--tools", default="pymeshlab,fast-simplification")
    a = ap.parse_args()

    import fast_simplification
    import pymeshlab

    os.makedirs(a.out, exist_ok=True)
    manifest = a.manifest or os.path.join(a.out, "peers.csv")
    tools = a.tools.split(",")
    targets = [float(t) for t in a.targets.split(",")]
    mlab_defaults = None
    rows = []
    start_load = load_average()
    for name in a.meshes.split(","):
        path = os.path.join(a.data, MESHES[name])
        ms0 = pymeshlab.MeshSet()
        ms0.load_new_mesh(path)
        m0 = ms0.current_mesh()
        verts = np.ascontiguousarray(m0.vertex_matrix(), dtype=np.float64)
        faces = np.ascontiguousarray(m0.face_matrix(), dtype=np.int32)
        n = len(faces)
        if mlab_defaults is None:
            mlab_defaults = ms0.filter_parameter_values("meshing_decimation_quadric_edge_collapse")
        for ratio in targets:
            target = int(round(ratio * n))
            tag = f"{name}_{ratio * 100:g}pct"
            if "pymeshlab" in tools:

                def fresh():
                    ms = pymeshlab.MeshSet()
                    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=verts, face_matrix=faces))
                    return ms

                def decimate(ms):
                    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=target)
                    return ms

                best, med, ms = time_runs(a.repeat, fresh, decimate)
                out = os.path.join(a.out, f"{tag}_pymeshlab.ply")
                m = ms.current_mesh()
                tris = write_ply(out, m.vertex_matrix(), m.face_matrix())
                rows.append([name, path, ratio, n, target, "pymeshlab", tris, best, med, a.repeat, out])
                print(f"{tag:16} pymeshlab            {tris:8d} tris  {best:.4f} s", file=sys.stderr)
            if "fast-simplification" in tools:
                best, med, res = time_runs(
                    a.repeat, lambda: (verts.copy(), faces.copy()),
                    lambda vf: fast_simplification.simplify(vf[0], vf[1], target_count=target))
                out = os.path.join(a.out, f"{tag}_fast-simplification.ply")
                tris = write_ply(out, res[0], res[1])
                rows.append([name, path, ratio, n, target, "fast-simplification", tris, best, med, a.repeat, out])
                print(f"{tag:16} fast-simplification  {tris:8d} tris  {best:.4f} s", file=sys.stderr)

    with open(manifest + ".tmp", "w", newline="") as f:
        f.write(f"# python {platform.python_version()}, numpy {np.__version__}\n")
        f.write(f"# pymeshlab {importlib.metadata.version('pymeshlab')}: "
                "meshing_decimation_quadric_edge_collapse(targetfacenum=N), defaults "
                + " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                           for k, v in (mlab_defaults or {}).items() if k != "targetfacenum") + "\n")
        f.write(f"# fast-simplification {importlib.metadata.version('fast-simplification')}: "
                "simplify(points, triangles, target_count=N), defaults agg=7 lossless=False "
                "preserve_border=False\n")
        f.write(f"# peers load average: {start_load} at the start, {load_average()} at the end; "
                f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}\n")
        w = csv.writer(f)
        w.writerow(["mesh", "input", "ratio", "input_triangles", "target", "tool", "triangles", "best_s",
                    "median_s", "runs", "output"])
        for r in rows:
            w.writerow(r[:7] + [f"{r[7]:.6f}", f"{r[8]:.6f}"] + r[9:])
    os.replace(manifest + ".tmp", manifest)
    print(f"wrote {manifest}", file=sys.stderr)


if __name__ == "__main__":
    main()
