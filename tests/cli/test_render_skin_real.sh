#!/bin/sh
# test_render_skin_real.sh - the issue's validation of the skin approaches
# on the Lee Perry-Smith head from $LIGHTABLE_TEST_DATA (skipped without
# it), small (64x64 pixels, 128x128 texels): through an asset that reads
# the maps v-flipped (uv_flip = v: the OBJ's UVs are flipped against its
# own maps) at 20 mm per mesh unit (171 mm ear to ear,
# tests/unit/test_skin_real.c), 'render --compare' orders the errors
# against skin.reference as the physics says: skin.sog's below both 12-tap
# variants', theirs below lambert's.  At this size the measured margins
# are 2.4x and 9x (0.0041, 0.0097 and 0.0101, 0.089), far above run-to-run changes
# (none: the passes are deterministic) and what a compiler's rounding
# moves.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

HEAD=$DATA/lee-perry-smith-head
require_data "$HEAD/obj/LeePerrySmith.obj" "$HEAD/original/Map-COL.jpg" \
	"$HEAD/original/Infinite-Level_02_Tangent_SmoothUV.jpg" "$HEAD/original/Map-SPEC.jpg"

sed "s|@HEAD@|$HEAD|g" "$LIGHTABLE_ROOT/tests/data/lee-perry-smith-skin.asset.in" >head.asset
"$LIGHTABLE" render head.asset --compare -o head.png --size 64x64 --aa 1 --texture-size 128 \
	--format json >head.json 2>head.err
check "head: compare exits 0" test $? = 0
check "head: sog < 12-tap variants < lambert in rmse against skin.reference" python3 - head.json <<'EOF'
import json, sys
a = {x["model"]: x["rmse_vs_reference"] for x in json.load(open(sys.argv[1]))["approaches"]}
twelve = (a["skin.12tap_separate"], a["skin.12tap_combined"])
assert 0 < a["skin.sog"] < min(twelve), a
assert max(twelve) < a["skin.lambert"], a
EOF
check "head: the sheet is written" test -s head.png
finish
