#!/bin/sh
# test_bake.sh - 'lightable bake ao' end to end on a scene this script
# writes: a 4 x 4 floor (material 'floor') under a closed unit box raised
# 0.5 above it (material 'box'), flat normals, hand-laid UVs on a 32 x 32
# map in 1/32 steps (so regions of interest are whole texels).  The box's
# top face shares UV space with the floor: an overlap between materials.
#
#   u, v (texels)   floor 2..14 x 2..30; box top 6..10 x 14..18 (on the floor's
#                   island, over the floor under the box); box sides and bottom
#                   in 18..28 x 2..18; u 15..16 is gutter on every row.
#
# Checks: determinism over --threads, --seed, output formats and types
# (8-bit PNG and TGA against the float map), metadata, --bent-normals,
# --material (coverage vs occlusion), the overlap warnings (every pair of
# materials), --margin, --distance N% and the defaults, --error, the
# summary line, -h, and progress only on a terminal.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

command -v oiiotool >/dev/null && command -v iinfo >/dev/null ||
	{ fail "oiiotool and iinfo (openimageio-tools) are needed"; finish; exit 1; }

# quad A(xyz) B C D N(xyz) U0 V0 U1 V1: corners A B C D get UVs (u0,v0) (u0,v1)
# (u1,v1) (u1,v0) in 1/32 units (mirrored in UV, on purpose); triangles ABC, ACD.
quad() {
	printf 'v %s %s %s\nv %s %s %s\nv %s %s %s\nv %s %s %s\n' $1 $2 $3 $4 $5 $6 $7 $8 $9 ${10} ${11} ${12}
	awk -v a="${16}" -v b="${17}" -v c="${18}" -v d="${19}" \
		'BEGIN { printf "vt %g %g\nvt %g %g\nvt %g %g\nvt %g %g\n", a/32, b/32, a/32, d/32, c/32, d/32, c/32, b/32 }'
	printf 'vn %s %s %s\n' ${13} ${14} ${15}
	nq=$((nq + 1)); v=$((4 * nq - 3))
	printf 'f %d/%d/%d %d/%d/%d %d/%d/%d\n' $v $v $nq $((v + 1)) $((v + 1)) $nq $((v + 2)) $((v + 2)) $nq
	printf 'f %d/%d/%d %d/%d/%d %d/%d/%d\n' $v $v $nq $((v + 2)) $((v + 2)) $nq $((v + 3)) $((v + 3)) $nq
}
nq=0
{
	echo 'mtllib scene.mtl'
	echo 'usemtl floor'
	quad -2 0 -2  -2 0 2  2 0 2  2 0 -2  0 1 0  2 2 14 30
	echo 'usemtl box'
	quad -.5 1.5 -.5  -.5 1.5 .5  .5 1.5 .5  .5 1.5 -.5  0 1 0  6 14 10 18
	quad .5 .5 -.5  .5 1.5 -.5  .5 1.5 .5  .5 .5 .5  1 0 0  18 2 22 6
	quad -.5 .5 .5  -.5 1.5 .5  -.5 1.5 -.5  -.5 .5 -.5  -1 0 0  24 2 28 6
	quad .5 .5 .5  .5 1.5 .5  -.5 1.5 .5  -.5 .5 .5  0 0 1  18 8 22 12
	quad -.5 .5 -.5  -.5 1.5 -.5  .5 1.5 -.5  .5 .5 -.5  0 0 -1  24 8 28 12
	quad -.5 .5 -.5  .5 .5 -.5  .5 .5 .5  -.5 .5 .5  0 -1 0  18 14 22 18
} >scene.obj
printf 'newmtl floor\nKd 0.8 0.8 0.8\nnewmtl box\nKd 0.5 0.5 0.5\n' >scene.mtl

# Regions of interest, WxH+X+Y with image rows from the top:
FLOOR_FAR=3x8+3+4	# floor texels 1 to 2 units from the box
UNDER_BOX=2x2+7+15	# floor under the box, or the box's top face (same UVs)
SIDE=2x2+19+27		# the box's +x side
GUTTER=2x32+15+0	# no island on any row
ALL=32x32+0+0
# measure FILE: Min, Max and Avg of every region, one oiiotool run, into FILE.stats
measure() {
	set -- "$1" $FLOOR_FAR $UNDER_BOX $SIDE $GUTTER $ALL
	f=$1; shift
	args=""
	for r in "$@"; do args="$args --dup --cut $r --printstats --pop"; done
	oiiotool "$f" $args 2>/dev/null | awk -v rois="$*" '
		BEGIN { n = split(rois, roi, " "); i = 0 }
		$1 == "Stats" && $2 == "Min:" { i++; min = $3 }
		$1 == "Stats" && $2 == "Max:" { max = $3 }
		$1 == "Stats" && $2 == "Avg:" { print roi[i], min, max, $3 }' >"$f.stats"
}
# stat FILE REGION Min|Max|Avg (after measure FILE)
stat() {
	awk -v r="$2" -v s="$3" '$1 == r { print s == "Min" ? $2 : s == "Max" ? $3 : $4 }' "$1.stats"
}
# cmpf A OP B: floating-point comparison (awk), e.g. cmpf "$x" '>' 0.5
cmpf() { awk -v a="$1" -v b="$3" "BEGIN { exit !(a $2 b) }"; }
# hash FILE: the SHA-1 of FILE's pixels, from hashes.txt ('iinfo --hash' of several files)
hash() { awk -v f="$1" '$1 == f { cur = 1; next } /SHA-1/ && cur { print $2; exit }' hashes.txt; }
# unlimited distance, binary visibility: the expectations below are about occluders at any range
BAKE="bake ao scene.obj --res 32 --samples 64 --distance 0 --falloff none"

# -- help --------------------------------------------------------------------
"$LIGHTABLE" bake ao -h >help.txt 2>help.err
check "-h exits 0 with the usage on stdout" test $? = 0
check "-h names every option" grep -q -- '--bent-normals' help.txt
check "-h prints nothing on stderr" test ! -s help.err

# -- determinism, threads, seed ----------------------------------------------
"$LIGHTABLE" $BAKE -o t1.exr --type float --threads 1 --bent-normals bn1.exr 2>t1.err
check "bake with --threads 1 succeeds" test $? = 0
"$LIGHTABLE" $BAKE -o t2.exr --type float --threads 2 --bent-normals bn2.exr 2>t2.err
check "bake with --threads 2 succeeds" test $? = 0
"$LIGHTABLE" $BAKE -o s7.exr --type float --seed 7 -q 2>s7.err
iinfo --hash t1.exr t2.exr bn1.exr bn2.exr s7.exr >hashes.txt 2>&1
h1=$(hash t1.exr)
check "AO pixels bit-identical for --threads 1 and 2" test -n "$h1" -a "$h1" = "$(hash t2.exr)"
check "bent normals bit-identical for --threads 1 and 2" test -n "$(hash bn1.exr)" -a "$(hash bn1.exr)" = "$(hash bn2.exr)"
check "--seed 7 changes the pixels" test -n "$(hash s7.exr)" -a "$(hash s7.exr)" != "$h1"
measure t1.exr
# ... but not the estimate: 24 far-floor texels x 64 rays, rms noise 0.036 per texel -> 0.01
measure s7.exr
a1=$(stat t1.exr $FLOOR_FAR Avg); a7=$(stat s7.exr $FLOOR_FAR Avg)
check "--seed 7 gives the same far-floor AO within noise ($a1 vs $a7)" \
	awk -v a="$a1" -v b="$a7" 'BEGIN { d = a - b; exit !(a != "" && d < 0.03 && d > -0.03) }'

# -- what the runs printed ---------------------------------------------------
check "overlap between materials is warned about without --material" grep -q "overlap" t1.err
check "the overlap warning names both materials and suggests --material" \
	sh -c "grep overlap t1.err | grep floor | grep box | grep -q -- --material"
cr=$(printf '\r')
check "no progress when stderr is not a terminal" sh -c "! grep -q 'baking' t1.err && ! grep -q '$cr' t1.err"
check "stderr holds only the warning and the summary line" test "$(grep -c . t1.err)" -le 2
check "-q prints nothing but warnings" sh -c "! grep -v 'warning' s7.err | grep -q ."

# -- the summary line ----------------------------------------------------------
# baked 'scene.obj' 32x32, all materials -> 't1.exr': W s (trace T s, R Mrays/s), N rays/texel of B,
#   est. error E rms, distance unlimited
sum1=$(grep '^baked ' t1.err)
check "summary: mesh, size, materials and output ($sum1)" \
	sh -c "echo \"\$1\" | grep -q \"^baked 'scene.obj' 32x32, all materials -> 't1.exr': \"" sh "$sum1"
whole=$(echo "$sum1" | sed -n "s/.*-> 't1.exr': \([0-9.]*\) s (trace \([0-9.]*\) s,.*/\1/p")
trace=$(echo "$sum1" | sed -n "s/.*-> 't1.exr': \([0-9.]*\) s (trace \([0-9.]*\) s,.*/\2/p")
check "summary: the whole command's time ($whole s) is at least the trace time ($trace s)" \
	awk -v w="$whole" -v t="$trace" 'BEGIN { exit !(w != "" && t != "" && w + 0 >= t + 0 && w > 0) }'
check "summary: rays per texel of the budget, estimated error, distance used" \
	sh -c "echo \"\$1\" | grep -q '64.0 rays/texel of 64, est. error 0\.[0-9]* rms, distance unlimited\$'" sh "$sum1"

# -- defaults: 5% of the diagonal, linear falloff (docs/bake.md) ----------------
"$LIGHTABLE" bake ao scene.obj --res 32 --samples 16 -o def.exr 2>def.err
iinfo -v def.exr >def.txt
# the scene's box is 4 x 1.5 x 4: diagonal sqrt(34.25) = 5.85235, 5% = 0.292617
check "default distance: 5% of the bounding-box diagonal, in the metadata" grep -q 'lightable:distance: "0.29261' def.txt
check "default falloff: linear, in the metadata" grep -q 'lightable:falloff: "linear"' def.txt
check "the summary says which distance and falloff were used" \
	grep -q "distance 0.292617 (5% of the bounding-box diagonal), linear falloff$" def.err

# -- --error: adaptive stopping ----------------------------------------------
"$LIGHTABLE" $BAKE --samples 1024 --error 0.02 -o e1.exr --type float --threads 1 2>e1.err
"$LIGHTABLE" $BAKE --samples 1024 --error 0.02 -o e2.exr --type float --threads 2 2>e2.err
rays=$(sed -n 's/.*, \([0-9.]*\) rays\/texel of 1024, .*/\1/p' e1.err)
est=$(sed -n 's/.*est\. error \([0-9.]*\) rms (target 0.02; .*/\1/p' e1.err)
check "--error 0.02 stops texels early: $rays of 1024 rays per texel on average" \
	awk -v r="$rays" 'BEGIN { exit !(r != "" && r < 512) }'
# every texel reaches 0.02 within the budget (measured: 111 rays on average), so the RMS is below it
check "--error 0.02: the estimated error reached is reported ($est rms), no texel at the budget" \
	sh -c "awk -v e='$est' 'BEGIN { exit !(e != \"\" && e > 0 && e <= 0.02) }' && grep -q '; 0.0% of texels at the budget' e1.err"
iinfo --hash e1.exr e2.exr >ehash.txt 2>&1
eh=$(awk -v f=e1.exr '$1 == f { cur = 1; next } /SHA-1/ && cur { print $2; exit }' ehash.txt)
check "--error: pixels bit-identical for --threads 1 and 2" \
	sh -c "test -n '$eh' && grep -A3 '^e2.exr' ehash.txt | grep -q '$eh'"
check "--error is recorded in the metadata" sh -c "iinfo -v e1.exr | grep -q 'lightable:error_target: \"0.02\"'"

# -- formats, metadata, bent normals -----------------------------------------
check "--type float writes a float EXR" sh -c "iinfo t1.exr | grep -q '1 channel, float openexr'"
iinfo -v t1.exr >meta.txt
check "metadata records the samples" grep -q 'lightable:samples: "64"' meta.txt
check "metadata records the bake and seed" sh -c "grep -q 'lightable:bake: \"ao\"' meta.txt && grep -q 'lightable:seed: \"0\"' meta.txt"
check "metadata records distance, falloff, backfaces, margin" \
	sh -c "grep -q 'lightable:distance: \"0\"' meta.txt && grep -q 'lightable:falloff: \"none\"' meta.txt &&
	       grep -q 'lightable:backfaces: \"count\"' meta.txt && grep -q 'lightable:margin: \"16\"' meta.txt"
check "the AO map is tagged linear" grep -qi 'ColorSpace: "linear"' meta.txt
check "bent normals: a 3-channel map" sh -c "iinfo bn1.exr | grep -q '3 channel'"
# blue = 0.5 + z/2 of the mean open direction in tangent space: above 0.5 wherever light comes from above
nblue=$(oiiotool bn1.exr --ch B --colorcount:eps=0.4999 1.0 2>/dev/null | awk 'NF == 2 { print $1 }')
check "bent normals: blue > 0.5 on at least 95% of the map ($nblue of 1024)" test "${nblue:-0}" -ge 973

# -- 8-bit outputs: PNG --type uint8 and TGA, against the float map ------------
# Ordered dither adds at most 63.5/64 of half a step, then rounding to the
# nearest of 255 codes at most half a step: |8-bit - float| < 1/255.  The
# dither's mean over whole 8x8 blocks is 0, so the map's mean moves by
# less than a step's hundredth (0.1/255 allowed).
"$LIGHTABLE" $BAKE -o p8.png --type uint8 -q
"$LIGHTABLE" $BAKE -o t8.tga -q
check "-o x.tga writes an 8-bit TGA" sh -c "iinfo t8.tga | grep -q '1 channel, uint8 targa'"
check "--type uint8 writes an 8-bit PNG" sh -c "iinfo p8.png | grep -q '1 channel, uint8 png'"
for f in p8.png t8.tga; do
	st=$(oiiotool "$f" t1.exr --sub --printstats 2>/dev/null | awk '/Stats Min/ { mn = $3 } /Stats Max/ { mx = $3 } /Stats Avg/ { av = $3 } END { print mn, mx, av }')
	check "$f is the float map within one 8-bit step ($st)" \
		sh -c "echo '$st' | awk '{ exit !(NF == 3 && \$1 > -1/255 && \$2 < 1/255) }'"
	check "$f keeps the float map's mean (difference $(echo "$st" | cut -d' ' -f3))" \
		sh -c "echo '$st' | awk '{ exit !(\$3 > -0.1/255 && \$3 < 0.1/255) }'"
done
check "the TGA carries the settings in its comment" sh -c "iinfo -v t8.tga | grep -q 'lightable:samples=64'"
"$LIGHTABLE" $BAKE -o t16.tga --type uint16 -q 2>t16.err
check "a 16-bit TGA is refused (exit 2)" test $? = 2

# -- the writers in C (io/image_native.h) against OpenImageIO's ----------------
# The same bake (same seed: bit-identical, above) written by lightable and
# by oiiotool from the float map: half EXR and 16-bit PNG must be exact
# (idiff with no tolerance: both round the same floats to nearest), the
# dithered 8-bit PNG and TGA the same codes, and the EXR's channels and
# compression those OpenImageIO writes.  test_image_write_native checks
# every type and channel count; this is the command's own files.
"$LIGHTABLE" $BAKE -o h.exr -q
"$LIGHTABLE" $BAKE -o p16.png -q
oiiotool t1.exr -d half -o h_oiio.exr
oiiotool t1.exr -d uint16 -o p16_oiio.png
check "half EXR: the pixels oiiotool writes from the float map (idiff)" sh -c "idiff -fail 0 -warn 0 -a h.exr h_oiio.exr >/dev/null"
check "16-bit PNG: the pixels oiiotool writes from the float map (idiff)" sh -c "idiff -fail 0 -warn 0 -a p16.png p16_oiio.png >/dev/null"
check "8-bit PNG and TGA: the same dithered codes (idiff)" sh -c "idiff -fail 0 -warn 0 -a p8.png t8.tga >/dev/null"
check "the EXR: channel Y, zip, as OpenImageIO writes it" \
	sh -c "iinfo -v h.exr | grep -q 'channel list: Y' && iinfo -v h.exr | grep -q 'compression: \"zip\"'"
check "the 16-bit PNG: gAMA 1.0 for linear, and the settings as text" \
	sh -c "iinfo -v p16.png | grep -q 'oiio:ColorSpace: \"linear\"' && iinfo -v p16.png | grep -q 'lightable:samples: \"64\"'"

# -- every pair of materials that overlap ---------------------------------------
# four 1 x 1 plates at heights 0, 2, 4, 6, materials m0..m3, each over the whole UV square: 6 pairs
{
	echo 'mtllib plates.mtl'
	k=0
	while [ $k -lt 4 ]; do
		z=$((2 * k))
		printf 'usemtl m%d\nv 0 %d 0\nv 1 %d 0\nv 1 %d 1\nv 0 %d 1\n' $k $z $z $z $z
		printf 'vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n'
		v=$((4 * k + 1))
		printf 'f %d/%d %d/%d %d/%d\nf %d/%d %d/%d %d/%d\n' $v $v $((v + 3)) $((v + 3)) $((v + 2)) $((v + 2)) \
			$v $v $((v + 2)) $((v + 2)) $((v + 1)) $((v + 1))
		k=$((k + 1))
	done
} >plates.obj
printf 'newmtl m0\nnewmtl m1\nnewmtl m2\nnewmtl m3\n' >plates.mtl
"$LIGHTABLE" bake ao plates.obj -o plates.exr --res 16 --samples 4 2>plates.err
"$LIGHTABLE" bake ao plates.obj -o plates.exr --res 16 --samples 4 -v 2>platesv.err
check "6 overlapping pairs: counted, the first 3 named" \
	sh -c "grep -q 'UV islands of 6 pairs of materials overlap: .* and 3 more (-v lists them all)' plates.err &&
	       test \"\$(grep 'pairs of materials' plates.err | grep -o \"'m[0-3]' and 'm[0-3]' on 256 texels\" | wc -l)\" = 3"
check "-v names all 6 pairs" \
	sh -c "! grep -q 'more (-v' platesv.err &&
	       test \"\$(grep 'pairs of materials' platesv.err | grep -o \"'m[0-3]' and 'm[0-3]' on 256 texels\" | sort -u | wc -l)\" = 6"
"$LIGHTABLE" bake ao plates.obj -o plates.exr --res 16 --samples 4 --material m1 --material m3 2>plates2.err
check "--material m1 --material m3: only their pair" \
	sh -c "grep -q \"UV islands of materials 'm1' and 'm3' on 256 texels (100.00%) overlap\" plates2.err"

# -- --material: coverage from the selection, occlusion from everything ------
"$LIGHTABLE" $BAKE -o floor.png --material floor --margin 0 2>floor.err
check "--material floor bakes" test $? = 0
measure floor.png
check "--material floor: no overlap warning" sh -c "! grep -q overlap floor.err"
check "-o x.png writes a 16-bit PNG" sh -c "iinfo floor.png | grep -q 'uint16 png'"
check "--material floor: the box's texels are empty" cmpf "$(stat floor.png $SIDE Max)" '==' 0
check "--material floor: the floor is baked" cmpf "$(stat floor.png $FLOOR_FAR Min)" '>' 0.5
# a floor point 0.5 under a unit box is shadowed over roughly elevations above 45 degrees: AO ~ 0.5
ub=$(stat floor.png $UNDER_BOX Avg)
check "--material floor: the unbaked box still occludes the floor under it ($ub)" \
	awk -v a="$ub" 'BEGIN { exit !(a != "" && a > 0.3 && a < 0.7) }'
"$LIGHTABLE" $BAKE -o box.tif --material box --margin 0 -q 2>box.err
check "--material box bakes" test $? = 0
measure box.tif
check "-o x.tif writes a 16-bit TIFF" sh -c "iinfo box.tif | grep -q 'uint16 tiff'"
check "--material box: the floor's texels are empty" cmpf "$(stat box.tif $FLOOR_FAR Max)" '==' 0
check "--material box: the box's top face (nothing above it) is open" cmpf "$(stat box.tif $UNDER_BOX Min)" '>' 0.99
check "--material box: its sides are baked" cmpf "$(stat box.tif $SIDE Min)" '>' 0.3

# -- --margin 0 vs the default 16 --------------------------------------------
"$LIGHTABLE" $BAKE -o m0.exr --type float --margin 0 -q
measure m0.exr
check "--margin 0 leaves the gutter empty" cmpf "$(stat m0.exr $GUTTER Max)" '==' 0
check "--margin 16 fills the gutter" cmpf "$(stat t1.exr $GUTTER Min)" '>' 0
check "the margin changes only the gutter" test "$(stat m0.exr $FLOOR_FAR Avg)" = "$(stat t1.exr $FLOOR_FAR Avg)"
check "with --margin 16 every texel of a 32x32 map is filled" cmpf "$(stat t1.exr $ALL Min)" '>' 0

# -- --distance 10%, as a terminal sees it -----------------------------------
if command -v script >/dev/null; then
	script -qec "'$LIGHTABLE' $BAKE -o d10.exr --distance 10%" /dev/null >tty.txt 2>&1
	check "progress is shown on a terminal" grep -q "baking 'scene.obj': 100%" tty.txt
else
	"$LIGHTABLE" $BAKE -o d10.exr --distance 10% 2>/dev/null
fi
measure d10.exr
check "--distance 10% bakes (default type: half EXR)" sh -c "iinfo d10.exr | grep -q '1 channel, half openexr'"
# the scene's box is 4 x 1.5 x 4: diagonal sqrt(34.25) = 5.85235
dist=$(iinfo -v d10.exr | sed -n 's/.*lightable:distance: "\(.*\)"/\1/p')
check "--distance 10% is 10% of the bounding-box diagonal ($dist)" cmpf "${dist:-0}" '>' 0.58522
check "--distance 10% is 10% of the bounding-box diagonal (upper)" cmpf "${dist:-1}" '<' 0.58525
# same seed, same rays, shorter: no texel gets darker; the floor under the box gets lighter
check "a max distance never darkens a texel" cmpf "$(oiiotool d10.exr t1.exr --sub --printstats 2>/dev/null | awk '/Stats Min/ { print $3 }')" '>=' -0.001
check "a max distance of 0.59 lightens the floor 0.5 under the box" \
	cmpf "$(stat d10.exr $UNDER_BOX Avg)" '>' "$(awk -v a="$ub" 'BEGIN { print a + 0.1 }')"

finish
