"""The report's errors, by name (math.md section 8), for the ablation and the docs.

Each entry says what the report's MATLAB does, what the corrected method
does, and why.  Every variant of :mod:`unsteady_frames.core.published.formulas` is a set of
these names: the errors left in.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PublishedError:
    """One error of the report, reproduced on purpose by :mod:`unsteady_frames.core.published`.

    Attributes
    ----------
    name : str
        Identifier used in the API and the ablation table.
    number : int
        Its number in math.md section 8.
    title : str
        A few words.
    published : str
        The formula or line as the report has it.
    corrected : str
        The formula the service uses.
    why : str
        Why the published one is wrong, in a sentence or two.
    """

    name: str
    number: int
    title: str
    published: str
    corrected: str
    why: str


TRANSPOSE = PublishedError(
    name="transpose",
    number=1,
    title="Which way the matrix goes",
    published="r = R + G rbar, with G = [T; N; B] (the frame vectors as rows)",
    corrected="r = R + Q rbar, with Q = G^T = [T N B] (the frame vectors as columns)",
    why=(
        "G maps GS components to Frenet ones; rbar is given in Frenet components, so it "
        "needs the opposite map. The report's G rbar is used everywhere: in r, in the "
        "transport theorem's G rbar, G rbar', G rbar'', and in the direct derivative of r."
    ),
)
FULL_POSITION = PublishedError(
    name="full_position",
    number=2,
    title="Relative position in the transport theorem",
    published="a = R'' + G rbar'' + alpha x r + 2 omega x G rbar' + omega x (omega x r)",
    corrected="a = R'' + Q rbar'' + alpha x rho + 2 omega x Q rbar' + omega x (omega x rho)",
    why=(
        "The rotating-frame terms act on the position relative to the rotating origin "
        "(the mothership), rho = Q rbar; with the full r they add "
        "alpha x R + omega x (omega x R), which grows with the distance from the ground station."
    ),
)
EULER_ATAN = PublishedError(
    name="euler_atan",
    number=3,
    title="Euler angles from atan, of the wrong matrix",
    published=(
        "phi = atan(G13 / -G23), theta = atan(sqrt(1 - G33^2) / G33), psi = atan(G31 / G32), "
        "first sample moved from t = 0 to 1e-4"
    ),
    corrected=(
        "phi = atan2(G31, -G32), theta = atan2(hypot(G31, G32), G33), psi = atan2(G13, G23); "
        "no sample moved"
    ),
    why=(
        "atan of a quotient loses the quadrant and divides by zero where the denominator "
        "vanishes (at t = 0 on the report's example, hence the moved sample); reading phi "
        "from G13, G23 and psi from G31, G32 gives the 3-1-3 angles of G^T, not of G."
    ),
)
OMEGA_COMPONENTS = PublishedError(
    name="omega_components",
    number=4,
    title="Body-frame angular velocity used as GS components",
    published="w = wbf (the 3-1-3 body rates, Frenet components) in cross(w, G rbar)",
    corrected="omega = Q omega_F (GS components; equals the Darboux vector s tau T + s kappa B)",
    why=(
        "The body-rate formula gives the angular velocity in the rotating frame's own "
        "components; the transport theorem is written in GS components and needs Q omega_F. "
        "alpha = d(omega)/dt inherits the error."
    ),
)
DATA_COLUMN = PublishedError(
    name="data_column",
    number=5,
    title="The data file's binormal column",
    published="bread = Pos_read(:,1) (the time column)",
    corrected="bread = Pos_read(:,4) (the fourth column: rbar_B)",
    why="The first column of the file is time; rbar_B is the fourth.",
)

FORMULA_ERRORS: tuple[PublishedError, ...] = (
    TRANSPOSE,
    FULL_POSITION,
    EULER_ATAN,
    OMEGA_COMPONENTS,
)
"""The four formula errors, in math.md's order."""

DATA_ERROR: PublishedError = DATA_COLUMN
"""The data-code error: only when the MAV is read from a file as published."""

ERRORS: dict[str, PublishedError] = {e.name: e for e in (*FORMULA_ERRORS, DATA_COLUMN)}
"""Every error by name."""

PUBLISHED_FIRST_SAMPLE = 1e-4
"""The time the report's MATLAB puts in place of its first sample, t = 0 (``time(1,:) = .0001``)."""
