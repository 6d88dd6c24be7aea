"""Established codes run on the project's samples, as independent references (optional extras)."""
