#!/bin/sh
# test_bake_bad_input.sh - 'lightable bake ao' refuses bad input cleanly: for
# each case one error line naming the file (or the option), an exit status
# of 2 (command line), 3 (input), 4 (output) or 5 (out of memory), as
# docs/exit-codes.md says, no sanitizer report, no new file, and an
# existing output left exactly as it was.  The bad meshes are written here.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

quad_v='v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n'
quad_vt='vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n'
printf "$quad_v$quad_vt"'f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n' >good.obj
printf '\177ELF\002\001\001\000\000\000garbage \377\376\375\nv 1 2\nf x y z\n\000\000\001' >garbage.obj
printf 'this is not a mesh\nat all\n' >text.obj
printf "$quad_v$quad_vt"'f 1/1 2/2 3/3\nf 1/1 3/' >truncated.obj
printf 'v 0 0 0\nv nan 0 0\nv 1 1 0\nv 0 1 0\n'"$quad_vt"'f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n' >nan.obj
printf "$quad_v$quad_vt"'f 1/1 2/2 3/3\nf 1/1 3/3 9/4\n' >range.obj
printf "$quad_v$quad_vt"'f 1/1 2/2 3/3\nf 1/1 3/3 4/7\n' >uvrange.obj
printf "$quad_v"'f 1 2 3\nf 1 3 4\n' >nouv.obj
# collinear in space and in UV, and a triangle with a repeated corner
printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nvt 0 0\nvt .5 .5\nvt 1 1\nvt .2 .2\n''f 1/1 2/2 3/3\nf 2/2 3/3 4/4\nf 1/1 1/1 2/2\n' >degenerate.obj
: >empty.obj
echo 'not a directory' >afile

# The existing output every case must leave alone (lib.sh's refuse).
printf 'the previous bake, precious\n' >out.exr
REFUSE_CMD="bake ao" REFUSE_KEEP=out.exr REFUSE_NEW=new.exr REFUSE_SUM=$(cksum <out.exr)
# refuse DESCRIPTION WORD STATUS ARGS...: 'lightable bake ao ARGS'; $OUT names
# -o out.exr and --bent-normals new.exr unless ARGS name their own outputs.
OUT="-o out.exr --bent-normals new.exr --res 8 --samples 4"

refuse "missing file" "'missing.obj'" 3 missing.obj $OUT
refuse "binary garbage" "'garbage.obj'" 3 garbage.obj $OUT
refuse "text that is not an OBJ" "'text.obj'" 3 text.obj $OUT
refuse "truncated OBJ" "'truncated.obj'" 3 truncated.obj $OUT
refuse "NaN vertex" "'nan.obj'" 3 nan.obj $OUT
refuse "vertex index out of range" "'range.obj'" 3 range.obj $OUT
refuse "texture coordinate index out of range" "'uvrange.obj'" 3 uvrange.obj $OUT
refuse "mesh without UVs" "'nouv.obj'" 3 nouv.obj $OUT
refuse "only degenerate triangles" "'degenerate.obj'" 3 degenerate.obj $OUT
refuse "empty file" "'empty.obj'" 3 empty.obj $OUT
refuse "a directory as the mesh" "'.'" 3 . $OUT
refuse "unwritable output: no such directory" "'nodir/new.exr'" 4 good.obj -o nodir/new.exr --res 8 --samples 4
refuse "unwritable output: parent is a file" "'afile/new.exr'" 4 good.obj -o afile/new.exr --res 8 --samples 4
refuse "unwritable bent-normal map, existing AO kept" "'nodir/bn.exr'" 4 good.obj -o out.exr --bent-normals nodir/bn.exr --res 8
refuse "unsupported output extension" "'new.xyz'" 2 good.obj -o new.xyz --bent-normals new.exr --res 8
refuse "--type uint16 for a TGA" "'new.tga'" 2 good.obj -o new.tga --type uint16 --res 8
refuse "--error above 0.5" "--error" 2 good.obj $OUT --error 0.6
refuse "--type the format cannot hold" "'out.exr'" 2 good.obj -o out.exr --type uint8 --res 8
refuse "--res 0" "--res" 2 good.obj $OUT --res 0
refuse "--samples -1" "--samples" 2 good.obj $OUT --samples -1
refuse "--supersample 3" "--supersample" 2 good.obj $OUT --supersample 3
refuse "--size 0x5" "--size" 2 good.obj $OUT --size 0x5
refuse "--distance -1" "--distance" 2 good.obj $OUT --distance -1
refuse "--material that the mesh lacks" "'nope'" 3 good.obj $OUT --material nope
refuse "no output given" "-o" 2 good.obj --res 8

# Out of memory: a 65536 x 65536 map needs 51 GB for its UV raster alone.
# Allocations above 4 GB are made to fail on any machine: the sanitizer
# build returns NULL for them (allocator_may_return_null,
# max_allocation_size_mb), a plain build gets a 4 GB address-space limit.
if ldd "$LIGHTABLE" 2>/dev/null | grep -q libasan; then
	ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1:max_allocation_size_mb=4096" \
	REFUSED_ALLOCATIONS=1 \
		refuse "out of memory (--res 65536)" "'good.obj'" 5 good.obj -o new.exr --res 65536 --samples 1
	grep -q 'out of memory' stderr.txt || fail "out of memory: the message says so ($(cat stderr.txt))"
else
	# a wrapper, not a subshell around refuse, so its verdict is counted
	printf '#!/bin/sh\nulimit -v 4194304\nexec "%s" "$@"\n' "$LIGHTABLE" >limited.sh
	chmod +x limited.sh
	LIGHTABLE_ALL=$LIGHTABLE LIGHTABLE=./limited.sh
	refuse "out of memory (--res 65536)" "'good.obj'" 5 good.obj -o new.exr --res 65536 --samples 1
	LIGHTABLE=$LIGHTABLE_ALL
	grep -q 'out of memory' stderr.txt || fail "out of memory: the message says so ($(cat stderr.txt))"
fi

# and the good mesh does bake, over the existing file, so the cases above failed for their reason
"$LIGHTABLE" bake ao good.obj -o out.exr --res 8 --samples 4 -q 2>stderr.txt
check "the control bake succeeds and replaces out.exr" sh -c "test \"\$(cksum <out.exr)\" != \"$REFUSE_SUM\" && iinfo out.exr | grep -q '8 x    8'"
finish
