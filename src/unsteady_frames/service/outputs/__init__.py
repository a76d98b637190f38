"""Encoding answers: JSON, CSV, Arrow, compression, content negotiation, figures, errata.

The formats (:mod:`~.to_json`, :mod:`~.compression`, :mod:`~.negotiation`, :mod:`~.figures`)
stand alone; CSV builds on the JSON series, Arrow on CSV's table, the errata's JSON on the
analysis's.

May import the packages below it (:mod:`~unsteady_frames.service.compute`,
:mod:`~unsteady_frames.service.inputs`, :mod:`~unsteady_frames.service.schemas`,
:mod:`~unsteady_frames.service.ops`, :mod:`~unsteady_frames.service.errors`) and the core;
never what runs the work.
"""
