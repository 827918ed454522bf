"""The scene directory, the one format every later stage reads: the schema of file names and channels
(schema.py), image and EXR codecs (imageio.py), the writer that publishes a scene whole (writer.py, readme.py,
crops.py), remote destinations (destination.py) and the one reader (reader.py). Imports only `recipe` and `spec`
(and `durable`): writers take a Sample of plain arrays and never import the renderer."""
