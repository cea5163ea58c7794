"""The closed-loop simulation of the rise: will these motors stand this patient up?"""

from __future__ import annotations

from fastapi import APIRouter

from app.api.responses import heavy, problem
from app.contract.simulate import SimulateRequest, SimulateResponse
from app.service.simulate import run_simulation

router = APIRouter(tags=["simulate"])


@router.post(
    "/simulate",
    summary="Simulate the rise with these motors and this controller",
    **heavy({501: problem("A server without the Pinocchio engine.")}),
)
def simulate_route(body: SimulateRequest) -> SimulateResponse:
    """Return the verdict, tracking and torques of the rise simulated on Pinocchio's forward dynamics.

    A plain function, so FastAPI runs it in its thread pool: a simulation takes up to seconds,
    which must not hold up the event loop's other requests; it waits for a heavy-work turn.
    """
    response, _ = run_simulation(body)
    return response
