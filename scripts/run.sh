#!/usr/bin/env bash
# scripts/run.sh: set up, then run the main job: the seed §6.1 round-off verification
# (every integrator, dt 1e-2 .. 1e-8, with and without contact), report in results/roundoff/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/railquake verify roundoff --out results/roundoff
echo "report: results/roundoff/roundoff.md"
