"""Presentation: report text, recipes a person can follow, pictures, progress."""
