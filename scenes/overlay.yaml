# `datagen overlay PHOTOS OUT`: datagen's elastic bands rendered in front of real photos and composited physically
# (out = T * photo_blurred + L). Band sizes and materials, the lighting and the render settings come from
# `recipe`; this file says how many bands, where, how tinted and whether to augment the whole image.
name: overlay
recipe: shelf.yaml                 # relative to this file
render:
  spp: 64                          # the sheets alone render fast: more samples than a shelf scene
bands:
  count: {choice: [1, 2, 3]}
  angle_deg: {uniform: [-12, 12]}  # tilt in the image (0: level)
  front_gap: {uniform: [0.02, 0.05]}   # m before the nearest surface the photo's depth shows under a band
  distance: {uniform: [0.6, 1.0]}  # m from the camera, for photos without depth
  behind: 0.3                      # m from a band to what it covers, for photos without depth (the haze's blur)
  min_distance: 0.15
  camera_height: 1.2               # m: the camera in the recipe's lighting frame (lights stand as for a shelf)
hsl:                               # each band's tint: drawn always, recorded in scene.json overlay.bands
  hue_deg: {uniform: [0, 360]}
  saturation: {uniform: [0.0, 0.35]}
  lightness: {uniform: [0.8, 1.0]}
augment:                           # the paper's whole-image augmentations, on rgb and rgb_nobarrier alike
  enabled: false
  brightness: {uniform: [0.6, 1.2]}
  gain: {uniform: [[0.9, 0.9, 0.9], [1.1, 1.1, 1.1]]}
  box_blur_px: {choice: [1, 2, 3, 4]}
