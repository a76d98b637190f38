#!/usr/bin/env bash
# CI: /docs, /redoc and CORS in a real headless Chromium with no network beyond loopback.
# Installs Debian's chromium (apt) and Playwright for Python (the project's
# `browser` extra), which drives /usr/bin/chromium: `playwright install` would
# download a browser build and is never run.  Expects the project's venv active.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== browser (Chromium, Playwright)"
if ! [ -x /usr/bin/chromium ]; then
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium
fi
python -m pip install --quiet -e '.[browser]'
/usr/bin/chromium --version 2>/dev/null | head -n 1
# The browser group only (tests/service/api/test_docs_browser.py); the offline checks of the
# same pages run in process in the unit layer.
UNSTEADY_FRAMES_CHROMIUM=/usr/bin/chromium python -m pytest -q -p no:cacheprovider -m browser -n 0
