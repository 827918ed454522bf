# Bundled, read-only assets. `source: pybullet_data` meshes ship inside the pybullet wheel (zlib licence), so a
# fresh install has them with no download; `source: procedural` shapes are generated from their primitive.
# Each mesh is loaded with trimesh, cleaned and scaled per object to the recipe's target size.
assets:
  duck:      {source: pybullet_data, path: duck.obj,       category: toy}
  bunny:     {source: pybullet_data, path: bunny.obj,      category: figurine}
  mug:       {source: pybullet_data, path: objects/mug.obj, category: mug}
  soccerball: {source: pybullet_data, path: soccerball.obj, category: ball}
  blob_000:  {source: pybullet_data, path: random_urdfs/000/000.obj, category: blob}
  blob_001:  {source: pybullet_data, path: random_urdfs/001/001.obj, category: blob}
  blob_002:  {source: pybullet_data, path: random_urdfs/002/002.obj, category: blob}
  blob_003:  {source: pybullet_data, path: random_urdfs/003/003.obj, category: blob}
  blob_004:  {source: pybullet_data, path: random_urdfs/004/004.obj, category: blob}
  blob_005:  {source: pybullet_data, path: random_urdfs/005/005.obj, category: blob}
  box:       {source: procedural, primitive: box,      category: box}
  sphere:    {source: procedural, primitive: sphere,   category: ball}
  cylinder:  {source: procedural, primitive: cylinder, category: can}
