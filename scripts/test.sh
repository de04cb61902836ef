#!/usr/bin/env bash
# Install the toolkit with its test dependencies into .venv and run lint, type checks and tests.
# This is the README's test command; .ci/run runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e '.[dev]'
# Browser tests use Debian's chromium (never `playwright install`).
if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
      || echo "warning: could not install chromium; browser tests will fail" >&2
  fi
fi
# The browser tests (pytest -m browser) fail, never skip, without it: say which one they use.
if command -v chromium >/dev/null 2>&1; then
  echo "browser tests: $(chromium --version 2>/dev/null)" >&2
fi
.venv/bin/ruff check .
.venv/bin/ruff format --check .
.venv/bin/mypy
# the API reference and guides (mkdocs.yml), warnings as errors, into a throwaway directory
site_tmp=$(mktemp -d)
NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict --quiet --site-dir "$site_tmp"
rm -rf "$site_tmp"
# every test, the slow ones too (the bare `pytest` default skips them)
.venv/bin/python -m pytest -n 2 -q -m "slow or not slow" "$@"
