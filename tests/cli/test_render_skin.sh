#!/bin/sh
# test_render_skin.sh - the skin.* models and --compare end to end on the
# generated sphere (tests/tools/make_render_scenes; radius 1 unit, 20 mm
# at units_per_mm 0.05) with a faceted normal map (an 8-texel checker of
# normals tilted +-0.24 in x, oiiotool's --pattern: the same bytes with
# any OpenImageIO):
# - golden images of every skin approach (the rule of test_render.sh:
#   at most 0.5% of the pixels off by more than 0.001);
# - --compare's JSON: exactly the issue's keys; on a sun-lit white sphere
#   every skin model's terminator_red_minus_blue above lambert's (the
#   talk: red bleeds into the shadow side), and without a normal map the
#   bent and blended normals equal lambert (n = ng leaves nothing to bend);
# - the units hazard: the same 20 mm sphere modelled in metres and in
#   centimetres, each with its units_per_mm, is the same picture; the
#   centimetre one read as metres is not.
# The head's ordering of the errors is tests/cli/test_render_skin_real.sh.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

command -v idiff >/dev/null && command -v oiiotool >/dev/null ||
	{ fail "idiff and oiiotool (openimageio-tools) are needed"; finish; exit 1; }
SCENES=$(dirname "$LIGHTABLE")/tools/make_render_scenes
GOLDEN=$LIGHTABLE_ROOT/tests/data/render
"$SCENES" . || { fail "make_render_scenes"; finish; exit 1; }
oiiotool --pattern checker:width=8:height=8:color1=0.62,0.5,0.98:color2=0.38,0.5,0.98 64x64 3 \
	-d uint8 -o facets.png || { fail "oiiotool: the normal map"; finish; exit 1; }
sed 's/sphere.mtl/white.mtl/' sphere.obj >white.obj
printf 'newmtl ball\nKd 1 1 1\n' >white.mtl
# asset NAME MESH UNITS [NORMAL]: a one-material skin asset
asset() {
	printf '[asset]\nmesh = %s\nunits_per_mm = %s\n[material ball]\nrole = skin\nmodel = skin.sog\n' \
		"$2" "$3" >"$1.asset"
	[ -z "${4:-}" ] || printf 'normal = %s\n' "$4" >>"$1.asset"
}
asset skin sphere.obj 0.05 facets.png
asset white white.obj 0.05 facets.png
asset plain white.obj 0.05

# golden NAME ARGS...: as in test_render.sh, with 64x64 texture-space passes
golden() {
	name=$1; shift
	"$LIGHTABLE" render "$@" -o "$name.sheet.png" --exr "$name.exr" --size 48x48 --aa 2 --view sun \
		--texture-size 64 -q 2>"$name.err" || { fail "golden $name: render failed: $(head -c 300 "$name.err")"; return; }
	golden_compare "$name"
}
for m in lambert sog 12tap_separate 12tap_combined bent_normals blended_normals reference; do
	golden "skin_$m" skin.asset --model "skin.$m"
done
# a golden must be able to fail: each approach differs from the next
check "skin goldens differ between approaches" sh -c "
	! idiff -q -fail 0.001 -failpercent 0.5 skin_lambert.exr '$GOLDEN/skin_sog.exr' >/dev/null 2>&1 &&
	! idiff -q -fail 0.001 -failpercent 0.5 skin_sog.exr '$GOLDEN/skin_12tap_separate.exr' >/dev/null 2>&1 &&
	! idiff -q -fail 0.001 -failpercent 0.5 skin_lambert.exr '$GOLDEN/skin_bent_normals.exr' >/dev/null 2>&1"

# --compare on the white spheres: 64x64 pixels, 128x128 texels (1 mm each)
for a in white plain; do
	"$LIGHTABLE" render $a.asset --compare -o $a.cmp.png --size 64x64 --aa 1 --texture-size 128 \
		--format json >$a.json 2>$a.err
	check "compare $a: exit 0" test $? = 0
done
check "compare: the sheet is written" test -s white.cmp.png
check "compare json: the issue's keys; every skin model's terminator R-B above lambert's" \
	python3 - white.json plain.json <<'EOF'
import json, math, sys
r = json.load(open(sys.argv[1]))
assert set(r) == {"threads", "reference", "approaches"}, set(r)
assert set(r["reference"]) == {"ms"} and r["reference"]["ms"] > 0
keys = {"model", "texture_ms", "final_ms", "total_ms", "rmse_vs_reference", "max_vs_reference",
        "rmse_vs_sog", "terminator_red_minus_blue"}
names = ["skin.lambert", "skin.sog", "skin.12tap_separate", "skin.12tap_combined",
         "skin.bent_normals", "skin.blended_normals", "skin.reference"]
assert [a["model"] for a in r["approaches"]] == names
a = {x["model"]: x for x in r["approaches"]}
for x in r["approaches"]:
    assert set(x) == keys, set(x) ^ keys
    assert all(math.isfinite(x[k]) for k in keys - {"model"})
    assert abs(x["total_ms"] - x["texture_ms"] - x["final_ms"]) < 1e-6 * max(1.0, x["total_ms"])
ref = a["skin.reference"]
assert ref["rmse_vs_reference"] == 0 and ref["max_vs_reference"] == 0
assert a["skin.sog"]["rmse_vs_sog"] == 0
# the talk's claim, strictly: the margins measured are 0.006 and more
lam = a["skin.lambert"]["terminator_red_minus_blue"]
for m in names[1:]:
    assert a[m]["terminator_red_minus_blue"] > lam, (m, a[m]["terminator_red_minus_blue"], lam)
# the blurs' errors: sog below the 12-tap variants, below lambert
e = {m: a[m]["rmse_vs_reference"] for m in names}
assert e["skin.sog"] < min(e["skin.12tap_separate"], e["skin.12tap_combined"])
assert max(e["skin.12tap_separate"], e["skin.12tap_combined"]) < e["skin.lambert"]
# no normal map: the shading normal is the geometric one, so bending does
# nothing: the same N.L per channel, up to the float rounding of lerping
# two equal normals (a few ulps, 2.4e-7 each, of pixels about 1..4 in
# linear light: 1e-6 bounds the change of an rmse; measured 1.4e-8)
p = {x["model"]: x for x in json.load(open(sys.argv[2]))["approaches"]}
for m in ("skin.bent_normals", "skin.blended_normals"):
    for k in ("rmse_vs_reference", "terminator_red_minus_blue"):
        assert abs(p[m][k] - p["skin.lambert"][k]) < 1e-6, (m, k)
EOF

# units: a 20 mm sphere in metres and in centimetres
awk '/^v /{ printf "v %.9g %.9g %.9g\n", $2 * 0.02, $3 * 0.02, $4 * 0.02; next } { print }' white.obj >m.obj
awk '/^v /{ printf "v %.9g %.9g %.9g\n", $2 * 2, $3 * 2, $4 * 2; next } { print }' white.obj >cm.obj
asset metres m.obj 0.001 facets.png
asset centimetres cm.obj 0.1 facets.png
asset wrong cm.obj 0.001 facets.png
for a in metres centimetres wrong; do
	"$LIGHTABLE" render $a.asset -o $a.png --exr $a.exr --size 48x48 --aa 2 --view sun --texture-size 64 -q 2>$a.err
done
check "units: metres and centimetres with their units_per_mm, the same picture" \
	idiff -q -fail 0.001 -failpercent 0.5 metres.exr centimetres.exr
check "units: centimetres read as metres, another picture" sh -c \
	"! idiff -q -fail 0.001 -failpercent 0.5 wrong.exr centimetres.exr >/dev/null 2>&1"
"$LIGHTABLE" render white.obj --model skin.sog -o bare.png --size 32x32 --aa 1 --texture-size 32 -v >bare.out 2>bare.err
check "units: a bare mesh warns that it is taken in metres" grep -q "no \[asset\] units_per_mm, so the skin models take the mesh to be in metres" bare.err
finish
