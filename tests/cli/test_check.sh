#!/bin/sh
# test_check.sh - 'lightable check' end to end: first on generated maps
# (hygiene, pairing by content, bad input; these run without the real
# data), then on the real maps of ../shared/data: a clean scan passes, maps made unlightable, blurry, with AO
# multiplied in, or with broken normals are flagged with their numbers; the
# JSON and JUnit reports parse; bad input gives one-line errors naming the
# file while the other files are still checked; a made-up cast with Chloe's
# and Drake's problems is called out side by side.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"
L=$LIGHTABLE
LPS=$DATA/lee-perry-smith-head
COL=$LPS/original/Map-COL.jpg
NRM=$LPS/original/Infinite-Level_02_Tangent_SmoothUV.jpg
OBJ=$LPS/obj/LeePerrySmith.obj
export OMP_NUM_THREADS=2

# one_line WHAT: the last expect_error printed exactly one line on stderr
one_line() { check "$1: exactly one line on stderr" test "$(grep -c . stderr.txt)" = 1; }

# json_get FILE EXPR: prints a Python expression over the parsed report 'r'
json_get() {
	python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"
}

# ---- hygiene -------------------------------------------------------------
oiiotool --pattern constant:color=0.5,0.5,0.5 64x64 3 --fill:color=0,0,0 8x8+4+4 --powc -1 \
	-d float -o inf_col.exr 2>/dev/null	# 1/0: an 8x8 block of Inf
oiiotool --pattern constant:color=0.5,0.5,0.5 100x60 3 -o odd_col.png 2>/dev/null
"$L" check --format json inf_col.exr odd_col.png >hygiene.json 2>err.txt
rc=$?
check "hygiene: Inf texels are an error (exit 1)" [ "$rc" = 1 ]
check "hygiene: 64 Inf texels, boxed at x 4-11, y 4-11" \
	test "$(json_get hygiene.json "[(d['value'], d['region']) for d in r['files'][0]['findings'] if d['check'] == 'hygiene.nonfinite']")" = "[(64, {'x0': 4, 'y0': 4, 'x1': 11, 'y1': 11})]"
check "hygiene: 100x60 is a power-of-two warning naming its rule" \
	test "$(json_get hygiene.json "[(d['severity'], d['rule'].split(',')[0]) for d in r['files'][1]['findings'] if d['check'] == 'hygiene.power_of_two']")" = "[('warning', 'rule maps')]"

# ---- detail under the 8-bit rounding noise (issue 9.1) ------------------
# a face map that is a gradient of 8 code values enlarged 4x: what lies
# above its source's Nyquist is the rounding alone, read as sharp before
# (no sharpness finding at all); now neither a pass nor a failure
oiiotool --pattern fill:top=0.39,0.39,0.39:bottom=0.42,0.42,0.42 64x64 3 \
	--resize:filter=triangle 256x256 -d uint8 -o sky_face_diffuse.png 2>/dev/null
"$L" check --format json sky_face_diffuse.png >sky.json 2>err.txt
check "rounding noise: a smooth enlarged face map is not measured, an info finding" \
	test "$(json_get sky.json "[(d['severity'], d['message']) for d in r['files'][0]['findings'] if d['check'] == 'sharpness']")" = "[('info', 'effective resolution not measured: no detail above the 8-bit rounding noise')]"
check "rounding noise: its effective_resolution is null" \
	test "$(json_get sky.json "r['files'][0]['measurements']['effective_resolution']")" = None
# the same with an alpha channel that cuts its left quarter out (a map with
# alpha is decoded through floats; its floor comes from its opaque bytes):
# before, no floor, and the cut read u 0.33, a soft-map error
oiiotool --pattern fill:top=0.39,0.39,0.39:bottom=0.42,0.42,0.42 64x64 3 --resize:filter=triangle 256x256 \
	--pattern constant:color=0 256x256 1 --fill:color=1 192x256+64+0 --chappend -d uint8 \
	-o sky_cut_face_diffuse.png 2>/dev/null
"$L" check --format json sky_cut_face_diffuse.png >sky_cut.json 2>err.txt
check "rounding noise: with alpha too, the smooth face map is not measured (75% of its texels counted)" \
	test "$(json_get sky_cut.json "(r['files'][0]['measurements']['coverage'], [(d['severity'], d['message']) for d in r['files'][0]['findings'] if d['check'] == 'sharpness'])")" = "(0.75, [('info', 'effective resolution not measured: no detail above the 8-bit rounding noise')])"
check "rounding noise: the finding is marked not_measured and counted in the summary" \
	test "$(json_get sky.json "([d['not_measured'] for d in r['files'][0]['findings'] if d['check'] == 'sharpness'], r['summary']['not_measured'])")" = "([True], 2)"
# with an AO map of spread the baked AO is measured: sharpness is the one
# check not measured, and the default report says so (line and count)
oiiotool --pattern fill:left=0.3:right=1 256x256 1 -d uint8 -o sky_ao.png 2>/dev/null
"$L" check --ao sky_ao.png sky_face_diffuse.png >sky.txt 2>err.txt
rc=$?
check "not measured: exit 0 (not an error)" [ "$rc" = 0 ]
check "not measured: the default summary line counts it" \
	grep -q '^lightable check: 1 file, 0 errors, 0 warnings, 1 not measured (rules' sky.txt
check "not measured: the default report prints its line" \
	grep -qx 'sky_face_diffuse.png: info: sharpness: effective resolution not measured: no detail above the 8-bit rounding noise' sky.txt
"$L" check --format json --ao sky_ao.png sky_face_diffuse.png >sky_ao.json 2>err.txt
check "not measured: json summary.not_measured is 1" \
	test "$(json_get sky_ao.json "r['summary']['not_measured']")" = 1
"$L" check --format junit --ao sky_ao.png sky_face_diffuse.png >sky.xml 2>err.txt
check "not measured: junit has the not_measured property, the line in system-out, no skipped" \
	test "$(python3 -c "
import sys, xml.dom.minidom as m
d = m.parse(sys.argv[1])
p = [e.getAttribute('value') for e in d.getElementsByTagName('property') if e.getAttribute('name') == 'not_measured']
o = ''.join(n.data for e in d.getElementsByTagName('system-out') for n in e.childNodes)
print(p, 'sharpness: effective resolution not measured' in o, len(d.getElementsByTagName('skipped')))" sky.xml)" = "['1'] True 0"
"$L" check --html sky.html --ao sky_ao.png sky_face_diffuse.png >/dev/null 2>err.txt
check "not measured: the html verdict names the count" \
	grep -q 'all files pass what could be measured: 1 file, 0 errors, 0 warnings, 1 not measured' sky.html
check "not measured: the html file status is not a bare 'passes'" \
	sh -c "grep -q '>passes, 1 not measured<' sky.html && ! grep -q '>passes<' sky.html"
# a diffuse map whose checks all measure: no count
oiiotool --pattern noise:type=uniform:min=0.3:max=0.6:seed=3 128x128 3 -d uint8 -o plain_col.png 2>/dev/null
oiiotool --pattern fill:top=0.3:bottom=1 128x128 1 -d uint8 -o plain_ao.png 2>/dev/null
"$L" check --ao plain_ao.png plain_col.png >plain.txt 2>err.txt
check "not measured: a map with everything measured prints no such count" \
	grep -qx "lightable check: 1 file, 0 errors, 0 warnings (rules .*)" plain.txt
# three diffuse maps with no mesh and no AO map share one reason: one line,
# with their count, at the default verbosity; -v names each file
cp plain_col.png plain2_col.png && cp plain_col.png plain3_col.png
"$L" check plain_col.png plain2_col.png plain3_col.png >three.txt 2>err.txt
"$L" check -v plain_col.png plain2_col.png plain3_col.png >three_v.txt 2>err.txt
check "not measured: a reason many files share prints once, with their count" \
	sh -c "[ \$(grep -c 'baked_ao' three.txt) = 1 ] && grep -qx '3 files: info: baked_ao: not measured: no AO map and no mesh (give --ao FILE, --mesh FILE or an .asset) (-v names them)' three.txt && grep -q ', 3 not measured (rules' three.txt"
check "not measured: -v names each file" \
	sh -c "[ \$(grep -c '_col.png: info: baked_ao: not measured' three_v.txt) = 3 ] && ! grep -q 'files: info' three_v.txt"

# ---- one axis under the rounding noise does not hide the other ----------
# a face map soft along u (a random profile blurred by a Gaussian of sigma
# 2 texels, which reads about 0.4 to 0.6 / sigma = 0.2 to 0.3, under the
# face limit 0.65) and constant along v (every row alike: nothing above
# the rounding noise along v); before, the whole map was not measured
python3 - <<'EOF'
import math, random
w = h = 256
rng = random.Random(1)
crisp = [rng.random() for _ in range(w)]
k = [math.exp(-t * t / 8.0) for t in range(-8, 9)]
soft = [sum(k[i] * crisp[(x + i - 8) % w] for i in range(17)) / sum(k) for x in range(w)]
row = bytes(int(round(255 * (0.25 + 0.5 * v))) for v in soft for _ in range(3))
open('softu.ppm', 'wb').write(b'P6\n%d %d\n255\n' % (w, h) + row * h)
EOF
oiiotool softu.ppm -o softu_face_diffuse.png 2>/dev/null
"$L" check --format json softu_face_diffuse.png >softu.json 2>err.txt
check "one axis: a map soft along u, flat along v is flagged sharpness, saying v not measured" \
	test "$(json_get softu.json "[(d['severity'], 'u 0.' in d['message'] and ', v not measured)' in d['message']) for d in r['files'][0]['findings'] if d['check'] == 'sharpness' and not d['not_measured']]")" = "[('error', True)]"
check "one axis: effective_resolution_uv is [u, null], u in 0.2..0.35, effective_resolution is u's" \
	test "$(json_get softu.json "(lambda m: (0.2 < m['effective_resolution_uv'][0] < 0.35, m['effective_resolution_uv'][1], m['effective_resolution'] == m['effective_resolution_uv'][0]))(r['files'][0]['measurements'])")" = "(True, None, True)"
check "one axis: a not-measured finding names the axis" \
	test "$(json_get softu.json "[d['message'].split(':')[0] for d in r['files'][0]['findings'] if d['check'] == 'sharpness' and d['not_measured']]")" = "['effective resolution not measured along v']"
"$L" check -vv softu_face_diffuse.png >softu.txt 2>err.txt
check "one axis: the -vv measured line says 'u 0.xx, v not measured'" \
	grep -q '^softu_face_diffuse.png: info: measured: .*; effective resolution 0\.[0-9]* (u 0\.[0-9]*, v not measured)' softu.txt

# ---- an --html page that cannot be written fails before the run ----------
"$L" check --html nodir/report.html plain_col.png >early.txt 2>early_err.txt
rc=$?
check "html: a folder that does not exist is status 4, before any map is checked (no report printed)" \
	sh -c "[ $rc = 4 ] && [ ! -s early.txt ] && grep -qx \"lightable: error: cannot write 'nodir/report.html': No such file or directory\" early_err.txt"

# ---- pairing without a mesh: where each map holds content ----------------
# a rules directory: the defaults plus a later file that turns the check on
mkdir rules.d
cp "$LIGHTABLE_ROOT/rules/default.rules" rules.d/
printf '[rule coverage]\nrole = diffuse\npairing.min_coverage_agreement = 0.9\n' >rules.d/50-coverage.rules
oiiotool --pattern constant:color=0,0,0 128x128 3 --fill:color=0.6,0.5,0.4 64x64+16+16 -o island_col.png 2>/dev/null
oiiotool --pattern constant:color=0 128x128 1 --fill:color=0.7 64x64+16+16 -o island_ao.png 2>/dev/null
oiiotool --pattern constant:color=0 128x128 1 --fill:color=0.7 64x64+48+48 -o moved_ao.png 2>/dev/null
"$L" check --rules rules.d --ao island_ao.png island_col.png >pair1.txt 2>&1
check "pairing: an AO map on the same islands passes" sh -c "! grep -q pairing pair1.txt"
"$L" check --rules rules.d --ao moved_ao.png island_col.png >pair2.txt 2>&1
check "pairing: an AO map on moved islands is flagged with its IoU" \
	grep -q "^island_col.png: warning: pairing.coverage: .* on 14.3% of their texels .*\[rule coverage, 50-coverage.rules:3\]" pair2.txt
oiiotool --pattern constant:color=0 128x64 1 --fill:color=0.7 64x32+16+16 -o wide_ao.png 2>/dev/null
"$L" check --rules rules.d --ao wide_ao.png island_col.png >pair3.txt 2>&1
check "pairing: an AO map of another aspect is flagged" grep -q "pairing.aspect: the AO map is 128x64, this map 128x128" pair3.txt

# ---- bad input that needs no real data ------------------------------------
# a PNG whose header claims 100000 x 100000 pixels (and holds 3 bytes)
python3 - <<'EOF'
import struct, zlib
def chunk(t, d):
    return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
ihdr = struct.pack('>IIBBBBB', 100000, 100000, 8, 2, 0, 0, 0)
open('huge_col.png', 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) +
    chunk(b'IDAT', zlib.compress(b'\0\0\0')) + chunk(b'IEND', b''))
EOF
expect_error "100000x100000 header refused by --max-pixels" "huge_col.png" "" -- check --max-pixels 16777216 huge_col.png odd_col.png
one_line "100000x100000 header refused by --max-pixels"
check "huge header: the message names the limit" grep -q '100000' stderr.txt
check "huge header: the other file is still reported" grep -q '^lightable check: 2 files' stdout.txt

printf '[rule diffuse]\nrole = diffuse\ndarkness.level 0.01\n' >syntax.rules
expect_error "rule file syntax error gives file:line" "syntax.rules:3:" "" -- check --rules syntax.rules odd_col.png
one_line "rule file syntax error gives file:line"
printf '[rule diffuse]\nrole = diffuse\ndarkness.lvl = 0.01\n' >typo.rules
expect_error "rule file unknown key gives file:line" "typo.rules:3: unknown key 'darkness.lvl'" "" -- check --rules typo.rules odd_col.png
one_line "rule file unknown key gives file:line"
# inih reads lines into a 200-byte buffer (INI_MAX_LINE); with its newline
# and the NUL a line keeps 197 characters (docs/rules.md): one of 197 is
# read, one of 198 refused, and the message states the limit it enforces
long197=$(printf 'match = %0189d' 0)
printf '[rule diffuse]\nrole = diffuse\n%s\n' "$long197" >long197.rules
"$L" check --rules long197.rules odd_col.png >/dev/null 2>err.txt
rc=$?
check "rule file: a line of 197 characters is read" sh -c "[ $rc -lt 2 ] && ! grep -q 'longer than' err.txt"
printf '[rule diffuse]\nrole = diffuse\n%s0\n' "$long197" >long198.rules
expect_error "rule file: a line of 198 characters is refused" "long198.rules:3: line longer than 197 characters" "" -- check --rules long198.rules odd_col.png
one_line "rule file: a line of 198 characters"
expect_error "unknown --colorspace" "no-such-space" "" -- check --colorspace no-such-space odd_col.png
one_line "unknown --colorspace"
expect_error "a path that is not there (no image extension) is an error, not unchecked" "cannot open 'textures_typo'" "" -- check textures_typo
one_line "a path that is not there"

# ---- the real maps of ../shared/data (skipped without them) ------------------
require_data "$COL" "$NRM" "$OBJ"

# ---- a clean map passes; a darkened copy is unlightable ------------------
"$L" check "$COL" >out.txt 2>err.txt
rc=$?
check "Map-COL.jpg passes (exit 0)" [ "$rc" = 0 ]
check "summary line counts 1 file, 0 errors" grep -q '^lightable check: 1 file, 0 errors' out.txt

# 8-bit values x0.15: linear ~0.36 becomes ~0.009, below the talk's 0.0126
oiiotool "$COL" --mulc 0.15 -o dark_col.png 2>/dev/null
"$L" check dark_col.png "$COL" >out.txt 2>err.txt
rc=$?
check "darkened map: exit 1" [ "$rc" = 1 ]
check "darkened map: 'file: error: darkness:' with the fraction and the limit" \
	grep -q '^dark_col.png: error: darkness: [0-9.]*% of texels are below linear 0.0126 (limit 5.0%)' out.txt
check "darkened map: the finding says which rule" grep -q 'darkness.*\[rule diffuse, default.rules:[0-9]*\]' out.txt
check "the clean map in the same run has no finding" sh -c "! grep -q 'Map-COL.jpg: error' out.txt"

# ---- JSON ---------------------------------------------------------------
"$L" check --format json dark_col.png "$COL" >report.json 2>err.txt
check "json: parses" python3 -m json.tool report.json >/dev/null
check "json: files[] with path, role, measurements, findings" \
	test "$(json_get report.json "' '.join(f['path'] + ':' + f['role'] for f in r['files'])")" = "dark_col.png:diffuse $COL:diffuse"
check "json: linear percentiles p1 <= p5 <= p50 <= p95 <= p99" \
	test "$(json_get report.json "all(0 < p['p1'] <= p['p5'] <= p['p50'] <= p['p95'] <= p['p99'] < 1 for p in (f['measurements']['linear_percentiles'] for f in r['files']))")" = True
check "json: Map-COL median is that of a bright scan (0.30..0.45)" \
	test "$(json_get report.json "0.30 < r['files'][1]['measurements']['linear_percentiles']['p50'] < 0.45")" = True
check "json: the darkened map is mostly below the level, the scan not at all" \
	test "$(json_get report.json "r['files'][0]['measurements']['dark_fraction'] > 0.9 and r['files'][1]['measurements']['dark_fraction'] < 0.001")" = True
check "json: baked_ao_k and effective_resolution are null when not measured" \
	test "$(json_get report.json "[r['files'][1]['measurements'][k] for k in ('baked_ao_k', 'effective_resolution')]")" = "[None, None]"
check "json: the darkness finding carries value, threshold, severity" \
	test "$(json_get report.json "[(d['check'], d['severity'], d['threshold'], d['value'] > 0.9) for d in r['files'][0]['findings'] if d['check'] == 'darkness']")" = "[('darkness', 'error', 0.05, True)]"
check "json: summary counts the error" test "$(json_get report.json "r['summary']['errors']")" = 1

# the report does not depend on the thread count
"$L" check --format json --threads 1 dark_col.png "$COL" >report1.json 2>/dev/null
check "json: --threads 1 and 2 give the same report" cmp -s report.json report1.json

# ---- JUnit --------------------------------------------------------------
"$L" check --format junit dark_col.png "$COL" >report.xml 2>err.txt
check "junit: well-formed XML, one testcase per file, one failure" \
	test "$(python3 -c "
import sys, xml.dom.minidom as m
d = m.parse(sys.argv[1])
print(len(d.getElementsByTagName('testcase')), len(d.getElementsByTagName('failure')),
      d.getElementsByTagName('failure')[0].getAttribute('type'))" report.xml)" = "2 1 darkness"

# ---- bad input: one line naming the file, exit >= 2, others still checked --
head -c 20000 "$COL" >trunc_col.jpg
expect_error "truncated image" "trunc_col.jpg" "" -- check trunc_col.jpg "$COL"
one_line "truncated image"
check "truncated image: the other file is still reported" grep -q '^lightable check: 2 files, 0 errors, 0 warnings, 1 not measured, 1 could not be checked' stdout.txt

cat >badspace.asset <<EOF
[asset]
name = badspace
[material head]
role = face
diffuse = $COL
diffuse.colorspace = NoSuchSpace
normal = $NRM
EOF
expect_error "unknown colour space name in an asset" "NoSuchSpace" "" -- check badspace.asset
one_line "unknown colour space name in an asset"
check "unknown colour space: names the map and the asset line" grep -q "Map-COL.jpg.*badspace.asset:6" stderr.txt
check "unknown colour space: the normal map is still checked" grep -q '^lightable check: 2 files, 0 errors, 0 warnings, 1 could not be checked' stdout.txt

oiiotool "$NRM" --ch R -o grey_normal.png 2>/dev/null
expect_error "normal map with one channel" "grey_normal.png" "" -- check grey_normal.png "$COL"
one_line "normal map with one channel"
check "one-channel normal map: says what it needs" grep -q 'needs 3 channels, the file has 1' stderr.txt


cat >missing.asset <<EOF
[asset]
name = missing
[material head]
role = face
diffuse = no_such_col.png
normal = $NRM
EOF
expect_error "missing map in an asset" "missing.asset:5: cannot open diffuse map 'no_such_col.png'" "" -- check missing.asset
one_line "missing map in an asset"
check "missing map: the normal map is still checked" grep -q '^lightable check: 2 files, 0 errors, 0 warnings, 1 could not be checked' stdout.txt

cat >badmat.asset <<EOF
[asset]
mesh = $OBJ
[material Skin]
role = face
diffuse = $COL
EOF
expect_error "a material the mesh lacks" "badmat.asset:3: material 'Skin' is not in mesh" "" -- check badmat.asset
one_line "a material the mesh lacks"
check "a material the mesh lacks: its map is still checked (without the mesh)" \
	grep -q '^lightable check: 2 files, 0 errors, 0 warnings, 1 not measured, 1 could not be checked' stdout.txt

# ---- normal maps ----------------------------------------------------------
# blue 0 decodes to z = -1: every texel points into the surface; blue 0.5
# decodes to z = 0 with small x, y: vectors far shorter than 1
oiiotool "$NRM" --resize 256x256 --ch R,G,B=0 -o flat_normal.png 2>/dev/null
oiiotool "$NRM" --resize 256x256 --ch R,G,B=0.5 -o short_normal.png 2>/dev/null
"$L" check --format json flat_normal.png short_normal.png "$NRM" >normal.json 2>err.txt
rc=$?
check "broken normal maps: exit 1" [ "$rc" = 1 ]
check "normal map with negative blue: normal_map.blue is an error" \
	test "$(json_get normal.json "[d['check'] for d in r['files'][0]['findings'] if d['severity'] == 'error']")" = "['normal_map.blue']"
check "normal map of short vectors: normal_map.length is an error" \
	test "$(json_get normal.json "[d['check'] for d in r['files'][1]['findings'] if d['severity'] == 'error']")" = "['normal_map.length']"
check "the real tangent map decodes to unit length (mean 0.97..1.01), under 0.01% negative blue, no error" \
	test "$(json_get normal.json "(lambda f: 0.97 < f['measurements']['normal_mean_length'] < 1.01 and f['measurements']['normal_negative_blue_fraction'] < 1e-4 and not [d for d in f['findings'] if d['severity'] == 'error'])(r['files'][2])")" = True

# ---- --staged: the index, not the working tree ------------------------------
mkdir repo
(
	cd repo && git init -q && git config user.email t@example.com && git config user.name t &&
	cp ../dark_col.png hero_col.png && cp "$COL" good_col.jpg && echo notes >README.md &&
	git add hero_col.png good_col.jpg README.md && cp "$COL" hero_col.png
) >/dev/null 2>&1
(cd repo && "$L" check --staged) >staged.txt 2>&1
rc=$?
check "--staged: the staged dark map is refused though the working copy is fixed" \
	sh -c "[ $rc = 1 ] && grep -q '^hero_col.png: error: darkness' staged.txt"
check "--staged: only the files the rules select (no README)" grep -q '^lightable check: 2 files' staged.txt
(cd repo && git add hero_col.png && "$L" check --staged) >staged.txt 2>&1
check "--staged: accepted once the fix is staged" [ $? = 0 ]
# a staged asset whose map is committed (not staged) reads it from the work tree
(
	cd repo && git commit -q -m maps && mkdir chars &&
	printf '[material m]\nrole = face\ndiffuse = ../good_col.jpg\nnormal = no_nrm.png\n' >chars/head.asset &&
	git add chars/head.asset
) >/dev/null 2>&1
(cd repo/chars && "$L" check --staged) >staged.txt 2>stderr.txt
rc=$?
check "--staged asset: the committed map is checked, the missing one named as the asset names it" \
	sh -c "[ $rc = 3 ] && grep -q '^lightable check: 2 files, 0 errors, 0 warnings, 1 not measured, 1 could not be checked' staged.txt && grep -q \"head.asset:4: cannot open normal map 'no_nrm.png'\" stderr.txt"

# ---- an asset: face maps, baked AO, blur (256 px copies keep it quick) ----
oiiotool "$COL" --resize 256x256 -o col256.png 2>/dev/null
oiiotool "$NRM" --resize 256x256 -o nrm256.png 2>/dev/null
oiiotool "$COL" --resize 256x256 --resize 1024x1024 -o soft_col.png 2>/dev/null
"$L" bake ao "$OBJ" -o lps_ao.png --res 256 --samples 32 --margin 4 -q 2>/dev/null
# AO multiplied into the diffuse, in linear light (k = 1)
oiiotool col256.png --colorconvert sRGB linear lps_ao.png --ch 0,0,0 --mul \
	--colorconvert linear sRGB -o col_ao.png 2>/dev/null
asset() { # NAME DIFFUSE AO (paths absolute or relative to here)
	case $2 in /*) d=$2 ;; *) d=$PWD/$2 ;; esac
	cat >"$1.asset" <<EOF
[asset]
mesh = $OBJ
[material Material.002]
role = face
diffuse = $d
normal = $PWD/nrm256.png
ao = $PWD/$3
EOF
}
# the sharpness part at the scan's own 1024 px, where its number was validated
asset head "$COL" lps_ao.png
asset baked col_ao.png lps_ao.png
asset soft soft_col.png lps_ao.png
"$L" check --format json head.asset baked.asset soft.asset >asset.json 2>err.txt
rc=$?
check "assets: exit 1 (findings), no tool error" sh -c "[ $rc = 1 ] && [ ! -s err.txt ]"
check "assets: maps carry their roles from the asset" \
	test "$(json_get asset.json "' '.join(f['role'] + '/' + f['material_role'] for f in r['files'][:3])")" = "diffuse/face normal/face ao/face"
check "baked AO: the clean head measures k < 0.25 and passes" \
	test "$(json_get asset.json "(lambda f: f['measurements']['baked_ao_k'] < 0.25 and not [d for d in f['findings'] if d['check'] == 'baked_ao'])(r['files'][0])")" = True
check "baked AO: AO multiplied in measures k within 0.2 of 1 and is an error" \
	test "$(json_get asset.json "(lambda f: abs(f['measurements']['baked_ao_k'] - 1) < 0.2 and [d['severity'] for d in f['findings'] if d['check'] == 'baked_ao'] == ['error'])(r['files'][3])")" = True
check "baked AO: the source is the asset's AO map" \
	test "$(json_get asset.json "r['files'][3]['measurements']['baked_ao_source']")" = "asset ao map"
check "blur: the sharp face map passes, the 4x upscaled one is flagged" \
	test "$(json_get asset.json "[bool([d for d in r['files'][i]['findings'] if d['check'] == 'sharpness' and d['severity'] == 'error']) for i in (0, 6)]")" = "[False, True]"
check "blur: the upscaled map's effective resolution is far below the sharp one's" \
	test "$(json_get asset.json "r['files'][6]['measurements']['effective_resolution'] < 0.6 * r['files'][0]['measurements']['effective_resolution']")" = True
check "pairing: the head's own AO matches its mesh's layout" \
	test "$(json_get asset.json "[d['check'] for d in r['files'][0]['findings'] if d['check'].startswith('pairing')]")" = "[]"

# ---- a cast: Chloe's direct too high and ambient too low, Drake the reverse -
oiiotool col256.png --mulc 1.27 -o chloe_col.png 2>/dev/null	# ~1.7x linear albedo
oiiotool col256.png --mulc 0.79 -o drake_col.png 2>/dev/null	# ~0.6x
oiiotool lps_ao.png --mulc 0.35 -o base_ao.png 2>/dev/null
oiiotool lps_ao.png --mulc 0.10 -o chloe_ao.png 2>/dev/null
asset neutral col256.png base_ao.png
asset chloe chloe_col.png chloe_ao.png
asset drake drake_col.png lps_ao.png
"$L" check -v --cast neutral.asset chloe.asset drake.asset >cast.txt 2>err.txt
check "cast: chloe's direct too high and ambient too low" \
	grep -q '^chloe.asset: info: cast: .*direct too high (.*) and ambient too low' cast.txt
check "cast: drake's direct too low and ambient too high" \
	grep -q '^drake.asset: info: cast: .*direct too low (.*) and ambient too high' cast.txt
check "cast: the neutral asset is not an outlier" sh -c "grep '^neutral.asset: info: cast:' cast.txt | grep -vq 'too'"
check "cast: the outliers are warnings on their diffuse maps, naming AO" \
	test "$(grep -c 'col.png: warning: consistency: .*AO is off' cast.txt)" = 2
check "cast: three assets, no word about too few" sh -c "! grep -q 'not meaningful' err.txt"
"$L" check -v --cast neutral.asset chloe.asset >cast2.txt 2>err.txt
check "cast of two: says a median of fewer than 3 is not meaningful, and flags nobody" \
	sh -c "grep -q 'the cast has 2 assets: a median of fewer than 3 is not meaningful' err.txt && ! grep -q 'warning: consistency' cast2.txt"

finish
