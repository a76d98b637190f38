"""The per-sample maths of a chunk: each concept a numpy reference and its compiled kernel.

Rule of the house: a concept ``X`` with a compiled kernel has two modules side by
side, ``X_reference.py`` (vectorised numpy, readable, what the maths notes
describe) and ``X_kernel.py`` (a numba loop over the samples, the same order of
operations).  Both define the step function of :mod:`~unsteady_frames.core.kinematics.steps`
under the same name and with the same arguments (inputs, then the thresholds it
applies, then the output arrays of :mod:`~unsteady_frames.core.kinematics.arrays`;
a kernel writes 0 where an output's mask is False and returns whether every number
it wrote is finite);
``steps`` runs the kernel or the reference, whichever :func:`unsteady_frames.core.kernels.backend`
names, so the numpy fallback is the very reference the kernels are tested against
(``tests/test_kernels.py``), and the reference is tested against the closed forms on
its own (the core tests run on both backends).

- ``frenet``: Frenet frame, intrinsic kinematics and the degeneracy classification of
  one curve (math.md sections 2 and 7);
- ``transport``: Darboux omega and alpha, the transport theorem on rho = Q rbar (4);
- ``direct``: jets of T, N, B and of r = R + Q rbar (5), plus ``direct_dense`` (no
  kernel) for the frames known only densely (Bishop, attitude).  The direct modules
  never import the transport ones: the two approaches share inputs, not code;
- ``euler``: 3-1-3 angles, their rates and the body rates (6);
- ``motion``: speed, a_T and a_N of a pair v, a;
- ``inputs``: where the evaluated derivatives are finite, X, X', X'' copied out;
- ``rounding``: the rounding bounds of the Frenet jets;
- ``comparison``: the consistency report's per-chunk statistics (11).

The numba machinery the kernels share (backend choice, cache, decorator, 3-vector
primitives, warm-up) is :mod:`unsteady_frames.core.kernels`.
"""
