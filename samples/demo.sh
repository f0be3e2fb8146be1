#!/bin/sh
# samples/demo.sh LIGHTABLE GEN OUTDIR - what `make demo` runs.
#
# Writes the sample meshes into OUTDIR with the generator GEN, bakes an AO
# map for each with LIGHTABLE and prints each bake's summary line (size,
# rays per texel, time, Mrays/s, estimated noise), and the warnings a bake
# gave.  The helmet is baked three times: whole (its two materials overlap in
# UV space, which the bake reports) and one map per material.  Then the
# other two jobs on the bust: an asset names its baked AO map, `check`
# checks it and `render` draws the bust in sun and in shadow with that AO,
# and with the sun swept round it (a page with a slider).
# Exits non-zero when a step fails.
if [ $# -ne 3 ]; then
	echo "usage: sh samples/demo.sh LIGHTABLE GEN OUTDIR" >&2
	exit 2
fi
lightable=$1
gen=$2
out=$3
settings="--res 512 --samples 64"

mkdir -p "$out" || exit 4
"$gen" "$out" >"$out/make_samples.log" || { cat "$out/make_samples.log"; exit 1; }
echo "samples in $out: $(sed -n "s|^wrote '$out/||; s|'.*||p" "$out/make_samples.log" | tr '\n' ' ')"

failed=0
# bake MESH OUT [OPTIONS...]: one bake, its summary line and warnings
bake() {
	mesh=$out/$1
	map=$out/$2
	shift 2
	# shellcheck disable=SC2086 # $settings is a list of options
	"$lightable" bake ao "$mesh" -o "$map" $settings "$@" 2>"$map.log"
	rc=$?
	if [ "$rc" -ne 0 ]; then
		echo "FAILED (exit $rc): lightable bake ao $mesh -o $map $settings $*"
		sed 's/^/    /' "$map.log"
		failed=1
		return
	fi
	summary=$(grep '^baked ' "$map.log" | tail -n 1)
	echo "${summary:-baked '$mesh' (no summary line)} -> $map"
	grep 'warning:' "$map.log" | sed 's/^/    /'
}

bake sphere_on_plane.obj sphere_on_plane_ao.png
bake bust.obj bust_ao.png
bake bust.obj bust_ao.exr --type float
bake helmet.obj helmet_ao.png
bake helmet.obj helmet_shell_ao.png --material shell
bake helmet.obj helmet_lining_ao.png --material lining
[ "$failed" = 0 ] || exit 1
echo "maps in $out/: *_ao.png (16-bit linear), bust_ao.exr (float)"

# run NAME CMD...: one check or render and its last line; its log on failure
# (check's exit 1, findings, is not a failure of the demo)
run() {
	name=$1
	shift
	"$@" >"$out/$name.log" 2>&1
	rc=$?
	tail -n 1 "$out/$name.log"
	if [ "$rc" -gt 1 ] || { [ "$rc" -ne 0 ] && [ "$name" != check ]; }; then
		echo "FAILED (exit $rc): $*"
		sed 's/^/    /' "$out/$name.log"
		failed=1
	fi
}
cat >"$out/bust.asset" <<EOF
; the bust and the AO map baked above (docs/check.md, "Assets")
[asset]
mesh = bust.obj

[material skin]
role = skin
ao = bust_ao.png
EOF
run check "$lightable" check "$out/bust.asset"
run render "$lightable" render "$out/bust.asset" -o "$out/bust.png"
run sweep "$lightable" render "$out/bust.asset" --sweep 8 --size 384x384 --html "$out/bust_sweep.html" \
	-o "$out/bust_sweep.png"
[ "$failed" = 0 ] || exit 1
echo "pictures in $out/: bust.png (sun | shadow), bust_sweep.png and bust_sweep.html (the sun moving)"
