#!/usr/bin/env bash
# The main job: sets up, builds, and runs `crane` with the given arguments
# (default: the laboratory-path experiment of section 7 rendered: its CSVs,
# summary, comparison video and plots in out/lab-path/, the table beside the
# paper's figures, and the files' paths).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
if [ $# -eq 0 ]; then set -- render lab-path; fi
exec "$root/build/bin/crane" "$@"
