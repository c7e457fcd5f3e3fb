"""Listen while looking: the camera frame taken and its perception begun while the person speaks.

Perception's command-free part (``Pipeline.look``: the table, the objects on it, their segmentation
for each colour in view) does not need the words, so it runs on a worker thread while the recogniser
works (or while the person is still talking, from the moment their voice starts); the turn then
decides on it as soon as the command is known. One look at a time; a look belongs to the world as
it was when its frame was taken, so anything that moves the arm or the objects drops it
(``forget``), and a turn whose look is gone looks again.
"""

from __future__ import annotations

import logging
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Callable

from saygrasp.core.camera import RGBDFrame
from saygrasp.perception.look import SceneLook

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Ahead:
    """A frame and its look in progress."""

    frame: RGBDFrame
    scene: Future[SceneLook]

    def wait(self) -> SceneLook:
        return self.scene.result()


class LookAhead:
    """``start(frame, look)`` begins ``look(frame)`` on the worker; ``take()`` hands it to one turn."""

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="saygrasp-look")
        self._ahead: Ahead | None = None

    def start(self, frame: RGBDFrame, look: Callable[[RGBDFrame], SceneLook]) -> Ahead:
        self.forget()
        self._ahead = Ahead(frame, self._pool.submit(look, frame))
        return self._ahead

    @property
    def begun(self) -> bool:
        """A look is in progress or ready, for the next turn."""
        return self._ahead is not None

    def peek(self) -> Ahead | None:
        """The look begun for the next turn, left in place (the turn takes it later)."""
        return self._ahead

    def take(self) -> Ahead | None:
        """The look begun for this turn (it is the turn's now), or None."""
        ahead, self._ahead = self._ahead, None
        return ahead

    def forget(self) -> None:
        """The world changed (or the turn needs no perception): the look in progress no longer holds."""
        ahead, self._ahead = self._ahead, None
        if ahead is not None and not ahead.scene.cancel():
            ahead.scene.add_done_callback(_log_failure)

    def close(self) -> None:
        self.forget()
        self._pool.shutdown(wait=False, cancel_futures=True)


def _log_failure(future: Future) -> None:
    if not future.cancelled() and future.exception() is not None:  # the turn that wanted it looks again
        log.info("a look made ahead failed: %s", future.exception())
