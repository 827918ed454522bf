"""`datagen overlay`: datagen's bands rendered alone (datagen/render/sheets.py) and composited physically over real
photographs, out = T * photo_blurred + L. The recipe (config.py), reading photos, depth and intrinsics (photos.py),
placing bands in front of the photo's nearest surface (placement.py), band hue / saturation / lightness (hsl.py),
the compositing and the hazy lobe's blur (composite.py), whole-image augmentations (augment.py) and one photo (or
stereo pair) end to end into a scene directory (pipeline.py). Sits where `run` sits: above render and scene_dir."""
