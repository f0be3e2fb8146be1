#!/bin/sh
# resolution.sh - the '## resolution' section of docs/benchmarks.md: the
# full confusion table of the effective resolution (issue 9) from
# BUILD/bench/resolution on centre crops of the real maps of CROP = 1024
# (each map cropped to min(CROP, its size): the 256 and 512 maps whole;
# 512 under BENCH_QUICK); the originals sweep (crops of 256, 512, 1024 of
# every colour map at a 3 x 3 grid of offsets, each should read >= 0.9 on
# both axes), and the same of the normal map apart; then four 2048 maps
# as check reads them (an original, it blurred, a v-only and a both-axes
# enlargement), the Lee tangent map enlarged 1.25x by Mitchell, and
# sergei's face.tga enlarged 1.25x by Lanczos-3 and triangle, with the
# sharpness measure's CPU.
#
#   sh tests/bench/resolution.sh BUILD FRAGMENT.md      (run.sh calls it)
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

DATA=${LIGHTABLE_TEST_DATA:-$BENCH_ROOT/../shared/data}
BIN=$BUILD/bench/resolution
[ -x "$BIN" ] || bench_die "no '$BIN'; run 'make bench'"
CROP=1024
[ "$BENCH_QUICK" = 1 ] && CROP=512
MAPS="lee-perry-smith-head/original/Map-COL.jpg
lee-perry-smith-head/original/Infinite-Level_02_Tangent_SmoothUV.jpg:normal
water-bottle/original/glTF/PF_WaterBottle_MR_baseColor.png
sheen-cloth/original/technicalFabricSmall_basecolor_256.png
openarena-sergei/original/skin.tga
openarena-sergei/original/face.tga"
args=
colour=
for m in $MAPS; do
	f=${m%:normal}
	[ -f "$DATA/$f" ] || bench_die "no map '$DATA/$f' (set LIGHTABLE_TEST_DATA)"
	args="$args $DATA/$m"
	[ "$f" = "$m" ] && colour="$colour $DATA/$m"
done
bench_log "resolution: the confusion table on crops of up to ${CROP}x$CROP"
t0=$(date +%s)
# shellcheck disable=SC2086
"$BIN" "$CROP" $args >"$BENCH_SECTION_WORK/table.md"
t1=$(date +%s)
bench_log "resolution: the originals sweep"
# shellcheck disable=SC2086
"$BIN" sweep $colour >"$BENCH_SECTION_WORK/sweep.md"
# the normal maps apart, so the colour maps' count stays comparable: the
# JPEG grid's own test (resampling.c, GRID_MIN_QUIET_EXCESS) is for the
# tangent map's crops whose blockiness is under the gate
normal=
for m in $args; do
	[ "${m%:normal}" = "$m" ] || normal="$normal $m"
done
# shellcheck disable=SC2086
"$BIN" sweep $normal >"$BENCH_SECTION_WORK/sweep_normal.md"

# Full size, as check reads it: the WaterBottle's 2048 base colour as it
# is, enlarged 2x along v only, and Map-COL enlarged 2x in both axes, named
# head_* (the face role: sharpness runs); the readings check -v prints, and
# the sharpness measure's CPU (check minus check with sharpness off,
# medians of REPEAT runs in turns).
LT=$BUILD/lightable
W=$BENCH_SECTION_WORK
REPEAT=5
[ "$BENCH_QUICK" = 1 ] && REPEAT=1
mkdir -p "$W/full" "$W/rules-nosharp"
cp "$BENCH_ROOT/rules/default.rules" "$W/rules-nosharp/"
printf '[rule bench-no-sharpness]\nmatch = *\nsharpness.severity = off\n' >"$W/rules-nosharp/zz-bench.rules"
BOTTLE=$DATA/water-bottle/original/glTF/PF_WaterBottle_MR_baseColor.png
HEAD=$DATA/lee-perry-smith-head/original/Map-COL.jpg
TANGENT=$DATA/lee-perry-smith-head/original/Infinite-Level_02_Tangent_SmoothUV.jpg
cp "$BOTTLE" "$W/full/head_bottle_diffuse.png"
oiiotool "$BOTTLE" --resize 2048x1024 --resize 2048x2048 -o "$W/full/head_bottle_v2_diffuse.png" ||
	bench_die "oiiotool failed"
oiiotool "$HEAD" --resize 2048x2048 -o "$W/full/head_col_2x_diffuse.png" || bench_die "oiiotool failed"
# The Lee tangent map (1024) enlarged 1.25x by Mitchell, a non-interpolating
# kernel: the small-enlargement rule of sharpness_confirm.c
# (weak_mirror_agrees; docs/measurements.md, issue 9.1) reads it 0.80 / 0.74.
oiiotool "$TANGENT" --resize:filter=lanczos3 819x819 --resize:filter=mitchell 1024x1024 -d uint8 \
	-o "$W/full/head_tangent_m125_normal.png" || bench_die "oiiotool failed"
# The WaterBottle blurred (9x9): its DCT candidates reach the tiles and none
# confirms, so every candidate's tiles are judged and their grid phases
# compared (resampling_in_phase; docs/measurements.md, "Long straight
# edges", issue 9.1): the cost of that rule.
oiiotool "$BOTTLE" --blur 9x9 -o "$W/full/head_bottle_blur_diffuse.png" || bench_die "oiiotool failed"
# sergei's face.tga (256, a soft original, flagged) enlarged 1.25x by
# Lanczos-3 and triangle: an axis found enlarged reads what its source
# reads when that is clearly less than m / n (sharpness_source.c,
# SOFT_SOURCE_SHARE; docs/measurements.md, "A soft source, enlarged").
FACE=$DATA/openarena-sergei/original/face.tga
oiiotool "$FACE" --resize:filter=lanczos3 320x320 -o "$W/full/head_face_l125_diffuse.png" ||
	bench_die "oiiotool failed"
oiiotool "$FACE" --resize:filter=triangle 320x320 -o "$W/full/head_face_t125_diffuse.png" ||
	bench_die "oiiotool failed"
FULL="head_bottle_diffuse head_bottle_blur_diffuse head_bottle_v2_diffuse head_col_2x_diffuse
head_tangent_m125_normal head_face_l125_diffuse head_face_t125_diffuse"
for m in $FULL; do
	: >"$W/full/$m.all" && : >"$W/full/$m.off"
done
r=0
while [ $r -lt $REPEAT ]; do
	r=$((r + 1))
	for m in $FULL; do
		f=$W/full/$m.png
		/usr/bin/time -f '%U %S' -a -o "$W/full/$m.all" "$LT" check --no-cache -v "$f" \
			>"$W/full/$m.out" 2>&1 || true
		/usr/bin/time -f '%U %S' -a -o "$W/full/$m.off" "$LT" check --no-cache \
			--rules "$W/rules-nosharp" "$f" >/dev/null 2>&1 || true
	done
done
median_cpu() { awk '/^[0-9]/ { print $1 + $2 }' "$1" | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
{
	echo "## resolution"
	echo
	echo "Effective resolution (\`check\`'s sharpness measure) of real maps reduced with"
	echo "Lanczos-3 and enlarged back with OpenImageIO's filters (\`ImageBufAlgo::resize\`;"
	echo "nearest: \`resample\` without interpolation), in their stored values, rounded to"
	echo "8 bits and decoded as \`check\` does. Each cell: measured u / v; the column head"
	echo "gives the factor and the truth (source size / size); ! marks a reading more than"
	echo "10% off. 'v only' tables enlarge along v only (truth along u: 1). Then Gaussian"
	echo "blurs. $((t1 - t0)) s; command:"
	echo
	echo "    build/bench/resolution $CROP ../shared/data/MAP[:normal] ...   # tests/bench/resolution.sh"
	echo
	echo "Each map is cropped to min($CROP, its size) at its centre."
	cat "$BENCH_SECTION_WORK/table.md"
	echo
	echo "The originals as they are (\`build/bench/resolution sweep\` on the colour maps):"
	cat "$BENCH_SECTION_WORK/sweep.md"
	echo
	echo "The same for the normal map (\`build/bench/resolution sweep MAP:normal\`):"
	cat "$BENCH_SECTION_WORK/sweep_normal.md"
	echo
	echo "Full size (\`lightable check -v --no-cache\`; the sharpness measure's CPU: check"
	echo "minus check with sharpness off, medians of $REPEAT runs in turns, load $(cut -d' ' -f1-3 /proc/loadavg)):"
	echo
	echo "    oiiotool PF_WaterBottle_MR_baseColor.png --blur 9x9 -o head_bottle_blur_diffuse.png"
	echo "    oiiotool PF_WaterBottle_MR_baseColor.png --resize 2048x1024 --resize 2048x2048 -o head_bottle_v2_diffuse.png"
	echo "    oiiotool Map-COL.jpg --resize 2048x2048 -o head_col_2x_diffuse.png"
	echo "    oiiotool Infinite-Level_02_Tangent_SmoothUV.jpg --resize:filter=lanczos3 819x819 \\"
	echo "        --resize:filter=mitchell 1024x1024 -d uint8 -o head_tangent_m125_normal.png"
	echo "    oiiotool face.tga --resize:filter=lanczos3 320x320 -o head_face_l125_diffuse.png   # and triangle: _t125"
	echo
	echo "| map | reading | sharpness CPU, s |"
	echo "|---|---|---:|"
	for m in $FULL; do
		reading=$(sed -n 's/.*effective resolution \([0-9.]*\) of nominal (\(u [0-9.]*, v [0-9.]*\)).*/\1 (\2)/p' "$W/full/$m.out" | head -n 1)
		[ -n "$reading" ] || reading=$(sed -n 's/.*effective resolution \([0-9.]*\).*/\1/p' "$W/full/$m.out" | head -n 1)
		echo "| $m.png | $reading | $(bench_calc "$(median_cpu "$W/full/$m.all") - $(median_cpu "$W/full/$m.off")") |"
	done
} >"$FRAG"
