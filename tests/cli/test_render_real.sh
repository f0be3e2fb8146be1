#!/bin/sh
# test_render_real.sh - 'lightable render' end to end on the real assets in
# $LIGHTABLE_TEST_DATA (skipped without them), small: each renders with
# exactly the materials its MTL names, finite numbers, the sun view
# brighter than the shadow view, and only the warnings its data deserves
# (none has an AO map; nothing else is wrong with them).  The pictures'
# values are checked in tests/unit/test_render_real.c.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

HEAD=$DATA/lee-perry-smith-head/obj/LeePerrySmith.obj
CLOTH=$DATA/sheen-cloth/obj/SheenCloth.obj
SERGEI=$DATA/openarena-sergei/obj/sergei.obj
require_data "$HEAD" "$CLOTH" "$SERGEI"

# real NAME MESH MATERIALS: renders MESH and checks its JSON
real() {
	name=$1; mesh=$2; mats=$3
	"$LIGHTABLE" render "$mesh" -o "$name.png" --size 64x64 --format json >"$name.json" 2>"$name.err"
	rc=$?
	check "$name: renders (exit 0)" test "$rc" = 0
	check "$name: the one warning, no AO map" sh -c \
		"[ \$(grep -c . '$name.err') = 1 ] && grep -q 'no AO map' '$name.err'"
	check "$name: finite, sun brighter than shadow, materials $mats" python3 - "$name.json" "$mats" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
sun, shadow = r["views"]["sun"]["mean_luminance"], r["views"]["shadow"]["mean_luminance"]
assert all(math.isfinite(v) for v in (sun, shadow, r["sun_shadow_ratio"], r["coverage_fraction"]))
assert sun > shadow > 0 and 0 < r["coverage_fraction"] < 1
assert ",".join(m["name"] for m in r["materials"]) == sys.argv[2]
assert all(m["model"] == "lambert" for m in r["materials"])
PY
}
real head "$HEAD" "Material.002"
real cloth "$CLOTH" "SheenClothMat"
real sergei "$SERGEI" "skin,face,hairs"
finish
