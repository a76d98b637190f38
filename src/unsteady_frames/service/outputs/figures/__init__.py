"""Figures of an analysis (the report's Figs. 2-6, corrected), rendered without pyplot.

:func:`unsteady_frames.service.outputs.figures.render.render_figure` is the entry point.
What a caller may ask of a figure (names, formats, sizes) is in
:mod:`unsteady_frames.service.outputs.figures.options`, which imports nothing, so that the
routes (in the server's process) read it without loading matplotlib.  The package itself
imports nothing.
"""
