"""Tests of the project's files: deployment, docs, lock, notebook, version."""
