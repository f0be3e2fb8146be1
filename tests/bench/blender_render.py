# blender_render.py - Blender Cycles rendering what 'lightable render'
# renders, the peer in docs/benchmarks.md (render).  Run headless:
#
#   blender -b --factory-startup -t 2 --python tests/bench/blender_render.py -- \
#       MESH DIFFUSE NORMAL OUT.png SAMPLES CAMERA...
#
# CAMERA is the line tests/bench/render_rays prints ('camera origin X Y Z
# forward X Y Z up X Y Z fov_y DEG width W height H'), followed by
# 'sun X Y Z ANGLE_DEG SUN_STRENGTH R G B AMBIENT_STRENGTH': lightable's
# own camera and rig, in the mesh's space (Y up).  The OBJ importer turns
# Y up into Blender's Z up, (x, y, z) -> (x, -z, y), so the camera and the
# sun are turned the same way.  The scene: the mesh with one diffuse BSDF
# (the diffuse map, sRGB, and the tangent-space normal map, as lightable's
# lambert reads them), a sun lamp with the rig's direction and angular
# diameter, a uniform world of the ambient colour, SAMPLES samples per
# pixel, no denoising or adaptive sampling, max bounces 0 (direct light
# only), the given resolution.  Only bpy.ops.render.render is timed, in
# wall-clock and in CPU time of the process; the script prints one line
# 'blender_render_seconds S cpu_seconds C'.
import math
import sys
import time

import bpy
from mathutils import Matrix, Vector


def to_blender(v):
    return Vector((v[0], -v[2], v[1]))


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 5:
        sys.exit("usage: blender -b --python blender_render.py -- MESH DIFFUSE NORMAL OUT SAMPLES CAMERA... sun ...")
    mesh, diffuse, normal, out, samples = argv[:5]
    words = argv[5:]

    def after(key, n):
        i = words.index(key)
        return [float(w) for w in words[i + 1:i + 1 + n]]

    cam = {
        "origin": after("origin", 3), "forward": after("forward", 3), "up": after("up", 3),
        "fov_y": after("fov_y", 1)[0], "width": int(after("width", 1)[0]),
        "height": int(after("height", 1)[0]),
    }
    sun = after("sun", 9)
    return mesh, diffuse, normal, out, int(samples), cam, sun


def diffuse_material(diffuse, normal):
    mat = bpy.data.materials.new("lambert")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    col = nodes.new("ShaderNodeTexImage")
    col.image = bpy.data.images.load(diffuse)
    col.image.colorspace_settings.name = "sRGB"
    nrm = nodes.new("ShaderNodeTexImage")
    nrm.image = bpy.data.images.load(normal)
    nrm.image.colorspace_settings.name = "Non-Color"
    nmap = nodes.new("ShaderNodeNormalMap")
    nmap.space = "TANGENT"
    links.new(col.outputs["Color"], bsdf.inputs["Color"])
    links.new(nrm.outputs["Color"], nmap.inputs["Color"])
    links.new(nmap.outputs["Normal"], bsdf.inputs["Normal"])
    links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def main():
    mesh, diffuse, normal, out, samples, cam, sun = parse_args()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 0
    scene.cycles.caustics_reflective = False
    scene.cycles.caustics_refractive = False
    scene.render.resolution_x = cam["width"]
    scene.render.resolution_y = cam["height"]
    scene.render.resolution_percentage = 100
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 2
    scene.render.image_settings.file_format = "PNG"

    bpy.ops.import_scene.obj(filepath=mesh)
    mat = diffuse_material(diffuse, normal)
    for obj in [o for o in scene.objects if o.type == "MESH"]:
        obj.data.materials.clear()
        obj.data.materials.append(mat)

    # lightable's pinhole: right = forward x up; Blender cameras look down -Z with +Y up
    fwd, up = to_blender(cam["forward"]), to_blender(cam["up"])
    right = fwd.cross(up)
    rot = Matrix((right, up, -fwd)).transposed().to_4x4()
    cdata = bpy.data.cameras.new("camera")
    cdata.sensor_fit = "VERTICAL"
    cdata.angle_y = math.radians(cam["fov_y"])
    cobj = bpy.data.objects.new("camera", cdata)
    cobj.matrix_world = Matrix.Translation(to_blender(cam["origin"])) @ rot
    scene.collection.objects.link(cobj)
    scene.camera = cobj

    l_dir, angle, strength = to_blender(sun[0:3]), sun[3], sun[4]
    ldata = bpy.data.lights.new("sun", "SUN")
    ldata.energy = strength
    ldata.angle = math.radians(angle)
    lobj = bpy.data.objects.new("sun", ldata)
    lobj.rotation_mode = "QUATERNION"
    lobj.rotation_quaternion = l_dir.to_track_quat("Z", "Y")	# emits along -Z: towards -L
    scene.collection.objects.link(lobj)

    world = bpy.data.worlds.new("ambient")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (sun[5], sun[6], sun[7], 1.0)
    bg.inputs["Strength"].default_value = sun[8]
    scene.world = world

    c0 = time.process_time()
    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=False)
    seconds = time.perf_counter() - t0
    cpu = time.process_time() - c0
    bpy.data.images["Render Result"].save_render(filepath=out)
    print("blender_render_seconds %.4f cpu_seconds %.4f" % (seconds, cpu))


main()
