# STS Torque. Quick start: `make run` serves the calculator, `make test` runs every check.
# Both create .venv on first use and install the pinned dependencies of requirements/*.lock.

PYTHON ?= python3
# Another interpreter gets an environment of its own (`make test PYTHON=python3.13` builds
# .venv-3.13), so it never runs in, or installs over, the default one's .venv.
ifeq ($(origin PYTHON),file)
VENV   := .venv
else
PYTHON_VERSION := $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])')
$(if $(PYTHON_VERSION),,$(error PYTHON=$(PYTHON) does not run))
VENV   := .venv-$(PYTHON_VERSION)
endif
BIN    := $(VENV)/bin
HOST   ?= 127.0.0.1
PORT   ?= 8000

LOCALE_DIR := app/locale
POT        := $(LOCALE_DIR)/messages.pot
CATALOGUES := $(wildcard $(LOCALE_DIR)/*/LC_MESSAGES/messages.po)
# --statistics: how much of each catalogue is translated, on every install.
COMPILE    = $(BIN)/pybabel compile -d $(LOCALE_DIR) -D messages --statistics

RUN_STAMP  := $(VENV)/.run-installed
TEST_STAMP := $(VENV)/.test-installed
# Browser tests drive Debian's Chromium (never a browser downloaded by Playwright).
CHROMIUM   := /usr/bin/chromium
WRK        := /usr/bin/wrk
# The device store's tests start a PostgreSQL server of their own from Debian's programs,
# kept under /usr/lib/postgresql/<version>/bin whatever the version (tests/databases.py).
PG_CTL     := $(firstword $(wildcard /usr/lib/postgresql/*/bin/pg_ctl))
SUDO       := $(if $(filter 0,$(shell id -u)),,sudo)

.PHONY: run test lint typecheck unit bench profile audit lock clean screenshots validation postgresql \
	messages catalogues

run: $(RUN_STAMP)
	$(BIN)/uvicorn app.main:app --host $(HOST) --port $(PORT) --no-access-log

test: $(TEST_STAMP) lint typecheck unit

lint: $(TEST_STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/bandit -q -r app estimator
	$(BIN)/hadolint Dockerfile

typecheck: $(TEST_STAMP)
	$(BIN)/mypy

# Lines of estimator and app the tests run, per file and in total, after the results.
unit: $(TEST_STAMP) $(CHROMIUM) $(if $(PG_CTL),,postgresql)
	$(BIN)/pytest --cov=estimator --cov=app --cov-report=term

# Figures and ratios of one run on this machine (README, Performance); wrk is Debian's.
bench: $(TEST_STAMP) $(WRK)
	$(BIN)/python bench/run.py
	$(BIN)/python -m docs.validation
	$(BIN)/python bench/http_load.py
	$(BIN)/python bench/load.py
	$(BIN)/python bench/load.py --workers 2
	$(BIN)/python bench/fit_load.py
	$(BIN)/python bench/heavy.py

# Where one route's time goes, in process: pyinstrument's call tree (ROUTE=estimate|batch|page).
ROUTE ?= estimate
profile: $(TEST_STAMP)
	$(BIN)/python bench/request_profile.py --route $(ROUTE)

# Known vulnerabilities in the pinned versions. --strict fails when a package could not be
# checked, so unreachable vulnerability data is never mistaken for a clean result. The locks
# pin every package, so they are audited as they are (no resolver run).
audit: $(TEST_STAMP)
	$(BIN)/pip-audit --strict --progress-spinner off --no-deps --disable-pip -r requirements/run.lock
	$(BIN)/pip-audit --strict --progress-spinner off --no-deps --disable-pip -r requirements/test.lock

$(CHROMIUM):
	$(SUDO) apt-get update
	$(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium

# Only where pg_ctl is missing (unit names this target then): Debian's current PostgreSQL.
postgresql:
	$(SUDO) apt-get update
	$(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends postgresql

$(WRK):
	$(SUDO) apt-get update
	$(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends wrk

# docs/validation.md: the default rise beside published sit-to-stand figures, from the estimates.
validation: $(TEST_STAMP)
	$(BIN)/python -m docs.validation

screenshots: $(TEST_STAMP) $(CHROMIUM)
	$(BIN)/python docs/screenshots.py

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

# The installs compile the catalogues too: a page in Malay needs the .mo files, build outputs.
$(RUN_STAMP): requirements/run.lock pyproject.toml $(CATALOGUES) | $(BIN)/python
	$(BIN)/pip install --disable-pip-version-check -q -r requirements/run.lock
	$(BIN)/pip install --disable-pip-version-check -q --no-deps -e .
	$(COMPILE)
	touch $@

$(TEST_STAMP): requirements/test.lock pyproject.toml $(CATALOGUES) | $(BIN)/python
	$(BIN)/pip install --disable-pip-version-check -q -r requirements/test.lock
	$(BIN)/pip install --disable-pip-version-check -q --no-deps -e .
	$(COMPILE)
	touch $@ $(RUN_STAMP)

# The pages' languages (app/i18n.py). `make messages` gathers every marked sentence of app/
# and templates/ (babel.cfg) and merges them into each catalogue, new ones untranslated;
# translate those in app/locale/<language>/LC_MESSAGES/messages.po, then `make catalogues`
# (or any install) compiles them. Sorted and without line numbers, so a catalogue's diff
# shows sentences, not moved lines.
messages: $(TEST_STAMP)
	$(BIN)/pybabel -q extract -F babel.cfg -k _t --sort-output --add-location=file --no-wrap \
		--project "STS Torque" --copyright-holder "STS Torque" -o $(POT) .
	$(BIN)/pybabel -q update -i $(POT) -d $(LOCALE_DIR) -D messages --no-wrap --ignore-obsolete
	$(COMPILE)

catalogues: $(RUN_STAMP)
	$(COMPILE)

# Regenerate the locks after changing pyproject.toml (needs pip-tools in .venv). Compiled on
# Python 3.11, the lowest supported, so they hold what 3.11 alone needs; 3.12 and 3.13 install
# the same pins.
lock: $(TEST_STAMP)
	$(BIN)/python -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11) and "make lock: run it with Python 3.11")'
	$(BIN)/pip install -q pip-tools==7.7.0
	$(BIN)/pip-compile -q --strip-extras --no-emit-index-url --no-emit-find-links \
		-o requirements/run.lock pyproject.toml
	$(BIN)/pip-compile -q --strip-extras --no-emit-index-url --no-emit-find-links \
		--extra test -o requirements/test.lock pyproject.toml

clean:
	rm -rf $(VENV) .mypy_cache .pytest_cache .ruff_cache .coverage
