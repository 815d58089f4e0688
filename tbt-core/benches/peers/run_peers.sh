#!/usr/bin/env bash
# Side-by-side robustness throughput: tbt (criterion) next to rtamt and stlrom.
#
#   bash tbt-core/benches/peers/run_peers.sh [--n N] [--stlrom-n M]
#
# Installs rtamt and stlrom from PyPI with pip if missing (stlrom builds
# from source: it needs cmake, bison and flex, e.g. `apt-get install bison
# flex cmake`), runs the tbt benches unless target/criterion already holds
# their results (ROBUSTNESS_BENCH=1 forces a run), then the peers script.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
PYTHON="${PYTHON:-python3}"
"$PYTHON" -c "import rtamt" 2>/dev/null || "$PYTHON" -m pip install "rtamt==0.4.10"
"$PYTHON" -c "import stlrom" 2>/dev/null || "$PYTHON" -m pip install stlrom
cd "$root"
if [[ "${ROBUSTNESS_BENCH:-0}" == 1 || ! -d target/criterion/robustness_offline ]]; then
    cargo bench -p tbt-core --bench robustness -- "robustness_(offline|online)/"
fi
"$PYTHON" "$root/tbt-core/benches/peers/robustness_peers.py" --criterion "$root/target/criterion" "$@"
