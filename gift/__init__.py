"""GIFT: Glove-Inferred Force Transfer."""
__version__ = "0.1.0"
