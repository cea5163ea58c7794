# STS Torque as a container: the same pinned dependencies as `make run`, a non-root user,
# uvicorn as the entry, workers from WEB_CONCURRENCY. CI runs every RUN and the CMD of this
# file outside Docker (.ci/dockerfile.py), so a broken step is caught without an engine.
FROM python:3.11.7-slim-bookworm

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    WEB_CONCURRENCY=2 \
    STS_ACCESS_LOG=true \
    STS_DATA_DIR=data

WORKDIR /srv/sts-torque

# Dependencies first: this layer is rebuilt only when the lock changes.
COPY requirements/run.lock requirements/run.lock
RUN pip install --no-cache-dir -r requirements/run.lock

COPY pyproject.toml README.md ./
COPY estimator estimator
COPY app app
COPY templates templates
COPY static static
# The gettext catalogues are compiled here, as `make run` does: the .mo files are build outputs.
RUN pip install --no-cache-dir --no-deps -e . \
    && pybabel compile -d app/locale -D messages \
    && useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin sts \
    && mkdir -p data \
    && chown 10001:10001 data

# The device profiles (STS_DATA_DIR, relative to WORKDIR: an SQLite file) outlive the
# container on this volume; with STS_DATABASE_URL naming a PostgreSQL server it stays empty.
VOLUME ["/srv/sts-torque/data"]

USER 10001
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4).status != 200)"]

# uvicorn's own access log would carry query strings: off; the service logs method, path,
# status and duration only (STS_ACCESS_LOG). SIGTERM finishes the requests in flight.
CMD ["uvicorn", "app.main:app", "--host", "0.0.0.0", "--port", "8000", "--no-access-log"]
