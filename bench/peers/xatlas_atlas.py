"""The xatlas peer of the lightmap atlas (bench/atlas_peers.sh runs it).

    python xatlas_atlas.py RESOLUTION PADDING OBJ...

Each OBJ (aamopt convert of a real file: positions and the smoothing-group
normals as per-corner `vn`) becomes one xatlas mesh whose vertices are the
distinct (position, normal) pairs, so a hard edge is a seam xatlas sees, as
aamopt's charts are cut along smoothing borders. xatlas generates with its
default chart options and packs into RESOLUTION pages with PADDING texels
and bilinear padding, the texel density estimated from the resolution (its
own rule, as aamopt's default texel size). Prints one CSV row per file:
name, triangles, charts, pages, fill (xatlas' own utilization: covered
texels / texels of its pages, averaged over pages), L2 stretch (Sander's,
normalized so that an isometry up to one scale gives 1: the definition
aamopt's AtlasStats uses), seconds of Atlas.generate.
"""
import math
import os
import sys
import time

import numpy as np
import xatlas


def read_obj(path):
    v, vn, faces = [], [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                v.append([float(x) for x in p[1:4]])
            elif p[0] == "vn":
                vn.append([float(x) for x in p[1:4]])
            elif p[0] == "f":
                corners = []
                for c in p[1:]:
                    parts = c.split("/")
                    vi = int(parts[0]) - 1
                    ni = int(parts[2]) - 1 if len(parts) > 2 and parts[2] else -1
                    corners.append((vi, ni))
                for k in range(1, len(corners) - 1):
                    faces.append((corners[0], corners[k], corners[k + 1]))
    key, pos, nor, tris = {}, [], [], []
    for face in faces:
        t = []
        for vi, ni in face:
            if (vi, ni) not in key:
                key[(vi, ni)] = len(pos)
                pos.append(v[vi])
                nor.append(vn[ni] if ni >= 0 else [0.0, 0.0, 0.0])
            t.append(key[(vi, ni)])
        tris.append(t)
    return np.array(pos, dtype=np.float32), np.array(nor, dtype=np.float32), np.array(tris, dtype=np.uint32)


def l2_stretch(pos3, uv, tris):
    """Sander et al. 2001: per triangle, the singular values of the map from
    UV to the surface; L2 = sqrt(sum(L2_t^2 A3_t) / sum(A3_t)) times
    sqrt(sum(A2_t) / sum(A3_t)) (the scale-free form)."""
    num = den = uv_area = 0.0
    for a, b, c in tris:
        q1, q2, q3 = pos3[a].astype(np.float64), pos3[b].astype(np.float64), pos3[c].astype(np.float64)
        s1, t1 = uv[a]
        s2, t2 = uv[b]
        s3, t3 = uv[c]
        A2 = ((s2 - s1) * (t3 - t1) - (s3 - s1) * (t2 - t1)) / 2.0
        A3 = np.linalg.norm(np.cross(q2 - q1, q3 - q1)) / 2.0
        if A3 <= 0 or A2 == 0:
            continue
        Ss = (q1 * (t2 - t3) + q2 * (t3 - t1) + q3 * (t1 - t2)) / (2 * A2)
        St = (q1 * (s3 - s2) + q2 * (s1 - s3) + q3 * (s2 - s1)) / (2 * A2)
        l2 = math.sqrt((Ss.dot(Ss) + St.dot(St)) / 2.0)
        num += l2 * l2 * A3
        den += A3
        uv_area += abs(A2)
    if den == 0:
        return 0.0
    return math.sqrt(num / den) * math.sqrt(uv_area / den)


def main():
    resolution, padding = int(sys.argv[1]), int(sys.argv[2])
    print("# xatlas %s (python-xatlas), numpy %s" % (getattr(xatlas, "__version__", "?"), np.__version__))
    for path in sys.argv[3:]:
        pos, nor, tris = read_obj(path)
        atlas = xatlas.Atlas()
        atlas.add_mesh(pos, tris, nor)
        pack = xatlas.PackOptions()
        pack.resolution = resolution
        pack.padding = padding
        pack.bilinear = True
        t0 = time.perf_counter()
        atlas.generate(xatlas.ChartOptions(), pack)
        seconds = time.perf_counter() - t0
        vmapping, indices, uvs = atlas[0]
        util = [atlas.get_utilization(i) for i in range(atlas.atlas_count)]
        fill = sum(util) / max(len(util), 1)
        stretch = l2_stretch(pos[vmapping], uvs, indices)
        name = os.path.splitext(os.path.basename(path))[0]
        print("%s,%d,%d,%d,%.4f,%.4f,%.3f" % (name, len(tris), atlas.chart_count, atlas.atlas_count, fill,
                                           stretch, seconds))


main()
