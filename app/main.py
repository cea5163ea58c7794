"""The FastAPI application: the API, the pages, liveness and local docs, wired together.

Every error leaves as an RFC 9457 problem document (:mod:`app.api.problems`). Nothing about
a patient is logged: the access log (``app.middleware``) writes method, path, status and
duration only, and uvicorn's own access log, which would include query strings, is off
(``make run``).
"""

from __future__ import annotations

import logging
import sys
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any, Final

from fastapi import FastAPI, Request
from fastapi.middleware.cors import CORSMiddleware
from fastapi.openapi.utils import get_openapi
from fastapi.responses import FileResponse, HTMLResponse
from fastapi.staticfiles import StaticFiles

from app import api, editors
from app.api.coalescer import Coalescer
from app.api.problems import handle_problems
from app.api.responses import EXTRA_COMPONENTS
from app.heavy import HeavyWork
from app.language import LanguageChoice
from app.middleware import ACCESS_LOG, Guard
from app.settings import Settings, get_settings
from app.store import Store, database_url
from app.web import editing
from app.web import router as web_router
from app.web.templating import STATIC_DIR, TEMPLATES
from estimator import __version__
from estimator.estimate.compute import estimate
from estimator.estimate.inputs import EstimateInput

DESCRIPTION: Final = """
Joint torques a powered prosthesis or exoskeleton needs for a patient to stand up from a
chair: a three-link sagittal model (shank, thigh, head-arms-trunk) through a seated trunk
lean and the rise, with a closed-form law per joint and motor ratings.

Units are in the field names. Moments are net joint moments of both legs: ankle
plantarflexor, knee and hip extensor positive. Errors are RFC 9457 problem documents
(`application/problem+json`) whose `errors` name each refused field by its dotted path.
"""


def _openapi(app: FastAPI) -> dict[str, Any]:
    if app.openapi_schema is None:
        schema = get_openapi(
            title=app.title, version=app.version, description=app.description, routes=app.routes
        )
        components = schema.setdefault("components", {}).setdefault("schemas", {})
        for model in EXTRA_COMPONENTS:  # those the routes define already are kept as they are
            extra = model.model_json_schema(ref_template="#/components/schemas/{model}")
            for name, definition in extra.pop("$defs", {}).items():
                components.setdefault(name, definition)
            components.setdefault(model.__name__, extra)
        app.openapi_schema = schema
    return app.openapi_schema


def _body_media_types(app: FastAPI) -> dict[str, tuple[str, ...]]:
    """Return, per POST path of the API, the media types its documented request body takes.

    Read from the OpenAPI document, so the Guard refuses (415) exactly what the published
    contract does not accept: JSON, or multipart for the file uploads.
    """
    out = {}
    for path, item in app.openapi()["paths"].items():
        body = item.get("post", {}).get("requestBody")
        if body is not None:
            out[path] = tuple(body["content"])
    return out


def _configure_access_log() -> None:
    if not ACCESS_LOG.handlers:
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("%(asctime)s access %(message)s"))
        ACCESS_LOG.addHandler(handler)
    ACCESS_LOG.setLevel(logging.INFO)


#: The pages that take a file and refuse one over the body limit in words (the Guard lets it in).
UPLOAD_PAGES: Final = ("/motors", "/recorded")
#: Warmed at start-up: the default patients' kinds (law, envelopes), so no request pays for them.
WARM_UP: Final = (EstimateInput(75.0, 1.75, "female"), EstimateInput(75.0, 1.75, "male"))


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Migrate the device store and derive the default patients' kinds once per worker before it serves."""
    store: Store = app.state.store
    store.migrate()
    for request in WARM_UP:
        estimate(request)
    yield
    store.close()


def create_app(settings: Settings | None = None) -> FastAPI:
    """Return a new application configured by ``settings`` (default: the environment)."""
    settings = settings or get_settings()
    app = FastAPI(
        lifespan=_lifespan,
        title="STS Torque",
        version=__version__,
        description=DESCRIPTION,
        docs_url=None,
        redoc_url=None,
        openapi_url="/openapi.json",
        # No OpenTelemetry: nothing about a request leaves the process, and no per-request cost.
        telemetry={"tracing": False, "metrics": False, "logs": False},
    )
    app.state.settings = settings
    app.state.coalescer = Coalescer()
    app.state.heavy = HeavyWork(settings.heavy_concurrency, settings.heavy_queue)
    app.state.store = Store(database_url(settings.database_url, settings.data_dir))
    app.state.editors = editors.parse(settings.editor_keys)
    app.openapi = lambda: _openapi(app)  # type: ignore[method-assign]

    handle_problems(app, settings)

    @app.get("/healthz", tags=["service"], summary="Liveness")
    async def healthz() -> dict[str, str]:
        """Return 200 while the process serves."""
        return {"status": "ok"}

    @app.get("/favicon.ico", include_in_schema=False)
    def favicon() -> FileResponse:
        """Return the icon, for browsers that ask for it before reading a page's link."""
        return FileResponse(STATIC_DIR / "favicon.svg", media_type="image/svg+xml")

    @app.get("/docs", include_in_schema=False, response_class=HTMLResponse)
    def docs(request: Request) -> HTMLResponse:
        return TEMPLATES.TemplateResponse(request, "docs.html", {"version": __version__})

    api.include(app, keyed=bool(settings.api_keys))  # editor keys count only beside API keys
    app.include_router(web_router)
    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=list(settings.cors_origins),
            allow_methods=["GET", "POST", "PUT", "DELETE"],
            allow_headers=["Authorization", "Content-Type", "Accept", "If-Match"],
            expose_headers=["ETag", "Location"],
        )
    # Inside the Guard (added last, so outermost): its limits and headers come first.
    editing.install(app, settings)
    if settings.access_log:
        _configure_access_log()
    posts = _body_media_types(app)
    app.add_middleware(
        Guard,
        max_body_bytes=settings.max_body_bytes,
        access_log=settings.access_log,
        media_types=posts,
        api_keys=editors.api_keys(settings.api_keys, app.state.editors),
        body_timeout_s=settings.body_timeout_s,
        upload_pages=UPLOAD_PAGES,
    )
    # Outermost: the Guard's refusals are worded in the request's language too (app.language).
    app.add_middleware(LanguageChoice)
    return app


app = create_app()
