"""Choose MuJoCo's headless OpenGL backend before mujoco is imported.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, so the
choice must happen before that. If the user set ``MUJOCO_GL`` we respect it.
Otherwise we try EGL (fast, needs libEGL) in a throw-away subprocess and fall
back to OSMesa (pure software, needs Debian's ``libosmesa6``) when it fails.
The probe runs at most once per process (~1 s).
"""

from __future__ import annotations

import importlib
import logging
import os
import subprocess
import sys

log = logging.getLogger(__name__)
# PyOpenGL logs an INFO line about its optional accelerator module on every import.
logging.getLogger("OpenGL").setLevel(logging.WARNING)

_PROBE = (
    "import mujoco\n"
    "m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size=\".1\"/></worldbody></mujoco>')\n"
    "r = mujoco.Renderer(m, 8, 8)\n"
    "r.update_scene(mujoco.MjData(m))\n"
    "r.render()\n"
)


def probe_backend(backend: str, timeout: float = 30.0) -> bool:
    """True if ``backend`` can create a context and render, tested in a subprocess."""
    env = dict(os.environ, MUJOCO_GL=backend)
    if backend == "osmesa":
        env["PYOPENGL_PLATFORM"] = "osmesa"
    try:
        res = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, timeout=timeout)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return res.returncode == 0


def ensure_gl_backend() -> str:
    """Set ``MUJOCO_GL`` (egl, else osmesa) if unset; return the backend in use."""
    chosen = os.environ.get("MUJOCO_GL")
    if chosen:
        return chosen
    late = "mujoco" in sys.modules
    if late and "OpenGL" in sys.modules:
        log.warning("mujoco and PyOpenGL were imported before the GL backend was chosen; set MUJOCO_GL=egl")
        return "default"
    for backend in ("egl", "osmesa"):
        if probe_backend(backend):
            os.environ["MUJOCO_GL"] = backend
            if backend == "osmesa":
                os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
                log.info("EGL is not available; rendering with OSMesa (slower)")
            if late:
                _reload_mujoco_gl()
            return backend
    # Neither works: leave it unset; rendering will fail with a clear SimError later.
    log.warning("neither EGL nor OSMesa could render; set MUJOCO_GL yourself")
    return "none"


def _reload_mujoco_gl() -> None:
    """mujoco was imported first (e.g. by the object library): let its GL module re-read MUJOCO_GL.

    ``mujoco.Renderer`` looks ``gl_context.GLContext`` up at construction, so
    re-executing that module is enough while no OpenGL context exists yet.
    """
    # Imported here, never at the top: this module runs before mujoco may be imported (see the module doc).
    from mujoco.rendering.classic import gl_context

    importlib.reload(gl_context)
