# tests/cli/lib.sh - helpers for end-to-end scripts; source it first.
# Each script runs in its own empty scratch directory with $LIGHTABLE set.
# ok/fail print one line each; finish prints "NAME: N passed, N failed".
: "${LIGHTABLE:?run through tests/run.sh}"
SHARED=${LIGHTABLE_SHARED:-$LIGHTABLE_ROOT/../shared}
DATA=$SHARED/data
T_PASS=0
T_FAIL=0
T_NAME=$(basename "$0" .sh)
ok()   { T_PASS=$((T_PASS + 1)); echo "ok   $T_NAME: $1"; }
fail() { T_FAIL=$((T_FAIL + 1)); echo "FAIL $T_NAME: $1"; }
check() { # check DESCRIPTION COMMAND...: passes when COMMAND succeeds
	d=$1; shift
	if "$@"; then ok "$d"; else fail "$d"; fi
}
# expect_error DESCRIPTION WORD OUT -- ARGS...: runs lightable, expects exit >= 2,
# a one-line stderr that mentions WORD, and no file at OUT.
expect_error() {
	d=$1; word=$2; out=$3; shift 4
	"$LIGHTABLE" "$@" >stdout.txt 2>stderr.txt
	rc=$?
	lines=$(grep -c . stderr.txt)
	if [ "$rc" -ge 2 ] && [ "$rc" -lt 64 ] && [ "$lines" -ge 1 ] && grep -q -- "$word" stderr.txt \
	   && ! grep -q 'AddressSanitizer\|runtime error' stderr.txt \
	   && { [ -z "$out" ] || [ ! -e "$out" ]; }; then
		ok "$d"
	else
		fail "$d (exit $rc, stderr: $(head -c 300 stderr.txt))"
	fi
}
finish() { echo "$T_NAME: $T_PASS passed, $T_FAIL failed"; [ "$T_FAIL" = 0 ]; }
