# Shared by the shell tests: a temporary folder $t removed at exit with every
# process started into $pids, fail (exit 1 with the message), ok (counted),
# and a base port drawn at random (each test takes ports upward from it).
# Usage: source tests/lib.sh NAME PORT_STRIDE
t="$(mktemp -d "${TMPDIR:-/tmp}/crane-$1.XXXXXX")"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill -9 "$p" 2> /dev/null || true; done; rm -rf "$t"; }
trap cleanup EXIT
port=$(( 20000 + $2 * (RANDOM % 5000) ))
passed=0
fail() { echo "FAIL: $*"; exit 1; }
ok() { passed=$((passed + 1)); echo "ok: $*"; }
