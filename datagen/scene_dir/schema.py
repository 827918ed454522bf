"""The scene directory's one schema (docs/scene-format.md): every file name and EXR channel a
writer, reader, checker or exporter uses comes from here.

    OUT/classes.json  OUT/runs/*.jsonl  OUT/scenes/{index:06d}/scene.json
    OUT/scenes/{index:06d}/{view}/camera.json, rgb.png, depth.exr, ...  (the names below)
    OUT/scenes/{index:06d}/crops/c{id:03d}/{view}/...  and crop.json
"""
from __future__ import annotations

SCENES = "scenes"                        # OUT/scenes/{index:06d}/, one directory per scene
RUNS = "runs"                            # OUT/runs/*.jsonl, the run logs
CLASSES_JSON = "classes.json"            # OUT/classes.json: semantic and material class ids -> names
SCENE_JSON = "scene.json"                # the resolved SceneSpec, written last (its presence means complete)
CAMERA_JSON = "camera.json"              # per view: K, world_to_camera, size (+ baseline, stereo_pair)
CROPS = "crops"                          # per scene: crops/c{container_id:03d}/{view}/
CROP_JSON = "crop.json"

RGB = "rgb.png"                          # sRGB 8-bit, with barriers
RGB_NOBARRIER = "rgb_nobarrier.png"      # same camera and seed, ignored barriers removed
RGB_NOPACKAGING = "rgb_nopackaging.png"  # same camera and seed, every barrier removed (hard plastic too)
NOISY_SUFFIX = "_noisy.png"             # render.keep_noisy: rgb_noisy.png, ... (the images before denoising)
RGB_EXR = "rgb.exr"                      # linear float RGB, on request
DEPTH = "depth.exr"                      # float32 planar z (m), ground-truth policy
DEPTH_FIRST = "depth_first.exr"          # z of the first surface of any kind (scenes with barriers)
DEPTH_BACK = "depth_back.exr"            # z where the ray leaves the first-hit object (when enabled)
OBJECT_DEPTH = "object_depth.exr"        # depth_back - depth
DEPTH_SENSOR = "depth_sensor.exr"        # simulated sensor depth, 0 = hole
DISPARITY = "disparity.exr"              # stereo views
NORMAL = "normal.exr"                    # camera-frame unit normals
INSTANCE = "instance.png"                # uint16
SEMANTIC = "semantic.png"                # uint16
MATERIAL = "material.png"                # uint8 material class 0..5
BARRIER_MASK = "barrier_mask.png"        # uint8 0/1
PACKAGING = "packaging.png"              # uint8 0 none, 1 soft, 2 hard
IR_LEFT = "ir_left.png"                  # active stereo's grey pair
IR_RIGHT = "ir_right.png"
TRANSMITTANCE = "transmittance.exr"      # `datagen overlay`: RGB transmittance through the bands (1 outside)
SPP = "spp.png"                          # uint16 samples per pixel of rgb (adaptive sampling, barrier_spp_factor)

DEPTH_CHANNEL = "Z"                      # the one channel of every depth EXR
DISPARITY_CHANNEL = "D"
NORMAL_CHANNELS = ("X", "Y", "Z")


def noisy(stem: str) -> str:
    """The raw (not denoised) image beside a denoised one: "rgb" -> rgb_noisy.png."""
    return f"{stem}{NOISY_SUFFIX}"


def scene_name(index: int) -> str:
    """A scene directory's name under OUT/scenes/."""
    return f"{index:06d}"
