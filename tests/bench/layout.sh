#!/bin/sh
# layout.sh - the '## layout' section of docs/benchmarks.md: what the
# layout check (does the map belong to these UVs?) adds to checking a map.
#
#   sh tests/bench/layout.sh BUILD FRAGMENT.md      (run.sh calls it)
#
# BUILD/bench/layout_cost runs check_map() on each shipped map with its own
# mesh under two rule files that differ only in the layout check, in turns,
# and OpenImageIO's image_read() of the same file, all on one thread, and
# prints each call's least CPU time over the runs (best of N).  The layout
# check works on grids of at most 256 texels whatever the map's size, so
# its cost follows the grid and the mesh, not the texels; an AO map adds
# its quick bake.
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

COST=$BUILD/bench/layout_cost
W=$BENCH_SECTION_WORK
D=$LIGHTABLE_TEST_DATA
RUNS=7
RUNS_BIG=5
[ "$BENCH_QUICK" = 1 ] && RUNS=2 RUNS_BIG=1
[ -x "$COST" ] || bench_die "no '$COST'; run 'make bench'"

LPS=$D/lee-perry-smith-head
SER=$D/openarena-sergei
WB=$D/water-bottle
WBM=$WB/original/glTF/PF_WaterBottle_MR
for f in "$LPS/obj/LeePerrySmith.obj" "$SER/obj/sergei.obj" "$WB/obj/WaterBottle.obj" "${WBM}_baseColor.png"; do
	[ -f "$f" ] || bench_die "no '$f' (set LIGHTABLE_TEST_DATA)"
done

mkdir -p "$W"
: >"$W/commands"
printf '[rule bench]\nmatch = *\nlayout.severity = warning\n' >"$W/with.rules"
printf '[rule bench]\nmatch = *\nlayout.severity = off\n' >"$W/without.rules"
sec_started=$(date -u '+%Y-%m-%d %H:%M:%S UTC')
sec_t0=$(date +%s)
sec_load0=$(cut -d' ' -f1-3 /proc/loadavg)

# row NAME RUNS MESH MATERIAL ROLE MAP [CHANNEL]
: >"$W/rows.tsv"
row() {
	_n=$1 _r=$2
	shift 2
	bench_log "layout cost: $_n, $_r runs"
	OMP_NUM_THREADS=1 "$COST" "$W/with.rules" "$W/without.rules" "$_r" "$@" >"$W/out" 2>"$W/err" ||
		{ cat "$W/err" >&2; bench_die "layout_cost failed on $_n"; }
	_size=$(oiiotool --info "$4" 2>/dev/null | sed -n 's/.* : *\([0-9]*\) x *\([0-9]*\),.*/\1/p' | head -n 1)
	echo "$_n|$_size|$(bench_field "$W/out" decode)|$(bench_field "$W/out" check_without)|$(bench_field "$W/out" layout)" >>"$W/rows.tsv"
}
row "WaterBottle base colour (PNG)" "$RUNS" "$WB/obj/WaterBottle.obj" - diffuse "${WBM}_baseColor.png"
row "WaterBottle normal map (PNG)" "$RUNS" "$WB/obj/WaterBottle.obj" - normal "${WBM}_normal.png"
row "WaterBottle ORM, R as AO (PNG; + quick bake)" "$RUNS" "$WB/obj/WaterBottle.obj" - ao "${WBM}_occlusionRoughnessMetallic.png" 0
row "Lee Perry-Smith Map-COL (JPEG)" "$RUNS" "$LPS/obj/LeePerrySmith.obj" - diffuse "$LPS/original/Map-COL.jpg"
row "Lee Perry-Smith tangent map (JPEG)" "$RUNS" "$LPS/obj/LeePerrySmith.obj" - normal "$LPS/original/Infinite-Level_02_Tangent_SmoothUV.jpg"
row "Lee Perry-Smith displacement (JPEG, grey)" "$RUNS_BIG" "$LPS/obj/LeePerrySmith.obj" - mask "$LPS/original/Infinite-Level_02_Disp_NoSmoothUV-4096.jpg"
row "sergei skin.tga" "$RUNS" "$SER/obj/sergei.obj" skin diffuse "$SER/original/skin.tga"
row "sergei face.tga" "$RUNS" "$SER/obj/sergei.obj" face diffuse "$SER/original/face.tga"
bench_cmd "# with.rules: [rule bench] match = * layout.severity = warning; without.rules: the same with 'off'"
bench_cmd "OMP_NUM_THREADS=1 build/bench/layout_cost with.rules without.rules $RUNS MESH MATERIAL|- ROLE MAP [CHANNEL]    # $RUNS_BIG runs for the 4096 map"

sec_t1=$(date +%s)
sec_load1=$(cut -d' ' -f1-3 /proc/loadavg)
two=$(awk -F'|' 'NR == 1 { printf "%.0f ms against a %.0f ms decode (%.2fx)", $5, $3, $5 / $3 }' "$W/rows.tsv")
{
	echo "## layout"
	echo
	echo "| headline | measured | target |"
	echo "|---|---|---|"
	echo "| the layout check on a 2048 map (WaterBottle base colour), one thread | $two | a fraction of the decode |"
	echo
	echo "This section: started $sec_started, $((sec_t1 - sec_t0)) s; load average $sec_load0 at its start,"
	echo "$sec_load1 at its end."
	echo
	echo "Each shipped map with its own mesh (the material's triangles), \`check_map()\` under two rule"
	echo "files that differ only in \`layout.severity\`, in turns, $RUNS runs ($RUNS_BIG for the 4096 map), one"
	echo "thread; each call's least CPU time over the runs (\`tests/bench/layout_cost.c\`). *layout* is the"
	echo "difference; *decode* is \`image_read()\` of the same file. The check reads every map on grids"
	echo "of at most 256 texels across (256, 192, 128 and 96), so its cost follows the grids and the"
	echo "mesh's seams, not the map's size; an AO map adds a quick bake at 128."
	echo
	echo "| map | size | decode ms | check without layout ms | **layout ms** | layout / decode |"
	echo "|---|---:|---:|---:|---:|---:|"
	awk -F'|' '{ printf "| %s | %s | %.1f | %.1f | **%.1f** | %.2fx |\n", $1, $2, $3, $4, $5, $5 / $3 }' "$W/rows.tsv"
	echo
	echo "### Reproduce"
	echo
	echo '```'
	cat "$W/commands"
	echo '```'
} >"$FRAG"
