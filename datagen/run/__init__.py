"""Running a dataset: one scene end to end with retries (pipeline.py: layouts -> physics -> render -> scene_dir),
the scene task every executor runs (worker.py), the local process pool (local.py), Ray (ray_executor.py), the
run log (runlog.py) and its summary (report.py); a frozen RunConfig (config.py) carries what every scene of a
run shares. Imports everything below it; only `cli` imports it."""
