#!/bin/sh
# test_render.sh - 'lightable render' end to end on the scenes
# tests/tools/make_render_scenes writes (a sphere, hair cards, a cloth
# patch): golden images of every shading model, determinism over
# --threads, the JSON keys, the AOV layers, the sheet, the sweep, the
# Secret #2 warning and the help text.
#
# Golden images (tests/data/render/*.exr) are the linear beauty (--exr,
# float) at 48 x 48 with 2 x 2 samples.  They pass when at most 0.5% of
# the pixels (11 of 2304) differ by more than 0.001: the beauty spans
# 0..6, so 0.001 is 2e-4 of it, above the float rounding another compiler
# or libm could change (~1e-6 relative) and below the 8-bit display's step
# (1/255 of the tonemapped range); the 0.5% lets a silhouette or cut-out
# pixel whose sample sits on an edge flip.  After a deliberate change to a
# model, rewrite them with LIGHTABLE_UPDATE_GOLDEN=1 sh tests/run.sh and
# look at every picture before committing.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

command -v idiff >/dev/null && command -v oiiotool >/dev/null ||
	{ fail "idiff and oiiotool (openimageio-tools) are needed"; finish; exit 1; }
SCENES=$(dirname "$LIGHTABLE")/tools/make_render_scenes
GOLDEN=$LIGHTABLE_ROOT/tests/data/render
"$SCENES" . || { fail "make_render_scenes"; finish; exit 1; }

# golden NAME ARGS...: renders ARGS at 48x48 and compares its beauty with NAME.exr
golden() {
	name=$1; shift
	"$LIGHTABLE" render "$@" -o "$name.sheet.png" --exr "$name.exr" --size 48x48 --aa 2 --view sun -q \
		2>"$name.err" || { fail "golden $name: render failed: $(head -c 300 "$name.err")"; return; }
	golden_compare "$name"
}
golden sphere_lambert sphere.obj --model lambert
golden sphere_wrap sphere.obj --model wrap
golden sphere_blinn_phong sphere.obj --model blinn_phong
golden hair hair.asset --camera three-quarter
golden cloth cloth.asset --pitch 30
golden sheen cloth.asset --pitch 30 --model sheen

# a golden must be able to fail: the lambert sphere is not the wrap sphere
check "goldens differ between models" sh -c \
	"! idiff -q -fail 0.001 -failpercent 0.5 sphere_lambert.exr '$GOLDEN/sphere_wrap.exr' >/dev/null 2>&1"

# determinism: a soft sun, sun-disc samples, 3x3 samples, a sweep
printf '[sun]\ndirection = 0.4 0.8 0.45\ncolor = 1 1 1\nintensity = 4\nangular_diameter = 8\n[ambient]\ncolor = 1 0.9 0.7\nintensity = 1.1\n' >soft.rig
for t in 1 2; do
	"$LIGHTABLE" render hair.asset -o t$t.png --exr t$t.exr --aov t$t.aov.exr --html t$t.html \
		--size 40x30 --aa 3 --sun-samples 4 --rig soft.rig --sweep 3 --threads $t -q 2>/dev/null
done
# (EXR headers carry the time of writing: compare the pixels, exactly)
same_pixels() { idiff -q -a -fail 0 -warn 0 "$1" "$2" >/dev/null 2>&1; }
check "--threads 1 and 2: identical display image" cmp -s t1.png t2.png
check "--threads 1 and 2: identical beauty" same_pixels t1.exr t2.exr
check "--threads 1 and 2: identical AOVs" same_pixels t1.aov.exr t2.aov.exr

# JSON: exactly the issue's keys, with values that hold for this scene
"$LIGHTABLE" render hair.asset -o j.png --size 64x48 --aa 2 --threads 2 --format json >j.json 2>j.err
check "json: parses, exactly the issue's keys, consistent values" python3 - j.json <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
want = {"views", "sun_shadow_ratio", "coverage_fraction", "materials", "timings_ms", "rays",
        "fallback_normals", "threads"}
assert set(r) == want, set(r) ^ want
assert set(r["views"]) == {"sun", "shadow"}
assert all(set(v) == {"mean_luminance"} for v in r["views"].values())
assert set(r["timings_ms"]) == {"load", "primary", "shadow", "shading", "tonemap", "total"}
assert set(r["rays"]) == {"primary", "shadow"}
assert all(set(m) == {"name", "model", "pixels"} for m in r["materials"])
sun, shadow = r["views"]["sun"]["mean_luminance"], r["views"]["shadow"]["mean_luminance"]
assert shadow > 0 and sun > shadow and abs(r["sun_shadow_ratio"] - sun / shadow) < 1e-9 * sun / shadow
assert 0 < r["coverage_fraction"] < 1
assert r["rays"]["primary"] == 64 * 48 * 4 and 0 < r["rays"]["shadow"] <= r["rays"]["primary"]
assert [(m["name"], m["model"]) for m in r["materials"]] == [("head", "lambert"), ("hair", "hair")]
# every material's pixels add up to the covered area (each rounded to a whole pixel)
covered = r["coverage_fraction"] * 64 * 48
assert abs(sum(m["pixels"] for m in r["materials"]) - covered) <= len(r["materials"])
assert r["threads"] == 2 and r["fallback_normals"] == 0
t = r["timings_ms"]
assert t["total"] >= t["load"] + t["tonemap"] and min(t.values()) >= 0
EOF
check "json: nothing else on stdout" sh -c "python3 -m json.tool j.json >/dev/null"

# the AOVs: the issue's layers, named so oiiotool (and Nuke, Blender) see
# layers; OpenEXR keeps the channel list sorted by name
oiiotool --info -v t1.aov.exr >aov.txt 2>&1
check "aov: N P albedo direct ambient visibility ao coverage" grep -q \
	'channel list: N.X (half), N.Y (half), N.Z (half), P.X (float), P.Y (float), P.Z (float), albedo.R (half), albedo.G (half), albedo.B (half), ambient.R (half), ambient.G (half), ambient.B (half), ao.Y (half), coverage.Y (half), direct.R (half), direct.G (half), direct.B (half), visibility.Y (half)' aov.txt

# the sheet: two views side by side, wider than both; a sweep of 3 in one row
width() { iinfo "$1" | sed -n 's/^[^:]*: *\([0-9]*\) x .*/\1/p'; }
check "sheet: sun | shadow side by side" test "$(width j.png)" -gt 128
check "sweep: three frames in a row" test "$(width t1.png)" -gt 120
check "sweep page: three frames" grep -q 'data-frames="3"' t1.html
check "--threads 1 and 2: identical sweep page" cmp -s t1.html t2.html

# Secret #2: wrap on a cloth material is warned about, once, by name
"$LIGHTABLE" render cloth.asset -o w.png --size 16x16 --model wrap 2>w.err >/dev/null
check "wrap on cloth warns (Secret #2)" sh -c "grep -c \"material 'cloth'.*Secret #2\" w.err | grep -qx 1"
check "no AO map is said once" sh -c "grep -c 'no AO map' w.err | grep -qx 1"

# help
"$LIGHTABLE" render -h >help.txt
check "-h lists the options" sh -c "grep -q -- '--sweep N' help.txt && grep -q -- '--aov FILE' help.txt"
"$LIGHTABLE" help >overview.txt
check "the overview lists render" grep -q '^  render ' overview.txt
finish
