#!/bin/sh
# tests/run.sh BUILD - runs every unit test binary in BUILD/tests and every
# end-to-end script in tests/cli (each gets LIGHTABLE=BUILD/lightable and a
# scratch directory), then prints the closing line "N passed, N failed".
# Unit binaries count their own cases; each cli script counts its "ok"/"FAIL"
# lines (tests/cli/lib.sh).
build=${1:-build/asan}
root=$(cd "$(dirname "$0")/.." && pwd)
export LIGHTABLE="$root/$build/lightable"
export LIGHTABLE_ROOT="$root"
export LIGHTABLE_TEST_DATA="${LIGHTABLE_TEST_DATA:-$root/../shared/data}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
passed=0
failed=0
skipped=0
started=$(date +%s)
tally() { # LOG: adds up the "N passed, N failed, K skipped" line of one suite
	line=$(grep -E '[0-9]+ passed, [0-9]+ failed, [0-9]+ skipped$' "$1" | tail -n 1)
	p=$(echo "$line" | sed -n 's/.*[^0-9]\([0-9][0-9]*\) passed, .*/\1/p')
	f=$(echo "$line" | sed -n 's/.* \([0-9][0-9]*\) failed, .*/\1/p')
	k=$(echo "$line" | sed -n 's/.* \([0-9][0-9]*\) skipped$/\1/p')
	if [ -z "$p" ] || [ -z "$f" ] || [ -z "$k" ]; then
		echo "FAIL $2: no result line (crashed?)"; tail -n 20 "$1"; failed=$((failed + 1)); return
	fi
	passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + k))
	[ "$k" = 0 ] || grep '^skip ' "$1" | head -n 3 | sed 's/^/  /'
	[ "$f" = 0 ] && [ "$3" = 0 ] || { echo "FAIL $2 (exit $3)"; grep -v '^ok ' "$1" | tail -n 40; [ "$f" = 0 ] && failed=$((failed + 1)); }
}
for t in "$root/$build"/tests/test_*; do
	[ -x "$t" ] || continue
	name=$(basename "$t")
	log="$scratch/$name.log"
	t0=$(date +%s)
	(cd "$scratch" && "$t") >"$log" 2>&1
	rc=$?
	tally "$log" "$name" "$rc"
	sed -n "s/^\(.*: [0-9]* passed, [0-9]* failed, [0-9]* skipped\)$/  \1 ($(($(date +%s) - t0)) s)/p" "$log"
done
for s in "$root"/tests/cli/test_*.sh; do
	[ -f "$s" ] || continue
	name=$(basename "$s" .sh)
	log="$scratch/$name.log"
	mkdir -p "$scratch/$name"
	t0=$(date +%s)
	(cd "$scratch/$name" && sh "$s") >"$log" 2>&1
	rc=$?
	tally "$log" "$name" "$rc"
	sed -n "s/^\(.*: [0-9]* passed, [0-9]* failed, [0-9]* skipped\)$/  \1 ($(($(date +%s) - t0)) s)/p" "$log"
done
if [ "$skipped" != 0 ]; then
	echo "$skipped skipped: they need the real test data, expected in '$LIGHTABLE_TEST_DATA' (set LIGHTABLE_TEST_DATA)"
	if [ "${LIGHTABLE_REQUIRE_DATA:-0}" = 1 ]; then
		echo "LIGHTABLE_REQUIRE_DATA=1: a skipped real-data test is a failure here"
		failed=$((failed + skipped))
	fi
fi
echo "the suite took $(($(date +%s) - started)) s"
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ]
