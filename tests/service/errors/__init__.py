"""Tests of ``unsteady_frames.service.errors``: problems and the tables behind them."""
