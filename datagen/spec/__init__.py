"""The data every stage hands on: SceneSpec and its parts (models.py), the per-scene random streams (seeding.py)
and the plain arrays a render produces for writers (sample.py: Sample, ViewSample, GroundTruth, SensorDepth).
Pure data; imports nothing of datagen's but `recipe`."""
