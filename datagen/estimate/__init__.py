"""`datagen estimate`: render a few scenes of a recipe the way a run does (measure.py, in one worker process,
worker.py), split each scene's time into what is fixed, what grows with pixels and what grows with samples
(model.py), and project time, CPU-hours and disk for N scenes on W workers (plan.py), printed as a table or
JSON (table.py). Plain data in measurement.py. Imports `recipe`, `scene_dir`, `run` and `render`; only `cli`
imports it."""
