"""WebDataset shards of complete scene directories (writer.py: samples per scene, view, stereo pair or crop,
split by scene, finalised by rename) and the reader of scene directories and shards as plain numpy dicts
(reader.py). Imports `scene_dir` and the exporters' split; never the renderer."""
