#!/usr/bin/env bash
# Regenerates fixture.json: rtamt's offline discrete-time robustness of the
# formulas of make_fixture.py on the BENCH.md trace (N = 2000 by default).
#
#   bash tbt-core/tests/rtamt/make_fixture.sh [N]
#
# Installs rtamt (pinned) from PyPI with pip into the current Python
# environment if it is missing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
PYTHON="${PYTHON:-python3}"
if ! "$PYTHON" -c "import rtamt" 2>/dev/null; then
    "$PYTHON" -m pip install "rtamt==0.4.10"
fi
"$PYTHON" "$here/make_fixture.py" "${1:-2000}" "$here/fixture.json"
echo "wrote $here/fixture.json"
