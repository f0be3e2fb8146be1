#!/bin/sh
# test_check_names.sh - 'lightable check' never passes a map silently, and
# knows the names and packings artists' files have (issue 8).  On generated
# maps (no real data needed): the role every naming convention of
# docs/rules.md gives and the near misses that must give none; "not
# checked" in every report format and its exit status; folders (and the
# meshes and assets in them); an OBJ's
# MTL giving roles, and a missing MTL or texture; --mesh with --material;
# lightable info; packed ORM maps; metal-aware darkness; a JPEG named .png;
# the docs' own rules example.  Then the real assets of ../shared/data under
# the names they ship with: every map gets a role or is reported not
# checked.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"
L=$LIGHTABLE
export OMP_NUM_THREADS=2
command -v oiiotool >/dev/null 2>&1 || { fail "oiiotool (openimageio-tools) is needed"; finish; exit 1; }

json_get() {	# json_get FILE EXPR: a Python expression over the parsed report 'r'
	python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"
}
one_line() { check "$1: exactly one line on stderr" test "$(grep -c . stderr.txt)" = 1; }
# map FILE [R,G,B]: a 64x64 8-bit map (default: a flat normal, which is also
# a mid-grey colour and a 3-channel packed map, so every role reads it)
map() { oiiotool --pattern constant:color=${2:-0.5,0.5,1} 64x64 3 -d uint8 -o "$1" 2>/dev/null; }

# ---- names as teams write them ---------------------------------------------
mkdir names names/sub names/.git
expected="Hero_BaseColor.png:diffuse hero_basecolor_2k.png:diffuse T_Hero_D.tga:diffuse Map-COL.jpg:diffuse
diffuseMidnight.jpg:diffuse Hero_Albedo.png:diffuse rock_diff_2k.jpg:diffuse Hero_Col.png:diffuse
Diffuse_Hero.png:diffuse Hero_Metal_D.png:diffuse T_Hero_N.tga:normal Hero_Nrm.png:normal normal.jpg:normal
NRM_hero.png:normal Hero_AO.png:ao Hero_Occlusion.png:ao Hero_Mixed_AO.png:ao T_Hero_ORM.png:orm
rock_arm_2k.png:orm Hero_OcclusionRoughMetal.png:orm Hero_occlusionRoughnessMetallic.png:orm
Hero_metallicRoughness.png:orm Hero_S.png:specular Hero_Spec.tga:specular Hero_Mask.png:mask
Hero_Metallic.png:metallic Hero_Roughness.png:roughness
head.tga:diffuse face02.png:diffuse
Hero_Dirt.png:None Hero_Nose.png:None abnormal.png:None Collar.png:None Body_tex_003.jpg:None faceplate.png:None"
for e in $expected; do map "names/${e%%:*}"; done
map names/sub/Deep_D.png
map names/.git/Hidden_D.png
"$L" check --format json names >names.json 2>stderr.txt
rc=$?
check "names: a folder is searched recursively, in name order, hidden folders skipped" \
	test "$(json_get names.json "len(r['files']) == $(echo $expected | wc -w) + 1 and r['files'][-1]['path'] == 'names/sub/Deep_D.png' and not [f for f in r['files'] if 'Hidden' in f['path']]")" = True
got=$(json_get names.json "' '.join(f['path'].split('/')[-1] + ':' + str(f['role']) for f in r['files'] if '/sub/' not in f['path'])")
missing=""
for e in $expected; do case " $got " in *" $e "*) ;; *) missing="$missing $e" ;; esac; done
check "names: every convention gives its role, the near misses none (wrong:${missing:- none})" [ -z "$missing" ]
check "names: the six without a map role are 'not checked', a warning, in summary.not_checked" \
	test "$(json_get names.json "(r['summary']['not_checked'], sorted(f['path'].split('/')[-1] for f in r['files'] if not f['checked']), all([d['severity'] for d in f['findings'] if d['check'] == 'unchecked'] == ['warning'] for f in r['files'] if not f['checked']))")" = \
	"(6, ['Body_tex_003.jpg', 'Collar.png', 'Hero_Dirt.png', 'Hero_Nose.png', 'abnormal.png', 'faceplate.png'], True)"
check "names: a part's name alone (id Tech 3's head.tga, Colobot's face02.png) is that part's diffuse map" \
	test "$(json_get names.json "[(f['path'].split('/')[-1], f['role'], f['material_role'], f['checked']) for f in r['files'] if f['path'].split('/')[-1] in ('head.tga', 'face02.png')]")" = "[('face02.png', 'diffuse', 'face', True), ('head.tga', 'diffuse', 'face', True)]"
check "names: faceplate.png keeps no material role, its words are in the message" \
	test "$(json_get names.json "[(f['material_role'], 'words of its name: faceplate' in f['findings'][-1]['message']) for f in r['files'] if f['path'].endswith('faceplate.png')]")" = "[(None, True)]"
check "names: a run with checked files exits by its findings (0 or 1), not 3" sh -c "[ $rc -le 1 ] && [ ! -s stderr.txt ]"

# ---- not checked: every format says so, and nothing checked is exit 1 ----------
"$L" check names/Hero_Dirt.png names/Body_tex_003.jpg >out.txt 2>stderr.txt
rc=$?
check "unchecked only: exit 1" [ "$rc" = 1 ]
check "unchecked only: one warning per file, and 'N not checked' in the summary" \
	sh -c "[ \$(grep -c ': warning: unchecked: not checked: no map role' out.txt) = 2 ] && grep -q '^lightable check: 2 files, 0 errors, 2 warnings, 2 not checked' out.txt"
"$L" check --format junit names/Hero_Dirt.png names/Hero_D.png >out.xml 2>/dev/null
check "unchecked: JUnit marks the file skipped, with the reason" \
	test "$(python3 -c "
import sys, xml.dom.minidom as m
d = m.parse(sys.argv[1]); s = d.getElementsByTagName('skipped')
print(len(s), d.getElementsByTagName('testsuite')[0].getAttribute('skipped'), s[0].getAttribute('message')[:12])" out.xml 2>/dev/null)" = "1 1 not checked:"
map names/Hero_D.png
"$L" check --html report.html names/Hero_Dirt.png names/Hero_D.png >/dev/null 2>&1
check "unchecked: the HTML page says 'not checked', never 'passes', for it" \
	sh -c "grep -q 'pill skip\">not checked</span> <span class=\"path\">names/Hero_Dirt.png' report.html && grep -q '1 not checked' report.html"
printf '[rule strict]\nmatch = *.png\nunchecked.severity = error\n' >strict.rules
"$L" check --rules strict.rules names/Hero_Dirt.png names/Hero_D.png >out.txt 2>&1
rc=$?
check "unchecked.severity = error: the unchecked file is an error (exit 1)" \
	sh -c "[ $rc = 1 ] && grep -q '^names/Hero_Dirt.png: error: unchecked: .*\[rule strict, strict.rules:3\]' out.txt"
printf '[rule emissive]\nmatch = *_Dirt.*\nunchecked.severity = off\n' >off.rules
"$L" check --rules off.rules names/Hero_Dirt.png >out.txt 2>&1
check "unchecked.severity = off: a studio's deliberate exception passes (exit 0)" [ $? = 0 ]

# ---- folders and meshes: bad input is one line naming the file ------------------
mkdir empty && printf 'notes\n' >empty/README.txt
expect_error "a folder with no images" "no image files in folder 'empty'" "" -- check empty
one_line "a folder with no images"
expect_error "a folder with --no-recurse" "'names' is a folder (--no-recurse" "" -- check --no-recurse names
one_line "a folder with --no-recurse"

# two materials: A on the left half of the UV square, B on the right
cat >model.obj <<'EOF'
mtllib model.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 2 1 0
vt 0 0
vt 0.5 0
vt 0.5 1
vt 0 1
vt 1 0
vt 1 1
vn 0 0 1
usemtl A
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
usemtl B
f 2/2/1 5/5/1 6/6/1
f 2/2/1 6/6/1 3/3/1
EOF
printf 'newmtl A\nKd 1 1 1\nmap_Kd body_tex.png\nnewmtl B\nKd 1 1 1\nmap_Kd body_tex.png\nmap_Bump -bm 1 bumps.png\n' >model.mtl
# the left half bright, the right half too dark to light (sRGB 0.03)
oiiotool --pattern constant:color=0.5,0.45,0.4 64x64 3 --fill:color=0.03,0.03,0.03 32x64+32+0 -d uint8 -o body_tex.png 2>/dev/null
map bumps.png
"$L" check --format json model.obj >mesh.json 2>stderr.txt
check "mesh: the MTL gives its maps roles (map_Kd diffuse, map_Bump normal), whatever their names" \
	test "$(json_get mesh.json "[(f['path'], f['role'], f['asset'], f['checked']) for f in r['files']]")" = \
	"[('body_tex.png', 'diffuse', 'model.obj', True), ('bumps.png', 'normal', 'model.obj', True)]"
check "mesh: the diffuse map is checked over both materials' UVs (coverage 1, half of it dark)" \
	test "$(json_get mesh.json "(float(r['files'][0]['measurements']['coverage']), float(r['files'][0]['measurements']['dark_fraction']))")" = "(1.0, 0.5)"
mkdir nomtl && cp model.obj nomtl/
expect_error "a mesh whose MTL is missing" "cannot open the MTL file 'nomtl/model.mtl' that 'nomtl/model.obj' names" "" -- check nomtl/model.obj
one_line "a mesh whose MTL is missing"
mkdir notex && cp model.obj model.mtl notex/
expect_error "an MTL naming a missing texture" "notex/model.mtl:3: cannot open diffuse map 'notex/body_tex.png'" "" -- check notex/model.obj
check "an MTL naming a missing texture: one line per map, each naming the MTL line" \
	sh -c "[ \$(grep -c .  stderr.txt) = 2 ] && grep -q 'notex/model.mtl:7: cannot open normal map' stderr.txt"

# a folder checks as its owner keeps it: an OBJ's MTL and an .asset give roles and
# UVs to the maps they name; the images none names are listed by their names
mkdir -p char/mesh char/tex char/plain && cp model.obj char/mesh/ && cp body_tex.png bumps.png char/tex/
sed 's|map_Kd |map_Kd ../tex/|; s|-bm 1 |-bm 1 ../tex/|' model.mtl >char/mesh/model.mtl
map char/tex/Extra_D.png
map char/tex/notes.png
grep -v mtllib model.obj >char/plain/collision.obj	# a mesh without maps: just a mesh
"$L" check --format json char >char.json 2>stderr.txt
check "folder: its OBJ's MTL gives roles and UVs, each map once; the others by name; a mesh without MTL left out" \
	test "$(json_get char.json "[(f['path'], f['role'], f['asset'], f['checked']) for f in r['files']]")" = \
	"[('char/tex/body_tex.png', 'diffuse', 'char/mesh/model.obj', True), ('char/tex/bumps.png', 'normal', 'char/mesh/model.obj', True), ('char/tex/Extra_D.png', 'diffuse', None, True), ('char/tex/notes.png', None, None, False)]"
check "folder: the MTL's diffuse is checked over the mesh's UVs (half of it dark, as 'check model.obj')" \
	test "$(json_get char.json "(float(r['files'][0]['measurements']['coverage']), float(r['files'][0]['measurements']['dark_fraction']))")" = "(1.0, 0.5)"
printf '[asset]\nmesh = mesh/model.obj\n[material A]\nrole = skin\ndiffuse = tex/body_tex.png\n' >char/hero.asset
"$L" check --format json char >char2.json 2>stderr.txt
check "folder: an .asset first; the OBJ it uses is not read again through its MTL" \
	test "$(json_get char2.json "[(f['path'], f['role'], f['asset']) for f in r['files']]")" = \
	"[('char/tex/body_tex.png', 'diffuse', 'char/hero.asset'), ('char/tex/Extra_D.png', 'diffuse', None), ('char/tex/bumps.png', None, None), ('char/tex/notes.png', None, None)]"
rm char/hero.asset && rm char/mesh/model.mtl
expect_error "folder: an OBJ whose MTL is missing is an error naming both" "cannot open the MTL file 'char/mesh/model.mtl' that 'char/mesh/model.obj' names" "" -- check --format json char
check "folder: ... and the folder's images are still checked" grep -q "Extra_D.png" stdout.txt

# --mesh with --material: only that material's faces
cp body_tex.png body_D.png
"$L" check --format json --mesh model.obj --material A body_D.png >a.json 2>/dev/null
"$L" check --format json --mesh model.obj --material B body_D.png >b.json 2>/dev/null
"$L" check -v --mesh model.obj body_D.png >ab.txt 2>/dev/null
# coverage is conservative (the UV raster counts every texel an edge touches):
# A covers 33 of the 64 columns, one of them dark; B the 32 dark ones
check "--material A: half the map counts, none of it dark but the shared column; B: all of it dark" \
	test "$(json_get a.json "(r['files'][0]['measurements']['coverage'], round(r['files'][0]['measurements']['dark_fraction'], 4))") $(json_get b.json "float(r['files'][0]['measurements']['dark_fraction'])")" = "(0.515625, 0.0303) 1.0"
check "--mesh of two materials without --material says their UVs are mixed" \
	grep -q "info: mesh: coverage, AO and pairing use the UVs of all 2 materials of 'model.obj' (A, B); --material NAME keeps one" ab.txt
expect_error "--material the mesh lacks" "--material 'Skin': mesh 'model.obj' has no such material (its materials: A, B)" "" -- check --mesh model.obj --material Skin body_tex.png
one_line "--material the mesh lacks"

# ---- lightable info ----------------------------------------------------------
"$L" info model.obj >info.txt 2>&1
check "info: materials with their triangles and UV coverage" \
	sh -c "grep -q '^  material A: 2 triangles, covers 50.0% of the UV square' info.txt && grep -q '^  material B: 2 triangles, covers 50.0% of the UV square' info.txt"
check "info: the maps the MTL names" grep -q "^    normal map 'bumps.png'" info.txt
check "info: no overlap where there is none" grep -q '^  no UVs overlap' info.txt
# a third material over A's left quarter, and B mirrored over itself
sed 's/^mtllib.*/mtllib three.mtl/' model.obj >three.obj
printf 'vt 0.25 0\nvt 0.25 1\nusemtl C\nf 1/1/1 2/7/1 3/8/1\nf 1/1/1 3/8/1 4/4/1\nusemtl B\nf 2/5/1 5/2/1 6/3/1\n' >>three.obj
printf 'newmtl A\nmap_Kd a.png\nnewmtl B\nmap_Kd a.png\nnewmtl C\nmap_Kd c.png\n' >three.mtl
"$L" info --format json --res 64 three.obj >info.json 2>&1
# on 64 x 64: C is A's left half (32 x 32 of its 32 x 64... u 0-0.25: 16 x 64 = 1024
# texels); the mirrored triangle is half of B's 32 x 64 = 1024 texels
check "info --format json: every overlapping pair with its texels (A-C, B over itself)" \
	test "$(json_get info.json "sorted((o['a'], o['b'], o['texels'], o['share_a_map']) for o in r['overlaps'])")" = \
	"[('A', 'C', 1024, False), ('B', 'B', 1024, True)]"

# ---- packed maps and metal -----------------------------------------------------
oiiotool --pattern constant:color=0.5,0.45,0.4 64x64 3 --fill:color=0.03,0.03,0.03 32x64+0+0 -d uint8 -o col.png 2>/dev/null
oiiotool --pattern constant:color=0 64x64 1 --fill:color=1 32x64+0+0 -d uint8 -o all_metal.png 2>/dev/null
oiiotool --pattern constant:color=0 64x64 1 --fill:color=1 32x32+0+0 -d uint8 -o half_metal.png 2>/dev/null
# metalness in G (orm.channels = ao metallic roughness): the dark half's top is metal
oiiotool --pattern constant:color=1,0,0.5 64x64 3 --fill:color=1,1,0.5 32x32+0+0 -d uint8 -o packed.png 2>/dev/null
oiiotool --pattern constant:color=1,0.5 64x64 2 -d uint8 -o two_ch.png 2>/dev/null
printf '[material m]\ndiffuse = col.png\nmetallic = all_metal.png\n' >metal.asset
printf '[material m]\ndiffuse = col.png\nmetallic = half_metal.png\n' >dielectric.asset
printf '[material m]\ndiffuse = col.png\norm = packed.png\norm.channels = ao metallic roughness\n' >packed.asset
"$L" check --format json metal.asset dielectric.asset packed.asset >metal.json 2>/dev/null
check "metal: dark texels that are all metal are no darkness finding (half the texels metal)" \
	test "$(json_get metal.json "(r['files'][0]['measurements']['metal_fraction'], float(r['files'][0]['measurements']['dark_fraction']), [d['check'] for d in r['files'][0]['findings'] if d['check'] == 'darkness'])")" = "(0.5, 0.0, [])"
check "metal: a dark dielectric region is still an error (a third of the dielectric texels)" \
	test "$(json_get metal.json "(r['files'][2]['measurements']['metal_fraction'], round(r['files'][2]['measurements']['dark_fraction'], 3), [d['severity'] for d in r['files'][2]['findings'] if d['check'] == 'darkness'])")" = "(0.25, 0.333, ['error'])"
check "packed: orm.channels puts metalness in G, read as data (raw), never decoded" \
	test "$(json_get metal.json "(r['files'][4]['measurements']['metal_source'], r['files'][4]['measurements']['metal_fraction'], r['files'][5]['role'], r['files'][5]['colorspace'])")" = "('asset orm map (G)', 0.25, 'orm', 'raw')"
printf '[material m]\ndiffuse = col.png\norm = two_ch.png\n' >twoch.asset
expect_error "a packed map with fewer channels than its packing" "'two_ch.png': a packed orm map needs 3 channels (ao roughness metallic, the default packing), the file has 2" "" -- check twoch.asset
one_line "a packed map with fewer channels than its packing"
printf '[material m]\ndiffuse = col.png\norm = packed.png\norm.channels = ao roughness metallic ao\n' >badpack.asset
expect_error "orm.channels naming a role twice" "badpack.asset:4: orm.channels = ao roughness metallic ao: 'ao' is given twice" "" -- check badpack.asset

# ---- hygiene knows file contents ---------------------------------------------------
map real_jpeg.jpg 0.5,0.45,0.4
cp real_jpeg.jpg renamed_D.png
"$L" check renamed_D.png >out.txt 2>&1
check "a JPEG named .png: a hygiene warning naming both formats" \
	grep -q "^renamed_D.png: warning: hygiene.format: the file holds JPEG data but is named '.png' (a PNG extension)" out.txt

# ---- the docs' own examples ---------------------------------------------------------
# docs/rules.md's first example rule file, as printed there
sed -n '/^```ini$/,/^```$/p' "$LIGHTABLE_ROOT/docs/rules.md" | sed -n '2,/^```$/p' | sed '$d' >docs_example.rules
"$L" check --rules docs_example.rules names/Map-COL.jpg names/Hero_BaseColor.png >out.txt 2>stderr.txt
rc=$?
check "docs/rules.md's example loads and layers over the defaults (exit $rc)" \
	sh -c "[ $rc -le 1 ] && [ ! -s stderr.txt ] && grep -q \"rules '.*' + 'docs_example.rules'\" out.txt"
"$L" check --no-default-rules --rules docs_example.rules names/T_Hero_N.tga names/Hero_D.png >out.txt 2>&1
rc=$?
check "--no-default-rules: only the example's rules: its _D is diffuse, _N (not in it) is not checked (a warning: exit 0)" \
	sh -c "[ $rc = 0 ] && grep -q '^names/T_Hero_N.tga: warning: unchecked' out.txt && grep -q '1 not checked (rules .docs_example.rules.)' out.txt"

# ---- the real assets, under the names they ship with ------------------------------
require_data "$DATA/lee-perry-smith-head/original/Map-COL.jpg" "$DATA/openarena-sergei/obj/sergei.obj" \
	"$DATA/water-bottle/original/glTF/PF_WaterBottle_MR_baseColor.png" \
	"$DATA/sheen-cloth/original/technicalFabricSmall_orm_256.png"
mkdir shipped
for d in lee-perry-smith-head/original openarena-sergei/original water-bottle/original/glTF sheen-cloth/original; do
	for f in "$DATA/$d"/*.png "$DATA/$d"/*.jpg "$DATA/$d"/*.tga; do
		[ -e "$f" ] && cp "$f" shipped/
	done
done
"$L" check --format json --max-pixels 16777216 shipped >shipped.json 2>stderr.txt
check "real data: every file is checked with a role, or reported not checked; none silently passes" \
	test "$(json_get shipped.json "all((f['checked'] and f['role']) or (not f['checked'] and [d for d in f['findings'] if d['check'] == 'unchecked']) or f['error'] for f in r['files']) and len(r['files']) == 15")" = True
check "real data: the roles their names give" \
	test "$(json_get shipped.json "' '.join(f['path'].split('/')[-1] + ':' + str(f['role']) for f in r['files'] if f['role'])")" = \
	"Infinite-Level_02_Tangent_SmoothUV.jpg:normal Map-COL.jpg:diffuse Map-SPEC.jpg:specular PF_WaterBottle_MR_baseColor.png:diffuse PF_WaterBottle_MR_normal.png:normal PF_WaterBottle_MR_occlusionRoughnessMetallic.png:orm face.tga:diffuse hairs.tga:diffuse skin.tga:diffuse technicalFabricSmall_basecolor_256.png:diffuse technicalFabricSmall_normal_256.png:normal technicalFabricSmall_orm_256.png:orm"
check "real data: the three no name gives a map role are reported not checked" \
	test "$(json_get shipped.json "(r['summary']['not_checked'], sorted(f['path'].split('/')[-1] for f in r['files'] if not f['checked']))")" = \
	"(3, ['Infinite-Level_02_Disp_NoSmoothUV-4096.jpg', 'PF_WaterBottle_MR_emissive.png', 'technicalFabricSmall_sheen_256.png'])"
"$L" check --format json "$DATA/openarena-sergei/obj/sergei.obj" >sergei.json 2>/dev/null
check "real data: sergei.obj's MTL makes its TGAs diffuse maps, checked over its UVs (coverage < 1)" \
	test "$(json_get sergei.json "[(f['path'].split('/')[-1], f['role'], f['material'], f['measurements']['coverage'] < 0.8) for f in r['files']]")" = \
	"[('skin.tga', 'diffuse', 'skin', True), ('face.tga', 'diffuse', 'face', True), ('hairs.tga', 'diffuse', 'hairs', True)]"
"$L" check --format json "$DATA/openarena-sergei" >sergei_folder.json 2>/dev/null
check "real data: the sergei folder as it ships: obj/sergei.obj's MTL makes original/*.tga diffuse maps of their materials; the PNG copies are diffuse maps by their names alone, with no material; check_render.png is not checked" \
	test "$(json_get sergei_folder.json "[(f['path'].split('openarena-sergei/')[-1], f['role'], f['material']) for f in r['files']]")" = \
	"[('original/skin.tga', 'diffuse', 'skin'), ('original/face.tga', 'diffuse', 'face'), ('original/hairs.tga', 'diffuse', 'hairs'), ('check_render.png', None, None), ('textures_png/face.png', 'diffuse', None), ('textures_png/hairs.png', 'diffuse', None), ('textures_png/skin.png', 'diffuse', None)]"
B=$DATA/water-bottle
printf '[asset]\nmesh = %s\n[material M_WaterBottle_MR]\ndiffuse = %s\norm = %s\n' "$B/obj/WaterBottle.obj" \
	"$B/original/glTF/PF_WaterBottle_MR_baseColor.png" "$B/original/glTF/PF_WaterBottle_MR_occlusionRoughnessMetallic.png" >bottle.asset
"$L" check --format json bottle.asset >bottle.json 2>/dev/null
# measured: 60.7% of the covered texels are metal (the bottle), and the black
# plastic cap is still a darkness error; k measured against the ORM's red
check "real data: the bottle's ORM gives metalness (B) and AO (R); its black cap is still dark dielectric" \
	test "$(json_get bottle.json "(lambda m: (0.55 < m['metal_fraction'] < 0.66, m['metal_source'], m['baked_ao_source'], [d['severity'] for d in r['files'][0]['findings'] if d['check'] == 'darkness']))(r['files'][0]['measurements'])")" = \
	"(True, 'asset orm map (B)', 'asset orm map (R)', ['error'])"

finish
