"""Helpers the tests share: independent references (sympy, mpmath) and a live server."""
