"""Running the service: settings, limits, logging, metrics, refusals and process start-up.

Owns the settings (:mod:`~.settings`), the limits' numbers and variables (:mod:`~.limits`),
the logger and its JSON lines, the metrics, the one counted refusal (:mod:`~.refusals`) and
the process start-up.  Settings, limits, logging and start-up import nothing of the service;
metrics and refusals build on them.

May import :mod:`~unsteady_frames.service.errors` and the core.
"""
