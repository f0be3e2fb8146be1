#!/bin/sh
# skin_fit.sh - the '## skin fits' section of docs/benchmarks.md: the
# free parameters of skin.ini fitted against skin.reference on the Lee
# Perry-Smith head (maps read with uv_flip = v, 20 mm per mesh unit), the
# front camera, the standard rig, FIT_SIZE pixels (1 sample) and FIT_TEX
# texels:
# - [12tap] scale_mm: skin.12tap_combined over a grid of scales;
# - [bent_normals] bent and [blended_normals] blend: each channel's factor
#   over a grid.  A channel's factor changes only that channel of the
#   frame (the specular is white and the same for all), so the squared
#   error splits per channel and each channel is fitted on its own: one
#   render per grid value with all three channels set to it, the error
#   read per channel.  RMSE puts G and B (and R) at 0, which is lambert:
#   bending only moves a channel away from the reference.  What the talk
#   wants of them is the terminator's colour (red bleeding into the
#   shadow side), so R is fitted to it: bent = blend = (t 0 0) over
#   TERM_FACTORS, 'render --compare' at TERM_SIZE pixels and TERM_TEX
#   texels, and the t whose terminator_red_minus_blue is nearest the
#   reference's.
# The error is the per-channel mean of (approach - reference)^2 over the
# whole frame (oiiotool --printstats of the squared difference); the
# uncovered pixels are 0 in both, so they scale every value alike and
# leave the minimum where it is.
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

LT=$BUILD/lightable
W=$BENCH_SECTION_WORK
HEAD=$LIGHTABLE_TEST_DATA/lee-perry-smith-head
FIT_SIZE=256
FIT_TEX=512
SCALES="0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 1.0 1.2"
FACTORS="0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1"
TERM_SIZE=128
TERM_TEX=256
TERM_FACTORS="0.2 0.4 0.6 0.8 1"
if [ "$BENCH_QUICK" = 1 ]; then
	FIT_SIZE=64
	FIT_TEX=128
	SCALES="0.2 0.4 0.8"
	FACTORS="0 0.5 1"
	TERM_SIZE=32
	TERM_TEX=64
	TERM_FACTORS="0.5 1"
fi
[ -f "$HEAD/obj/LeePerrySmith.obj" ] || bench_die "no '$HEAD' (set LIGHTABLE_TEST_DATA)"
command -v oiiotool >/dev/null || bench_die "no oiiotool (openimageio-tools)"

# asset FILE [KEY = VALUE]: the head with one model.* override
asset() {
	sed "s|@HEAD@|$HEAD|g" "$BENCH_ROOT/tests/data/lee-perry-smith-skin.asset.in" >"$1"
	[ -z "${2:-}" ] || echo "$2" >>"$1"
}
# frame NAME MODEL [OVERRIDE]: NAME.exr, the linear sun view
frame() {
	asset "$W/$1.asset" "${3:-}"
	"$LT" render "$W/$1.asset" --model "$2" -o "$W/$1.png" --exr "$W/$1.exr" --size "${FIT_SIZE}x$FIT_SIZE" \
		--aa 1 --view sun --texture-size "$FIT_TEX" -q 2>"$W/$1.err" || { cat "$W/$1.err" >&2; bench_die "render $1"; }
}
# sqerr NAME: 'r g b', the mean squared difference from the reference per channel
sqerr() {
	oiiotool "$W/$1.exr" "$W/ref.exr" --sub --dup --mul --printstats 2>/dev/null |
		sed -n 's/^ *Stats Avg: \([^ ]*\) \([^ ]*\) \([^ ]*\) .*/\1 \2 \3/p'
}

load0=$(cut -d' ' -f1-3 /proc/loadavg)
frame ref skin.reference
: >"$W/scale.txt"
for s in $SCALES; do
	frame "s$s" skin.12tap_combined "model.scale_mm = $s"
	echo "$s $(sqerr "s$s")" >>"$W/scale.txt"
done
for m in bent blend; do
	model=skin.bent_normals
	[ $m = blend ] && model=skin.blended_normals
	: >"$W/$m.txt"
	for f in $FACTORS; do
		frame "$m$f" $model "model.$m = $f $f $f"
		echo "$f $(sqerr "$m$f")" >>"$W/$m.txt"
	done
done
: >"$W/term.txt"
for t in $TERM_FACTORS; do
	asset "$W/t$t.asset" "model.bent = $t 0 0"
	echo "model.blend = $t 0 0" >>"$W/t$t.asset"
	"$LT" render "$W/t$t.asset" --compare -o "$W/t$t.png" --size "${TERM_SIZE}x$TERM_SIZE" --aa 1 \
		--texture-size "$TERM_TEX" --format json >"$W/t$t.json" 2>"$W/t$t.err" || { cat "$W/t$t.err" >&2; bench_die "compare t$t"; }
	python3 - "$W/t$t.json" "$t" >>"$W/term.txt" <<'PY'
import json, sys
a = {x["model"]: x["terminator_red_minus_blue"] for x in json.load(open(sys.argv[1]))["approaches"]}
print(sys.argv[2], *("%.4f" % a["skin." + m] for m in ("lambert", "bent_normals", "blended_normals", "reference")))
PY
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
bench_cmd "lightable render head.asset --model MODEL --size ${FIT_SIZE}x$FIT_SIZE --aa 1 --view sun --texture-size $FIT_TEX --exr X.exr -o X.png"
bench_cmd "oiiotool X.exr ref.exr --sub --dup --mul --printstats"
bench_cmd "lightable render head.asset --compare --size ${TERM_SIZE}x$TERM_SIZE --aa 1 --texture-size $TERM_TEX --format json -o X.png"

# table FILE: 'value | rmse R | G | B | all', the minimum of each column starred
table() {
	awk '{ v[NR] = $1; for (c = 2; c <= 4; c++) { e[NR, c] = $c; if (NR == 1 || $c < best[c]) { best[c] = $c; at[c] = NR } }
	       t = ($2 + $3 + $4) / 3; e[NR, 5] = t; if (NR == 1 || t < best[5]) { best[5] = t; at[5] = NR } }
	     END { for (i = 1; i <= NR; i++) { printf "| %s", v[i]
	             for (c = 2; c <= 5; c++) printf " | %s%.5f%s", at[c] == i ? "**" : "", sqrt(e[i, c]), at[c] == i ? "**" : ""
	             print " |" }
	           printf "\nbest:"; for (c = 2; c <= 5; c++) printf " %s", v[at[c]]; print " (R G B all)" }' "$1"
}
{
	echo "## skin fits"
	echo
	echo "The skin.ini parameters the talk and the papers leave open, fitted against skin.reference on"
	echo "the Lee Perry-Smith head (\`uv_flip = v\`, \`units_per_mm = 0.05\`), front camera, standard rig,"
	echo "${FIT_SIZE}x$FIT_SIZE pixels with 1 sample, ${FIT_TEX}x$FIT_TEX texels. RMSE in linear RGB over the whole"
	echo "frame (the background is 0 in both, so it scales every row alike); the least of each column in bold."
	echo
	echo "### [12tap] scale_mm (skin.12tap_combined)"
	echo
	echo "| scale_mm | R | G | B | all |"
	echo "|---:|---:|---:|---:|---:|"
	table "$W/scale.txt"
	echo
	echo "### [bent_normals] bent (each channel's lerp to the geometric normal)"
	echo
	echo "| bent | R | G | B | all |"
	echo "|---:|---:|---:|---:|---:|"
	table "$W/bent.txt"
	echo
	echo "### [blended_normals] blend"
	echo
	echo "| blend | R | G | B | all |"
	echo "|---:|---:|---:|---:|---:|"
	table "$W/blend.txt"
	echo
	echo "### R of bent and blended normals, by the terminator's colour"
	echo
	echo "terminator_red_minus_blue with bent = blend = (t 0 0), ${TERM_SIZE}x$TERM_SIZE pixels, ${TERM_TEX}x$TERM_TEX texels:"
	echo
	echo "| t | lambert | bent_normals | blended_normals | reference |"
	echo "|---:|---:|---:|---:|---:|"
	awk '{ printf "| %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5 }' "$W/term.txt"
	echo
	echo "nearest the reference's: t = $(awk '{ d = $3 - $5; if (d < 0) d = -d; if (NR == 1 || d < best) { best = d; t = $1 } } END { print t }' "$W/term.txt") (bent)."
	echo
	echo "Load average $load0 before, $load1 after (the fit's values do not depend on it)."
	echo
	echo "Reproduce (the asset tests/data/lee-perry-smith-skin.asset.in, with one \`model.KEY = VALUE\` line):"
	echo
	echo '```'
	cat "$W/commands"
	echo '```'
} >"$FRAG"
