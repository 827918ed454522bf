"""Recipes: YAML -> frozen, validated models (models.py), the distributions they draw from (distributions.py),
material-family models (families.py), bundled data files (resources.py) and the error messages that name the file
and key (validation.py). The bottom of the package: imports nothing of datagen's but `spec`."""
