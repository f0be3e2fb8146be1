#!/bin/sh
# test_no_module.sh - what runs without OpenImageIO's module (lightable-oiio.so,
# 259 libraries that cost 0.3 s of CPU to load): a check of PNG maps, its
# HTML report included; a bake into .exr (half and float), .png and .tga;
# and what needs it says so.  The binary is copied into a folder that has no
# module beside it, so any load would fail (io/image_io_load.c looks only
# there): a command that succeeds here never loaded it.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"
command -v oiiotool >/dev/null 2>&1 || { fail "oiiotool (openimageio-tools) is needed"; finish; exit 1; }

mkdir -p nomod/bin
cp "$LIGHTABLE" nomod/bin/lightable
export LIGHTABLE_DATA="$LIGHTABLE_ROOT"	# presets/ and rules/ of the tree under test
L=$PWD/nomod/bin/lightable
[ ! -e nomod/bin/lightable-oiio.so ] && [ ! -e nomod/lightable-oiio.so ] || { fail "a module beside the copy"; finish; exit 1; }

# the scene: one quad under a smaller one, UVs side by side
cat >scene.obj <<'OBJ'
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0.25 0.25 0.2
v 0.75 0.25 0.2
v 0.75 0.75 0.2
v 0.25 0.75 0.2
vt 0.05 0.05
vt 0.45 0.05
vt 0.45 0.95
vt 0.05 0.95
vt 0.55 0.05
vt 0.95 0.05
vt 0.95 0.95
vt 0.55 0.95
vn 0 0 1
vn 0 0 -1
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
f 5/5/2 7/7/2 6/6/2
f 5/5/2 8/8/2 7/7/2
OBJ
for o in ao.exr ao_float.exr ao.png ao8.png ao.tga; do
	case $o in ao_float.exr) t="--type float" ;; ao8.png) t="--type uint8" ;; *) t="" ;; esac
	# shellcheck disable=SC2086
	"$L" bake ao scene.obj -o "$o" --res 32 --samples 16 $t >"$o.out" 2>&1
	check "bake into $o without the module: exit 0 and a file" sh -c "[ $? = 0 ] && [ -s '$o' ]"
done
check "the module-free bakes are the bakes the full tool makes (EXR float, by idiff)" \
	sh -c "'$LIGHTABLE' bake ao scene.obj -o full.exr --res 32 --samples 16 --type float >/dev/null 2>&1 && idiff -q ao_float.exr full.exr >/dev/null"
"$L" bake ao scene.obj -o ao.tif --res 32 --samples 16 >tif.out 2>tif.err
rc=$?
check "a .tif bake, which needs the module, fails with exit 5 and a line saying so, no output" \
	sh -c "[ $rc = 5 ] && [ ! -e ao.tif ] && grep -q 'lightable-oiio.so' tif.err && [ \$(ls -a | grep -c '^\.ao') = 0 ]"

# a check of PNG maps, text and HTML
oiiotool --pattern fill:top=0.6,0.5,0.4:bottom=0.3,0.25,0.2 64x64 3 -d uint8 -o hero_diffuse.png
oiiotool --pattern constant:color=0.5,0.5,1 64x64 3 -d uint8 -o hero_normal.png
"$L" check --no-cache --html report.html hero_diffuse.png hero_normal.png >check.out 2>check.err
rc=$?
check "check of PNG maps with --html without the module: exit 0, 2 files, a report with their pictures" \
	sh -c "[ $rc = 0 ] && grep -q '^lightable check: 2 files' check.out && [ \$(grep -c 'data:image/png;base64' report.html) -ge 2 ]"
"$LIGHTABLE" check --no-cache hero_diffuse.png hero_normal.png >full.out 2>&1
check "...and its text report is the full tool's" cmp -s check.out full.out
oiiotool hero_diffuse.png -o hero_diffuse.jpg
"$L" check --no-cache hero_diffuse.jpg >jpg.out 2>jpg.err
rc=$?
check "a JPEG map, which needs the module: 'could not be checked', exit 5 (the install is broken), naming the module" \
	sh -c "[ $rc = 5 ] && grep -q '1 could not be checked' jpg.out && grep -q 'cannot find the OpenImageIO module.*lightable-oiio.so' jpg.err"
finish
