"""Real cameras: capture one RGB-D frame into a frame folder (``core/frame_io.py``) for ``saygrasp run --frame``."""
