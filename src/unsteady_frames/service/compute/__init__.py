"""The computation of one request through the core."""
