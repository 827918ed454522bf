"""The scene directory, the one format every later stage reads: the schema of file names and channels
(schema.py), image and EXR codecs (imageio.py), the atomic writer (writer.py, atomic.py, readme.py, crops.py),
remote destinations (destination.py) and the one reader (reader.py). Imports only `recipe` and `spec`: writers
take a Sample of plain arrays and never import the renderer."""
