"""The version of Unsteady Frames, written here once.

Both distributions read it: the service's (``pyproject.toml``, which packages this
client too) and the client's own (``client/pyproject.toml``), through setuptools'
``attr:`` directive; it lives in the client because ``client/`` is the one folder
both contain.  The service's ``FastAPI(version=...)``, hence the OpenAPI document's
``info.version``, comes from the installed distribution's metadata, and
``tests/test_version.py`` checks that every place agrees.
"""

__version__ = "0.2.0"
