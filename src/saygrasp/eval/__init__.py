"""Evaluation, built on ``app``: benchmark suites (``suites``), episodes scored against the
simulator's ground truth (``episode``), the clutter-removal protocol (``clutter``), the papers'
metrics (``metrics``, ``perception_metrics``) and the runner (``bench``). ``app`` never imports it."""
