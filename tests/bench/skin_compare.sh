#!/bin/sh
# skin_compare.sh - the '## skin approaches (render --compare)' section of
# docs/benchmarks.md.
#
#   sh tests/bench/skin_compare.sh BUILD FRAGMENT.md      (run.sh calls it)
#
# The issue's compare table: 'lightable render --compare' on the Lee
# Perry-Smith head (maps v-flipped to match its UVs, 20 mm per mesh unit)
# at 1024x1024 pixels (--aa 2) with 1024x1024 texture-space passes, all
# threads, one run (skin.reference alone takes minutes); its JSON turned
# into the table, with the issue's targets: skin.12tap_combined's frame
# within 1.5x lambert's, skin.sog's within 3x.  A frame is the approach's
# texture-space passes (the shared lightmap included) plus its final pass;
# the set-up once per asset (texel G-buffers, stretch maps) is listed
# apart, as it is paid once and not per frame.
#
# The 1.5x target is then measured again with less noise: skin.lambert and
# skin.12tap_combined rendered alone (--model, the sun view), in turns,
# three times each, the best frame of each (texture-space lightmap and
# pass + the final pass's wall, from -vv), so that other processes' share
# of the cores falls on both alike.
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

LT=$BUILD/lightable
W=$BENCH_SECTION_WORK
HEAD=$LIGHTABLE_TEST_DATA/lee-perry-smith-head
SIZE=1024
TEX=1024
if [ "$BENCH_QUICK" = 1 ]; then
	SIZE=128
	TEX=128
fi
[ -f "$HEAD/obj/LeePerrySmith.obj" ] || bench_die "no '$HEAD' (set LIGHTABLE_TEST_DATA)"

sed "s|@HEAD@|$HEAD|g" "$BENCH_ROOT/tests/data/lee-perry-smith-skin.asset.in" >"$W/head.asset"
sed "s|$HEAD|../shared/data/lee-perry-smith-head|" "$W/head.asset" >"$W/head_shown.asset"

load0=$(cut -d' ' -f1-3 /proc/loadavg)
bench_cmd "lightable render head.asset --compare --size ${SIZE}x$SIZE --texture-size $TEX -o compare.png --format json"
bench_time "$W/cmp" "$LT" render "$W/head.asset" --compare --size "${SIZE}x$SIZE" --texture-size "$TEX" \
	-o "$W/compare.png" --format json
load1=$(cut -d' ' -f1-3 /proc/loadavg)

TURNS=3
[ "$BENCH_QUICK" = 1 ] && TURNS=1
bench_cmd "lightable render head.asset --model MODEL --size ${SIZE}x$SIZE --texture-size $TEX --view sun -o turn.png -vv   (MODEL: skin.lambert, skin.12tap_combined; $TURNS turns)"
i=0
while [ $i -lt $TURNS ]; do
	i=$((i + 1))
	for m in skin.lambert skin.12tap_combined; do
		bench_time "$W/turn.$m.$i" "$LT" render "$W/head.asset" --model "$m" --size "${SIZE}x$SIZE" \
			--texture-size "$TEX" --view sun -o "$W/turn.png" -vv
	done
done
load2=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$W" "$TURNS" >"$W/turns.md" <<'PY'
import re, sys
w, turns = sys.argv[1], int(sys.argv[2])
def frame(path):
    t = open(path).read()
    final = sum(float(x) for x in re.search(r"timings: .*primary ([0-9.]+) ms, shading ([0-9.]+) ms, "
                                            r"shadow ([0-9.]+) ms", t).groups())
    m = re.search(r"lightmaps ([0-9.]+) ms .*passes ([0-9.]+) ms", t)
    return final, (float(m.group(1)) + float(m.group(2))) if m else 0.0
best = {}
for m in ("skin.lambert", "skin.12tap_combined"):
    runs = [frame("%s/turn.%s.%d.out" % (w, m, i)) for i in range(1, turns + 1)]
    best[m] = min(runs, key=lambda r: r[0] + r[1])
    print("| %s | %.0f | %.0f | %.0f | %s |" % (m, best[m][1], best[m][0], sum(best[m]),
          ", ".join("%.0f" % sum(r) for r in runs)))
f = sum(best["skin.12tap_combined"]) / sum(best["skin.lambert"])
print()
print("- skin.12tap_combined, best of %d in turns: %.2fx lambert's frame, target <= 1.5x: %s" %
      (turns, f, "met" if f <= 1.5 else "NOT met"))
PY

python3 - "$W/cmp.out" >"$W/table.md" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a = {x["model"]: x for x in r["approaches"]}
lam = a["skin.lambert"]["total_ms"]
print("| model | texture ms | final ms | frame ms | x lambert | rmse vs ref | max vs ref | rmse vs sog | terminator R-B |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for x in r["approaches"]:
    print("| %s | %.0f | %.0f | %.0f | %.2f | %.5f | %.4f | %.5f | %.4f |" % (
        x["model"], x["texture_ms"], x["final_ms"], x["total_ms"], x["total_ms"] / lam,
        x["rmse_vs_reference"], x["max_vs_reference"], x["rmse_vs_sog"], x["terminator_red_minus_blue"]))
print()
for m, k in (("skin.12tap_combined", 1.5), ("skin.sog", 3.0)):
    f = a[m]["total_ms"] / lam
    print("- %s: %.2fx lambert's frame, target <= %.1fx: %s" % (m, f, k, "met" if f <= k else "NOT met"))
print("- threads %d; skin.reference %.0f ms" % (r["threads"], r["reference"]["ms"]))
PY

{
	echo "## skin approaches (render --compare)"
	echo
	echo "Lee Perry-Smith head (\`../shared/data/lee-perry-smith-head\`, maps read with"
	echo "\`uv_flip = v\`, \`units_per_mm = 0.05\`), ${SIZE}x$SIZE pixels, 2x2 samples, the standard rig,"
	echo "${TEX}x$TEX texture-space passes, one run. *texture ms*: the approach's texture-space"
	echo "work, the shared lightmap included (0 for the per-pixel models); *frame ms* = texture + final;"
	echo "errors in linear RGB over the covered pixels against skin.reference (the set-up once per"
	echo "asset, texel G-buffers and stretch maps, is in no frame)."
	echo
	cat "$W/table.md"
	echo
	echo "Whole command: $(bench_wall "$W/cmp") s wall, $(bench_cpu "$W/cmp") s CPU. Load average"
	echo "$load0 before, $load1 after (1, 5, 15 min): above 2, the frame times include other"
	echo "processes' share of the 2 cores, and the ratios are the comparable figures."
	echo "skin.reference's own error against a brute-force convolution of a small patch is"
	echo "tested in tests/unit/test_skin_reference.c."
	echo
	echo "The 1.5x target alone, with less noise: each model rendered by itself (\`--model\`, the sun"
	echo "view), in $TURNS turns, the best frame of each (texture-space lightmap and pass, then the final"
	echo "pass; load average $load1 before, $load2 after):"
	echo
	echo "| model | texture ms | final ms | frame ms | every turn's frame ms |"
	echo "|---|---:|---:|---:|---|"
	cat "$W/turns.md"
	echo
	echo "Reproduce (head.asset as above):"
	echo
	echo '```'
	cat "$W/commands"
	echo '```'
} >"$FRAG"
