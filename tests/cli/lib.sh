# tests/cli/lib.sh - helpers for end-to-end scripts; source it first.
# Each script runs in its own empty scratch directory with $LIGHTABLE set.
# ok/fail/skip print one line each; finish prints "NAME: N passed, N failed, K skipped".
# The real public assets are in $DATA ($LIGHTABLE_TEST_DATA, default
# <repository>/../shared/data); a test that needs them and finds them
# missing is skipped, never failed (require_data, have_data).
: "${LIGHTABLE:?run through tests/run.sh}"
DATA=${LIGHTABLE_TEST_DATA:-$LIGHTABLE_ROOT/../shared/data}
T_PASS=0
T_FAIL=0
T_SKIP=0
T_NAME=$(basename "$0" .sh)
ok()   { T_PASS=$((T_PASS + 1)); echo "ok   $T_NAME: $1"; }
fail() { T_FAIL=$((T_FAIL + 1)); echo "FAIL $T_NAME: $1"; }
skip() { T_SKIP=$((T_SKIP + 1)); echo "skip $T_NAME: $1"; }
# have_data FILE...: true when every file exists
have_data() { for f; do [ -e "$f" ] || return 1; done; }
# require_data FILE...: the script needs these real assets; without them it
# reports itself skipped and exits
require_data() {
	have_data "$@" && return 0
	skip "no test data (set LIGHTABLE_TEST_DATA; expected in $DATA)"
	finish
	exit 0
}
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
# refuse DESCRIPTION WORD STATUS ARGS...: runs 'lightable $REFUSE_CMD ARGS' and
# expects exit STATUS, exactly one error line, naming WORD, no sanitizer
# report, $REFUSE_KEEP as it was (its checksum in $REFUSE_SUM), no
# $REFUSE_NEW, and no other file left behind.  Besides the error, stderr
# may hold a usage error's "see 'lightable help ...'" and, with
# REFUSE_WARNINGS=1, warnings (a command that warns about its input first).
refuse() {
	d=$1; word=$2; want=$3; shift 3
	ls -a >before.lst
	# shellcheck disable=SC2086
	"$LIGHTABLE" $REFUSE_CMD "$@" >stdout.txt 2>stderr.txt
	rc=$?
	# the sanitizer's own note of an allocation a test makes it refuse on purpose is not ours
	if [ -n "${REFUSED_ALLOCATIONS:-}" ]; then
		grep -v '^==[0-9]*==WARNING: AddressSanitizer failed to allocate 0x[0-9a-f]* bytes$' stderr.txt >stderr.kept
		mv stderr.kept stderr.txt
	fi
	ls -a | grep -v '^std\(out\|err\)\.txt$\|^before2\?\.lst$\|^after\.lst$' >after.lst
	errors=$(grep -c 'error:' stderr.txt)
	if [ "${REFUSE_WARNINGS:-0}" = 1 ]; then
		others=$(grep -v 'error:\|warning:' stderr.txt | grep -vc "^see 'lightable help")
	else
		others=$(grep -v 'error:' stderr.txt | grep -vc "^see 'lightable help")
	fi
	why=""
	[ "$rc" = "$want" ] || why="$why exit $rc, not $want;"
	[ "$errors" = 1 ] || why="$why $errors error lines;"
	[ "$others" = 0 ] || why="$why $others other stderr lines;"
	grep 'error:' stderr.txt | grep -q -- "$word" || why="$why error does not name '$word';"
	grep -q 'AddressSanitizer\|LeakSanitizer\|runtime error' stderr.txt && why="$why sanitizer report;"
	[ "$(cksum <"$REFUSE_KEEP")" = "$REFUSE_SUM" ] || why="$why $REFUSE_KEEP changed;"
	[ ! -e "$REFUSE_NEW" ] || why="$why $REFUSE_NEW created;"
	grep -v '^std\(out\|err\)\.txt$\|^before2\?\.lst$\|^after\.lst$' before.lst >before2.lst
	cmp -s before2.lst after.lst || why="$why files left: $(comm -13 before2.lst after.lst | tr '\n' ' ');"
	if [ -z "$why" ]; then
		ok "$d"
	else
		fail "$d:$why stderr: $(head -c 300 stderr.txt)"
	fi
	rm -f "$REFUSE_NEW"
}
# golden_compare NAME: NAME.exr against $GOLDEN/NAME.exr (idiff: at most 0.5% of
# pixels off by more than 0.001), or with LIGHTABLE_UPDATE_GOLDEN=1 copied there
golden_compare() {
	if [ "${LIGHTABLE_UPDATE_GOLDEN:-0}" = 1 ]; then
		cp "$1.exr" "$GOLDEN/$1.exr" && ok "golden $1: rewritten"
		return
	fi
	if idiff -q -fail 0.001 -failpercent 0.5 -warn 0.001 -warnpercent 0.5 \
		"$1.exr" "$GOLDEN/$1.exr" >"$1.idiff" 2>&1; then
		ok "golden $1"
	else
		fail "golden $1: $(tr '\n' ' ' <"$1.idiff" | head -c 300)"
	fi
}
finish() { echo "$T_NAME: $T_PASS passed, $T_FAIL failed, $T_SKIP skipped"; [ "$T_FAIL" = 0 ]; }
