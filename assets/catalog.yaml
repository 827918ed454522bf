# Bundled, read-only defaults: a fresh clone renders meaningful scenes with no downloads and no library.
# - source: pybullet_data   meshes inside the pybullet wheel (zlib licence); `size` is their largest extent in m
#                           (their files have no reliable units); `up` is the file's up axis.
# - source: generated       procedural warehouse items (datagen/assets/generators/), textured, with UVs; with
#                           `products: N` a product line: N products KIND_00.. of one generator kind, each with
#                           sizes drawn from real retail dimensions (generators/products.py) and its own print.
# - source: primitive       analytic box / sphere / cylinder, sized by the recipe's objects.size (exact geometry,
#                           so ground truth can be checked analytically).
# Bundled meshes and generated items are imported on first use into the cache ($DATAGEN_CACHE or
# ~/.cache/datagen/bundled), exactly like user files: nothing generated is committed.
# Tag `by_name`: left out of the pool "*" (which means: every product, bundled or in your library); a pool
# still gets these by id, `category:`, `tag:` or `origin:` (e.g. `pool: [category:blob]`).
assets:
  duck:       {source: pybullet_data, path: duck.obj,               category: toy,      size: 0.10, up: y, tags: [by_name]}
  bunny:      {source: pybullet_data, path: bunny.obj,              category: figurine, size: 0.10, tags: [by_name]}
  mug:        {source: pybullet_data, path: objects/mug.obj,        category: mug, tags: [by_name]}
  soccerball: {source: pybullet_data, path: soccerball.obj,         category: ball,     size: 0.09, tags: [by_name]}
  blob_000:   {source: pybullet_data, path: random_urdfs/000/000.obj, category: blob,   size: 0.07, tags: [by_name]}
  blob_001:   {source: pybullet_data, path: random_urdfs/001/001.obj, category: blob,   size: 0.07, tags: [by_name]}
  blob_002:   {source: pybullet_data, path: random_urdfs/002/002.obj, category: blob,   size: 0.07, tags: [by_name]}
  blob_003:   {source: pybullet_data, path: random_urdfs/003/003.obj, category: blob,   size: 0.07, tags: [by_name]}
  box:        {source: primitive, primitive: box,      category: box, tags: [by_name]}
  sphere:     {source: primitive, primitive: sphere,   category: ball, tags: [by_name]}
  cylinder:   {source: primitive, primitive: cylinder, category: can, tags: [by_name]}
  # procedural warehouse items: `item` is a variant of datagen/assets/generators/registry.py DEFAULT_ITEMS (or give
  # `kind` and `params`); cartons and cans are convex, so one hull is their exact collider
  carton_small:     {source: generated, item: carton_small,     category: carton, collision: hull}
  carton_cereal:    {source: generated, item: carton_cereal,    category: carton, collision: hull}
  carton_flat:      {source: generated, item: carton_flat,      category: carton, collision: hull}
  can_soda:         {source: generated, item: can_soda,         category: can,    collision: hull}
  can_food:         {source: generated, item: can_food,         category: can,    collision: hull}
  can_tall:         {source: generated, item: can_tall,         category: can,    collision: hull}
  bottle_water:     {source: generated, item: bottle_water,     category: bottle}
  bottle_detergent: {source: generated, item: bottle_detergent, category: bottle}
  pouch_snack:      {source: generated, item: pouch_snack,      category: pouch}
  pouch_small:      {source: generated, item: pouch_small,      category: pouch}
  blister_card:     {source: generated, item: blister_card,     category: blister}
  tube_toothpaste:  {source: generated, item: tube_toothpaste,  category: tube}
  # product lines (what "*" draws, with the items above and your library): convex kinds collide as one hull,
  # the others (bottles, pouches, bags, blister cards, tubes) as a convex decomposition
  carton:   {source: generated, kind: carton,  products: 16, category: carton}
  can:      {source: generated, kind: can,     products: 12, category: can}
  bottle:   {source: generated, kind: bottle,  products: 12, category: bottle}
  jar:      {source: generated, kind: jar,     products: 12, category: jar}
  pouch:    {source: generated, kind: pouch,   products: 12, category: pouch}
  polybag:  {source: generated, kind: polybag, products: 12, category: polybag}
  blister:  {source: generated, kind: blister, products: 12, category: blister}
  tube:     {source: generated, kind: tube,    products: 10, category: tube}
  book:     {source: generated, kind: book,    products: 14, category: book}
  folded:   {source: generated, kind: folded,  products: 12, category: folded_goods}
