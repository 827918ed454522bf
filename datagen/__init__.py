"""datagen: physically rendered synthetic data for robots that see through translucent barriers."""

__version__ = "0.1.0"
