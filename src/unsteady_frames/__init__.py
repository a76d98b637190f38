"""Unsteady Frames: kinematics through moving, rotating reference frames.

Two layers: :mod:`unsteady_frames.core`, the numeric engine (numpy, scipy,
sympy, numba; no HTTP), and :mod:`unsteady_frames.service`, the FastAPI
service over it.  The core never imports the service.
"""

from unsteady_frames_client._version import __version__

__all__ = ["__version__"]
