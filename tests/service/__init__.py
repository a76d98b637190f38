"""Tests of ``unsteady_frames.service``, in process unless marked ``live``."""
