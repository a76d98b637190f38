"""The one place a request is refused for what it would cost: a counter hooks in here.

Every refusal of resource governance (422 ``computation-too-large``, 503
``computation-timeout`` and ``server-busy``) goes through :func:`refuse`.
A metrics module appends a callable to :data:`REFUSAL_HOOKS`; it gets the
problem kind, and must be quick and never raise.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NoReturn

from unsteady_frames.service.errors.catalogue import ProblemKind
from unsteady_frames.service.errors.problem import ApiProblem, FieldError
from unsteady_frames.service.ops.logger import logger

REFUSAL_HOOKS: list[Callable[[ProblemKind], None]] = []
"""Called with the kind of every refusal, in the process that answers it."""


def refuse(
    kind: ProblemKind,
    detail: str,
    errors: Sequence[FieldError] = (),
    *,
    retry_after_s: float | None = None,
) -> NoReturn:
    """Raise the problem answer of a refusal (``Retry-After`` in whole seconds, if given)."""
    for hook in REFUSAL_HOOKS:
        try:
            hook(kind)
        except Exception:  # a broken counter must not change the answer
            logger.exception("refusal hook failed")
    headers = {}
    if retry_after_s is not None:
        headers["Retry-After"] = str(max(1, math.ceil(retry_after_s)))
    raise ApiProblem(kind, detail, errors, headers=headers)
