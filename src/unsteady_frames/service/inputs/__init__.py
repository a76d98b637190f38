"""What users send, turned into checked requests: JSON bodies, uploads, data files, limits.

Owns the strict JSON parser (:mod:`~.json_body`), the upload parser (:mod:`~.uploads`:
data files and the ``request`` field into one request), the frame inputs read into core
specs (:mod:`~.frames`), the checks of a request's sizes against the app's limits
(:mod:`~.limit_checks`) and the flight-log parts (:mod:`~.log_parts`: a log written to a
temporary file, read with the core's readers, removed).  The upload parser builds on the other
four; they are independent.

May import :mod:`~unsteady_frames.service.schemas`, :mod:`~unsteady_frames.service.ops`,
:mod:`~unsteady_frames.service.errors` and the core; never what runs or answers a request.
"""
