#!/bin/sh
# test_samples.sh - the sample generator (samples/make_samples.c): its
# meshes are what it claims (sizes, closed, UVs in [0,1], materials), load
# and bake through lightable, and two runs write identical bytes.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"
GEN=${MAKE_SAMPLES:-$(dirname "$LIGHTABLE")/samples/make_samples}
SAMPLES="sphere_on_plane bust helmet"

if ! "$GEN" a >gen.txt 2>gen.err; then
	fail "make_samples runs (exit $?: $(head -c 300 gen.err))"
	finish
	exit 1
fi
ok "make_samples runs"
"$GEN" b >/dev/null 2>&1

for s in $SAMPLES; do
	if [ -s "a/$s.obj" ] && [ -s "a/$s.mtl" ] && cmp -s "a/$s.obj" "b/$s.obj" &&
	   cmp -s "a/$s.mtl" "b/$s.mtl"; then
		ok "$s: written, identical across two runs"
	else
		fail "$s: missing or different across two runs"
	fi
	tris=$(sed -n "s|^wrote 'a/$s.obj': \([0-9]*\) triangles.*|\1|p" gen.txt)
	faces=$(grep -c '^f ' "a/$s.obj")
	check "$s: $faces triangles, as reported ($tris), within 5k-50k" \
		test "$faces" = "${tris:-x}" -a "$faces" -ge 5000 -a "$faces" -le 50000
	bad=$(awk '$1 == "vt" && ($2 < 0 || $2 > 1 || $3 < 0 || $3 > 1)' "a/$s.obj" | wc -l)
	check "$s: every UV inside [0,1] ($bad outside)" test "$bad" = 0
done
check "generator refuses no arguments with exit 2" sh -c '"$1" >/dev/null 2>&1; [ $? = 2 ]' sh "$GEN"
check "generator reports an unwritable directory" \
	sh -c '"$1" /proc/no/such >/dev/null 2>err.txt; [ $? -ge 2 ] && grep -q "/proc/no/such" err.txt' sh "$GEN"

# Closed meshes: each edge used once in each direction (watertight, wound
# consistently); the ground plane is the only open part of sphere_on_plane.
edges() { # OBJ: prints "open reversed" edge counts
	awk '$1 == "f" {
		for (i = 2; i <= 4; i++) { split($i, c, "/"); v[i - 1] = c[1] }
		for (i = 1; i <= 3; i++) { a = v[i]; b = v[i % 3 + 1]; n[a " " b]++ }
	}
	END {
		for (e in n) { split(e, p, " "); r = p[2] " " p[1]
			if (!(r in n)) open++; else if (n[e] != 1 || n[r] != 1) bad++ }
		print open + 0, bad + 0
	}' "$1"
}
check "bust: closed and consistently wound" test "$(edges a/bust.obj)" = "0 0"
check "helmet: closed and consistently wound" test "$(edges a/helmet.obj)" = "0 0"
check "sphere_on_plane: only the plane's 4 x 48 border edges are open" \
	test "$(edges a/sphere_on_plane.obj)" = "192 0"
check "sphere_on_plane: materials ground and sphere" \
	test "$(grep '^usemtl' a/sphere_on_plane.obj | tr '\n' ' ')" = "usemtl ground usemtl sphere "
check "helmet: materials shell and lining" \
	test "$(grep '^newmtl' a/helmet.mtl | tr '\n' ' ')" = "newmtl shell newmtl lining "

# Through the tool's own loader and bake, at tiny settings.
tiny="--res 32 --samples 4"
for s in $SAMPLES; do
	# shellcheck disable=SC2086
	"$LIGHTABLE" bake ao "a/$s.obj" -o "$s.png" $tiny -v >"$s.out" 2>"$s.err"
	rc=$?
	if [ "$rc" = 0 ] && [ -s "$s.png" ] && grep -q "^baked 'a/$s.obj' 32x32" "$s.err" &&
	   ! grep -q 'AddressSanitizer\|runtime error' "$s.err"; then
		ok "$s: bakes"
	else
		fail "$s: bake (exit $rc: $(head -c 400 "$s.err"))"
	fi
done
# the loader's topology: 0 boundary and 0 non-manifold edges on closed meshes,
# and the bust's cylindrical unwrap has a seam
topo() { sed -n "s/.*; \([0-9]*\) boundary, \([0-9]*\) non-manifold, \([0-9]*\) UV-seam edges.*/\1 \2 \3/p" "$1"; }
set -- $(topo bust.err)
check "bust: loader sees it closed with a UV seam ($*)" test "${1:-x}" = 0 -a "${2:-x}" = 0 -a "${3:-0}" -ge 144
set -- $(topo helmet.err)
check "helmet: loader sees it closed ($*)" test "${1:-x}" = 0 -a "${2:-x}" = 0
for s in sphere_on_plane bust; do
	check "$s: bakes without warnings" sh -c '! grep -q "warning:" "$1"' sh "$s.err"
done
check "helmet: whole bake reports the overlap between materials" \
	grep -q "warning: 'a/helmet.obj': .*overlap.*--material" helmet.err
for m in shell lining; do
	# shellcheck disable=SC2086
	"$LIGHTABLE" bake ao a/helmet.obj -o "helmet_$m.png" $tiny --material "$m" 2>"helmet_$m.err"
	rc=$?
	check "helmet: --material $m bakes without overlap warning (exit $rc)" \
		sh -c '[ "$1" = 0 ] && [ -s "$2" ] && ! grep -q "overlap" "$3"' sh "$rc" "helmet_$m.png" "helmet_$m.err"
done

# The claim in sphere_on_plane's header: a point on the plane at horizontal
# distance rho from below the sphere's centre (radius r = 0.5, height
# h = 0.75) sees the sphere's form factor r^2 h / d^3, d^2 = h^2 + rho^2
# (the sphere is above its horizon), so AO = 1 - r^2 h / d^3.  At 32x32 the
# plane's island (u 0.27..0.73, v 0.02..0.48, x and z in [-2, 2]) puts the
# four texels around (u, v) = (0.5, 0.25) (columns 15-16, rows 23-24 with
# the top row at v = 1) at x, z = +-0.139, rho = 0.197: AO = 0.598.
# (unlimited distance, binary visibility: the closed form is for occluders at any range)
"$LIGHTABLE" bake ao a/sphere_on_plane.obj -o sop.exr --res 32 --samples 1024 --distance 0 --falloff none 2>sop.err
avg=$(oiiotool sop.exr --cut 2x2+15+23 --printstats 2>&1 | sed -n 's/.*Stats Avg: *\([0-9.]*\).*/\1/p')
expect=$(awk 'BEGIN { r = 0.5; h = 0.75; x = (15.5 / 32 - 0.5) / 0.46 * 4; rho2 = 2 * x * x
	d = sqrt(h * h + rho2); printf "%.4f", 1 - r * r * h / (d * d * d) }')
check "sphere_on_plane: AO under the sphere $avg, analytic $expect (+-0.03)" \
	awk -v a="${avg:-nan}" -v e="$expect" 'BEGIN { exit !(a != "nan" && a - e < 0.03 && e - a < 0.03) }'
# and the sphere's island above it: row 14 (v = 0.547) is 10.6 degrees from
# the bottom pole, facing the plane 0.26 below: nearly all occluded (0.031
# measured).  A map flipped in v would put the plane's far edge here (~0.98).
stat() { # IMAGE CUT WHAT: one statistic of a region
	oiiotool "$1" --cut "$2" --printstats 2>&1 | sed -n "s/.*Stats $3: *\([0-9.]*\).*/\1/p"
}
avg=$(stat sop.exr 32x1+0+14 Avg)
check "sphere_on_plane: AO under the sphere's bottom $avg < 0.1" \
	awk -v a="${avg:-nan}" 'BEGIN { exit !(a != "nan" && a < 0.1) }'

# The bust has concavities that show: under the jaw, the eye sockets
# (measured 0.42 minimum at this size, 0.38 at 512x512), and open areas.
"$LIGHTABLE" bake ao a/bust.obj -o bust.exr --res 32 --samples 64 --distance 0 --falloff none 2>bust64.err
lo=$(stat bust.exr 32x32+0+0 Min)
hi=$(stat bust.exr 32x32+0+0 Max)
check "bust: AO from $lo (< 0.6) to $hi (> 0.95)" \
	awk -v lo="${lo:-nan}" -v hi="${hi:-nan}" 'BEGIN { exit !(lo != "nan" && lo < 0.6 && hi > 0.95) }'
# An AO map lightable bakes from a mesh with the defaults belongs to that
# mesh's UVs: check's layout check (whose quick bake uses the same reach)
# must not say otherwise (make demo checks the bust's map so; at 512x512
# and 64 rays, the demo's settings, the fit was once 0.12: "no reading fits").
"$LIGHTABLE" bake ao a/bust.obj -o a/bust_ao.png --res 512 --samples 64 2>bust_ao.err
printf '[asset]\nmesh = bust.obj\n[material skin]\nrole = skin\nao = bust_ao.png\n' >a/bust.asset
"$LIGHTABLE" check --no-cache -v a/bust.asset >bust_check.txt 2>&1
rc=$?
check "bust: its own baked AO map passes check (exit $rc), layout fits as given" \
	test "$rc" = 0 -a "$(grep -c 'layout fits as given' bust_check.txt)" = 1 -a "$(grep -c 'layout\.' bust_check.txt)" = 0

finish
