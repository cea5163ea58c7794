"""The model itself: the segments a patient gets, the patient as files, and the versions."""

from __future__ import annotations

from importlib.metadata import version
from typing import Annotated, Final

from fastapi import APIRouter, Query, Response

from app.contract.estimate import AnthropometryQuery, EstimateRequest, VersionOut
from app.contract.segments import SegmentsOut
from app.service.estimate import export_text, segments_of
from app.service.files import EXPORTS, attachment
from estimator import __version__
from estimator.body.anthropometry import TABLES
from estimator.estimate.envelope import DURATION_RANGE_S, FIT_TOLERANCE, HEIGHT_RANGE_M
from estimator.mechanics.engine import engine_info
from estimator.motion.trajectory import TRAJECTORIES

CONTRACT_VERSION: Final = "1"

router = APIRouter()


@router.get("/anthropometry", tags=["model"], summary="The segments the model assumes for a patient")
def anthropometry(query: Annotated[AnthropometryQuery, Query()]) -> SegmentsOut:
    """Return the table's shank, thigh, HAT (per leg for shank and thigh) and foot."""
    return segments_of(query)


def _export_route(fmt: str) -> None:
    media, filename = EXPORTS[fmt]

    def export(body: EstimateRequest) -> Response:
        return Response(export_text(body, fmt), media_type=media, headers=attachment(filename))

    export.__doc__ = f"Return the patient's {fmt.upper()} file ({filename})."
    router.add_api_route(
        f"/export/{fmt}",
        export,
        methods=["POST"],
        tags=["export"],
        summary=f"The patient's model or motion as {fmt}",
        response_class=Response,
        responses={200: {"description": filename, "content": {media: {"schema": {"type": "string"}}}}},
    )


for _fmt in EXPORTS:
    _export_route(_fmt)


@router.get("/version", tags=["service"], summary="Versions")
def version_info() -> VersionOut:
    """Return the product, contract, model and engine versions."""
    info = engine_info()
    return VersionOut(
        product="sts-torque",
        version=__version__,
        contract=CONTRACT_VERSION,
        anthropometry=list(TABLES),
        trajectories=list(TRAJECTORIES),
        closed_form={
            "form": "M*g*H*max(a_k + b_k*H/(g*T^2)) per joint and phase",
            "fit_tolerance": FIT_TOLERANCE,
            "height_range_m": list(HEIGHT_RANGE_M),
            "duration_range_s": list(DURATION_RANGE_S),
        },
        engines={
            "numpy": version("numpy"),
            "scipy": version("scipy"),
            "pinocchio": None if info is None else info.version,
        },
    )
