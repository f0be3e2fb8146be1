# blender_ao.py - Blender Cycles' AO bake of one mesh, the peer in
# docs/benchmarks.md.  Run headless:
#
#   blender -b --factory-startup -t 2 --python tests/bench/blender_ao.py -- \
#       MESH OUT.exr RES SAMPLES DISTANCE [SEED]
#
# DISTANCE is in scene units, or 'N%' of the bounding-box diagonal (as
# lightable's --distance).  Only the bpy.ops.object.bake call is timed, in
# wall-clock and in CPU time of the process (all threads); the script
# prints one line 'blender_bake_seconds S cpu_seconds C distance D'.
import math
import sys
import time

import bpy


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) not in (5, 6):
        sys.exit("usage: blender -b --python blender_ao.py -- MESH OUT RES SAMPLES DISTANCE [SEED]")
    mesh, out, res, samples, distance = argv[:5]
    seed = int(argv[5]) if len(argv) == 6 else 0
    return mesh, out, int(res), int(samples), distance, seed


def bbox_diagonal(obj):
    pts = [obj.matrix_world @ v.co for v in obj.data.vertices]
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    return math.sqrt(sum((hi[i] - lo[i]) ** 2 for i in range(3)))


def main():
    mesh, out, res, samples, distance, seed = parse_args()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.seed = seed

    bpy.ops.import_scene.obj(filepath=mesh)
    objs = [o for o in scene.objects if o.type == "MESH"]
    if len(objs) != 1:
        sys.exit("blender_ao.py: expected one mesh object in '%s', got %d" % (mesh, len(objs)))
    obj = objs[0]
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)

    if distance.endswith("%"):
        dist = float(distance[:-1]) * 0.01 * bbox_diagonal(obj)
    else:
        dist = float(distance)
    if scene.world is None:
        scene.world = bpy.data.worlds.new("World")
    scene.world.light_settings.distance = dist

    # Bake target: an image texture node, active, in every material slot.
    img = bpy.data.images.new("ao", res, res, alpha=False, float_buffer=True)
    if not obj.data.materials:
        obj.data.materials.append(bpy.data.materials.new("bake"))
    for mat in obj.data.materials:
        mat.use_nodes = True
        node = mat.node_tree.nodes.new("ShaderNodeTexImage")
        node.image = img
        mat.node_tree.nodes.active = node

    bake = scene.render.bake
    bake.margin = 16
    bake.use_clear = True
    c0 = time.process_time()
    t0 = time.perf_counter()
    bpy.ops.object.bake(type="AO", margin=16, use_clear=True)
    seconds = time.perf_counter() - t0
    cpu = time.process_time() - c0

    img.filepath_raw = out
    img.file_format = "OPEN_EXR"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.image_settings.color_mode = "RGB"
    img.save_render(out, scene=scene)
    print("blender_bake_seconds %.4f cpu_seconds %.4f distance %.9g" % (seconds, cpu, dist))


main()
