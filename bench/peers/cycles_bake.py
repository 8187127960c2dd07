# The Cycles peer of `aamopt bake` (bench/bake_peers.sh runs it):
#
#   blender -b --python cycles_bake.py -- bake OBJ OUT.f32 RES SAMPLES SUN_DIR SUN_E SKY
#       imports OBJ (its UVs are aamopt's lightmap layer), lights it with a sun
#       (direction towards it, irradiance SUN_E) and a uniform world of radiance
#       SKY, bakes the direct diffuse light (no colour, no bounces: irradiance,
#       as aamopt's texels hold it) into one RES x RES float image on the CPU,
#       writes its raw floats (OUT.f32: width, height, then RGBA rows bottom
#       first) and prints {"seconds": bake time}
#   blender -b --python cycles_bake.py -- compare REF MASK.png VISIBLE BAKE...
#       RMS difference of each BAKE to REF over the texels MASK marks (those
#       whose centre lies inside a triangle: both tools bake the surface
#       there, not their padding) where VISIBLE is not 0 (Cycles' converged
#       bake: 0 inside geometry)
#   blender -b --python cycles_bake.py -- referee OBJ SUN_DIR SUN_E SKY N PAGE...
#       how far each PAGE is from the definition of a texel itself,
#       evaluated by independent ray casts at N points (see referee())
#   (pages: aamopt's .hdr, or the .f32 of bake)
#
# Units. Cycles' diffuse light pass is irradiance / pi (a white Lambertian
# surface reflects E / pi). aamopt's texel is E max(0, n.l) for a sun of
# irradiance E, and sky x A for a sky of radiance sky (the issue's
# definition, so that an open plane under sky 1 holds 1): a Cycles world of
# radiance L gives the pass pi L A / pi = L A, the same number, while a
# Cycles sun of strength S gives S cos / pi. So the world is set to the sky
# as it is and the sun's strength is scaled by the factor the script
# measures on a plane facing a sun of strength 1 (pi, if Cycles is as
# documented).
import json
import math
import struct
import sys
import time

import bpy
from mathutils import Vector


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 2
    # Direct light only: the sun and the world, shadowed. One bounce is
    # allowed so that Cycles' BSDF-sampled rays that reach the world count
    # (they are half of its multiple-importance sampling of the world: with
    # 0 bounces the world's light comes out too dark); light reflected off
    # other surfaces goes to the INDIRECT pass, which is not baked.
    scene.cycles.max_bounces = 1
    scene.cycles.diffuse_bounces = 1
    scene.cycles.glossy_bounces = 0
    scene.cycles.transmission_bounces = 0
    scene.cycles.use_denoising = False
    # Equal samples means every texel gets them: no adaptive stop (aamopt
    # traces its --ao count everywhere too).
    scene.cycles.use_adaptive_sampling = False
    # A texel is the mean over its own square, as in aamopt (Cycles' default
    # pixel filter, a 1.5-texel Blackman-Harris, blurs every shadow edge).
    scene.cycles.pixel_filter_type = "BOX"
    scene.cycles.filter_width = 1.0
    return scene


def lights(scene, sun_dir, sun_e, sky):
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs[0].default_value = (sky[0], sky[1], sky[2], 1.0)
    background.inputs[1].default_value = 1.0
    scene.world = world
    if sun_e > 0:
        sun = bpy.data.lights.new("sun", "SUN")
        sun.energy = sun_e
        sun.angle = 0.0
        obj = bpy.data.objects.new("sun", sun)
        # A sun shines along its local -Z: +Z points towards it.
        obj.rotation_mode = "QUATERNION"
        obj.rotation_quaternion = Vector(sun_dir).normalized().to_track_quat("Z", "Y")
        scene.collection.objects.link(obj)


def bake_into(scene, image, samples):
    meshes = [o for o in scene.objects if o.type == "MESH"]
    for o in meshes:
        # A white Lambertian surface (no specular layer taking its share of
        # the light, as the default Principled BSDF would).
        mat = bpy.data.materials.new("m_" + o.name)
        mat.use_nodes = True
        nodes = mat.node_tree.nodes
        for n in list(nodes):
            if n.type == "BSDF_PRINCIPLED":
                nodes.remove(n)
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Color"].default_value = (1, 1, 1, 1)
        output = next(n for n in nodes if n.type == "OUTPUT_MATERIAL")
        mat.node_tree.links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])
        node = nodes.new("ShaderNodeTexImage")
        node.image = image
        mat.node_tree.nodes.active = node
        o.data.materials.clear()
        o.data.materials.append(mat)
    bpy.ops.object.select_all(action="DESELECT")
    for o in meshes:
        o.select_set(True)
    bpy.context.view_layer.objects.active = meshes[0]
    scene.cycles.samples = samples
    scene.render.bake.margin = 0
    t0 = time.perf_counter()
    bpy.ops.object.bake(type="DIFFUSE", pass_filter={"DIRECT"}, margin=0, use_clear=True)
    return time.perf_counter() - t0


def new_image(name, res):
    image = bpy.data.images.new(name, res, res, alpha=True, float_buffer=True)
    image.generated_color = (0, 0, 0, 0)
    image.colorspace_settings.name = "Linear"  # the bake's values are scene-linear
    return image


def calibration(sun_dir, sun_e, sky):
    """The sun strength per unit of irradiance: 1 / the pass of a plane facing a sun of strength 1."""
    scene = reset()
    bpy.ops.mesh.primitive_plane_add(size=2)
    plane = bpy.context.active_object
    plane.rotation_mode = "QUATERNION"
    plane.rotation_quaternion = Vector(sun_dir).normalized().to_track_quat("Z", "Y")
    lights(scene, sun_dir, 1.0, (0, 0, 0))
    image = new_image("calibration", 16)
    bake_into(scene, image, 16)
    px = list(image.pixels)
    values = [px[i] for i in range(0, len(px), 4) if px[i + 3] > 0]
    return 1.0 / (sum(values) / len(values))


def bake(obj, out, res, samples, sun_dir, sun_e, sky):
    k = calibration(sun_dir, sun_e, sky)
    scene = reset()
    bpy.ops.wm.obj_import(filepath=obj, forward_axis="Y", up_axis="Z")
    lights(scene, sun_dir, sun_e * k, sky)
    image = new_image("bake", res)
    seconds = bake_into(scene, image, samples)
    # note: raw floats, not Blender's image writer: saving a float image as
    # HDR or EXR applies the display's sRGB curve to it (0.808 -> 0.912),
    # whatever its colour space says.
    with open(out, "wb") as f:
        f.write(struct.pack("<II", res, res))
        f.write(struct.pack("<%df" % (4 * res * res), *image.pixels))
    print(json.dumps({"seconds": seconds, "calibration": k}))


def pixels(path):
    """RGBA floats, rows bottom first (Blender's order): a .f32 of bake(), or
    an image file Blender reads (aamopt's .hdr pages)."""
    if path.endswith(".f32"):
        with open(path, "rb") as f:
            w, h = struct.unpack("<II", f.read(8))
            return list(struct.unpack("<%df" % (4 * w * h), f.read(16 * w * h)))
    image = bpy.data.images.load(path)
    return list(image.pixels)


def compare(ref, mask, visible, bakes):
    """RMS difference of each bake to `ref` over the texels `mask` marks and
    `visible` (Cycles' converged bake) does not hold 0."""
    pr, pm, pv = pixels(ref), pixels(mask), pixels(visible)
    # Texels whose converged irradiance is (nearly) 0 see neither the sun
    # nor the sky: inside geometry (under a box resting on the ground),
    # never seen. Cycles leaves them black, aamopt fills them from their
    # chart (docs/bake.md): they are left out.
    covered = [i for i in range(0, len(pr), 4) if pm[i] > 0.5 and pv[i] + pv[i + 1] + pv[i + 2] > 0.01]
    rms = []
    for path in bakes:
        p = pixels(path)
        sq = sum((p[i + c] - pr[i + c]) ** 2 for i in covered for c in range(3))
        rms.append(math.sqrt(sq / (3 * len(covered))))
    mean = sum(pr[i] + pr[i + 1] + pr[i + 2] for i in covered) / (3 * len(covered))
    print(json.dumps({"rms": rms, "texels": len(covered), "reference_mean": mean}))


def sample_page(p, w, u, v):
    """Bilinear lookup of RGB in a bottom-first RGBA list at (u, v), v up."""
    x, y = u * w - 0.5, v * w - 0.5
    x0, y0 = math.floor(x), math.floor(y)
    fx, fy = x - x0, y - y0
    out = [0.0, 0.0, 0.0]
    for dx, dy, wt in ((0, 0, (1 - fx) * (1 - fy)), (1, 0, fx * (1 - fy)), (0, 1, (1 - fx) * fy), (1, 1, fx * fy)):
        xi = min(max(x0 + dx, 0), w - 1)
        yi = min(max(y0 + dy, 0), w - 1)
        for c in range(3):
            out[c] += wt * p[4 * (yi * w + xi) + c]
    return out


def referee(obj, sun_dir, sun_e, sky, count, refs):
    """The texel's definition evaluated independently of both bakers, at
    `count` seeded points on the flat objects (the ground and the boxes,
    whose normal is their face's): E max(0, n.l) V from one shadow ray and
    sky x A from a 24 x 24 cosine-weighted grid of rays, cast with
    mathutils' BVH tree; each reference is looked up at the point's UV.
    Prints the median absolute difference of each page to it."""
    import random
    from mathutils.bvhtree import BVHTree

    reset()
    bpy.ops.wm.obj_import(filepath=obj, forward_axis="Y", up_axis="Z")
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    verts, polys = [], []
    for o in meshes:
        base = len(verts)
        verts += [o.matrix_world @ v.co for v in o.data.vertices]
        polys += [[base + i for i in p.vertices] for p in o.data.polygons]
    tree = BVHTree.FromPolygons(verts, polys)
    pages = [pixels(r) for r in refs]
    w = int(math.sqrt(len(pages[0]) // 4))
    light = Vector(sun_dir).normalized()
    rng = random.Random(1)
    flat = [o for o in meshes if o.name != "spot"]
    deviations = [[] for _ in refs]
    n = 24
    while len(deviations[0]) < count:
        o = rng.choice(flat)
        me = o.data
        poly = rng.choice(me.polygons)
        loops = list(poly.loop_indices)[:3]
        b1, b2 = rng.random(), rng.random()
        if b1 + b2 > 1:
            b1, b2 = 1 - b1, 1 - b2
        bw = (1 - b1 - b2, b1, b2)
        p = sum((bw[k] * (o.matrix_world @ me.vertices[me.loops[loops[k]].vertex_index].co) for k in range(3)), Vector())
        uv = [sum(bw[k] * me.uv_layers.active.data[loops[k]].uv[c] for k in range(3)) for c in range(2)]
        normal = (o.matrix_world.to_3x3() @ poly.normal).normalized()
        origin = p + normal * 1e-4
        cos = max(0.0, normal.dot(light))
        visible = cos > 0 and tree.ray_cast(origin, light)[0] is None
        t = normal.orthogonal().normalized()
        bt = normal.cross(t)
        open_rays = 0
        for i in range(n):
            for j in range(n):
                u1, u2 = (i + 0.5) / n, (j + 0.5) / n
                r, phi = math.sqrt(u1), 2 * math.pi * u2
                d = t * (r * math.cos(phi)) + bt * (r * math.sin(phi)) + normal * math.sqrt(1 - u1)
                open_rays += tree.ray_cast(origin, d)[0] is None
        a = open_rays / (n * n)
        if a < 0.05:
            continue  # inside geometry (under a box): never seen
        expected = [sun_e * cos * visible + sky[c] * a for c in range(3)]
        for k, page in enumerate(pages):
            got = sample_page(page, w, uv[0], uv[1])
            deviations[k].append(sum(abs(got[c] - expected[c]) for c in range(3)) / 3)
    medians = [sorted(d)[len(d) // 2] for d in deviations]
    print(json.dumps({"points": count, "median_abs": medians}))


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    if args[0] == "bake":
        obj, out, res, samples = args[1], args[2], int(args[3]), int(args[4])
        sun_dir = [float(x) for x in args[5].split(",")]
        sun_e = float(args[6])
        sky = [float(x) for x in args[7].split(",")]
        bake(obj, out, res, samples, sun_dir, sun_e, sky)
    elif args[0] == "compare":
        compare(args[1], args[2], args[3], args[4:])
    elif args[0] == "referee":
        referee(args[1], [float(x) for x in args[2].split(",")], float(args[3]), [float(x) for x in args[4].split(",")],
                int(args[5]), args[6:])
    else:
        raise SystemExit("usage: see the top of cycles_bake.py")


main()
