#!/bin/sh
# render.sh - the '## render' section of docs/benchmarks.md.
#
#   sh tests/bench/render.sh BUILD FRAGMENT.md      (run.sh calls it)
#
# On the Lee Perry-Smith head at 1024x1024, sun and shadow views, --aa 2
# (4 samples per pixel), 2 threads: the whole command's wall clock (best
# of 5) and CPU time with its per-pass breakdown (--format json), the
# start-up every lightable command pays (loading its libraries), the
# render's primary + shadow rays/s against raw Embree on the same rays
# (BUILD/bench/render_rays), and Blender Cycles rendering the same mesh,
# camera, resolution and 4 samples per pixel with a sun lamp and a
# uniform world, max bounces 0 (tests/bench/blender_render.py).
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

LT=$BUILD/lightable
RAYS=$BUILD/bench/render_rays
FRAMES=$BUILD/bench/render_frames
W=$BENCH_SECTION_WORK
HEAD=$LIGHTABLE_TEST_DATA/lee-perry-smith-head
MESH=$HEAD/obj/LeePerrySmith.obj
MESH_SHOWN=../shared/data/lee-perry-smith-head/obj/LeePerrySmith.obj
SIZE=1024
AA=2
REPEAT=5
BL_REPEAT=2
if [ "$BENCH_QUICK" = 1 ]; then
	SIZE=256 REPEAT=2 BL_REPEAT=1
fi
for f in "$LT" "$RAYS" "$FRAMES"; do
	[ -x "$f" ] || bench_die "no '$f'; run 'make bench'"
done
[ -f "$MESH" ] || bench_die "no mesh '$MESH' (set LIGHTABLE_TEST_DATA)"
have_blender=0
command -v blender >/dev/null 2>&1 && have_blender=1
load1() { cut -d' ' -f1 /proc/loadavg; }
sec_started=$(date -u '+%Y-%m-%d %H:%M:%S UTC')
sec_t0=$(date +%s)
sec_load0=$(cut -d' ' -f1-3 /proc/loadavg)
json() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"; }
round() { awk -v v="$1" -v d="${2:-1}" 'BEGIN { printf "%.*f", d, v }'; }

# fastest METRIC NAME N CMD...: runs CMD N times (W/NAME-1 .. W/NAME-N, bench_time);
# prints the NAME-i whose METRIC (a function of the prefix printing seconds) is lowest.
blender_seconds() { bench_field "$1.out" blender_render_seconds; }
fastest() {
	_m=$1 _n=$2 _k=$3
	shift 3
	_best="" _bv=""
	_i=1
	while [ $_i -le "$_k" ]; do
		bench_time "$W/$_n-$_i" "$@"
		_v=$($_m "$W/$_n-$_i")
		if [ -z "$_best" ] || awk -v a="$_v" -v b="$_bv" 'BEGIN { exit !(a < b) }'; then
			_best=$_n-$_i _bv=$_v
		fi
		_i=$((_i + 1))
	done
	echo "$_best"
}

# the whole command, best wall clock of REPEAT; CPU time: the median
ARGS="render $MESH -o $W/head.png --size ${SIZE}x$SIZE --aa $AA --threads 2 --format json"
bench_cmd "build/lightable render $MESH_SHOWN -o head.png --size ${SIZE}x$SIZE --aa $AA --threads 2 --format json"
load_cmd=$(load1)
# shellcheck disable=SC2086
best=$(fastest bench_wall lt "$REPEAT" "$LT" $ARGS)
wall=$(bench_wall "$W/$best")
cpu=$(for f in "$W"/lt-*.time; do bench_cpu "${f%.time}"; echo; done | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
B=$W/$best.out
t_load=$(json "$B" 'r["timings_ms"]["load"]')
t_primary=$(json "$B" 'r["timings_ms"]["primary"]')
t_shading=$(json "$B" 'r["timings_ms"]["shading"]')
t_shadow=$(json "$B" 'r["timings_ms"]["shadow"]')
t_tonemap=$(json "$B" 'r["timings_ms"]["tonemap"]')
t_total=$(json "$B" 'r["timings_ms"]["total"]')
n_primary=$(json "$B" 'r["rays"]["primary"]')
n_shadow=$(json "$B" 'r["rays"]["shadow"]')
ratio=$(json "$B" '"%.2f" % r["sun_shadow_ratio"]')
coverage=$(json "$B" '"%.1f" % (100 * r["coverage_fraction"])')
render_ms=$(bench_calc "$t_primary + $t_shading + $t_shadow")
render_s=$(round "$(bench_calc "$render_ms / 1000")" 3)
rest_ms=$(round "$(bench_calc "$t_total - $t_load - $t_primary - $t_shading - $t_shadow - $t_tonemap")")
for v in t_load t_primary t_shading t_shadow t_tonemap t_total; do
	eval "$v=\$(round \"\$$v\")"
done

# start-up: 'lightable --version' loads the same libraries and does nothing else
bench_cmd "build/lightable --version    # 5 times, the fastest"
start_ms=$(bench_calc "1000 * $(bench_wall "$W/$(fastest bench_wall start 5 "$LT" --version)")")
other_ms=$(round "$(bench_calc "1000 * $wall - $t_total")")
start_ms=$(round "$start_ms" 0)

# the render passes alone: one frame pair (sun, shadow), and a 12-sun sweep
load_frames=$(load1)
bench_cmd "build/bench/render_frames $MESH_SHOWN --size ${SIZE}x$SIZE --aa $AA --threads 2 --repeat 5    # and --sweep 12"
LIGHTABLE_DATA=$BENCH_ROOT bench_time "$W/frames" "$FRAMES" "$MESH" --size "${SIZE}x$SIZE" --aa $AA --threads 2 --repeat 5
LIGHTABLE_DATA=$BENCH_ROOT bench_time "$W/sweep" "$FRAMES" "$MESH" --size "${SIZE}x$SIZE" --aa $AA --threads 2 --repeat 3 --sweep 12
F=$W/frames.out
pass_s=$(bench_field "$F" best_seconds)
pass_cpu=$(bench_field "$F" cpu_seconds)
pass_p=$(bench_field "$F" primary_cpu)
pass_d=$(bench_field "$F" shading_cpu)
pass_sh=$(bench_field "$F" shadow_cpu)
sweep_s=$(bench_field "$W/sweep.out" best_seconds)
sweep_cpu=$(bench_field "$W/sweep.out" cpu_seconds)

# raw Embree on the same rays
load_raw=$(load1)
bench_cmd "build/bench/render_rays $MESH_SHOWN --size ${SIZE}x$SIZE --aa $AA --threads 2 --repeat 5"
LIGHTABLE_DATA=$BENCH_ROOT bench_time "$W/raw" "$RAYS" "$MESH" --size "${SIZE}x$SIZE" --aa $AA --threads 2 --repeat 5
R=$W/raw.out
raw_p_n=$(awk '$1 == "primary_bare" { print $3 }' "$R")
raw_p=$(awk '$1 == "primary_bare" { print $9 }' "$R")
raw_pf=$(awk '$1 == "primary_filter" { print $9 }' "$R")
raw_s_n=$(awk '$1 == "shadow_bare" { print $3 }' "$R")
raw_s=$(awk '$1 == "shadow_bare" { print $9 }' "$R")
raw_sf=$(awk '$1 == "shadow_filter" { print $9 }' "$R")
raw_p_t=$(awk '$1 == "primary_bare" { print $7 }' "$R")
raw_s_t=$(awk '$1 == "shadow_bare" { print $7 }' "$R")
raw_p_c=$(awk '$1 == "primary_bare" { print $11 }' "$R")
raw_s_c=$(awk '$1 == "shadow_bare" { print $11 }' "$R")
raw_both=$(round "$(bench_calc "($raw_p_n + $raw_s_n) / ($raw_p_t + $raw_s_t) * 1e-6")" 1)
raw_both_cpu=$(round "$(bench_calc "($raw_p_n + $raw_s_n) / ($raw_p_c + $raw_s_c) * 1e-6")" 1)
lt_rays=$(round "$(bench_calc "($n_primary + $n_shadow) / (($t_primary + $t_shadow) * 1e-3) * 1e-6")" 1)
lt_rays_cpu=$(round "$(bench_calc "($n_primary + $n_shadow) / ($pass_p + $pass_sh) * 1e-6")" 1)
rays_ratio=$(round "$(bench_calc "$lt_rays_cpu / $raw_both_cpu")" 2)
rays_ratio_wall=$(round "$(bench_calc "$lt_rays / $raw_both")" 2)
camera=$(grep '^camera ' "$R")

# Blender Cycles
if [ "$have_blender" = 1 ]; then
	load_bl=$(load1)
	sun=$(python3 - "$BENCH_ROOT/presets/rigs/sun_shadow.rig" <<'EOF'
import configparser, sys
c = configparser.ConfigParser(inline_comment_prefixes=(";",))
c.read(sys.argv[1])
d = [float(x) for x in c["sun"]["direction"].split()]
n = sum(x * x for x in d) ** 0.5
print("sun %s %s %s %s %s" % (" ".join("%.9g" % (x / n) for x in d), c["sun"].get("angular_diameter", "0"),
      float(c["sun"]["intensity"]), c["ambient"]["color"], c["ambient"]["intensity"]))
EOF
)
	BL="blender -b --factory-startup -t 2 --python $BENCH_ROOT/tests/bench/blender_render.py --"
	bench_cmd "blender -b --factory-startup -t 2 --python tests/bench/blender_render.py -- $MESH_SHOWN DIFFUSE NORMAL bl.png 4 $camera $sun    # $BL_REPEAT times, the fastest"
	# shellcheck disable=SC2086
	bl=$(fastest blender_seconds bl "$BL_REPEAT" $BL "$MESH" "$HEAD/original/Map-COL.jpg" \
		"$HEAD/original/Infinite-Level_02_Tangent_SmoothUV.jpg" "$W/blender.png" 4 $camera $sun)
	bl_best=$(blender_seconds "$W/$bl")
	bl_cpu=$(bench_field "$W/$bl.out" cpu_seconds)
	bl_vs_render=$(round "$(bench_calc "$bl_best / $pass_s")" 1)
	bl_vs_frame=$(round "$(bench_calc "2 * $bl_best / $pass_s")" 1)
	bl_vs_sweep=$(round "$(bench_calc "12 * $bl_best / $sweep_s")" 1)
	bl_vs_total=$(round "$(bench_calc "$bl_best / $wall")" 1)
	bl_cpu_vs=$(round "$(bench_calc "$bl_cpu / $pass_cpu")" 1)
	bl_best=$(round "$bl_best" 2)
	bl_cpu=$(round "$bl_cpu" 2)
fi

{
	echo "## render"
	echo
	echo "| headline | measured | target |"
	echo "|---|---|---|"
	echo "| head ${SIZE}x$SIZE, sun + shadow, --aa $AA: the whole command | $wall s wall (best of $REPEAT), $cpu s CPU | <= 1 s |"
	echo "| primary + shadow rays per CPU-second against raw Embree, same rays | $lt_rays_cpu / $raw_both_cpu Mrays = **$rays_ratio** (wall clock: $lt_rays / $raw_both Mrays/s = $rays_ratio_wall) | >= 0.7 |"
	if [ "$have_blender" = 1 ]; then
		echo "| Blender Cycles' render call (1 frame) / lightable's render passes (2 frames: sun, shadow) | $bl_best s / $(round "$pass_s" 3) s = **${bl_vs_render}x**, per frame ${bl_vs_frame}x; in a 12-sun sweep, per frame ${bl_vs_sweep}x; CPU time ${bl_cpu_vs}x | >= 10x |"
	fi
	echo
	echo "This section: started $sec_started, $(($(date +%s) - sec_t0)) s; \`$("$LT" --version | head -n 1)\` of commit"
	echo "$(git -C "$BENCH_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown); load average $sec_load0 at its start, $(cut -d' ' -f1-3 /proc/loadavg) at its end."
	echo
	echo "Mesh: Lee Perry-Smith head (\`$MESH_SHOWN\`), 17684 triangles, its diffuse and"
	echo "normal maps (1024x1024 JPEG), lambert, the shipped rig (\`presets/rigs/sun_shadow.rig\`:"
	echo "sun angular diameter 0.53 degrees, one disc sample per camera sample); the front camera,"
	echo "fov 30; ${coverage}% of the pixels show the head; sun / shadow ratio $ratio."
	echo "Load average (1 min) before the command's runs: $load_cmd; before the render passes' runs: $load_frames; before the raw Embree runs: $load_raw."
	[ "$have_blender" = 1 ] && echo "Before the Blender runs: $load_bl."
	echo
	echo "### Where the time goes"
	echo
	echo "From the fastest run's \`--format json\`. The render passes run on both threads at"
	echo "once; their figures are the loop's wall time shared out in proportion to each pass's"
	echo "thread time. *other* is the command's wall clock minus its own total: the start-up"
	echo "before \`main\` (\`lightable --version\` alone takes $start_ms ms) and exit. OpenImageIO's"
	echo "~260 shared libraries load on the other core during *load* (io/image_io.h: its module,"
	echo "preloaded while the colour config, rig and OBJ are read)."
	echo
	echo "| pass | ms |"
	echo "|---|---:|"
	echo "| load: colour config, rig, OBJ (OpenMesh), maps decoded in parallel, mip pyramids, MikkTSpace tangents, Embree BVH | $t_load |"
	echo "| primary: camera rays, coherent streams | $t_primary |"
	echo "| shading: footprints, trilinear lookups, normal mapping, the model, accumulation | $t_shading |"
	echo "| shadow: sun-disc rays where N.L > 0, coherent streams | $t_shadow |"
	echo "| tonemap: exposure, filmic, OCIO display (both views in parallel), sheet | $t_tonemap |"
	echo "| the rest of the command (PNG write, freeing) | $rest_ms |"
	echo "| total (the command's own clock) | $t_total |"
	echo "| other: start-up and exit | $other_ms |"
	echo
	echo "### Rays against raw Embree"
	echo
	echo "\`tests/bench/render_rays\`: lightable's camera, every pixel's ${AA}x$AA strata centres in the"
	echo "render's tile order (one coherent stream per 16 x 16 tile and sample position), then one"
	echo "shadow ray towards the sun from every hit whose normal faces it, made before the clock"
	echo "starts; best of 5 (wall clock) and median (CPU time), 2 threads. *bare*: the scene"
	echo "without the filter callback; *filter*: the render's scene. lightable's figures: its rays"
	echo "over the CPU time of its primary and shadow passes (\`tests/bench/render_frames\`, median"
	echo "of 5: those passes include making the rays, the disc samples, the terminator lift and"
	echo "the origin offsets), and over their wall-clock share in the fastest command above. The"
	echo "CPU figures hold when other processes take the cores; the wall-clock ones do not."
	echo
	echo "| rays | count | bare Mrays/s | filter Mrays/s | bare Mrays per CPU-s |"
	echo "|---|---:|---:|---:|---:|"
	echo "| camera | $raw_p_n | $raw_p | $raw_pf | $(round "$(bench_calc "$raw_p_n / $raw_p_c * 1e-6")" 1) |"
	echo "| shadow | $raw_s_n | $raw_s | $raw_sf | $(round "$(bench_calc "$raw_s_n / $raw_s_c * 1e-6")" 1) |"
	echo "| both, raw bare | $((raw_p_n + raw_s_n)) | $raw_both | | $raw_both_cpu |"
	echo "| both, lightable | $((n_primary + n_shadow)) | $lt_rays | | $lt_rays_cpu |"
	echo
	echo "lightable's passes, CPU time summed over the threads (median of 5): primary"
	echo "$(round "$pass_p" 3) s, shading $(round "$pass_d" 3) s, shadow $(round "$pass_sh" 3) s; all of render_frames $(round "$pass_cpu" 3) s."
	echo
	if [ "$have_blender" = 1 ]; then
		echo "### Blender Cycles"
		echo
		echo "$(blender --version 2>/dev/null | head -n 1), \`tests/bench/blender_render.py\`: the OBJ"
		echo "imported, one diffuse BSDF with the same diffuse and tangent-space normal maps,"
		echo "lightable's camera (from \`render_rays\`) and rig (a sun lamp, its angle, a uniform"
		echo "world of the ambient colour), ${SIZE}x$SIZE, 4 samples per pixel, no denoising or"
		echo "adaptive sampling, max bounces 0, 2 threads. Only \`bpy.ops.render.render\` is timed"
		echo "(it includes Cycles' scene sync, BVH build and image loading); best of $BL_REPEAT."
		echo
		echo "| | Blender Cycles | lightable | ratio |"
		echo "|---|---:|---:|---:|"
		echo "| Cycles' render call (1 frame) / lightable's render passes (2 frames: sun and shadow, best of 5) | $bl_best s | $(round "$pass_s" 3) s | **${bl_vs_render}x** (per frame ${bl_vs_frame}x) |"
		echo "| the same, CPU time (median) | $bl_cpu s | $(round "$pass_cpu" 3) s | ${bl_cpu_vs}x |"
		echo "| Cycles' render call / a 12-sun sweep's render passes per frame | $bl_best s | $(round "$(bench_calc "$sweep_s / 12")" 3) s | ${bl_vs_sweep}x |"
		echo "| Cycles' render call / lightable's whole command (start-up, load, both views, display, PNG) | $bl_best s | $wall s | ${bl_vs_total}x |"
		echo
		echo "Cycles also traces the world as a light (its shadow rays make it an AO pass), work"
		echo "lightable's ambient term does not do: lightable takes AO from a map (Secret #4)."
		echo
	fi
	echo "### Reproduce"
	echo
	echo '```'
	cat "$W/commands"
	echo '```'
} >"$FRAG"
