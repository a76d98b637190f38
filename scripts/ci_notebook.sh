#!/usr/bin/env bash
# CI: execute examples/notebook.ipynb with nbclient in a real kernel. The
# notebook starts the service on a free loopback port and stops it at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== notebook"
python -m pip install --quiet -e '.[notebook]'
python scripts/run_notebook.py examples/notebook.ipynb
