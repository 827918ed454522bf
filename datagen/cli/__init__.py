"""The command line, the top of the package: nothing imports it. main.py is the `datagen` group; one module per
command group (render.py: render, rerender; shard.py; check.py: verify, stats, preview; export.py; assets.py;
materials.py; report.py), the options they share in options.py. It may import every other sub-package."""
