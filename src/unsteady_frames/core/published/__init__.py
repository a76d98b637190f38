"""The course report's method as published, with its errors reproduced on purpose.

Nothing in this package is the right way to compute anything: it exists so
that the service can show what the report's formulas give beside what the
corrected ones give (math.md section 8), and which error does what.  The
corrected path (:mod:`unsteady_frames.core.analysis` and everything it imports) never
imports this package; a test keeps it so.

- :mod:`unsteady_frames.core.published.errors`: the four formula errors and the data-code
  error, by name, with the published and the corrected formula.
- :mod:`unsteady_frames.core.published.formulas`: the report's series for any set of those
  errors left in (the transport theorem and the direct derivative as the
  report's MATLAB computes them).
- :mod:`unsteady_frames.core.published.ablation`: every variant against the corrected
  truth, the table of issue 14.
- :mod:`unsteady_frames.core.published.measures`: how far one variant is off (its
  discrepancies) and Fig. 5's speed, a_T and a_N of one approach.
"""

from unsteady_frames.core.published.ablation import (
    AblationRow,
    ErrataResult,
    errata_analysis,
    variants,
)
from unsteady_frames.core.published.errors import (
    DATA_ERROR,
    ERRORS,
    FORMULA_ERRORS,
    PUBLISHED_FIRST_SAMPLE,
    PublishedError,
)
from unsteady_frames.core.published.formulas import PublishedKinematics, published_kinematics
from unsteady_frames.core.published.measures import Discrepancy

__all__ = [
    "DATA_ERROR",
    "ERRORS",
    "FORMULA_ERRORS",
    "PUBLISHED_FIRST_SAMPLE",
    "AblationRow",
    "Discrepancy",
    "ErrataResult",
    "PublishedError",
    "PublishedKinematics",
    "errata_analysis",
    "published_kinematics",
    "variants",
]
