"""Figures of the studies (μ curves, RAOs, time histories) drawn with matplotlib on its file-only backend."""
