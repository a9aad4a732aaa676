"""Experiment support: seeded synthetic FOONs and resumable experiment grids."""
