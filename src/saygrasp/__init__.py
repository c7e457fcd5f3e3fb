"""saygrasp: say what to pick up, and a robot arm grasps it.

Layers, each importing only itself and the layers below (docs/architecture.md):
``core`` (the contracts and the maths) < ``objects``, ``arms`` (the object library, the arm
models) < the stages ``speech``, ``language``, ``sim``, ``sensors``, ``perception``, ``grasp``,
``robot`` (never each other) < ``app`` (the product: ``app.pipeline`` is the one module that
knows every stage) < ``eval`` (the benchmarks, built on ``app``) < ``cli`` (the ``saygrasp``
command). ``examples/`` shows each stage's public API in a short script.
"""

__version__ = "0.1.0"
