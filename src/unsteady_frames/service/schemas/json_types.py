"""The JSON shapes the response models are made of, and their base model.

Units are the user's: lengths and times as the expressions use them,
velocities length/time, accelerations length/time^2, angles rad, angular rates
rad/time.  ``null`` marks a value undefined at that sample (a vector or matrix
is ``null`` as a whole).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

Vector = Annotated[list[float], Field(min_length=3, max_length=3)]
"""Three components (GS x, y, z or T, N, B)."""
Vectors = list[Vector | None]
"""A vector series: one per sample, null where undefined."""
Scalars = list[float | None]
"""A scalar series: one per sample, null where undefined."""
Matrix = Annotated[list[Vector], Field(min_length=3, max_length=3)]
"""A 3 x 3 matrix, row by row."""


class ResponseModel(BaseModel):
    """Base of every response model: no field beyond the declared ones.

    The tests validate real responses against the models, so an undeclared
    field in the output fails them: the documentation cannot drift.
    """

    model_config = ConfigDict(extra="forbid")
