"""Blender as the reference client: does Blender's own BVH importer see our motion?

Run inside Blender:

    blender -b --factory-startup --python-exit-code 1 \
        --python tests/blender/check_import.py -- \
        --unit 0.01 A.bvh A.json [B.bvh B.json ...] [--unit 0.0254/0.45 C.bvh C.json ...]

Each BVH is imported with bpy.ops.import_anim.bvh (armature, global_scale 1, default axes),
and every bone's head at each frame listed in the matching JSON (written by fk_positions from
strider::forward_kinematics_frame) is compared with our position of that joint, after undoing
the importer's axis conversion, so in the BVH's own frame and units. --unit M (metres per file
unit, "A/B" allowed) applies to the files after it. A file passes when the frame count, the
bone count and the frame rate match and the largest error is at most 1 mm. BVH frame i is
Blender frame 1 + i (no fps scaling). One summary line per file; the Blender process exits
non-zero if any file fails.
"""
import builtins
import json
import math
import re
import sys
import traceback

import bpy
from bpy_extras.io_utils import axis_conversion
from mathutils import Vector

TOLERANCE_MM = 1.0
AXIS_FORWARD, AXIS_UP = '-Z', 'Y'  # the importer's defaults, passed explicitly
FRAME_START = 1                    # BVH frame i -> Blender frame FRAME_START + i (no fps scaling)
MAX_BONE_NAME_BYTES = 63           # Blender's MAXBONENAME - 1

# Blender 3.4's importer opens the file with mode 'rU', which Python 3.11 rejects.
_builtin_open = builtins.open


def _open_without_u(file, mode='r', *args, **kwargs):
    if isinstance(mode, str) and 'U' in mode:
        mode = mode.replace('U', '') or 'r'
    return _builtin_open(file, mode, *args, **kwargs)


builtins.open = _open_without_u


class CheckFailed(Exception):
    pass


def parse_unit(text):
    num, _, den = text.partition('/')
    value = float(num) / float(den) if den else float(num)
    if not value > 0:
        raise ValueError("--unit must be positive: %r" % text)
    return value


def parse_args(argv):
    jobs, unit, i = [], None, 0
    while i < len(argv):
        if argv[i] == '--unit':
            if i + 1 >= len(argv):
                raise ValueError("--unit needs a value")
            unit = parse_unit(argv[i + 1])
            i += 2
            continue
        if i + 1 >= len(argv):
            raise ValueError("expected BVH FK_JSON pairs, got a lone %r" % argv[i])
        if unit is None:
            raise ValueError("give --unit METRES_PER_UNIT before the first file")
        jobs.append((argv[i], argv[i + 1], unit))
        i += 2
    if not jobs:
        raise ValueError("usage: ... -- --unit M BVH FK_JSON [BVH FK_JSON ...]")
    return jobs


def blender_bone_name(bvh_name):
    """The name the importer gives a joint: spaces joined by '_', cut to Blender's limit."""
    name = '_'.join(bvh_name.split())
    raw = name.encode('utf-8')
    if len(raw) > MAX_BONE_NAME_BYTES:
        name = raw[:MAX_BONE_NAME_BYTES].decode('utf-8', errors='ignore')
    return name


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    for collection in (bpy.data.armatures, bpy.data.actions):
        for block in list(collection):
            collection.remove(block)


def check_one(bvh_path, json_path, unit):
    with _builtin_open(json_path, encoding='utf-8') as f:
        fk = json.load(f)
    joints = fk['joints']
    if len(set(joints)) != len(joints) or fk['joint_count'] != len(joints):
        raise CheckFailed("joint names are not unique or joint_count disagrees in %s" % json_path)
    if not fk['frames']:
        raise CheckFailed("no frames in %s" % json_path)

    clear_scene()
    result = bpy.ops.import_anim.bvh(
        filepath=bvh_path, target='ARMATURE', global_scale=1.0, frame_start=FRAME_START,
        use_fps_scale=False, update_scene_fps=True, update_scene_duration=False,
        rotate_mode='NATIVE', axis_forward=AXIS_FORWARD, axis_up=AXIS_UP)
    if result != {'FINISHED'}:
        raise CheckFailed("import_anim.bvh returned %s" % result)
    armatures = [o for o in bpy.context.scene.objects if o.type == 'ARMATURE']
    if len(armatures) != 1:
        raise CheckFailed("expected one armature, found %d" % len(armatures))
    arm = armatures[0]
    bones = arm.data.bones

    # Frame count: every animation curve holds one key per BVH frame, FRAME_START onwards.
    action = arm.animation_data.action if arm.animation_data else None
    counts = {len(c.keyframe_points) for c in action.fcurves} if action else set()
    blender_frames = counts.pop() if len(counts) == 1 else None
    if blender_frames is not None and action.frame_range[0] != FRAME_START:
        raise CheckFailed("animation starts at Blender frame %g" % action.frame_range[0])

    # Frame rate: update_scene_fps sets the scene to the file's Frame Time (frames still map 1:1).
    render = bpy.context.scene.render
    blender_fps, our_fps = render.fps / render.fps_base, 1.0 / fk['frame_time']

    counts_ok = blender_frames == fk['frame_count'] and len(bones) == fk['joint_count']
    summary = "frames=%s/%d bones=%d/%d fps=%.6g/%.6g" % (
        blender_frames, fk['frame_count'], len(bones), fk['joint_count'], blender_fps, our_fps)
    if not counts_ok:
        raise CheckFailed(summary + " (count mismatch)")
    if abs(blender_fps - our_fps) > 1e-5 * our_fps:
        raise CheckFailed(summary + " (frame rate mismatch)")

    # Bone for each joint, by the name the importer gives it (it may differ from the joint's).
    mapping, renamed = {}, 0
    for joint in joints:
        name = blender_bone_name(joint)
        if name not in bones:
            raise CheckFailed("%s (no bone %r for joint %r)" % (summary, name, joint))
        mapping[joint] = name
        renamed += name != joint
    if renamed:
        summary += " renamed=%d" % renamed

    to_bvh = axis_conversion(from_forward=AXIS_FORWARD, from_up=AXIS_UP).to_4x4().inverted()
    scene = bpy.context.scene
    worst = (0.0, None, None)
    for entry in fk['frames']:
        frame = entry['frame']
        scene.frame_set(FRAME_START + frame)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        arm_eval = arm.evaluated_get(depsgraph)
        world = to_bvh @ arm_eval.matrix_world
        positions = entry['positions']
        if len(positions) != len(joints):
            raise CheckFailed("frame %d lists %d joints" % (frame, len(positions)))
        for joint, ours in positions.items():
            head = world @ arm_eval.pose.bones[mapping[joint]].head
            err_mm = (head - Vector(ours)).length * unit * 1000.0
            if not math.isfinite(err_mm):
                err_mm = math.inf
            if err_mm > worst[0] or worst[1] is None:
                worst = (err_mm, joint, frame)
    ok = worst[0] <= TOLERANCE_MM
    frames = ','.join(str(e['frame']) for e in fk['frames'])
    return ok, "%s max_err_mm=%.6f worst=%s@%d checked_frames=%s" % (
        summary, worst[0], worst[1], worst[2], frames)


def main():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    try:
        jobs = parse_args(argv)
    except ValueError as e:
        print("check_import: error: %s" % e)
        return 2
    failures = 0
    for bvh_path, json_path, unit in jobs:
        try:
            ok, text = check_one(bvh_path, json_path, unit)
        except CheckFailed as e:
            ok, text = False, str(e)
        except Exception as e:  # an importer crash is a failure of this file, not of the run
            traceback.print_exc()
            lines = str(e).strip().splitlines() or ['']
            last = ([l for l in lines if re.match(r'\w*(Error|Exception): ', l)] or lines)[-1]
            ok, text = False, "exception: %s: %s" % (type(e).__name__, last)
        failures += not ok
        print("check_import: %s file=%s %s" % ("OK" if ok else "FAIL", bvh_path, text),
              flush=True)
    print("check_import: %d of %d files passed (tolerance %g mm)" % (
        len(jobs) - failures, len(jobs), TOLERANCE_MM), flush=True)
    return 1 if failures else 0


status = main()
if status:
    sys.stdout.flush()
    sys.exit(status)
