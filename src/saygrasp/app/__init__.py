"""The product, built on the stages: the pipeline (``pipeline``, its results in ``results``), the
simulated run (``sim_run``) and the frame run (``frame_run``), output folders, run records,
reports and the questions asked back."""
