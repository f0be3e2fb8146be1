# tests/cli/test_mesh_bad_input.sh - 'lightable bake ao' on broken meshes.
# Each bad mesh must fail with exit 3 and one stderr line naming the file
# (and the line, for OBJ text), write no map, and leave an existing map
# untouched.  Good small meshes (two materials, polygons) must bake.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

# bad DESCRIPTION MESH WORD: bake MESH, expect exit 3, exactly one stderr
# line that names MESH and contains WORD, and no output.
bad() {
	d=$1 mesh=$2 word=$3
	rm -f out.exr
	"$LIGHTABLE" bake ao "$mesh" -o out.exr --res 64 --samples 4 >stdout.txt 2>stderr.txt
	rc=$?
	if [ "$rc" = 3 ] && [ "$(grep -c . stderr.txt)" = 1 ] && grep -qF -- "$mesh" stderr.txt \
	   && grep -qF -- "$word" stderr.txt && ! grep -q 'AddressSanitizer\|runtime error' stderr.txt \
	   && [ ! -e out.exr ] && [ -z "$(ls -A . | grep '^\.out')" ]; then
		ok "$d"
	else
		fail "$d (exit $rc, stderr: $(head -c 300 stderr.txt))"
	fi
}

TRI_UV='vt 0 0
vt 1 0
vt 0 1
f 1/1 2/2 3/3'

bad "missing mesh" nothere.obj "cannot open 'nothere.obj': No such file or directory"

head -c 4096 "$LIGHTABLE" >elf.obj
bad "binary junk named .obj" elf.obj "binary data, not an OBJ file"

printf 'This is a shopping list.\nmilk\neggs\n' >prose.obj
bad "text that is not an OBJ" prose.obj "has no faces"

printf 'v 0 0 0\nv 1 0 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n' >cutverts.obj
bad "truncated vertex list" cutverts.obj "line 6: face index 3 out of range (2 vertices)"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/' >cutface.obj
bad "file cut inside a face" cutface.obj "line 7: face with fewer than three corners"

printf 'v 0 0 0\nv 1 nan 0\nv 0 1 0\n%s\n' "$TRI_UV" >nan.obj
bad "NaN position" nan.obj "line 2: non-finite vertex position"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt inf 0\nvt 0 1\nf 1/1 2/2 3/3\n' >infuv.obj
bad "Inf texture coordinate" infuv.obj "line 5: non-finite texture coordinate"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n' >badvt.obj
bad "texture index out of range" badvt.obj "texture coordinate index 2 out of range"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' >nofaces.obj
bad "no faces" nofaces.obj "has no faces"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >nouv.obj
bad "mesh without UVs" nouv.obj "has no UVs"

printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n' >badidx.ply
bad "PLY face index out of range" badidx.ply "face index 9 out of range (3 vertices)"

printf 'solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n' >nan.stl
bad "STL with NaN vertex" nan.stl "line 5: non-finite vertex position"

head -c 2048 "$LIGHTABLE" >elf.ply
bad "binary junk named .ply" elf.ply "not a valid PLY file"

# A failed bake leaves the map already on disk as it was.
printf 'previous map\n' >keep.exr
"$LIGHTABLE" bake ao nan.obj -o keep.exr --res 64 --samples 4 >/dev/null 2>stderr.txt
rc=$?
check "failed bake exits 3 and keeps the old map" \
	sh -c '[ "$1" = 3 ] && [ "$(cat keep.exr)" = "previous map" ]' sh "$rc"

# Two materials and a quad: loads and bakes; --material picks by usemtl name.
printf 'newmtl left\nKd 1 1 1\nnewmtl right\nKd 1 1 1\n' >two.mtl
cat >two.obj <<'EOF'
mtllib two.mtl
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
usemtl left
f 1/1 2/2 3/3 4/4
usemtl right
f 2/2 5/5 6/6 3/3
EOF
"$LIGHTABLE" bake ao two.obj -o right.exr --res 64 --samples 4 --material right >stdout.txt 2>stderr.txt
rc=$?
check "two-material OBJ bakes one material" sh -c '[ "$1" = 0 ] && [ -s right.exr ]' sh "$rc"
"$LIGHTABLE" bake ao two.obj -o none.exr --res 64 --samples 4 --material Right >stdout.txt 2>stderr.txt
rc=$?
check "material names are case-sensitive" \
	sh -c '[ "$1" = 3 ] && grep -q "Right" stderr.txt && [ ! -e none.exr ]' sh "$rc"

finish
