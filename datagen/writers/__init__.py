"""Writers turn Samples into files: the scene directory (master copy) and, later, shards and exports."""
