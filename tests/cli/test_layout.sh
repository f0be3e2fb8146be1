#!/bin/sh
# test_layout.sh - the layout check ("does the map belong to these UVs?")
# end to end on the real assets in $LIGHTABLE_TEST_DATA, with the default
# rules' thresholds (every other check turned off by a rule file that sorts
# after default.rules, to keep the run short):
# - every shipped map with its own mesh passes: sergei's TGAs (the ones the
#   MTL names), the WaterBottle's base colour, normal map and ORM (its R as
#   AO, compared with a quick bake too);
# - the Lee Perry-Smith head as shipped: its OBJ's UVs are v-flipped
#   against all of its maps (Map-COL's neck at v 0.95: the dataset's
#   check_render.png shows the beard on the neck), so each map is an error
#   naming exactly that flip; its layout is mirror-symmetric in u, which the
#   finding says (u cannot be told there);
# - sergei's textures_png/ hold the TGAs upside down: each is named flipped
#   in v;
# - copies flipped in u, in v and in both (oiiotool --flop, --flip,
#   --rotate 180) of sergei's skin and the WaterBottle's base colour are
#   caught with that flip named; Map-COL flipped in v (the fix) passes;
# - maps from another asset fit nowhere (layout.fit);
# - the SheenCloth material tiles its maps 30x (MTL -s): not measured, with
#   the reason.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"
L=$LIGHTABLE
LPS=$DATA/lee-perry-smith-head
SER=$DATA/openarena-sergei
WB=$DATA/water-bottle
WBM=$WB/original/glTF/PF_WaterBottle_MR
SHEEN=$DATA/sheen-cloth/obj/SheenCloth.obj
require_data "$LPS/obj/LeePerrySmith.obj" "$LPS/original/Map-COL.jpg" "$SER/obj/sergei.obj" \
	"$SER/original/skin.tga" "$SER/textures_png/skin.png" "$WB/obj/WaterBottle.obj" \
	"${WBM}_baseColor.png" "$SHEEN"
export OMP_NUM_THREADS=2

mkdir rules.d
cp "$LIGHTABLE_ROOT/rules/default.rules" rules.d/
cat >rules.d/z-layout-only.rules <<'EOF'
[rule layout-only]
match = *
hygiene.severity = off
histogram.severity = off
darkness.severity = off
baked_ao.severity = off
sharpness.severity = off
normal_map.severity = off
pairing.severity = off
consistency.severity = off
EOF

# json_get FILE EXPR: a Python expression over the parsed report 'r'
json_get() {
	python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"
}
# layout_of FILE: one line per file, "name best_flip findings", findings being the layout.* ones as check/severity
layout_of() {
	python3 - "$1" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
for f in r['files']:
    l = f['measurements']['layout'] if f.get('measurements') else None
    fs = ','.join(d['check'] + '/' + d['severity'] for d in f['findings'] if d['check'].startswith('layout'))
    print(f['path'].split('/')[-1], l['best_flip'] if l else '-', fs or 'clean')
EOF
}
# asset NAME MESH MATERIAL KEY=PATH...: a one-material asset
asset() {
	n=$1 m=$2 mat=$3
	shift 3
	printf '[asset]\nmesh = %s\n[material %s]\n' "$m" "$mat" >"$n.asset"
	for kv; do printf '%s\n' "$kv" | sed 's/=/ = /' >>"$n.asset"; done
}
# sergei_asset NAME DIR EXT: sergei's three materials with their maps from DIR (original, textures_png)
sergei_asset() {
	printf '[asset]\nmesh = %s\n' "$SER/obj/sergei.obj" >"$1.asset"
	for mat in skin face hairs; do
		printf '[material %s]\ndiffuse = %s\n' "$mat" "$SER/$2/$mat.$3" >>"$1.asset"
	done
}

# ---- shipped maps with their own meshes ------------------------------------
sergei_asset sergei original tga
asset bottle "$WB/obj/WaterBottle.obj" M_WaterBottle_MR "diffuse=${WBM}_baseColor.png" \
	"normal=${WBM}_normal.png" "ao=${WBM}_occlusionRoughnessMetallic.png" "ao.channel=r"
"$L" check --rules rules.d --format json sergei.asset bottle.asset >shipped.json 2>err.txt
rc=$?
layout_of shipped.json >shipped.txt
check "shipped maps with their meshes: exit 0, no tool error" sh -c "[ $rc = 0 ] && [ ! -s err.txt ]"
check "sergei's TGAs and the WaterBottle's maps fit their UVs as given, no layout finding" \
	test "$(cat shipped.txt)" = "skin.tga none clean
face.tga none clean
hairs.tga none clean
PF_WaterBottle_MR_baseColor.png none clean
PF_WaterBottle_MR_normal.png none clean
PF_WaterBottle_MR_occlusionRoughnessMetallic.png none clean"
check "the WaterBottle's AO is also compared with a quick bake of its mesh" \
	test "$(json_get shipped.json "r['files'][5]['measurements']['layout']['readings']['none']['bake'] > 0.2")" = True

# ---- the Lee Perry-Smith head as shipped: its UVs are v-flipped against its maps
"$L" check --rules rules.d --format json "$LPS/obj/LeePerrySmith.obj" >lps.json 2>err.txt
rc=$?
check "the head through its MTL: exit 1 (errors), no tool error" sh -c "[ $rc = 1 ] && [ ! -s err.txt ]"
check "Map-COL, Map-SPEC and the tangent map each fit flipped in v, an error, nothing else" \
	test "$(layout_of lps.json)" = "Map-COL.jpg v layout.flip/error
Infinite-Level_02_Tangent_SmoothUV.jpg v layout.flip/error
Map-SPEC.jpg v layout.flip/error"
check "the finding says which way to flip and that u cannot be told on this symmetric layout" \
	test "$(json_get lps.json "all('fits these UVs flipped in v' in d['message'] and 'flip the map upside down' in d['message'] and 'flipped in u and v reads the same: the layout is mirror-symmetric' in d['message'] for f in r['files'] for d in f['findings'] if d['check'] == 'layout.flip')")" = True
check "the head's layout is mirror-symmetric in u" \
	test "$(json_get lps.json "r['files'][0]['measurements']['layout']['symmetric']")" = "['u']"
check "Map-COL fits flipped in v far better than as given" \
	test "$(json_get lps.json "(lambda l: l['fit'] > 0.4 and l['fit_as_given'] < 0.1)(r['files'][0]['measurements']['layout'])")" = True
# the fix: Map-COL flipped upside down fits as given
oiiotool "$LPS/original/Map-COL.jpg" --flip -o col_fixed.png 2>/dev/null
asset lps_fixed "$LPS/obj/LeePerrySmith.obj" Material.002 "diffuse=$PWD/col_fixed.png"
"$L" check --rules rules.d --format json lps_fixed.asset >fixed.json 2>err.txt
check "Map-COL flipped in v (what the artist should commit) passes" test "$(layout_of fixed.json)" = "col_fixed.png none clean"

# ---- sergei's PNGs are the TGAs upside down -----------------------------------
sergei_asset sergei_png textures_png png
"$L" check --rules rules.d --format json sergei_png.asset >png.json 2>err.txt
check "sergei's textures_png are each named flipped in v" test "$(layout_of png.json)" = "skin.png v layout.flip/error
face.png v layout.flip/error
hairs.png v layout.flip/error"

# ---- flipped copies: the right flip is named ----------------------------------
oiiotool "${WBM}_baseColor.png" --resize 512x512 -o wb.png 2>/dev/null
for src in "$SER/original/skin.tga:skin" "$PWD/wb.png:wb"; do
	f=${src%:*} n=${src#*:}
	oiiotool "$f" --flop -o "${n}_u.png" 2>/dev/null
	oiiotool "$f" --flip -o "${n}_v.png" 2>/dev/null
	oiiotool "$f" --rotate 180 -o "${n}_uv.png" 2>/dev/null
done
for fl in u v uv; do
	asset "skin_$fl" "$SER/obj/sergei.obj" skin "diffuse=$PWD/skin_$fl.png"
	asset "wb_$fl" "$WB/obj/WaterBottle.obj" M_WaterBottle_MR "diffuse=$PWD/wb_$fl.png"
done
"$L" check --rules rules.d --format json skin_u.asset skin_v.asset skin_uv.asset wb_u.asset wb_v.asset \
	wb_uv.asset >copies.json 2>err.txt
check "flipped copies of sergei's skin and the WaterBottle's base colour: the flip named, an error each" \
	test "$(layout_of copies.json)" = "skin_u.png u layout.flip/error
skin_v.png v layout.flip/error
skin_uv.png uv layout.flip/error
wb_u.png u layout.flip/error
wb_v.png v layout.flip/error
wb_uv.png uv layout.flip/error"
check "the message names the reading in words" \
	test "$(json_get copies.json "[d['message'].split(' (')[0] for d in r['files'][2]['findings'] if d['check'] == 'layout.flip']")" = "['the map fits these UVs flipped in u and v']"

# ---- a map from another asset fits nowhere ---------------------------------
asset other1 "$WB/obj/WaterBottle.obj" M_WaterBottle_MR "diffuse=$SER/original/skin.tga"
asset other2 "$SER/obj/sergei.obj" skin "diffuse=$PWD/wb.png"
asset other3 "$SER/obj/sergei.obj" face "diffuse=$LPS/original/Map-COL.jpg"
"$L" check --rules rules.d --format json other1.asset other2.asset other3.asset >other.json 2>err.txt
check "sergei's skin on the bottle, the bottle on sergei's skin, the head's colour on sergei's face: layout.fit" \
	test "$(layout_of other.json | cut -d' ' -f3)" = "layout.fit/warning
layout.fit/warning
layout.fit/warning"
check "layout.fit says the best fit and the limit" \
	test "$(json_get other.json "all(d['value'] < d['threshold'] == 0.2 and 'no reading of the map fits these UVs' in d['message'] for f in r['files'] for d in f['findings'] if d['check'] == 'layout.fit')")" = True

# ---- a tiling material is not measured ---------------------------------------
"$L" check -v --rules rules.d "$SHEEN" >sheen.txt 2>err.txt
check "SheenCloth (MTL -s 30 30 1): both maps not measured, saying the map tiles" \
	test "$(grep -c 'info: layout: not measured: the material repeats the map 30 x 30 times over its UVs' sheen.txt)" = 2

finish
