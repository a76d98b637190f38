"""What users send, turned into checked requests: JSON bodies, uploads, data files, limits.

Owns the strict JSON parser (:mod:`~.json_body`), the upload parser (:mod:`~.uploads`:
data files and the ``request`` field into one request), the frame inputs read into core
specs (:mod:`~.frames`) and the checks of a request's sizes against the app's limits
(:mod:`~.limit_checks`).  The upload parser builds on the other three; they are independent.

May import :mod:`~unsteady_frames.service.schemas`, :mod:`~unsteady_frames.service.ops`,
:mod:`~unsteady_frames.service.errors` and the core; never what runs or answers a request.
"""
