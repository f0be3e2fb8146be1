#!/bin/sh
# test_render_bad_input.sh - 'lightable render' refuses bad input cleanly:
# for each case one error line naming the file and line (or the option),
# an exit status of 2 (command line), 3 (input) or 4 (output), no
# sanitizer report, no new file, and an existing output left exactly as it
# was.  The bad assets, maps and rigs are written here.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

command -v oiiotool >/dev/null || { fail "oiiotool (openimageio-tools) is needed"; finish; exit 1; }

quad='v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n'
printf 'mtllib good.mtl\nusemtl m\n'"$quad"'f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n' >good.obj
printf 'newmtl m\nKd 0.5 0.5 0.5\n' >good.mtl
printf 'P6\n2 2\n255\n\200\200\377\200\200\377\200\200\377\200\200\377' >rgb.ppm
printf 'P5\n2 2\n255\n\200\200\200\200' >grey.pgm
# a bare mesh whose MTL names a missing map on its line 3
printf 'mtllib lost.mtl\nusemtl m\n'"$quad"'f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n' >lost.obj
printf 'newmtl m\nKd 1 1 1\nmap_Kd nowhere.png\n' >lost.mtl
# a mesh without UVs whose material has a map
printf 'mtllib nouv.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n' >nouv.obj
printf 'newmtl m\nmap_Kd rgb.ppm\n' >nouv.mtl
asset() { # asset NAME BODY: an asset on good.obj's material m
	printf '[asset]\nmesh = good.obj\n[material m]\n%b' "$2" >"$1"
}
asset model.asset 'role = skin\nmodel = skin_magic\n'			# line 5
asset param.asset 'model = cloth\nmodel.rim_exp = 2\n'			# line 5
asset badvalue.asset 'model = wrap\nmodel.wrap = 3\n'			# line 5
asset nomap.asset 'diffuse = missing.png\n'				# line 4
asset greynormal.asset 'normal = grey.pgm\n'
asset channel.asset 'ao = rgb.ppm\nao.channel = a\n'
asset space.asset 'diffuse = rgb.ppm\ndiffuse.colorspace = NotASpace\n'	# line 5
printf '[asset]\nname = no mesh\n[material m]\n' >nomesh.asset
printf '[asset]\nmesh = missing.obj\n[material m]\n' >lostmesh.asset
printf '[sun]\ndirection = 0 1 0\ncolor = 1 1 1\nintensity = 4\nsize = 2\n[ambient]\ncolor = 1 1 1\nintensity = 1\n' >key.rig
printf '[sun]\ndirection = 0 1 0\ncolor = 1 1 1\nintensity = 4\nangular_diameter = 95\n[ambient]\ncolor = 1 1 1\nintensity = 1\n' >disc.rig
printf '[sun]\ndirection = 0 1 0\ncolor = 1 1 1\nintensity = 4\n' >short.rig
printf '[sun]\ndirection = 0 1 0\ncolor = 1 1 1\nintensity = 0\n[ambient]\ncolor = 0 0 0\nintensity = 1\n' >dark.rig
echo 'not a directory' >afile

# The existing output every case must leave alone (lib.sh's refuse); a bare
# mesh without AO is warned about before the failure, so warnings may precede it.
printf 'the previous render, precious\n' >out.png
REFUSE_CMD=render REFUSE_KEEP=out.png REFUSE_NEW=new.exr REFUSE_SUM=$(cksum <out.png) REFUSE_WARNINGS=1
# refuse DESCRIPTION WORD STATUS ARGS...: 'lightable render ARGS'
OUT="-o out.png --exr new.exr --size 8x8 --aa 1"

refuse "missing asset" "'missing.asset'" 3 missing.asset $OUT
refuse "missing mesh" "'missing.obj'" 3 missing.obj $OUT
refuse "asset's mesh missing: file and line" "lostmesh.asset:2: cannot read the mesh 'missing.obj'" 3 lostmesh.asset $OUT
refuse "asset without a mesh" "nomesh.asset" 3 nomesh.asset $OUT
refuse "unknown model: file and line" "model.asset:5: unknown model 'skin_magic'" 3 model.asset $OUT
refuse "unknown model parameter: file and line" "param.asset:5: unknown parameter 'rim_exp'" 3 param.asset $OUT
refuse "model parameter out of range" "badvalue.asset:5:" 3 badvalue.asset $OUT
refuse "missing map: the asset's line" "nomap.asset:4: cannot read the diffuse map 'missing.png'" 3 nomap.asset $OUT
refuse "missing map: the MTL's line" "lost.mtl:3: cannot read the diffuse map 'nowhere.png'" 3 lost.obj $OUT
refuse "normal map with one channel" "'grey.pgm'" 3 greynormal.asset $OUT
refuse "packed channel the map lacks" "'rgb.ppm'" 3 channel.asset $OUT
refuse "unknown colour space" "NotASpace" 3 space.asset $OUT
refuse "maps on a mesh without UVs" "'nouv.obj' has no UVs" 3 nouv.obj $OUT
refuse "unknown rig key: file and line" "key.rig:5: unknown key 'size'" 3 good.obj $OUT --rig key.rig
refuse "rig sun disc of 95 degrees" "disc.rig:5:" 3 good.obj $OUT --rig disc.rig
refuse "rig without ambient" "short.rig" 3 good.obj $OUT --rig short.rig
refuse "rig that gives no light" "dark.rig: the rig gives no light" 3 good.obj $OUT --rig dark.rig
refuse "missing rig" "'missing.rig'" 3 good.obj $OUT --rig missing.rig
refuse "--size 0x0" "--size" 2 good.obj $OUT --size 0x0
refuse "--size 8" "--size" 2 good.obj $OUT --size 8
refuse "--aa 0" "--aa" 2 good.obj $OUT --aa 0
refuse "--aa 17" "--aa" 2 good.obj $OUT --aa 17
refuse "--sun-samples 0" "--sun-samples" 2 good.obj $OUT --sun-samples 0
refuse "--sweep 1" "--sweep" 2 good.obj $OUT --sweep 1
refuse "--model unknown" "--model" 2 good.obj $OUT --model velvet
refuse "--camera unknown" "--camera" 2 good.obj $OUT --camera top
refuse "--pitch 90" "--pitch" 2 good.obj $OUT --pitch 90
refuse "--fov 0" "--fov" 2 good.obj $OUT --fov 0
refuse "--view unknown" "--view" 2 good.obj $OUT --view moon
refuse "--format unknown" "--format" 2 good.obj $OUT --format xml
refuse "--exposure nan" "--exposure" 2 good.obj $OUT --exposure nan
refuse "unknown display" "NoSuchDisplay" 3 good.obj $OUT --display NoSuchDisplay
refuse "no output given" "-o" 2 good.obj --size 8x8
refuse "-o not a .png" "'new.exr'" 2 good.obj -o new.exr --size 8x8
refuse "--aov not an .exr" "'new.png'" 2 good.obj $OUT --aov new.png
refuse "two outputs the same file" "'new.exr'" 2 good.obj -o out.png --exr new.exr --aov new.exr
refuse "two assets" "extra" 2 good.obj good.obj $OUT
refuse "--html without --sweep" "--sweep" 2 good.obj $OUT --html new.html
refuse "--html not an .html" "'new.htm'" 2 good.obj $OUT --sweep 2 --html new.htm
oiiotool rgb.ppm -o map.png
asset clobber.asset 'diffuse = map.png\n'
map_sum=$(cksum <map.png)
refuse "an output that is an input map" "output 'map.png' is the diffuse map" 2 clobber.asset -o map.png --size 8x8
check "the map is intact" sh -c "[ \"\$(cksum <map.png)\" = \"$map_sum\" ]"
refuse "unwritable output: no such directory" "'nodir/new.png'" 4 good.obj -o nodir/new.png --size 8x8
refuse "unwritable output: parent is a file" "'afile/new.png'" 4 good.obj -o afile/new.png --size 8x8
refuse "unwritable --exr, existing -o kept" "'nodir/b.exr'" 4 good.obj -o out.png --exr nodir/b.exr --size 8x8

# and the good scene renders, replacing out.png only then
"$LIGHTABLE" render good.obj -o out.png --size 8x8 -q 2>/dev/null
check "a good render replaces the output" sh -c "[ \"\$(cksum <out.png)\" != \"$REFUSE_SUM\" ]"
finish
