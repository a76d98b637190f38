"""A Python client of the Unsteady Frames API, on httpx.

>>> from unsteady_frames_client import Client
>>> with Client("http://127.0.0.1:8000") as api:            # doctest: +SKIP
...     analysis = api.analyze(**api.report_example())
...     analysis.mav.velocity.direct                       # (N, 3), GS components
...     analysis.consistency["velocity"]["max_rel"]

Series are numpy masked arrays, masked where the JSON has null (undefined);
errors are :class:`ProblemError`.  The package needs httpx and numpy only
(pandas for ``Analysis.to_pandas``) and never imports the service.
"""

from unsteady_frames_client._version import __version__
from unsteady_frames_client.client import AsyncClient, Client
from unsteady_frames_client.errors import ProblemError, ProblemField
from unsteady_frames_client.results import Analysis, SeriesGroup
from unsteady_frames_client.retry import RetryPolicy

__all__ = [
    "Analysis",
    "AsyncClient",
    "Client",
    "ProblemError",
    "ProblemField",
    "RetryPolicy",
    "SeriesGroup",
    "__version__",
]
