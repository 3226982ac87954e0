#!/usr/bin/env bash
# scripts/ctest_check.py against real ctest output (this machine's ctest, not
# a hand-written file): a scratch project whose tests skip the ways this suite
# could (exit 77 with SKIP_RETURN_CODE, GTEST_SKIP's "[  SKIPPED ]" as
# gtest_discover_tests matches it, a missing program, DISABLED) beside passing
# ones. ctest calls that run green; the check must fail and name each one.
# Usage: ci_check_test.sh SOURCE_DIR CMAKE CTEST
set -euo pipefail
src="$1"; cmake="$2"; ctest="$3"
source "$src/tests/lib.sh" ci-check 1
check="$src/scripts/ctest_check.py"

project() {  # DIR with_skips(0|1)
  mkdir -p "$1"
  {
    echo 'cmake_minimum_required(VERSION 3.25)'
    echo 'project(probe NONE)'
    echo 'enable_testing()'
    echo 'add_test(NAME Passes COMMAND true)'
    if [ "$2" = 1 ]; then
      echo 'add_test(NAME SkipsWith77 COMMAND sh -c "echo SKIP: no qemu-aarch64-static; exit 77")'
      echo 'set_tests_properties(SkipsWith77 PROPERTIES SKIP_RETURN_CODE 77)'
      echo 'add_test(NAME GtestSkips COMMAND sh -c "echo \"[  SKIPPED ] Batch.Plots (0 ms)\"")'
      echo 'set_tests_properties(GtestSkips PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")'
      echo 'add_test(NAME IsDisabled COMMAND true)'
      echo 'set_tests_properties(IsDisabled PROPERTIES DISABLED TRUE)'
    fi
  } > "$1/CMakeLists.txt"
  "$cmake" -S "$1" -B "$1/b" > /dev/null
}

# 1. Skips: ctest exits 0, the check exits 1 naming all three and why.
project "$t/skips" 1
(cd "$t/skips/b" && "$ctest" --output-junit "$t/skips.xml" > "$t/skips.ctest" 2>&1) || fail "ctest itself failed: $(cat "$t/skips.ctest")"
grep -q "100% tests passed" "$t/skips.ctest" || fail "expected ctest to call the skips green: $(cat "$t/skips.ctest")"
status=0
python3 "$check" "$t/skips.xml" > "$t/skips.out" || status=$?
[ "$status" -eq 1 ] || fail "the check exited $status on a run with skips: $(cat "$t/skips.out")"
for n in "SkipsWith77 (notrun: SKIP_RETURN_CODE=77): SKIP: no qemu-aarch64-static" \
         "GtestSkips (notrun: SKIP_REGULAR_EXPRESSION_MATCHED)" "IsDisabled (disabled)" "3 of 4 tests did not run"; do
  grep -qF "$n" "$t/skips.out" || fail "the check does not say '$n': $(cat "$t/skips.out")"
done
grep -q "Passes" "$t/skips.out" && fail "the check names a test that ran: $(cat "$t/skips.out")"
ok "ctest: $(grep -o '[0-9]*% tests passed.*' "$t/skips.ctest"); the check: exit 1, $(head -1 "$t/skips.out")"

# 2. A program that is not there ("Not Run"): ctest fails, and the check names it too.
printf 'add_test(NAME ProgramMissing COMMAND %s/no-such-program)\n' "$t" >> "$t/skips/CMakeLists.txt"
"$cmake" -S "$t/skips" -B "$t/skips/b" > /dev/null
(cd "$t/skips/b" && "$ctest" --output-junit "$t/notrun.xml" > /dev/null 2>&1) && fail "ctest passed a run with a missing program"
status=0
python3 "$check" "$t/notrun.xml" > "$t/notrun.out" || status=$?
[ "$status" -eq 1 ] && grep -qF "ProgramMissing (notrun: Unable to find executable)" "$t/notrun.out" \
  || fail "the check (exit $status) does not name the missing program: $(cat "$t/notrun.out")"
ok "a missing program: $(grep ProgramMissing "$t/notrun.out" | head -1 | sed 's/^ *//')"

# 3. Every test ran: exit 0. No file, or a damaged one: exit 1.
project "$t/clean" 0
(cd "$t/clean/b" && "$ctest" --output-junit "$t/clean.xml" > /dev/null 2>&1) || fail "ctest failed the clean project"
python3 "$check" "$t/clean.xml" > "$t/clean.out" || fail "the check failed a clean run: $(cat "$t/clean.out")"
grep -q "all 1 tests ran and passed" "$t/clean.out" || fail "$(cat "$t/clean.out")"
python3 "$check" "$t/none.xml" > /dev/null && fail "the check passed without a JUnit file"
head -c 200 "$t/skips.xml" > "$t/cut.xml"
python3 "$check" "$t/cut.xml" > /dev/null && fail "the check passed a truncated JUnit file"
ok "a clean run passes; no file or a truncated one fails"
echo "$passed passed, 0 failed"
