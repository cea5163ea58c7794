"""Heavy requests bounded: a few at once, a short queue, and a plain "busy" beyond it.

A simulation of the largest size the contract allows, a recorded rise with its noise band,
a large batch or a population each take seconds of a core and tens of megabytes; many at
once would take minutes each and the worker's memory with them. So at most
``STS_HEAVY_CONCURRENCY`` of them run at once (the server's cores by default), at most
``STS_HEAVY_QUEUE`` more wait for a turn, and any further one is answered at once with 503,
a ``Retry-After`` header and a problem document saying what to do. The work itself runs
in the thread pool, off the event loop, so ``/healthz`` and single estimates are answered
meanwhile.

Routes take a turn with the :data:`HeavyTurn` dependency (held until the route returns,
whatever it raises), or with ``async with`` :func:`turn` where only part of a route is heavy.

Work that is not heavy but takes a core for some tens of milliseconds (a device's fit, the
first for a patient never seen) runs in the thread pool through :func:`in_thread`, one at a
time per worker (:data:`LOCK_BOUND_THREADS`): it is small numpy calls and Python, held by the
interpreter's lock, so a second thread only takes turns at the lock with the first, and the
turns cost more than they share (bench/RESULTS.md, 2026-12-22, third pass: two fits at once
took some 65 ms of CPU each, one at a time 39). The rest wait their turn without a thread,
and the pool's other routes (a profile's change) are not kept waiting for threads.
"""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from contextlib import AbstractAsyncContextManager, asynccontextmanager
from functools import partial
from typing import Final, TypeVar

import anyio
import anyio.to_thread
from fastapi import Depends, HTTPException, Request

from app.i18n import N_, _

#: Batches of more requests than this take a turn; smaller ones are answered as they come.
LARGE_BATCH: Final = 100

#: Lock-bound work (:func:`in_thread`) run at once per worker: one, as the interpreter's lock
#: runs it anyway (module notes). [-]
LOCK_BOUND_THREADS: Final = 1

#: What a refused request is told to wait before it asks again. [s]
RETRY_AFTER_S: Final = 10

BUSY: Final = N_(
    "The server is busy with other long calculations (simulations, recorded rises, large "
    "batches or populations). Nothing was computed for this request: send it again in "
    "{seconds} seconds."
)


T = TypeVar("T")


class HeavyWork:
    """At most ``concurrency`` heavy requests at once and ``queue`` waiting (one per application).

    ``threads`` bounds the work run through :func:`in_thread` to :data:`LOCK_BOUND_THREADS` at once.
    """

    def __init__(self, concurrency: int, queue: int) -> None:
        self._turns = anyio.Semaphore(concurrency)
        self._queue = queue
        self._waiting = 0
        self.threads = anyio.CapacityLimiter(LOCK_BOUND_THREADS)

    @property
    def waiting(self) -> int:
        """The requests waiting for a turn now."""
        return self._waiting

    @asynccontextmanager
    async def turn(self) -> AsyncIterator[None]:
        """Hold one turn while the body runs, after waiting for it in the queue.

        Raises
        ------
        fastapi.HTTPException
            503 with ``Retry-After`` when every turn is taken and the queue is full.
        """
        if self._turns.value == 0 and self._waiting >= self._queue:
            raise HTTPException(
                status_code=503,
                detail=_(BUSY).format(seconds=RETRY_AFTER_S),
                headers={"Retry-After": str(RETRY_AFTER_S)},
            )
        self._waiting += 1
        try:
            await self._turns.acquire()
        finally:
            self._waiting -= 1
        try:
            yield
        finally:
            self._turns.release()


def turn(request: Request) -> AbstractAsyncContextManager[None]:
    """Return a turn of the serving app's heavy work, to hold with ``async with``."""
    heavy: HeavyWork = request.app.state.heavy
    return heavy.turn()


async def in_thread(request: Request, fn: Callable[..., T], *args: object) -> T:
    """Return ``fn(*args)`` computed in a worker thread, :data:`LOCK_BOUND_THREADS` at once per worker."""
    heavy: HeavyWork = request.app.state.heavy
    return await anyio.to_thread.run_sync(partial(fn, *args), limiter=heavy.threads)


async def _held(request: Request) -> AsyncIterator[None]:
    async with turn(request):
        yield


#: A route's dependency on a heavy-work turn, released as soon as the route function returns.
HeavyTurn: Final = Depends(_held, scope="function")
