#!/bin/sh
# bake.sh - the '## bake ao' section of docs/benchmarks.md.
#
#   sh tests/bench/bake.sh BUILD FRAGMENT.md      (run.sh calls it)
#
# On the Lee Perry-Smith head: a sample sweep against a high-sample
# reference (speed against error), the bake's rays/s against raw Embree
# (BUILD/bench/embree_raw), where the bake's time goes (perf, when
# installed), and peak memory of a 4096x4096 bake.  On every mesh of the
# test data, at 512x512 (and the head at 1024x1024): Blender Cycles' AO
# bake against lightable at equal noise, side by side in one run, and the
# fixed costs of a bake; and whether the bake's per-texel error estimate
# is honest (BUILD/bench/ao_honesty), with what adaptive sampling saves.
# Errors are measured by BUILD/bench/ao_error over the texels the mesh
# covers.  References are cached in BUILD/bench/cache
# under a key made of the binary's and the mesh's hashes and the settings,
# so only a rebuilt tool pays for them again.
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

LT=$BUILD/lightable
AO_ERROR=$BUILD/bench/ao_error
AO_HONESTY=$BUILD/bench/ao_honesty
EMBREE_RAW=$BUILD/bench/embree_raw
W=$BENCH_SECTION_WORK
MESH=$LIGHTABLE_TEST_DATA/lee-perry-smith-head/obj/LeePerrySmith.obj
MESH_SHOWN=../shared/data/lee-perry-smith-head/obj/LeePerrySmith.obj

RES=1024			# sweep, ratio and peer resolution
DIST=10%			# max distance everywhere: Blender has no 'unlimited'
SWEEP="4 8 16 32 64 128 256 512 1024"
SWEEP_REPEAT_MAX=128		# bakes up to this many samples run 3 times, the fastest kept
REF_SAMPLES=4096
RATIO_SAMPLES=256
PERF_SAMPLES=64
RAW_POINTS=100000
BL_SAMPLES="16 32 64 128"
BL_CHECK_RES=256		# agreement check at high samples, where Blender is affordable
BL_CHECK_SAMPLES=512
MEM_RES=4096
MEM_SAMPLES=16
# every mesh of the test data: a short name and the OBJ
MESHES="head:lee-perry-smith-head/obj/LeePerrySmith.obj bottle:water-bottle/obj/WaterBottle.obj
	cloth:sheen-cloth/obj/SheenCloth.obj sergei:openarena-sergei/obj/sergei.obj"
MESH_RES=512			# the per-mesh peer comparison and the honesty runs
PEER_SWEEP="4 8 16 32 64 128 256"	# lightable, seeds 0 and 1, for the equal-noise curve
HON_REF_SAMPLES=2048		# the honesty references (two seeds; their difference is their noise)
HON_RUNS="16 64 256 e0.02 e0.01"	# fixed budgets, and --error E with a budget of HON_BUDGET
HON_BUDGET=1024
# BENCH_BAKE_PEERS="head bottle ...": a partial run for a loaded machine,
# only the speed at equal noise against Blender and the fixed costs (4b),
# on those meshes (the head at RES, the others at MESH_RES; "head-MESH_RES",
# e.g. head-512, is the head at MESH_RES); its fragment says it is partial
# and which meshes it left out.
# BENCH_BAKE_HONESTY="bottle ...": the same for the honesty of the
# per-texel estimate (4c); with both, both.
PEERS_ONLY=${BENCH_BAKE_PEERS:-}
HONESTY_ONLY=${BENCH_BAKE_HONESTY:-}
PARTIAL=$(echo $PEERS_ONLY $HONESTY_ONLY)
if [ "$BENCH_QUICK" = 1 ]; then
	RES=128 SWEEP="4 16 64" SWEEP_REPEAT_MAX=16 REF_SAMPLES=512 RATIO_SAMPLES=64 PERF_SAMPLES=16 RAW_POINTS=10000
	BL_SAMPLES="4 16" BL_CHECK_RES=64 BL_CHECK_SAMPLES=64 MEM_RES=512
	MESH_RES=64 PEER_SWEEP="4 16 64" HON_REF_SAMPLES=256 HON_RUNS="16 e0.05" HON_BUDGET=64
fi

for f in "$LT" "$AO_ERROR" "$AO_HONESTY" "$EMBREE_RAW"; do
	[ -x "$f" ] || bench_die "no '$f'; run 'make bench'"
done
[ -f "$MESH" ] || bench_die "no mesh '$MESH' (set LIGHTABLE_TEST_DATA)"
have_blender=0
command -v blender >/dev/null 2>&1 && have_blender=1
BL="blender -b --factory-startup -t 2 --python $BENCH_ROOT/tests/bench/blender_ao.py --"
if [ -n "$PARTIAL" ]; then
	[ -z "$PEERS_ONLY" ] || [ "$have_blender" = 1 ] || bench_die "BENCH_BAKE_PEERS needs blender"
	for k in $PARTIAL; do
		case " $PEERS_ONLY " in *" head-$MESH_RES "*) [ "$k" = "head-$MESH_RES" ] && continue ;; esac
		echo " $MESHES " | tr '\t\n' '  ' | grep -q " $k:" || bench_die "BENCH_BAKE_PEERS, BENCH_BAKE_HONESTY: no mesh '$k' (one of: $(for e in $MESHES; do printf '%s ' "${e%%:*}"; done))"
	done
fi
have_perf=0
command -v perf >/dev/null 2>&1 && perf stat -o /dev/null true >/dev/null 2>&1 && have_perf=1

load1() { cut -d' ' -f1 /proc/loadavg; }

# raw_mrays PREFIX QUERY: embree_raw's Mrays/s for one query.
raw_mrays() { awk -v q="$2" '$1 == q { print $3 }' "$1.out"; }

# bake PREFIX ARGS...: one lightable bake of the head into W/PREFIX.exr, binary
# visibility (Blender's AO has no falloff), with -v's timings line.
bake() {
	_n=$1
	shift
	bench_time "$W/$_n" "$LT" bake ao "$MESH" -o "$W/$_n.exr" --type float --falloff none -v "$@"
}

# mesh_bake PREFIX MESH ARGS...: the same for any mesh, at the peers' distance.
mesh_bake() {
	_n=$1 _m=$2
	shift 2
	bench_time "$W/$_n" "$LT" bake ao "$_m" -o "$W/$_n.exr" --type float --falloff none --distance "$DIST" -v "$@"
}

# error PREFIX MAP REF [ao_error options]: 'texels N rmse X p99 Y ...' into W/PREFIX.err.txt
error() {
	_n=$1 _map=$2 _ref=$3
	shift 3
	"$AO_ERROR" --mesh "$MESH" "$@" "$_map" "$_ref" >"$W/$_n.error" || bench_die "ao_error failed on '$_map'"
}

# reference RES [MESH SAMPLES SEED]: a high-sample bake (the head, REF_SAMPLES,
# seed 1 by default: the sweep uses seed 0, so their noise is independent),
# cached; sets REF and REF_STATE.
reference() {
	_res=$1 _rm=${2:-$MESH} _rs=${3:-$REF_SAMPLES} _seed=${4:-1}
	_key=$(bench_key "ao res=$_res samples=$_rs distance=$DIST falloff=none seed=$_seed type=float" "$LT" "$_rm")
	REF=$BENCH_CACHE/ao-ref-$_key.exr
	if [ -f "$REF" ]; then
		REF_STATE="reused from build/bench/cache, key $_key; it took $(bench_wall "$BENCH_CACHE/ao-ref-$_key") s to bake"
		return
	fi
	bench_log "baking a ${_res}x$_res reference of '$(basename "$_rm")' ($_rs samples, seed $_seed), cached afterwards"
	mesh_bake "ref-$_key" "$_rm" --res "$_res" --samples "$_rs" --seed "$_seed"
	cp "$W/ref-$_key.time" "$BENCH_CACHE/ao-ref-$_key.time"
	cp "$W/ref-$_key.err" "$BENCH_CACHE/ao-ref-$_key.err"
	mv "$W/ref-$_key.exr" "$REF"
	REF_STATE="baked by this run in $(bench_wall "$W/ref-$_key") s and cached under key $_key"
}

: >"$W/commands"
if [ -z "$PARTIAL" ]; then
reference "$RES"
REF_MAIN=$REF
REF_MAIN_STATE=$REF_STATE
bench_cmd "build/lightable bake ao $MESH_SHOWN -o ref.exr --type float --res $RES --samples $REF_SAMPLES --distance $DIST --falloff none --seed 1"

# -- 1. sample sweep --------------------------------------------------------
bench_log "sample sweep at ${RES}x$RES: $SWEEP"
: >"$W/sweep.tsv"
for s in $SWEEP; do
	bake "sweep-$s" --res "$RES" --samples "$s" --distance "$DIST"
	error "sweep-$s" "$W/sweep-$s.exr" "$REF_MAIN"
	error "sweep-$s-centres" "$W/sweep-$s.exr" "$REF_MAIN" --centres-only
	rm -f "$W/sweep-$s.exr"
	# Short bakes are repeated and the fastest kept: on a shared machine a
	# few seconds of someone else's build would otherwise decide the figure.
	best=sweep-$s
	if [ "$s" -le "$SWEEP_REPEAT_MAX" ]; then
		for k in 2 3; do
			bake "sweep-$s-$k" --res "$RES" --samples "$s" --distance "$DIST"
			rm -f "$W/sweep-$s-$k.exr"
			if awk -v a="$(bench_wall "$W/sweep-$s-$k")" -v b="$(bench_wall "$W/$best")" 'BEGIN { exit !(a < b) }'; then
				best=sweep-$s-$k
			fi
		done
	fi
	printf '%s %s %s %s %s %s %s %s %s %s\n' "$s" "$(bench_bake_seconds "$W/$best")" \
		"$(bench_wall "$W/$best")" "$(bench_cpu "$W/$best")" "$(bench_bake_mrays "$W/$best")" \
		"$(bench_field "$W/sweep-$s.error" rmse)" "$(bench_field "$W/sweep-$s.error" p99)" \
		"$(bench_bake_noise "$W/sweep-$s")" "$(bench_field "$W/sweep-$s-centres.error" rmse)" \
		"$(bench_calc "$(bench_bake_whole "$W/$best") - $(bench_bake_seconds "$W/$best")")" >>"$W/sweep.tsv"
done
bench_cmd "for s in $SWEEP; do build/lightable bake ao $MESH_SHOWN -o s\$s.exr --type float --res $RES --samples \$s --distance $DIST --falloff none -v; build/bench/ao_error --mesh $MESH_SHOWN s\$s.exr ref.exr; done"
covered=$(bench_field "$W/sweep-$(echo "$SWEEP" | cut -d' ' -f1).error" texels)

# -- 2. bake against raw Embree ----------------------------------------------
bench_log "raw Embree throughput and the bake at $RATIO_SAMPLES samples"
: >"$W/ratio.tsv"
for d in "$DIST" 0; do
	tag=$(echo "$d" | tr -d '%')
	dl=$(load1)
	bench_time "$W/raw-$tag" "$EMBREE_RAW" "$MESH" --distance "$d" --points "$RAW_POINTS" --threads 2
	bl=$(load1)
	# Three bakes: the best wall-clock one (closest to an idle machine, as the
	# raw figure's best run) and the median CPU-time one; the 1-sample bake's
	# CPU time is their fixed cost (start-up, load, raster, gutter fill, write).
	bake "ratio1-$tag" --res "$RES" --samples 1 --distance "$d"
	fixed_cpu=$(bench_cpu "$W/ratio1-$tag")
	: >"$W/ratio-$tag.runs"
	for k in 1 2 3; do
		bake "ratio-$tag-$k" --res "$RES" --samples "$RATIO_SAMPLES" --distance "$d"
		echo "$(bench_bake_mrays "$W/ratio-$tag-$k") $(bench_calc "$covered * ($RATIO_SAMPLES - 1) / ($(bench_cpu "$W/ratio-$tag-$k") - $fixed_cpu) * 1e-6")" >>"$W/ratio-$tag.runs"
		rm -f "$W/ratio-$tag-$k.exr"
	done
	rm -f "$W/ratio1-$tag.exr"
	raw() { awk -v q="$1" -v f="$2" '$1 == q { print $f }' "$W/raw-$tag.out"; }
	# ratio.tsv: distance, raw best wall 1M filter / bare / single filter / single bare,
	# bake best wall, loads, occluded fraction, raw per-CPU 1M filter / bare, bake median per-CPU
	printf '%s %s %s %s %s %s %s %s %s %s %s %s\n' "$d" \
		"$(raw occluded1M_filter 13)" "$(raw occluded1M_bare 13)" "$(raw occluded1_filter 13)" \
		"$(raw occluded1_bare 13)" "$(sort -n "$W/ratio-$tag.runs" | tail -n 1 | cut -d' ' -f1)" \
		"$dl" "$bl" "$(raw occluded1M_filter 7)" "$(raw occluded1M_filter 9)" "$(raw occluded1M_bare 9)" \
		"$(cut -d' ' -f2 "$W/ratio-$tag.runs" | sort -n | sed -n 2p)" >>"$W/ratio.tsv"
done
bench_cmd "build/bench/embree_raw $MESH_SHOWN --distance $DIST --points $RAW_POINTS --threads 2    # and --distance 0"
bench_cmd "build/lightable bake ao $MESH_SHOWN -o r.exr --type float --res $RES --samples $RATIO_SAMPLES --distance $DIST --falloff none    # and --distance 0"

# -- 3. where the bake's time goes --------------------------------------------
if [ "$have_perf" = 1 ]; then
	bench_log "perf profile of a $PERF_SAMPLES-sample bake"
	perf record -q -F 1999 -o "$W/perf.data" -- "$LT" bake ao "$MESH" -o "$W/perf.exr" --type float \
		--res "$RES" --samples "$PERF_SAMPLES" --distance "$DIST" --falloff none >/dev/null 2>"$W/perf.err" ||
		bench_die "perf record failed: $(cat "$W/perf.err")"
	perf report -i "$W/perf.data" --no-children --sort dso,sym --stdio 2>/dev/null |
		awk '/^ *[0-9.]+%/ { p = $1; sub("%", "", p); d = $2; s = $0;
			sub(/^.*\] /, "", s); sub(/ +$/, "", s); print p "\t" d "\t" s }' >"$W/perf.tsv"
	rm -f "$W/perf.exr" "$W/perf.data"
	bench_cmd "perf record -F 1999 -- build/lightable bake ao $MESH_SHOWN -o p.exr --type float --res $RES --samples $PERF_SAMPLES --distance $DIST --falloff none; perf report --no-children --sort dso,sym"
fi

# -- 4. Blender Cycles --------------------------------------------------------
if [ "$have_blender" = 1 ]; then
	bench_log "Blender agreement check at ${BL_CHECK_RES}x$BL_CHECK_RES, $BL_CHECK_SAMPLES samples"
	reference "$BL_CHECK_RES"
	REF_CHECK=$REF
	REF_CHECK_STATE=$REF_STATE
	# shellcheck disable=SC2086
	bench_time "$W/blcheck" $BL "$MESH" "$W/blcheck.exr" "$BL_CHECK_RES" "$BL_CHECK_SAMPLES" "$DIST" 0
	# shellcheck disable=SC2086
	bench_time "$W/blcheck1" $BL "$MESH" "$W/blcheck1.exr" "$BL_CHECK_RES" "$BL_CHECK_SAMPLES" "$DIST" 1
	bake "ltcheck" --res "$BL_CHECK_RES" --samples "$BL_CHECK_SAMPLES" --distance "$DIST"
	error blcheck-all "$W/blcheck.exr" "$REF_CHECK"
	error blcheck "$W/blcheck.exr" "$REF_CHECK" --centres-only
	error blcheck-seeds "$W/blcheck1.exr" "$W/blcheck.exr" --centres-only
	error blcheck-flip "$W/blcheck.exr" "$REF_CHECK" --flip-y --centres-only
	error ltcheck "$W/ltcheck.exr" "$REF_CHECK" --centres-only
	rm -f "$W/blcheck.exr" "$W/blcheck1.exr" "$W/ltcheck.exr"
	bl_dist=$(bench_field "$W/blcheck.out" distance)
	bench_cmd "blender -b --factory-startup -t 2 --python tests/bench/blender_ao.py -- $MESH_SHOWN bl.exr $BL_CHECK_RES $BL_CHECK_SAMPLES $DIST SEED    # SEED 0 and 1"
	bench_cmd "build/bench/ao_error --mesh $MESH_SHOWN --centres-only bl.exr ref.exr    # and --flip-y; and seed 1 against seed 0"

fi
fi	# not PARTIAL

# at E FILE ECOL COSTCOL: the cost (column COSTCOL) at error E along a sweep
# whose column 1 is the sample count and ECOL the error (falling as samples
# grow), by log-log interpolation.  Prints 'cost samples flag'.
at() {
	awk -v e="$1" -v ec="$3" -v col="$4" '{ n++; s[n] = $1; t[n] = $col; r[n] = $ec }
	END {
		if (n < 2) { print "nan nan none"; exit }
		flag = "interpolated";
		for (i = 1; i < n; i++) if (r[i] >= e && e >= r[i + 1]) break;
		if (i == n) { flag = "extrapolated"; i = (e > r[1]) ? 1 : n - 1 }
		f = (log(e) - log(r[i])) / (log(r[i + 1]) - log(r[i]));
		printf "%.3f %.0f %s\n", exp(log(t[i]) + f * (log(t[i + 1]) - log(t[i]))),
			exp(log(s[i]) + f * (log(s[i + 1]) - log(s[i]))), flag;
	}' "$2"
}

# peer-KEY-RES-eq.tsv: Blender N, Blender s, Blender CPU s, noise, lightable samples
# at that noise, flag, lightable wall s, its fixed s, wall ratio, lightable CPU s, CPU ratio
peer_eq() {
	pe_p=peer-$1-$2
	: >"$W/$pe_p-eq.tsv"
	while read -r bn bs bc bnoise; do
		set -- $(at "$bnoise" "$W/$pe_p-lt.tsv" 6 2)
		lw=$1 ls=$2 lf=$3
		set -- $(at "$bnoise" "$W/$pe_p-lt.tsv" 6 3)
		lc=$1
		set -- $(at "$bnoise" "$W/$pe_p-lt.tsv" 6 5)
		echo "$bn $bs $bc $bnoise $ls $lf $lw $1 $(bench_calc "$bs / $lw") $lc $(bench_calc "$bc / $lc")" >>"$W/$pe_p-eq.tsv"
	done <"$W/$pe_p-bl.tsv"
}
# peer_table KEY RES TITLE: the equal-noise table of one mesh
peer_table() {
	pt_p=peer-$1-$2
	echo "**$3** (${2}x$2):"
	echo
	echo "| Blender samples | Blender s | Blender CPU s | noise | lightable samples at that noise | lightable s | of which fixed s | Blender / lightable, wall | lightable CPU s | Blender / lightable, CPU |"
	echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
	awk '{ printf "| %s | %.2f | %.2f | %.4f | %s%s | %.2f | %.2f | **%.1fx** | %.2f | **%.1fx** |\n", $1, $2, $3, $4,
		$5, ($6 == "extrapolated" ? " (extrapolated)" : ""), $7, $8, $9, $10, $11 }' "$W/$pt_p-eq.tsv"
	echo
}
# fixed_header, fixed_row KEY MESH PREFIX RES: the fixed-costs table
fixed_header() {
	echo "| mesh | size | triangles | whole command | start-up | mesh load | raster | outputs (module wait, .tif only) | scene | trace | gutters | overlaps | write |"
	echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
}
fixed_row() {
	f=$3
	echo "| $1 | $4 | $(grep -c '^f ' "$2") | $(bench_wall "$f") | $(bench_bake_phase "$f" start-up) | $(bench_bake_phase "$f" 'mesh load') | $(bench_bake_phase "$f" raster) | $(bench_bake_phase "$f" outputs) | $(bench_bake_phase "$f" scene) | $(bench_bake_phase "$f" trace) | $(bench_bake_phase "$f" gutters) | $(bench_bake_phase "$f" overlaps) | $(bench_bake_phase "$f" write) |"
}

# honesty_run KEY MESH: ao_honesty over HON_RUNS against two HON_REF_SAMPLES
# references, into W/hon-KEY-RUN.out
honesty_run() {
	hr_k=$1 hr_m=$2
	reference "$MESH_RES" "$hr_m" "$HON_REF_SAMPLES" 1
	ref_a=$REF
	reference "$MESH_RES" "$hr_m" "$HON_REF_SAMPLES" 2
	ref_b=$REF
	for h in $HON_RUNS; do
		case $h in
		e*) args="--samples $HON_BUDGET --error ${h#e}" ;;
		*) args="--samples $h" ;;
		esac
		bench_log "honesty of the estimate on '$hr_k': $args"
		# shellcheck disable=SC2086
		"$AO_HONESTY" "$hr_m" --ref "$ref_a" --ref "$ref_b" --res "$MESH_RES" --distance "$DIST" $args \
			>"$W/hon-$hr_k-$h.out" || bench_die "ao_honesty failed on '$hr_k' ($args)"
	done
}
# honesty_tables KEY...: the honesty and what-adaptive-saves tables
honesty_tables() {
	echo "### Is the per-texel error estimate honest?"
	echo
	echo "\`tests/bench/ao_honesty.c\` bakes each mesh in process at ${MESH_RES}x$MESH_RES ($DIST, no falloff)"
	echo "and compares every covered texel's estimated standard error (the one \`--error\` stops"
	echo "on and the summary line reports) with its measured error against the mean of two"
	echo "$HON_REF_SAMPLES-sample bakes with seeds 1 and 2, whose own noise (their difference) is taken"
	echo "out in quadrature. *ratio*: measured RMS error / RMS estimate; 1 is exact, below 1"
	echo "the estimate errs high (it is built to: ao.c), above 1 it would be optimistic. Per bin"
	echo "of the estimate (a factor of 2 wide; bins of fewer than 100 texels left out):"
	echo
	echo "| mesh | run | rays/texel | est. error (RMS) | measured | ratio | ratio per bin of the estimate (share of texels) |"
	echo "|---|---|---:|---:|---:|---:|---|"
	for k in "$@"; do
		for h in $HON_RUNS; do
			case $h in e*) run="\`--error ${h#e}\`" ;; *) run="$h rays" ;; esac
			awk -v k="$k" -v run="$run" '$1 == "all" { printf "| %s | %s | %.1f | %.4f | %.4f | %.2f | ", k, run, $5, $7, $9, $13 }
				$1 == "bin" { b = b sprintf("%s%g-%g: %.2f (%.0f%%)", (b == "" ? "" : "; "), $2, $3, $13, 100 * $5 / tot) }
				END { print b " |" }' tot="$(awk '$1 == "all" { print $3 }' "$W/hon-$k-$h.out")" "$W/hon-$k-$h.out"
		done
	done
	echo
	echo "**What adaptive sampling saves.** A fixed budget spending the same mean rays per"
	echo "texel as each \`--error\` run would have measured (log-log interpolation between the"
	echo "fixed runs above):"
	echo
	echo "| mesh | run | rays/texel | measured RMSE | fixed budget of the same rays: RMSE | max. per-texel estimate |"
	echo "|---|---|---:|---:|---:|---:|"
	for k in "$@"; do
		: >"$W/hon-$k-fixed.tsv"
		for h in $HON_RUNS; do
			case $h in e*) ;; *) awk '$1 == "all" { print $5, $9 }' "$W/hon-$k-$h.out" >>"$W/hon-$k-fixed.tsv" ;; esac
		done
		for h in $HON_RUNS; do
			case $h in e*) ;; *) continue ;; esac
			rays=$(awk '$1 == "all" { print $5 }' "$W/hon-$k-$h.out")
			fixed=$(awk -v r="$rays" '{ n++; x[n] = $1; y[n] = $2 } END {
				if (n < 2) { printf "n/a"; exit }
				for (i = 1; i < n; i++) if (x[i] <= r && r <= x[i + 1]) break;
				if (i == n) i = (r < x[1]) ? 1 : n - 1;
				f = (log(r) - log(x[i])) / (log(x[i + 1]) - log(x[i]));
				printf "%.4f", exp(log(y[i]) + f * (log(y[i + 1]) - log(y[i]))) }' "$W/hon-$k-fixed.tsv")
			awk -v k="$k" -v run="\`--error ${h#e}\`" -v f="$fixed" '$1 == "bin" { top = $3 }
				$1 == "all" { line = sprintf("| %s | %s | %.1f | %.4f | %s |", k, run, $5, $9, f) }
				END { printf "%s < %g |\n", line, top }' "$W/hon-$k-$h.out"
		done
	done
	echo
	echo "Stopping each texel at a target error is a per-texel guarantee, not the least RMSE"
	echo "per ray: for the least RMSE a texel's rays would grow with the square root of its"
	echo "variance, not in proportion (docs/bake.md). It saves rays where many texels are"
	echo "easy (wholly open or closed within the distance), and spends more where texels are"
	echo "alike."
	echo
}

# -- 4b. speed at equal noise, every mesh, side by side with Blender -----------
# Each tool's noise is its own: the RMSE between two bakes with seeds 0 and 1,
# divided by sqrt(2) (the two are independent), over the texels whose centre
# lies inside a triangle (Blender bakes those; ao_error --centres-only).  So
# neither tool is measured against the other's definition of AO (they differ
# a little, see the agreement check), and a mesh whose UV islands overlap
# (Sergei: each tool keeps a different one of the stacked faces) compares as
# well as any.
# peer_mesh KEY MESH RES SWEEP: lightable over SWEEP and Blender over BL_SAMPLES,
# into W/peer-KEY-RES-lt.tsv (samples, wall s, CPU s, trace s, fixed s, noise) and
# W/peer-KEY-RES-bl.tsv (samples, bake-call s, bake-call CPU s, noise); and the
# fixed costs of a 1-sample bake into W/peer-KEY-RES-fixed.err (best of 3).
peer_mesh() {
	pm_k=$1 pm_m=$2 pm_r=$3 pm_sw=$4
	pm_p=peer-$pm_k-$pm_r
	bench_log "peers on '$pm_k' at ${pm_r}x$pm_r"
	: >"$W/$pm_p-lt.tsv"
	for s in $pm_sw; do
		mesh_bake "$pm_p-$s-0" "$pm_m" --res "$pm_r" --samples "$s" --seed 0
		mesh_bake "$pm_p-$s-1" "$pm_m" --res "$pm_r" --samples "$s" --seed 1
		"$AO_ERROR" --mesh "$pm_m" --centres-only "$W/$pm_p-$s-0.exr" "$W/$pm_p-$s-1.exr" >"$W/$pm_p-$s.noise" ||
			bench_die "ao_error failed on '$pm_p-$s'"
		best=$pm_p-$s-0
		awk -v a="$(bench_wall "$W/$pm_p-$s-1")" -v b="$(bench_wall "$W/$best")" 'BEGIN { exit !(a < b) }' && best=$pm_p-$s-1
		if [ "$s" -le "$SWEEP_REPEAT_MAX" ]; then	# short bakes: a third run, the fastest kept
			mesh_bake "$pm_p-$s-2" "$pm_m" --res "$pm_r" --samples "$s" --seed 0
			awk -v a="$(bench_wall "$W/$pm_p-$s-2")" -v b="$(bench_wall "$W/$best")" 'BEGIN { exit !(a < b) }' && best=$pm_p-$s-2
		fi
		rm -f "$W/$pm_p-$s-"*.exr
		printf '%s %s %s %s %s %s\n' "$s" "$(bench_wall "$W/$best")" "$(bench_cpu "$W/$best")" \
			"$(bench_bake_seconds "$W/$best")" \
			"$(bench_calc "$(bench_bake_whole "$W/$best") - $(bench_bake_seconds "$W/$best")")" \
			"$(awk '{ printf "%.6f", $4 / sqrt(2) }' "$W/$pm_p-$s.noise")" >>"$W/$pm_p-lt.tsv"
	done
	for k in 1 2 3; do
		mesh_bake "$pm_p-one-$k" "$pm_m" --res "$pm_r" --samples 1
		rm -f "$W/$pm_p-one-$k.exr"
		if [ "$k" = 1 ] || awk -v a="$(bench_wall "$W/$pm_p-one-$k")" -v b="$(bench_wall "$W/$pm_p-fixed")" 'BEGIN { exit !(a < b) }'; then
			cp "$W/$pm_p-one-$k.err" "$W/$pm_p-fixed.err"
			cp "$W/$pm_p-one-$k.time" "$W/$pm_p-fixed.time"
		fi
	done
	: >"$W/$pm_p-bl.tsv"
	[ "$have_blender" = 1 ] || return 0
	for s in $BL_SAMPLES; do
		# shellcheck disable=SC2086
		bench_time "$W/$pm_p-bl-$s-0" $BL "$pm_m" "$W/$pm_p-bl-$s-0.exr" "$pm_r" "$s" "$DIST" 0
		# shellcheck disable=SC2086
		bench_time "$W/$pm_p-bl-$s-1" $BL "$pm_m" "$W/$pm_p-bl-$s-1.exr" "$pm_r" "$s" "$DIST" 1
		"$AO_ERROR" --mesh "$pm_m" --centres-only "$W/$pm_p-bl-$s-0.exr" "$W/$pm_p-bl-$s-1.exr" >"$W/$pm_p-bl-$s.noise" ||
			bench_die "ao_error failed on '$pm_p-bl-$s'"
		rm -f "$W/$pm_p-bl-$s-"*.exr
		best=$pm_p-bl-$s-0	# the faster of the two bake calls
		awk -v a="$(bench_field "$W/$pm_p-bl-$s-1.out" blender_bake_seconds)" \
			-v b="$(bench_field "$W/$best.out" blender_bake_seconds)" 'BEGIN { exit !(a < b) }' && best=$pm_p-bl-$s-1
		printf '%s %s %s %s\n' "$s" "$(bench_field "$W/$best.out" blender_bake_seconds)" \
			"$(bench_field "$W/$best.out" cpu_seconds)" \
			"$(awk '{ printf "%.6f", $4 / sqrt(2) }' "$W/$pm_p-bl-$s.noise")" >>"$W/$pm_p-bl.tsv"
	done
}

HEAD_SWEEP=$(echo "$SWEEP" | awk '{ for (i = 1; i <= NF; i++) if ($i <= 256) printf "%s ", $i }')
# mesh_title KEY: the tables' name of a mesh
mesh_title() {
	case $1 in
	head) echo "Lee Perry-Smith head" ;;
	bottle) echo "WaterBottle" ;;
	cloth) echo "SheenCloth" ;;
	sergei) echo "Sergei (OpenArena), all three materials" ;;
	*) echo "$1" ;;
	esac
}
# peer_commands: the reproduce lines of 4b
peer_commands() {
	bench_cmd "# every mesh M (and the head at $RES), each sample count S, seeds 0 and 1; noise = RMSE(seed 0, seed 1) / sqrt(2):"
	bench_cmd "build/lightable bake ao M -o sS-SEED.exr --type float --res $MESH_RES --samples S --distance $DIST --falloff none --seed SEED -v; build/bench/ao_error --mesh M --centres-only sS-0.exr sS-1.exr"
	bench_cmd "blender -b --factory-startup -t 2 --python tests/bench/blender_ao.py -- M blS-SEED.exr $MESH_RES S $DIST SEED; build/bench/ao_error --mesh M --centres-only blS-0.exr blS-1.exr    # S in $BL_SAMPLES"
	bench_cmd "build/lightable bake ao M -o one.exr --res $MESH_RES --samples 1 --distance $DIST --falloff none -v    # the fixed costs, best of 3"
}
[ -n "$PARTIAL" ] && [ -z "$PEERS_ONLY" ] || peer_commands
if [ -n "$PARTIAL" ]; then
	left="" peers_load0=$(cut -d' ' -f1-3 /proc/loadavg | sed 's/ /, /g')
	for entry in $MESHES; do
		case " $HONESTY_ONLY " in *" ${entry%%:*} "*) honesty_run "${entry%%:*}" "$LIGHTABLE_TEST_DATA/${entry#*:}" ;; esac
	done
	[ -z "$HONESTY_ONLY" ] || { bench_cmd "build/lightable bake ao M -o refSEED.exr --type float --res $MESH_RES --samples $HON_REF_SAMPLES --distance $DIST --falloff none --seed SEED    # SEED 1 and 2; M: $HONESTY_ONLY"
		bench_cmd "build/bench/ao_honesty M --ref ref1.exr --ref ref2.exr --res $MESH_RES --distance $DIST --samples S    # S in 16 64 256; and --samples $HON_BUDGET --error E, E in 0.02 0.01"; }
	for entry in $MESHES; do
		[ -n "$PEERS_ONLY" ] || break
		key=${entry%%:*}
		m=$LIGHTABLE_TEST_DATA/${entry#*:}
		ran=0
		[ -f "$m" ] || bench_die "no mesh '$m' (set LIGHTABLE_TEST_DATA)"
		case " $PEERS_ONLY " in *" $key "*)
			ran=1
			if [ "$key" = head ]; then
				peer_mesh head "$m" "$RES" "$HEAD_SWEEP"
				peer_eq head "$RES"
			else
				peer_mesh "$key" "$m" "$MESH_RES" "$PEER_SWEEP"
				peer_eq "$key" "$MESH_RES"
			fi ;;
		esac
		case " $PEERS_ONLY " in *" $key-$MESH_RES "*)
			ran=1
			peer_mesh "$key" "$m" "$MESH_RES" "$PEER_SWEEP"
			peer_eq "$key" "$MESH_RES" ;;
		esac
		[ "$ran" = 1 ] || left="$left $key"
	done
	{
		echo "## bake ao (partial run)"
		echo
		echo "A partial run of the bake section (\`${PEERS_ONLY:+BENCH_BAKE_PEERS=\"$PEERS_ONLY\" }${HONESTY_ONLY:+BENCH_BAKE_HONESTY=\"$HONESTY_ONLY\" }sh"
		echo "tests/bench/run.sh build OUT.md bake\`) for a machine other agents share, on commit"
		echo "$(git -C "$BENCH_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown). Load average (1, 5, 15 min): $peers_load0 at the start, $(cut -d' ' -f1-3 /proc/loadavg | sed 's/ /, /g') at the end."
		if [ -n "$PEERS_ONLY" ]; then
			echo
			echo "### Speed at equal noise against Blender"
			echo
			echo "On$(for k in $PEERS_ONLY; do
				[ "$k" = head ] && printf ' the head at %sx%s,' "$RES" "$RES" || printf ' %s at %sx%s,' "$(echo "${k%-$MESH_RES}" | sed 's/^head$/the head/')" "$MESH_RES" "$MESH_RES"; done | sed 's/,$//');"
			echo "left out:${left:- nothing}$(case " $PEERS_ONLY " in *" head-$MESH_RES "*) ;; *) printf ' (and the head at %sx%s)' "$MESH_RES" "$MESH_RES" ;; esac)."
			echo "Side by side in one run, the same mesh, size, distance ($DIST, no falloff) and"
			echo "threads (2); $(blender --version 2>/dev/null | head -n 1) (\`tests/bench/blender_ao.py\`) timed on its"
			echo "\`bpy.ops.object.bake\` call only, lightable on its whole command. Each tool's *noise*"
			echo "is its own: the RMSE between its bakes with seeds 0 and 1 over the texels whose"
			echo "centre lies inside a triangle, divided by sqrt(2). lightable's cost at Blender's"
			echo "noise is interpolated on the log-log curve of its own sweep; *fixed s*: its time"
			echo "outside the trace at that point of the curve."
			echo
			for k in $PEERS_ONLY; do
				if [ "$k" = head ]; then r=$RES; else r=$MESH_RES; fi
				peer_table "${k%-$MESH_RES}" "$r" "$(mesh_title "${k%-$MESH_RES}")"
			done
			echo "Targets: >= 10x on the head at ${RES}x$RES, >= 5x at ${MESH_RES}x$MESH_RES on every mesh."
			echo "When the load average exceeds the core count (2) the two tools may have had"
			echo "different shares of the CPU, and the CPU-time ratio is the fairer one."
			echo
			echo "Fixed costs, from \`-v\`'s timings line of a 1-sample bake (the fastest of 3), seconds:"
			echo "*outputs*: after the trace, what is left to wait of OpenImageIO's module; the bench writes"
			echo "\`.exr\`, which OpenEXRCore writes (io/image_exr.c), so the module is never loaded and this is 0"
			echo "(only a \`.tif\` output loads it, on another thread from the command's start; cmd_bake.c)."
			echo
			fixed_header
			for k in $PEERS_ONLY; do
				if [ "$k" = head ]; then r=$RES; else r=$MESH_RES; fi
				k=${k%-$MESH_RES}
				for entry in $MESHES; do [ "${entry%%:*}" = "$k" ] && fixed_row "$k" "$LIGHTABLE_TEST_DATA/${entry#*:}" "$W/peer-$k-$r-fixed" "$r"; done
			done
		fi
		if [ -n "$HONESTY_ONLY" ]; then
			echo
			# shellcheck disable=SC2086
			honesty_tables $HONESTY_ONLY
		fi
		echo
		echo "Reproduce:"
		echo
		echo '```'
		cat "$W/commands"
		echo '```'
	} >"$FRAG"
	exit 0
fi
peer_mesh head "$MESH" "$RES" "$HEAD_SWEEP"
for entry in $MESHES; do
	key=${entry%%:*}
	m=$LIGHTABLE_TEST_DATA/${entry#*:}
	[ -f "$m" ] || bench_die "no mesh '$m' (set LIGHTABLE_TEST_DATA)"
	peer_mesh "$key" "$m" "$MESH_RES" "$PEER_SWEEP"
done
# -- 4c. the per-texel error estimate, and adaptive sampling --------------------
for entry in $MESHES; do
	honesty_run "${entry%%:*}" "$LIGHTABLE_TEST_DATA/${entry#*:}"
done
bench_cmd "build/lightable bake ao M -o refSEED.exr --type float --res $MESH_RES --samples $HON_REF_SAMPLES --distance $DIST --falloff none --seed SEED    # SEED 1 and 2"
bench_cmd "build/bench/ao_honesty M --ref ref1.exr --ref ref2.exr --res $MESH_RES --distance $DIST --samples S    # S in 16 64 256; and --samples $HON_BUDGET --error E, E in 0.02 0.01"

# -- 5. peak memory -----------------------------------------------------------
bench_log "peak memory at ${MEM_RES}x$MEM_RES"
bench_time "$W/mem-big" "$LT" bake ao "$MESH" -o "$W/mem-big.exr" --res "$MEM_RES" --samples "$MEM_SAMPLES"
bench_time "$W/mem-small" "$LT" bake ao "$MESH" -o "$W/mem-small.exr" --res 16 --samples "$MEM_SAMPLES"
rm -f "$W/mem-big.exr" "$W/mem-small.exr"
bench_cmd "/usr/bin/time -v build/lightable bake ao $MESH_SHOWN -o m.exr --res $MEM_RES --samples $MEM_SAMPLES    # and --res 16: the mesh alone"

# == the fragment =============================================================
if [ "$have_blender" = 1 ]; then
	peer_eq head "$RES"
	for entry in $MESHES; do
		peer_eq "${entry%%:*}" "$MESH_RES"
	done
fi
# ratio_range FILE COL: "lo to hi" of a ratio column
ratio_range() { awk -v c="$2" 'NR == 1 || $c < lo { lo = $c } NR == 1 || $c > hi { hi = $c }
	END { printf "%.1fx to %.1fx", lo, hi }' "$1"; }
big=$(bench_maxrss_kb "$W/mem-big")
small=$(bench_maxrss_kb "$W/mem-small")

{
	echo "## bake ao"
	echo
	echo "| headline | measured | target |"
	echo "|---|---|---|"
	awk -v s="$RATIO_SAMPLES" '$1 == s { printf "| %s samples at %s: time, error | %.1f s for the command (%.1f s tracing), RMSE %.4f, p99 %.4f | |\n", $1, "'"${RES}x$RES"'", $3, $2, $6, $7 }' "$W/sweep.tsv"
	awk 'NR == 1 { printf "| bake / raw Embree rays/s, %s | %.2f wall clock, %.2f per CPU-s | >= 0.8 |\n", $1, $6 / $2, $12 / $10 }
	     NR == 2 { printf "| bake / raw Embree rays/s, unlimited | %.2f wall clock, %.2f per CPU-s | >= 0.8 |\n", $6 / $2, $12 / $10 }' "$W/ratio.tsv"
	if [ "$have_blender" = 1 ]; then
		echo "| Blender Cycles / lightable at equal noise, head at ${RES}x$RES ($(echo $BL_SAMPLES | wc -w) Blender sample counts) | $(ratio_range "$W/peer-head-$RES-eq.tsv" 9) wall clock, $(ratio_range "$W/peer-head-$RES-eq.tsv" 11) CPU time | >= 10x |"
		for entry in $MESHES; do
			k=${entry%%:*}
			echo "| Blender Cycles / lightable at equal noise, $k at ${MESH_RES}x$MESH_RES | $(ratio_range "$W/peer-$k-$MESH_RES-eq.tsv" 9) wall clock, $(ratio_range "$W/peer-$k-$MESH_RES-eq.tsv" 11) CPU time | >= 5x |"
		done
	fi
	cat "$W"/hon-*.out | awk '$1 == "bin" { r = $13; if (n++ == 0 || r < lo) lo = r; if (r > hi) hi = r }
		END { printf "| measured / estimated per-texel error, per bin of the estimate (%d bins, %s) | %.2f to %.2f | <= 1 (the estimate is not optimistic) |\n", n, "every mesh and run", lo, hi }'
	hon_e=$(for h in $HON_RUNS; do case $h in e*) echo "$h" ;; esac; done | tail -n 1)
	echo "| adaptive \`--error ${hon_e#e}\` (budget $HON_BUDGET): mean rays per texel, measured RMSE | $(for entry in $MESHES; do k=${entry%%:*}; awk -v k="$k" '$1 == "all" { printf "%s %.0f, %.4f; ", k, $5, $9 }' "$W/hon-$k-$hon_e.out"; done | sed 's/; $//') | |"
	awk -v a="$big" -v b="$small" 'BEGIN { printf "| peak memory of a '"${MEM_RES}x$MEM_RES"' bake beyond the mesh | %.0f MiB | <= 1024 MiB |\n", (a - b) / 1024 }'
	echo
	echo "Mesh: Lee Perry-Smith head (\`$MESH_SHOWN\`), $(bench_field "$W/raw-$tag.out" triangles) triangles;"
	echo "$covered texels covered at ${RES}x$RES. Every bake here uses \`--distance $DIST\`"
	echo "(10% of the bounding-box diagonal; Blender has no unlimited AO distance, and one"
	echo "distance everywhere lets one reference serve every table), \`--falloff none\`,"
	echo "\`--supersample 1\`, all cores (\`--threads 0\`), \`--type float\`."
	echo "Errors are over the covered texels only (coverage from the bake's own UV raster,"
	echo "\`tests/bench/ao_error.c\`), against a $REF_SAMPLES-sample bake with \`--seed 1\`"
	echo "($REF_MAIN_STATE); the sweep uses seed 0, so the two noises are independent and the"
	echo "RMSE includes the reference's own noise (its estimate is in its summary line:"
	echo "est. noise $(bench_bake_noise "${REF_MAIN%.exr}" 2>/dev/null || true) rms)."
	echo
	echo "### Speed against error (${RES}x$RES)"
	echo
	echo "*bake s*: the trace, from the bake's summary line; *wall s*: the whole command (load,"
	echo "raster, trace, gutter fill, write); *CPU s*: user + system time of the command;"
	echo "*est. noise*: the bake's own per-texel standard-error estimate. Bakes of up to"
	echo "$SWEEP_REPEAT_MAX samples ran 3 times and the fastest is shown (the maps are identical)."
	echo
	echo "| samples | bake s | wall s | of which fixed s | CPU s | Mrays/s | Mrays per CPU-s | RMSE | p99 abs error | est. error |"
	echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
	awk -v c="$covered" '{ printf "| %s | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.4f | %.4f | %.4f |\n",
		$1, $2, $3, $10, $4, $5, c * $1 / $4 * 1e-6, $6, $7, $8 }' "$W/sweep.tsv"
	echo
	echo "*fixed s*: the command's time outside the trace (start-up, mesh load, raster, scene"
	echo "build, gutter fill, overlap search, write), from its summary line; *est. error*: the"
	echo "RMS over covered texels of the bake's own per-texel standard-error estimate."
	echo
	echo "### Bake against raw Embree"
	echo
	echo "\`tests/bench/embree_raw.c\`: $RAW_POINTS area-weighted random surface points x 64"
	echo "cosine rays, origins offset with the bake's \`ray_offset_origin()\`, generated before the"
	echo "clock starts; 2 OpenMP threads. *filter*: the bake's own scene (\`ray_scene_init\`,"
	echo "with the callback that skips the origin triangle); *bare*: the same scene without the"
	echo "callback. *bake*: \`bake ao --res $RES --samples $RATIO_SAMPLES\`, rays/s from its summary line"
	echo "(the trace phase, which includes generating the rays). Wall clock: the best of 5 raw"
	echo "runs and of 3 bakes, the closest each gets to an idle machine. *per CPU-s*: rays per"
	echo "second of CPU time the process was given, which stays meaningful when other processes"
	echo "share the cores (raw: median of 5, the trace calls only; bake: median of 3, CPU time"
	echo "of the bake minus that of the same bake at 1 sample, so start-up, mesh load, raster,"
	echo "gutter fill and write cancel out). *load*: the 1-minute load average before the raw"
	echo "runs and before the bakes."
	echo
	echo "| distance | 1M stream, filter | 1M stream, bare | single, filter | single, bare | bake | bake / 1M filter | bake / 1M bare | per CPU-s: 1M filter | per CPU-s: 1M bare | per CPU-s: bake | per CPU-s: bake / 1M filter | load |"
	echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
	awk '{ printf "| %s | %.1f | %.1f | %.1f | %.1f | %.1f | **%.2f** | %.2f | %.1f | %.1f | %.1f | **%.2f** | %s, %s |\n",
		($1 == "0" ? "unlimited" : $1), $2, $3, $4, $5, $6, $6 / $2, $6 / $3, $10, $11, $12, $12 / $10, $7, $8 }' "$W/ratio.tsv"
	echo
	echo "All figures in Mrays/s. Target: bake / raw >= 0.8. The raw rays leave area-weighted"
	echo "points along the geometric normal; the bake's leave texel centres around the"
	echo "interpolated shading normal; occluded fraction of the raw rays:"
	echo "$(awk '{ printf "%s%s %.4f", (NR > 1 ? "; " : ""), ($1 == "0" ? "unlimited" : $1), $9 }' "$W/ratio.tsv")."
	echo "The filter callback costs $(awk 'NR == 1 { printf "%.0f%%", 100 * (1 - $10 / $11) }' "$W/ratio.tsv")"
	echo "of the stream throughput per CPU-s at $DIST, $(awk 'NR == 2 { printf "%.0f%%", 100 * (1 - $10 / $11) }' "$W/ratio.tsv") unlimited (negative: within the noise)."
	if [ "$have_perf" = 1 ]; then
		echo
		echo "### Where the bake's time goes"
		echo
		echo "\`perf record\` of a $PERF_SAMPLES-sample bake at ${RES}x$RES, whole process, share of CPU samples:"
		echo
		echo "| part | share |"
		echo "|---|---:|"
		awk -F'\t' '
		{
			p = $1; d = $2; s = $3; c = "other";
			if (d ~ /embree/) c = "Embree traversal and intersection";
			else if (s ~ /^filter_hits/) c = "filter callback (skip origin triangle)";
			else if (s ~ /^(trace_sample|bake_tile|sobol_owen|sample_cosine|ray_offset_origin|texel_gbuffer_point|sample_point_at|hash_|__nextafterf|ray_occluded_stream|ray_intersect_stream)/) c = "ray generation and sampling";
			else if (s ~ /^(uv_raster|texel_gbuffer_build|mesh_crease_normals|mesh_triangle_frames|mesh_triangle_normals)/) c = "UV raster and texel G-buffer";
			else if (s ~ /^dilate/) c = "gutter fill (dilation)";
			else if (d ~ /OpenMesh/ || s ~ /(mesh_read|read_mesh|recorder|polygons|strto)/) c = "mesh load";
			else if (d ~ /(OpenImageIO|OpenEXR|IlmImf|Imath|Iex|libz|deflate)/) c = "image write";
			else if (d ~ /gomp/) c = "OpenMP runtime (waits)";
			else if (d ~ /^ld-linux/) c = "start-up (dynamic linking)";
			else if (d ~ /kernel/) c = "kernel (page faults, threads)";
			sum[c] += p
		}
		END { for (c in sum) printf "%s\t%.1f\n", c, sum[c] }' "$W/perf.tsv" | sort -t'	' -k2 -rn |
			awk -F'\t' '{ printf "| %s | %.1f%% |\n", $1, $2 }'
		echo
		echo "Top symbols outside Embree (whose library has no symbols): $(awk -F'\t' '$2 !~ /embree/ && $3 !~ /^0x/' "$W/perf.tsv" | head -n 6 | awk -F'\t' '{ printf "%s%s (%s) %.1f%%", (NR > 1 ? "; " : ""), $3, $2, $1 }')."
	fi
	if [ "$have_blender" = 1 ]; then
		echo
		echo "### Peer: Blender Cycles AO bake"
		echo
		echo "$(blender --version 2>/dev/null | head -n 1), \`tests/bench/blender_ao.py\`: OBJ import, a float"
		echo "image of RES², bake type AO, Cycles samples = N (adaptive sampling and denoising off),"
		echo "World AO distance = $DIST of the bounding-box diagonal ($bl_dist scene units; lightable's"
		echo "$DIST is $(bench_field "$W/raw-$(echo "$DIST" | tr -d '%').out" distance)), margin 16,"
		echo "2 threads (\`-t 2\`), saved as float EXR. *Blender s* times the \`bpy.ops.object.bake\`"
		echo "call only (not start-up, import or save), *Blender CPU s* is the process's CPU time"
		echo "during that call; lightable's figures are its whole command, which also starts up,"
		echo "loads the mesh, finds overlaps and writes the file."
		echo
		echo "Blender samples at texel centres inside triangles and fills the rest with its"
		echo "margin; lightable also bakes the border texels that a triangle only touches (at the"
		echo "nearest point inside it). So every error in this section, lightable's too, is over"
		echo "the $(bench_field "$W/sweep-$(echo "$SWEEP" | cut -d' ' -f1)-centres.error" texels) texels whose centre lies inside a triangle (\`ao_error --centres-only\`);"
		echo "over all covered texels Blender's check RMSE below would be $(bench_field "$W/blcheck-all.error" rmse)."
		echo
		echo "**Agreement at high samples** (${BL_CHECK_RES}x$BL_CHECK_RES, against lightable's $REF_SAMPLES-sample"
		echo "reference at that size, $REF_CHECK_STATE):"
		echo
		echo "| map | samples | RMSE | p99 abs error | mean (map - ref) |"
		echo "|---|---:|---:|---:|---:|"
		for n in blcheck ltcheck blcheck-flip blcheck-seeds; do
			case $n in
			blcheck) label="Blender, seed 0" ;;
			ltcheck) label="lightable, seed 0" ;;
			blcheck-flip) label="Blender, read upside down" ;;
			*) label="Blender seed 1 against Blender seed 0 (not the reference)" ;;
			esac
			awk -v l="$label" -v s="$BL_CHECK_SAMPLES" '{ printf "| %s | %s | %.4f | %.4f | %+.4f |\n", l, s, $4, $6, $8 }' "$W/$n.error"
		done
		echo
		agree=$(awk -v f="$(bench_field "$W/blcheck-flip.error" rmse)" '{ m = ($8 < 0 ? -$8 : $8);
			print ((f > 4 * $4 && m < 0.01) ? "yes" : "no") }' "$W/blcheck.error")
		bl_noise=$(awk '{ printf "%.4f", $4 / sqrt(2) }' "$W/blcheck-seeds.error")
		bl_sys=$(awk -v n="$bl_noise" -v e="$(bench_field "$W/blcheck.error" rmse)" 'BEGIN { d = e * e - n * n; printf "%.4f", (d > 0 ? sqrt(d) : 0) }')
		if [ "$agree" = yes ]; then
			echo "Reading Blender's map upside down is far off, so both put v = 1 on the top row,"
			echo "and Blender's mean is within $(awk '{ printf "%.4f", ($8 < 0 ? -$8 : $8) }' "$W/blcheck.error") of lightable's (same cosine"
			echo "weighting, same scale), so the maps are compared as they are, with no flip or"
			echo "rescaling. They do not converge to quite the same map: two Blender seeds differ by"
			echo "$(awk '{ printf "%.4f", $4 }' "$W/blcheck-seeds.error") RMSE, so Blender's own noise at $BL_CHECK_SAMPLES samples is about $bl_noise, and the"
			echo "rest, about $bl_sys RMSE at ${BL_CHECK_RES}x$BL_CHECK_RES, is systematic. It is local"
			echo "(the mean agrees) and, in the difference image (\`ao_error --diff\`), follows triangle"
		echo "edges and sharp creases; the likely causes, from"
			echo "Cycles' source (kernel/integrator/init_from_bake.h, shade_surface.h): Blender jitters its samples over the texel footprint (mirrored at"
			echo "triangle edges) where lightable samples the texel centre, and Cycles counts cosine"
			echo "rays below the geometric plane as occluded where lightable traces them through"
			echo "the origin triangle. Both are definitions, not errors of either tool."
		else
			echo "**The maps disagree** (orientation or mean off by more than 0.01): the"
			echo "comparison below is not at equal quality until that is explained."
		fi
		echo
		echo "### Speed at equal noise, every mesh"
		echo
		echo "Side by side in one run, the same mesh, size, distance ($DIST, no falloff) and"
		echo "threads (2); Blender timed on its bake call only, lightable on its whole command."
		echo "Each tool's *noise* is its own: the RMSE between its bakes with seeds 0 and 1"
		echo "over the texels whose centre lies inside a triangle, divided by sqrt(2), so neither"
		echo "is measured against the other's slightly different map (above), and meshes whose"
		echo "UV islands overlap (Sergei's, where each tool keeps a different one of the stacked"
		echo "faces) compare as fairly as any. lightable's cost at Blender's noise is interpolated"
		echo "on the log-log curve of its own sweep ($PEER_SWEEP samples, the fastest of two or three"
		echo "runs); Blender's time is the faster of its two seeds. *fixed s*: lightable's time"
		echo "outside the trace at that point of the curve."
		echo
		peer_table head "$RES" "$(mesh_title head)"
		for entry in $MESHES; do
			peer_table "${entry%%:*}" "$MESH_RES" "$(mesh_title "${entry%%:*}")"
		done
		echo "Targets: >= 10x on the head at ${RES}x$RES, >= 5x at ${MESH_RES}x$MESH_RES on every mesh."
		echo "The wall-clock ratio is the target's measure on an idle machine; when the load"
		echo "average exceeds the core count the two tools may have had different shares of the"
		echo "CPU, and the CPU-time ratio is the fairer one."
	fi
	echo
	echo "### Fixed costs of a bake (${MESH_RES}x$MESH_RES, 1 sample)"
	echo
	echo "From \`-v\`'s timings line of a 1-sample bake (the fastest of 3), seconds. *start-up*:"
	echo "from the process's start to \`main\` (the dynamic linker loads $(ldd "$LT" 2>/dev/null | grep -c '=>')"
	echo "shared libraries, most of them OpenImageIO's); *mesh load*: OpenMesh's OBJ reader and"
	echo "the tool's own scan of the file; *raster*, *overlaps*: the UV raster and the search for"
	echo "overlapping islands (both in parallel bands of rows); *scene*: Embree's BVH build."
	echo
	fixed_header
	for entry in $MESHES; do
		fixed_row "${entry%%:*}" "$LIGHTABLE_TEST_DATA/${entry#*:}" "$W/peer-${entry%%:*}-$MESH_RES-fixed" "$MESH_RES"
	done
	echo
	echo "(*triangles*: the OBJ's face lines; SheenCloth's are quads.)"
	echo
	honesty_tables $(for entry in $MESHES; do printf '%s ' "${entry%%:*}"; done)
	echo "### Peak memory"
	echo
	echo "| bake | max RSS (GNU time) |"
	echo "|---|---:|"
	echo "| \`--res $MEM_RES --samples $MEM_SAMPLES\` | $(awk -v k="$big" 'BEGIN { printf "%.0f", k / 1024 }') MiB |"
	echo "| \`--res 16 --samples $MEM_SAMPLES\` (the mesh and libraries alone) | $(awk -v k="$small" 'BEGIN { printf "%.0f", k / 1024 }') MiB |"
	echo "| difference: the ${MEM_RES}x$MEM_RES bake's own memory | **$(awk -v a="$big" -v b="$small" 'BEGIN { printf "%.0f", (a - b) / 1024 }') MiB** |"
	echo
	echo "Target: <= 1024 MiB beyond the mesh."
	echo
	echo "### Reproduce"
	echo
	echo "\`make bench\` runs all of the above. The commands, from the repository root:"
	echo
	echo '```'
	cat "$W/commands"
	echo '```'
} >"$FRAG"
