"""Readers and writers, one module per format family; nothing outside io/ knows a file format."""
