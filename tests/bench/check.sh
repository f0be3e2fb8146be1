#!/bin/sh
# check.sh - the '## check' section of docs/benchmarks.md.
#
#   sh tests/bench/check.sh BUILD FRAGMENT.md      (run.sh calls it)
#
# 1. Per map, 'lightable check FILE' against BUILD/bench/decode_only FILE
#    (OpenImageIO's image_read() and nothing else, linked like the tool, so
#    both pay the same process start-up), on diffuse maps made with
#    oiiotool from WaterBottle's base colour and the Lee Perry-Smith
#    Map-COL at 1K, 2K and 4K, PNG and JPEG.  The two commands run in
#    turns, so a load from other processes falls on both; the figure is the
#    median of the per-pair ratios.
# 2. What each check costs: the same map checked under rule files that turn
#    all but one check off, and a perf profile of a 4K check.
# 3. A pre-commit: a temporary git repository with 50 2K maps staged,
#    'lightable check --staged' on an empty cache, again with one map
#    changed, again with none, against decoding the same files as 8-bit in
#    two processes; the plain check of the same files.
# 4. Peak memory (GNU time's max RSS) of checking an 8K RGBA map.
#
# The maps are made once and kept in BUILD/bench/cache under a key of the
# source files' hashes and the oiiotool command, so reruns skip that.
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

LT=$BUILD/lightable
DEC=$BUILD/bench/decode_only
W=$BENCH_SECTION_WORK
DATA=$LIGHTABLE_TEST_DATA
BOTTLE=$DATA/water-bottle/original/glTF/PF_WaterBottle_MR_baseColor.png
BOTTLE_ORM=$DATA/water-bottle/original/glTF/PF_WaterBottle_MR_occlusionRoughnessMetallic.png
HEAD=$DATA/lee-perry-smith-head/original/Map-COL.jpg
BOTTLE_SHOWN=../shared/data/water-bottle/original/glTF/PF_WaterBottle_MR_baseColor.png
ORM_SHOWN=../shared/data/water-bottle/original/glTF/PF_WaterBottle_MR_occlusionRoughnessMetallic.png
HEAD_SHOWN=../shared/data/lee-perry-smith-head/original/Map-COL.jpg

SIZES="1024 2048 4096"
BIG=4096			# sizes from here on get REPEAT_BIG runs
REPEAT=5
REPEAT_BIG=3
BREAK_SIZE=4096			# the sharpness cost table
PERF_SIZE=4096
PRE_N=50
PRE_SIZE=2048
PRE_REPEAT=3
MEM_SIZE=8192
JPEG_Q=90
if [ "$BENCH_QUICK" = 1 ]; then
	SIZES="256 512" BIG=512 REPEAT=2 REPEAT_BIG=2 BREAK_SIZE=256 PERF_SIZE=512
	PRE_N=6 PRE_SIZE=256 PRE_REPEAT=2 MEM_SIZE=1024
fi

for f in "$LT" "$DEC"; do
	[ -x "$f" ] || bench_die "no '$f'; run 'make bench'"
done
for f in "$BOTTLE" "$BOTTLE_ORM" "$HEAD"; do
	[ -f "$f" ] || bench_die "no map '$f' (set LIGHTABLE_TEST_DATA)"
done
command -v oiiotool >/dev/null 2>&1 || bench_die "no oiiotool (Debian package 'openimageio-tools')"
command -v git >/dev/null 2>&1 || bench_die "no git"
have_perf=0
command -v perf >/dev/null 2>&1 && perf stat -o /dev/null true >/dev/null 2>&1 && have_perf=1

mkdir -p "$W/maps" "$W/t"
: >"$W/commands"
sec_started=$(date -u '+%Y-%m-%d %H:%M:%S UTC')
sec_t0=$(date +%s)
sec_load0=$(cut -d' ' -f1-3 /proc/loadavg)

# chk_time PREFIX CMD...: bench_time for lightable check, whose status 1
# (error findings) is a result, not a failure; PREFIX.status keeps it.
chk_time() {
	_p=$1
	shift
	_rc=0
	/usr/bin/time -f '%e %U %S %M' -o "$_p.t" "$@" >"$_p.out" 2>"$_p.err" || _rc=$?
	if [ "$_rc" -gt 1 ]; then
		cat "$_p.err" >&2
		bench_die "failed (status $_rc): $*"
	fi
	tail -n 1 "$_p.t" >"$_p.time"
	echo "$_rc" >"$_p.status"
}

# median FILE COL: the median of column COL.
median() {
	awk -v c="$2" '{ print $c }' "$1" | sort -g |
		awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2];
			else printf "%.6g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# make_map NAME CMD...: runs 'oiiotool CMD... -o FILE' once (cached under
# a key of the command and the sources named in it) and links the result
# as W/maps/NAME.
make_map() {
	_name=$1
	shift
	_srcs=
	for _a in "$@"; do
		[ -f "$_a" ] && _srcs="$_srcs $_a"
	done
	# shellcheck disable=SC2086
	_key=$(bench_key "oiiotool $* -o ${_name##*.} $(oiiotool --version | head -n 1)" $_srcs)
	_c=$BENCH_CACHE/check-$_key-$_name
	if [ ! -f "$_c" ]; then
		oiiotool "$@" -o "$W/maps/tmp-$_name" || bench_die "oiiotool failed making '$_name'"
		mv "$W/maps/tmp-$_name" "$_c"
	fi
	ln -sf "$_c" "$W/maps/$_name"
}

size_tag() { echo "$(($1 / 1024))k" | sed 's/^0k$/'"$1"'/'; }

# -- the maps -----------------------------------------------------------------
bench_log "making the maps (cached in $BENCH_CACHE)"
for size in $SIZES; do
	k=$(size_tag "$size")
	rs_b= rs_h=
	[ "$size" != 2048 ] && rs_b="--resize ${size}x$size"
	[ "$size" != 1024 ] && rs_h="--resize ${size}x$size"
	# shellcheck disable=SC2086
	make_map "bottle_${k}_diffuse.png" "$BOTTLE" $rs_b
	# shellcheck disable=SC2086
	make_map "bottle_${k}_diffuse.jpg" "$BOTTLE" $rs_b --compression "jpeg:$JPEG_Q"
	# shellcheck disable=SC2086
	make_map "head_${k}_diffuse.png" "$HEAD" $rs_h
	# shellcheck disable=SC2086
	make_map "head_${k}_diffuse.jpg" "$HEAD" $rs_h --compression "jpeg:$JPEG_Q"
done
bench_cmd "# the maps: WaterBottle's base colour (2048) and Map-COL (1024), re-encoded and resized by oiiotool"
bench_cmd "oiiotool $BOTTLE_SHOWN [--resize NxN] -o bottle_Nk_diffuse.png    # and --compression jpeg:$JPEG_Q -o bottle_Nk_diffuse.jpg"
bench_cmd "oiiotool $HEAD_SHOWN [--resize NxN] -o head_Nk_diffuse.png       # and .jpg; 'head' gives the face role: sharpness runs"

# -- 1. check against decode ---------------------------------------------------
# process start-up alone: the shared libraries the tool loads
: >"$W/t/startup.runs"
r=0
while [ $r -lt "$REPEAT" ]; do
	r=$((r + 1))
	bench_time "$W/t/startup" "$LT" --version
	awk '{ print $1, $2 + $3, $4 }' "$W/t/startup.time" >>"$W/t/startup.runs"
done
nlibs=$(ldd "$LT" | grep -c '=>' || true)
oiio_so=$(dirname "$LT")/lightable-oiio.so
nlibs_oiio=$(ldd "$oiio_so" | grep -c '=>' || true)
# and with OpenImageIO's module loaded: decoding a 16x16 map
oiiotool --pattern constant:color=0.5,0.5,0.5 16x16 3 -d uint8 -o "$W/maps/tiny.png"
: >"$W/t/startup-oiio.runs"
r=0
while [ $r -lt "$REPEAT" ]; do
	r=$((r + 1))
	bench_time "$W/t/startup-oiio" "$DEC" "$W/maps/tiny.png"
	awk '{ print $1, $2 + $3, $4 }' "$W/t/startup-oiio.time" >>"$W/t/startup-oiio.runs"
done
bench_cmd "/usr/bin/time build/lightable --version    # start-up; ldd build/lightable | grep -c '=>' counts its shared libraries"
bench_cmd "/usr/bin/time build/bench/decode_only tiny.png    # start-up and OpenImageIO's module (ldd build/lightable-oiio.so) on a 16x16 map"

# per map: src fmt size bytes dec_wall dec_cpu chk_wall chk_cpu ratio_wall
#          ratio_cpu read_s dec_rss chk_rss status runs
: >"$W/permap.tsv"
: >"$W/findings.txt"
for src in bottle head; do
	for fmt in png jpg; do
		for size in $SIZES; do
			k=$(size_tag "$size")
			f=$W/maps/${src}_${k}_diffuse.$fmt
			n=$REPEAT
			[ "$size" -ge "$BIG" ] && n=$REPEAT_BIG
			bench_log "check against decode: ${src}_${k}_diffuse.$fmt, $n runs each"
			cat "$f" >/dev/null
			p=$W/t/$src-$k-$fmt
			: >"$p.pairs"
			r=0
			while [ $r -lt "$n" ]; do
				r=$((r + 1))
				# alternate the order, so neither always runs first
				if [ $((r % 2)) = 1 ]; then
					bench_time "$p-dec" "$DEC" "$f"
					chk_time "$p-chk" "$LT" check --no-cache "$f"
				else
					chk_time "$p-chk" "$LT" check --no-cache "$f"
					bench_time "$p-dec" "$DEC" "$f"
				fi
				echo "$(cat "$p-dec.time") $(cat "$p-chk.time") $(awk '{ print $(NF - 1) }' "$p-dec.out")" >>"$p.pairs"
			done
			# pairs: dec wall user sys rss, chk wall user sys rss, image_read s
			# derived: check/decode wall, decode CPU, check CPU, check/decode CPU
			awk '{ dc = $2 + $3; cc = $6 + $7; print $5 / ($1 > 0 ? $1 : 1e-3), dc, cc, cc / (dc > 0 ? dc : 1e-3) }' "$p.pairs" >"$p.derived"
			printf '%s %s %s %s %s %s %s %s %s %s %s %s %s %s %s\n' "$src" "$fmt" "$size" \
				"$(wc -c <"$f")" "$(median "$p.pairs" 1)" "$(median "$p.derived" 2)" \
				"$(median "$p.pairs" 5)" "$(median "$p.derived" 3)" "$(median "$p.derived" 1)" \
				"$(median "$p.derived" 4)" "$(median "$p.pairs" 9)" "$(median "$p.pairs" 4)" \
				"$(median "$p.pairs" 8)" "$(cat "$p-chk.status")" "$n" >>"$W/permap.tsv"
			findings=$(tail -n 1 "$p-chk.out")
			echo "$src $fmt $size $findings" >>"$W/findings.txt"
		done
	done
done
bench_cmd "# per map, in turns, $REPEAT runs each ($REPEAT_BIG at ${BIG}+); default rules, default threads:"
bench_cmd "/usr/bin/time -f '%e %U %S %M' build/bench/decode_only MAP; /usr/bin/time -f '%e %U %S %M' build/lightable check --no-cache MAP"

# -- 2. what each check costs ------------------------------------------------------
# hygiene, histogram and darkness always measure (their rules only gate the
# findings); sharpness and baked_ao run only when a rule enables them.  So:
# decode alone, the check with sharpness off, the check as it ships.
mkdir -p "$W/rules-nosharp"
cp "$BENCH_ROOT/rules/default.rules" "$W/rules-nosharp/"
printf '[rule bench-no-sharpness]\nmatch = *\nsharpness.severity = off\n' >"$W/rules-nosharp/zz-bench.rules"
bk=$(size_tag "$BREAK_SIZE")
bf=$W/maps/head_${bk}_diffuse.png
bench_log "the sharpness check's cost on head_${bk}_diffuse.png, $REPEAT_BIG runs each"
: >"$W/break.tsv"
for v in dec nosharp all; do : >"$W/t/brk-$v.runs"; done
r=0
while [ $r -lt "$REPEAT_BIG" ]; do
	r=$((r + 1))
	bench_time "$W/t/brk-dec" "$DEC" "$bf"
	chk_time "$W/t/brk-nosharp" "$LT" check --no-cache -v --rules "$W/rules-nosharp" "$bf"
	chk_time "$W/t/brk-all" "$LT" check --no-cache -v "$bf"
	for v in dec nosharp all; do
		awk '{ print $1, $2 + $3 }' "$W/t/brk-$v.time" >>"$W/t/brk-$v.runs"
	done
done
for v in dec nosharp all; do
	echo "$v $(median "$W/t/brk-$v.runs" 1) $(median "$W/t/brk-$v.runs" 2)" >>"$W/break.tsv"
done
measured_all=$(sed -n 's/.*: info: measured: .*counted; //p' "$W/t/brk-all.out")
measured_nosharp=$(sed -n 's/.*: info: measured: .*counted; //p' "$W/t/brk-nosharp.out")
bench_cmd "# the sharpness check's cost: rules-nosharp/ holds rules/default.rules and zz-bench.rules: [rule bench-no-sharpness] match = * sharpness.severity = off"
bench_cmd "build/bench/decode_only head_${bk}_diffuse.png; build/lightable check --no-cache -v --rules rules-nosharp head_${bk}_diffuse.png; build/lightable check --no-cache -v head_${bk}_diffuse.png"

if [ "$have_perf" = 1 ]; then
	pk=$(size_tag "$PERF_SIZE")
	bench_log "perf profile of the check of head_${pk}_diffuse.png"
	perf record -q -F 1999 -o "$W/perf.data" -- "$LT" check --no-cache "$W/maps/head_${pk}_diffuse.png" \
		>/dev/null 2>"$W/perf.err" || [ $? = 1 ] || bench_die "perf record failed: $(cat "$W/perf.err")"
	perf report -i "$W/perf.data" --no-children --sort dso,sym --stdio 2>/dev/null |
		awk '/^ *[0-9.]+%/ { p = $1; sub("%", "", p); d = $2; s = $0;
			sub(/^.*\] /, "", s); sub(/ +$/, "", s); print p "\t" d "\t" s }' >"$W/perf.tsv"
	perf record -q -F 1999 -o "$W/perf-dec.data" -- "$DEC" "$W/maps/head_${pk}_diffuse.png" \
		>/dev/null 2>"$W/perf.err" || bench_die "perf record failed: $(cat "$W/perf.err")"
	perf report -i "$W/perf-dec.data" --no-children --sort dso,sym --stdio 2>/dev/null |
		awk '/^ *[0-9.]+%/ { p = $1; sub("%", "", p); d = $2; s = $0;
			sub(/^.*\] /, "", s); sub(/ +$/, "", s); print p "\t" d "\t" s }' >"$W/perf-dec.tsv"
	perf_n=$(perf report -i "$W/perf.data" --stdio 2>/dev/null | sed -n 's/^# Samples: \([0-9.]*[KM]*\).*/\1/p' | head -n 1)
	perf_dec_n=$(perf report -i "$W/perf-dec.data" --stdio 2>/dev/null | sed -n 's/^# Samples: \([0-9.]*[KM]*\).*/\1/p' | head -n 1)
	rm -f "$W/perf.data" "$W/perf-dec.data"
	bench_cmd "perf record -F 1999 -- build/lightable check --no-cache head_${pk}_diffuse.png; perf report --no-children --sort dso,sym    # and the same for build/bench/decode_only"
fi

# -- 3. pre-commit ---------------------------------------------------------------
pk=$(size_tag "$PRE_SIZE")
bench_log "pre-commit: $PRE_N ${pk} maps"
R=$W/repo
rm -rf "$R"
mkdir -p "$R/textures"
git -C "$R" init -q
git -C "$R" config user.email bench@localhost
git -C "$R" config user.name bench
rs=
[ "$PRE_SIZE" != 2048 ] && rs="--resize ${PRE_SIZE}x$PRE_SIZE"
i=0
while [ $i -lt "$PRE_N" ]; do
	i=$((i + 1))
	nn=$(printf '%02d' "$i")
	# each a different picture (git stores equal files once): a brightness
	# step, and every other one mirrored
	gain=$(bench_calc "0.80 + 0.008 * $i")
	flop=
	[ $((i % 2)) = 0 ] && flop=--flop
	# shellcheck disable=SC2086
	make_map "bottle_${nn}_diffuse.png" "$BOTTLE" $rs --mulc "$gain" $flop
	cp "$W/maps/bottle_${nn}_diffuse.png" "$R/textures/"
	rm -f "$W/maps/bottle_${nn}_diffuse.png"
done
git -C "$R" add textures
staged_n=$(git -C "$R" diff --cached --name-only | wc -l)
staged_mb=$(du -sm "$R/textures" | cut -f1)
pre_load0=$(cut -d' ' -f1-3 /proc/loadavg)
# the decode baseline: the same files as 8-bit, in two processes at once
# (one per core), each decoding every other file
ls "$R"/textures/*.png >"$W/t/pre-files"
awk 'NR % 2 == 1' "$W/t/pre-files" >"$W/t/pre-files.1"
awk 'NR % 2 == 0' "$W/t/pre-files" >"$W/t/pre-files.2"
{
	echo '#!/bin/sh'
	echo "xargs '$DEC' <'$W/t/pre-files.1' >/dev/null &"
	echo "xargs '$DEC' <'$W/t/pre-files.2' >/dev/null &"
	echo 'wait'
} >"$W/t/decode2.sh"
# the same through the reader the tool uses for PNG (libpng directly, no OpenImageIO)
sed "s|'$DEC'|'$DEC' --png|" "$W/t/decode2.sh" >"$W/t/decode2png.sh"
: >"$W/t/pre-first.runs"
: >"$W/t/pre-dec2.runs"
: >"$W/t/pre-dec2png.runs"
: >"$W/t/pre-one.runs"
: >"$W/t/pre-cached.runs"
r=0
while [ $r -lt "$PRE_REPEAT" ]; do
	r=$((r + 1))
	# in turns: the decode, the first run (an empty cache), one map changed, nothing changed
	bench_time "$W/t/pre-dec2" sh "$W/t/decode2.sh"
	awk '{ print $1, $2 + $3, $4 }' "$W/t/pre-dec2.time" >>"$W/t/pre-dec2.runs"
	bench_time "$W/t/pre-dec2png" sh "$W/t/decode2png.sh"
	awk '{ print $1, $2 + $3, $4 }' "$W/t/pre-dec2png.time" >>"$W/t/pre-dec2png.runs"
	rm -rf "$R/.git/lightable"
	chk_time "$W/t/pre-first" env -C "$R" "$LT" check --staged
	awk '{ print $1, $2 + $3, $4 }' "$W/t/pre-first.time" >>"$W/t/pre-first.runs"
	# a new blob for one map each time (0.1% brighter, r times), staged again
	oiiotool "$R/textures/bottle_01_diffuse.png" --mulc "1.00$r" -o "$R/textures/bottle_01_diffuse.png"
	git -C "$R" add textures/bottle_01_diffuse.png
	chk_time "$W/t/pre-one" env -C "$R" "$LT" check --staged
	awk '{ print $1, $2 + $3, $4 }' "$W/t/pre-one.time" >>"$W/t/pre-one.runs"
	chk_time "$W/t/pre-cached" env -C "$R" "$LT" check --staged
	awk '{ print $1, $2 + $3, $4 }' "$W/t/pre-cached.time" >>"$W/t/pre-cached.runs"
	cmp -s "$W/t/pre-one.out" "$W/t/pre-cached.out" ||
		bench_die "the cached pre-commit's report differs from the one that checked the changed map"
done
cache_mb=$(du -sm "$R/.git/lightable" | cut -f1)
# for scale: the work tree's files (no git, no cache), and one thread
# shellcheck disable=SC2046
chk_time "$W/t/pre-plain" env -C "$R" "$LT" check --no-cache $(cd "$R" && ls textures/*.png)
chk_time "$W/t/pre-1thread" env -C "$R" "$LT" check --staged --no-cache --threads 1
pre_load1=$(cut -d' ' -f1-3 /proc/loadavg)
pre_checked=$(grep -c '' "$W/t/pre-first.out" || true)
pre_summary=$(tail -n 1 "$W/t/pre-first.out")
bench_cmd "# pre-commit: a git repository with textures/bottle_NN_diffuse.png, NN = 01..$PRE_N:"
bench_cmd "oiiotool $BOTTLE_SHOWN --mulc 0.80+0.008*NN [--flop for even NN] -o textures/bottle_NN_diffuse.png; git add textures"
bench_cmd "ls textures/*.png | awk 'NR % 2 == 1' | xargs build/bench/decode_only & ls textures/*.png | awk 'NR % 2 == 0' | xargs build/bench/decode_only & wait    # the baseline (OpenImageIO); the same with 'decode_only --png': libpng directly"
bench_cmd "rm -rf .git/lightable; /usr/bin/time build/lightable check --staged    # the first run"
bench_cmd "oiiotool textures/bottle_01_diffuse.png --mulc 1.00R -o textures/bottle_01_diffuse.png; git add textures; /usr/bin/time build/lightable check --staged    # one map changed; then once more: nothing changed"
bench_cmd "/usr/bin/time build/lightable check --no-cache textures/*.png; /usr/bin/time build/lightable check --staged --no-cache --threads 1"

# -- 4. peak memory: an 8K RGBA map ---------------------------------------------------
mk=$(size_tag "$MEM_SIZE")
bench_log "peak memory: an ${MEM_SIZE}x$MEM_SIZE RGBA map"
make_map "bottle_${mk}_rgba_diffuse.png" "$BOTTLE" --resize "${MEM_SIZE}x$MEM_SIZE" \
	"$BOTTLE_ORM" --resize "${MEM_SIZE}x$MEM_SIZE" --ch R --chappend --chnames R,G,B,A
mf=$W/maps/bottle_${mk}_rgba_diffuse.png
cat "$mf" >/dev/null
chk_time "$W/t/mem-chk" "$LT" check --no-cache -v "$mf"
bench_time "$W/t/mem-dec" "$DEC" "$mf"
chk_time "$W/t/mem-small" "$LT" check --no-cache "$W/maps/head_$(size_tag "$(echo "$SIZES" | cut -d' ' -f1)")_diffuse.png"
mem_info=$(oiiotool --info "$mf" | sed 's/^[^:]*: *//')
bench_cmd "# peak memory: WaterBottle's base colour at ${MEM_SIZE}, its ORM's occlusion as alpha"
bench_cmd "oiiotool $BOTTLE_SHOWN --resize ${MEM_SIZE}x$MEM_SIZE $ORM_SHOWN --resize ${MEM_SIZE}x$MEM_SIZE --ch R --chappend --chnames R,G,B,A -o bottle_${mk}_rgba_diffuse.png"
bench_cmd "/usr/bin/time -v build/lightable check --no-cache bottle_${mk}_rgba_diffuse.png; /usr/bin/time -v build/bench/decode_only bottle_${mk}_rgba_diffuse.png"

# == the fragment =====================================================================
mib() { awk -v k="$1" 'BEGIN { printf "%.0f", k / 1024 }'; }
worst=$(sort -k9 -g "$W/permap.tsv" | tail -n 1)
best=$(sort -k9 -g "$W/permap.tsv" | head -n 1)
over=$(awk '$9 > 1.5' "$W/permap.tsv" | wc -l)
pre_wall=$(median "$W/t/pre-first.runs" 1)
pre_dec=$(median "$W/t/pre-dec2.runs" 1)
pre_ratio=$(awk -v a="$pre_wall" -v b="$pre_dec" 'BEGIN { printf "%.2f", a / b }')
pre_one=$(median "$W/t/pre-one.runs" 1)
mem_kb=$(tail -n 1 "$W/t/mem-chk.time" | cut -d' ' -f4)

{
	echo "## check"
	echo
	echo "| headline | measured | target |"
	echo "|---|---|---|"
	echo "| check / decode, per map (wall clock; $(wc -l <"$W/permap.tsv") maps: 2 sources x PNG, JPEG x $(echo "$SIZES" | wc -w) sizes) | $(echo "$best" | awk '{ printf "%.2fx", $9 }') to $(echo "$worst" | awk '{ printf "%.2fx (%s %s %s)", $9, $1, $3, ($2 == "jpg" ? "JPEG" : "PNG") }'); $over over the target | <= 1.5x |"
	echo "| pre-commit, $staged_n ${pk} maps: \`check --staged\` / 8-bit decode in 2 processes | $(awk -v s="$pre_wall" 'BEGIN { printf "%.2f s", s }') / $(awk -v s="$pre_dec" 'BEGIN { printf "%.2f s", s }') = **${pre_ratio}x** (medians of $PRE_REPEAT) | <= 1.5x |"
	echo "| pre-commit again, one map changed (the others cached) | **$(awk -v s="$pre_one" 'BEGIN { printf "%.2f s", s }')** | <= 0.5 s |"
	echo "| start-up: \`lightable --version\` | $(median "$W/t/startup.runs" 1) s, $(mib "$(median "$W/t/startup.runs" 3)") MiB | |"
	echo "| peak memory, ${MEM_SIZE}x$MEM_SIZE RGBA map | $(mib "$mem_kb") MiB | <= 1536 MiB |"
	echo
	echo "This section: started $sec_started, $(($(date +%s) - sec_t0)) s; \`$("$LT" --version | head -n 1)\` of commit"
	echo "$(git -C "$BENCH_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown); load average $sec_load0 at its start, $(cut -d' ' -f1-3 /proc/loadavg) at its end."
	echo
	echo "Maps: WaterBottle's base colour (\`$BOTTLE_SHOWN\`, 2048, a diffuse map:"
	echo "hygiene, histogram and darkness run) and the Lee Perry-Smith Map-COL (\`$HEAD_SHOWN\`,"
	echo "1024; named \`head_*\`, so it also has the face role and the sharpness check runs),"
	echo "re-encoded and resized with oiiotool (Lanczos-3 \`--resize\`; JPEG quality $JPEG_Q). Default rules"
	echo "(\`rules/default.rules\`), default \`--threads\` (all cores), \`--no-cache\` (every check here is"
	echo "computed, none read from the result cache, but the pre-commit's second and third runs)."
	echo "*decode*: \`tests/bench/decode_only.c\`, which reads the file through OpenImageIO as the"
	echo "check does (an 8-bit file as bytes, \`image_read_8bit()\`) and nothing else, linked with the"
	echo "tool's objects so that it starts up as \`lightable\` does."
	echo
	echo "### Check against decode, per map"
	echo
	echo "Each map's decode and check run in turns, $REPEAT times ($REPEAT_BIG from ${BIG}x$BIG), the order"
	echo "swapped every run; medians. *check / decode* is the median of the per-run ratios of"
	echo "wall-clock times, *CPU ratio* the same for user + system time (fairer when other"
	echo "processes share the cores). *image_read()*: the decode call alone, timed inside"
	echo "decode_only; the rest of its wall time is process start-up and exit."
	echo
	echo "| map | format | size | file | decode s | check s | **check / decode** | decode CPU s | check CPU s | CPU ratio | image_read() s | max RSS decode / check | check's summary |"
	echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
	awk -v F="$W/findings.txt" '
	BEGIN { while ((getline l < F) > 0) { split(l, a, " "); k = a[1] " " a[2] " " a[3]; sub(/^[^ ]+ [^ ]+ [^ ]+ lightable check: /, "", l); sub(/ \(rules.*/, "", l); fnd[k] = l } }
	{ printf "| %s | %s | %d | %.1f MB | %.3f | %.3f | **%.2fx** | %.3f | %.3f | %.2fx | %.3f | %.0f / %.0f MiB | %s |\n",
		($1 == "bottle" ? "WaterBottle base colour" : "Lee Perry-Smith Map-COL"), ($2 == "jpg" ? "JPEG" : "PNG"),
		$3, $4 / 1e6, $5, $7, $9, $6, $8, $10, $11, $12 / 1024, $13 / 1024, fnd[$1 " " $2 " " $3] }' "$W/permap.tsv"
	echo
	echo "Target: check <= 1.5x decode. By size and format (WaterBottle, Lee Perry-Smith):"
	echo "$(for s in $SIZES; do for fm in png jpg; do awk -v s="$s" -v f="$fm" '$3 == s && $2 == f { r = r (r == "" ? "" : ", ") sprintf("%.2fx", $9) }
		END { printf "%s %s %s; ", s, (f == "jpg" ? "JPEG" : "PNG"), r }' "$W/permap.tsv"; done; done | sed 's/; $//')."
	echo
	echo "Both commands pay the same start-up: \`lightable --version\` takes"
	echo "$(median "$W/t/startup.runs" 1) s wall, $(median "$W/t/startup.runs" 2) s CPU and $(mib "$(median "$W/t/startup.runs" 3)") MiB (median of $REPEAT; $nlibs shared libraries),"
	echo "and the first image read loads OpenImageIO's module and its $nlibs_oiio libraries: decoding a 16x16"
	echo "map takes $(median "$W/t/startup-oiio.runs" 1) s wall, $(median "$W/t/startup-oiio.runs" 2) s CPU and $(mib "$(median "$W/t/startup-oiio.runs" 3)") MiB in all (\"Start-up\" below), so at 1K"
	echo "the ratio is mostly that constant."
	echo
	echo "### What each check costs"
	echo
	echo "Hygiene, histogram and darkness always measure (their rules only decide which"
	echo "findings print); the sharpness measure runs only when a rule enables it (the face"
	echo "rules do); baked AO is \"not measured\" without an AO map or mesh. So on"
	echo "\`head_${bk}_diffuse.png\` (face and diffuse), $REPEAT_BIG runs each in turns, medians:"
	echo
	echo "| run | wall s | CPU s | CPU beyond decode_only | what \`-v\` says it measured |"
	echo "|---|---:|---:|---:|---|"
	awk -v ma="$measured_all" -v mn="$measured_nosharp" '$1 == "dec" { dc = $3 }
	{ printf "| %s | %.3f | %.3f | %s | %s |\n",
		($1 == "dec" ? "decode_only (image_read)" : $1 == "nosharp" ? "check, sharpness off (a rule, below)" : "check, default rules"),
		$2, $3, ($1 == "dec" ? "" : sprintf("%+.3f", $3 - dc)), ($1 == "dec" ? "" : $1 == "all" ? ma : mn) }' "$W/break.tsv"
	echo
	echo "The sharpness measure costs $(awk '$1 == "nosharp" { n = $3 } $1 == "all" { a = $3 } END { printf "%+.3f", a - n }' "$W/break.tsv") s of CPU here; the"
	echo "cost of each part of the rest is in the profile below."
	echo
	if [ "$have_perf" = 1 ]; then
		pk=$(size_tag "$PERF_SIZE")
		echo "### Where the time goes"
		echo
		echo "\`perf record\` of \`lightable check head_${pk}_diffuse.png\` ($perf_n samples) and of"
		echo "\`decode_only\` on the same file ($perf_dec_n samples); share of each process's CPU samples:"
		echo
		echo "| part | check | decode_only |"
		echo "|---|---:|---:|"
		for t in "$W/perf.tsv" "$W/perf-dec.tsv"; do
			awk -F'\t' '
			{
				p = $1; d = $2; s = $3; c = "other";
				if (d ~ /(libpng|libz|libjpeg|libturbojpeg)/) c = "PNG/JPEG decompression (libpng, zlib, libjpeg)";
				else if (d ~ /OpenImageIO/) c = "OpenImageIO (8-bit to float conversion, rest)";
				else if (d ~ /(OpenColorIO|libm\.)/) c = "OpenColorIO sRGB to linear (and libm powf)";
				else if (s ~ /^(pull_push|residuals?_and_decimate|scan_plane|level0|halfband|band_energ|counted_row|tile_sums|measure_sharpness|predict|deblock|fill_|octave|decimate|ring_)/) c = "lightable: sharpness measure: band energies";
				else if (d ~ /kissfft/ || s ~ /^(tiles_run|tile_|count_repeats|judge_repeats|add_votes|detect_axis|grid_quiet|resampling_|dct_|kiss_fft|sharpness_)/) c = "lightable: sharpness measure: resampling (DCT, repeats, tiles)";
				else if (s ~ /^check_sharpness/) c = "lightable: sharpness check (soft tiles into the heat map)";
				else if (s ~ /^check_histogram|^check_darkness|^percentile|^histogram/) c = "lightable: histogram and darkness";
				else if (s ~ /^check_hygiene/) c = "lightable: hygiene";
				else if (d ~ /^lightable/ || d ~ /^decode_only/) c = "lightable: check_map and the rest (8-bit decode tables, mask, thumbnail, luminance, heat map)";
				else if (d ~ /gomp/) c = "OpenMP runtime";
				else if (d ~ /^ld-linux/) c = "start-up (dynamic linking)";
				else if (d ~ /kernel/) c = "kernel (page faults on fresh memory, file reads)";
				else if (d ~ /libc/) c = "libc (memcpy, malloc, free)";
				sum[c] += p
			}
			END { for (c in sum) printf "%s\t%.1f\n", c, sum[c] }' "$t" >"$t.parts"
		done
		awk -F'\t' 'FNR == NR { a[$1] = $2; o[$1] = 1; next } { b[$1] = $2; o[$1] = 1 }
			END { for (c in o) printf "%s\t%.1f\t%.1f\n", c, a[c], b[c] }' "$W/perf.tsv.parts" "$W/perf-dec.tsv.parts" |
			sort -t'	' -k2 -rn | awk -F'\t' '{ printf "| %s | %.1f%% | %.1f%% |\n", $1, $2, $3 }'
		echo
		echo "Top symbols of the check: $(head -n 8 "$W/perf.tsv" | awk -F'\t' '{ printf "%s%s (%s) %.1f%%", (NR > 1 ? "; " : ""), $3, $2, $1 }')."
		echo
	fi
	echo "### Pre-commit: $staged_n maps of ${PRE_SIZE}x$PRE_SIZE"
	echo
	echo "A temporary git repository with \`textures/bottle_01_diffuse.png\` ..."
	echo "\`bottle_$(printf '%02d' "$PRE_N")_diffuse.png\` staged ($staged_mb MB): WaterBottle's base colour"
	echo "times 0.808 ... $(bench_calc "0.80 + 0.008 * $PRE_N"), every other one mirrored, so that"
	echo "each is a different blob. \`--staged\` lists the index (\`git diff --cached --raw\`), writes"
	echo "each blob (\`git cat-file\`) when its check reaches it, on the core that checks it, and checks"
	echo "the maps in parallel, one per core, biggest first; a map whose key (its blob id, the rules' values"
	echo "for it, the tool's build: docs/precommit.md, \"The result cache\") has an entry in"
	echo "\`.git/lightable/cache\` takes the entry and needs no blob. *decode, 2 processes*: \`decode_only\`"
	echo "(OpenImageIO's 8-bit read, no conversion to float) on every other file, two processes at once."
	echo "The four runs took turns, $PRE_REPEAT times; medians. Load average $pre_load0 before, $pre_load1 after."
	# a 1-minute load above the core count: other processes had the cores part of the time
	if awk -v l="${pre_load1%% *}" -v n="$(nproc)" 'BEGIN { exit !(l > n) }'; then
		echo "That is more than the $(nproc) cores: other processes ran meanwhile, so every wall time here is"
		echo "longer than on an idle machine; the CPU column (user + system) compares the work done."
	fi
	echo
	echo "| run | wall s | CPU s | max RSS |"
	echo "|---|---:|---:|---:|"
	echo "| decode only, 8-bit, 2 processes (OpenImageIO: the baseline) | $(median "$W/t/pre-dec2.runs" 1) | $(median "$W/t/pre-dec2.runs" 2) | |"
	echo "| decode only, 8-bit, 2 processes, libpng directly (\`decode_only --png\`: the tool's PNG reader) | $(median "$W/t/pre-dec2png.runs" 1) | $(median "$W/t/pre-dec2png.runs" 2) | |"
	echo "| \`check --staged\`, first run (empty cache) | **$(median "$W/t/pre-first.runs" 1)** | $(median "$W/t/pre-first.runs" 2) | $(mib "$(median "$W/t/pre-first.runs" 3)") MiB |"
	echo "| first run / decode | **${pre_ratio}x** | $(awk -v a="$(median "$W/t/pre-first.runs" 2)" -v b="$(median "$W/t/pre-dec2.runs" 2)" 'BEGIN { printf "%.2fx", a / b }') | |"
	echo "| \`check --staged\`, one map changed and staged again | **$(median "$W/t/pre-one.runs" 1)** | $(median "$W/t/pre-one.runs" 2) | $(mib "$(median "$W/t/pre-one.runs" 3)") MiB |"
	echo "| \`check --staged\`, nothing changed | $(median "$W/t/pre-cached.runs" 1) | $(median "$W/t/pre-cached.runs" 2) | $(mib "$(median "$W/t/pre-cached.runs" 3)") MiB |"
	echo "| \`check --no-cache textures/*.png\` (the work tree, one run) | $(awk '{ printf "%.2f | %.2f | %.0f MiB", $1, $2 + $3, $4 / 1024 }' "$W/t/pre-plain.time") |"
	echo "| \`check --staged --no-cache --threads 1\` (one run) | $(awk '{ printf "%.2f | %.2f | %.0f MiB", $1, $2 + $3, $4 / 1024 }' "$W/t/pre-1thread.time") |"
	echo
	echo "Targets: the first run within 1.5x of the decode; one map changed <= 0.5 s. The cache held"
	echo "$cache_mb MB for the $staged_n maps (an entry keeps a map's findings, measurements, thumbnail and"
	echo "heat map). The reports with and without the cache are the same, byte for byte (checked here);"
	echo "the first run's: $pre_checked lines, ending \`$(echo "$pre_summary" | sed 's/ (rules.*//')\`."
	echo
	echo "### Peak memory: an ${MEM_SIZE}x$MEM_SIZE RGBA map"
	echo
	echo "WaterBottle's base colour resized to ${MEM_SIZE}x$MEM_SIZE with its ORM map's occlusion"
	echo "as alpha ($mem_info, $(awk -v b="$(wc -c <"$mf")" 'BEGIN { printf "%.0f MB", b / 1e6 }'))."
	echo "The decoded image alone is $(awk -v s="$MEM_SIZE" 'BEGIN { printf "%.0f MiB", s * s * 4 * 4 / 1048576 }') of floats."
	echo
	echo "| command | max RSS (GNU time) | wall s |"
	echo "|---|---:|---:|"
	echo "| \`lightable check bottle_${mk}_rgba_diffuse.png\` | **$(mib "$mem_kb") MiB** | $(cut -d' ' -f1 "$W/t/mem-chk.time") |"
	echo "| \`decode_only bottle_${mk}_rgba_diffuse.png\` | $(mib "$(bench_maxrss_kb "$W/t/mem-dec")") MiB | $(bench_wall "$W/t/mem-dec") |"
	echo "| \`lightable check\` of a $(echo "$SIZES" | cut -d' ' -f1) map (libraries, rules, colour config) | $(mib "$(cut -d' ' -f4 "$W/t/mem-small.time")") MiB | $(cut -d' ' -f1 "$W/t/mem-small.time") |"
	echo
	echo "Target: <= 1536 MiB (1.5 GiB). The check's report: \`$(tail -n 1 "$W/t/mem-chk.out" | sed 's/ (rules.*//')\`."
	echo
	echo "### Reproduce"
	echo
	echo "\`make bench\` runs all of the above (\`sh tests/bench/run.sh build OUT.md check\`"
	echo "for this section alone). The commands, from the repository root:"
	echo
	echo '```'
	cat "$W/commands"
	echo '```'
} >"$FRAG"
