"""The only package that imports mitsuba / drjit: backend choice (backend.py), the scene dict of a spec
(scene_dict.py) and its BSDFs, emitters and films (materials.py, emitters.py, cie.py), datagen's BSDF plugins
(bsdfs.py) and integrator (integrator.py), the kernel palette (kernel_palette.py), loading and path tracing
(load.py), the denoiser's guides and OIDN denoising (guides.py, denoise.py), the colour camera's noise
(camera_noise.py, numpy only), ground-truth ray casts (groundtruth.py) and their re-cast of a written scene for
`datagen verify` (recast.py), simulated sensor depth (sensor_depth.py), material swatches (swatches.py) and the
kernel-compile seconds `datagen estimate` takes out of a scene's time (compile_time.py). Imports the data
packages below it; nothing outside `run`, `estimate` and `cli` imports it (`checks` gets the re-cast from
its caller)."""
