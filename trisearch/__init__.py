"""trisearch: a reference implementation of Yang's distributed multi-robot search (S3)."""

__version__ = "0.1.0"
