#!/usr/bin/env bash
# Refreshes docs/img/serve.png: the browser test (real server, headless chromium) run once, writing the
# screenshot it takes after the grasp there too. A normal test run writes it only under pytest's tmp_path.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p docs/img
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1 TRANSFORMERS_OFFLINE=1
SAYGRASP_SERVE_SCREENSHOT="$(pwd)/docs/img/serve.png" \
  .venv/bin/python -m pytest -q -p no:cacheprovider tests/test_serve_browser.py -k talk
echo "wrote docs/img/serve.png"
