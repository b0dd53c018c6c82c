"""Planners written in Python, shipped as examples (docs/python.md)."""
