#!/usr/bin/env bash
# The main job: sets up, builds, and runs `crane` with the given arguments
# (default: the laboratory-path experiment of section 7, its CSVs and summary
# in out/lab-path/, and the table beside the paper's figures).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
if [ $# -eq 0 ]; then set -- experiment lab-path; fi
exec "$root/build/bin/crane" "$@"
