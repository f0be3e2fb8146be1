#!/bin/sh
# test_cache.sh - the result cache never changes a result: every check of the
# shipped rules (hygiene, histogram, darkness, normal map, baked AO from a map
# and from a quick bake, sharpness, pairing, layout, metal-aware diffuse, the
# cast comparison, not checked) on real assets and generated maps, reported
# as text, JSON, JUnit and HTML with --no-cache, on the run that fills the
# cache and on the run that reads it, byte for byte; entries cut, flipped,
# emptied or swapped are ignored and written again; where entries live
# (.git/lightable/cache inside a repository, $XDG_CACHE_HOME/lightable
# outside); --staged keyed by the staged blob, so a changed map is checked
# again and the others are not; three runs at once filling one cache;
# --cache-size prunes the least recently used, never the run's own.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

unset GIT_DIR GIT_INDEX_FILE GIT_WORK_TREE GIT_PREFIX
export GIT_CONFIG_NOSYSTEM=1 GIT_CONFIG_GLOBAL=/dev/null
export GIT_AUTHOR_NAME=artist GIT_AUTHOR_EMAIL=artist@example.com
export GIT_COMMITTER_NAME=artist GIT_COMMITTER_EMAIL=artist@example.com
L=$LIGHTABLE
top=$PWD
export XDG_CACHE_HOME="$top/xdg"
export GIT_CEILING_DIRECTORIES="$top"	# the scratch folder is "outside a repository", wherever it is

LPS=$DATA/lee-perry-smith-head
SERGEI=$DATA/openarena-sergei
BOTTLE=$DATA/water-bottle
require_data "$LPS/obj/LeePerrySmith.obj" "$LPS/original/Map-COL.jpg" "$SERGEI/obj/sergei.obj" \
	"$BOTTLE/obj/WaterBottle.obj" "$BOTTLE/original/glTF/PF_WaterBottle_MR_baseColor.png"

# -- the maps: real assets at small sizes, and generated ones -------------------
mkdir -p set/maps
G=$BOTTLE/original/glTF
oiiotool "$LPS/original/Map-COL.jpg" --resize 256x256 -o set/maps/lps_col.png
oiiotool "$LPS/original/Infinite-Level_02_Tangent_SmoothUV.jpg" --resize 256x256 -o set/maps/lps_nrm.png
oiiotool "$LPS/original/Map-SPEC.jpg" --resize 256x256 -o set/maps/lps_spec.png
oiiotool "$G/PF_WaterBottle_MR_baseColor.png" --resize 256x256 -o set/maps/bottle_col.png
oiiotool "$G/PF_WaterBottle_MR_normal.png" --resize 256x256 -o set/maps/bottle_nrm.png
oiiotool "$G/PF_WaterBottle_MR_occlusionRoughnessMetallic.png" --resize 256x256 -o set/maps/bottle_orm.png
cp "$SERGEI/original/skin.tga" "$SERGEI/original/face.tga" "$SERGEI/original/hairs.tga" set/maps/
# hygiene: Inf texels and a size that is no power of two; pairing with --ao; a map no rule names
oiiotool --pattern constant:color=0.5,0.5,0.5 64x64 3 --fill:color=0,0,0 8x8+4+4 --powc -1 \
	-d float -o set/inf_col.exr 2>/dev/null	# 1/0: an 8x8 block of Inf
oiiotool --pattern constant:color=0.2,0.2,0.2 100x60 3 -d uint8 -o set/odd_col.png
oiiotool --pattern constant:color=0.03,0.03,0.03 128x128 3 -d uint8 -o set/dark_col.png
oiiotool --pattern constant:color=0.9,0.9,0.9 128x128 3 -d uint8 -o set/plain_ao.png
oiiotool --pattern constant:color=0.5,0.5,0.5 32x32 3 -d uint8 -o set/untitled.png
for f in set/maps/lps_col.png set/maps/bottle_orm.png set/inf_col.exr set/odd_col.png set/plain_ao.png; do
	[ -s "$f" ] || { fail "oiiotool made '$f'"; finish; exit 1; }
done
cat >set/lps.asset <<EOF
[asset]
mesh = $LPS/obj/LeePerrySmith.obj
[material Material.002]
role = face
diffuse = maps/lps_col.png
normal = maps/lps_nrm.png
specular = maps/lps_spec.png
EOF
cat >set/sergei.asset <<EOF
[asset]
mesh = $SERGEI/obj/sergei.obj
[material skin]
role = skin
diffuse = maps/skin.tga
[material face]
role = face
diffuse = maps/face.tga
[material hairs]
role = hair
diffuse = maps/hairs.tga
EOF
cat >set/bottle.asset <<EOF
[asset]
mesh = $BOTTLE/obj/WaterBottle.obj
[material M_WaterBottle_MR]
role = skin
diffuse = maps/bottle_col.png
normal = maps/bottle_nrm.png
orm = maps/bottle_orm.png
EOF

# every format of one run: text (and the HTML beside it), JSON, JUnit
run_all() { # NAME OPTIONS...: NAME.txt NAME.html NAME.json NAME.xml and NAME.rc
	n=$1; shift
	(cd set && "$L" check --cast -v "$@" --html "../$n.html" lps.asset sergei.asset bottle.asset \
		inf_col.exr odd_col.png dark_col.png untitled.png >"../$n.txt" 2>"../$n.err"; echo $? >"../$n.rc")
	(cd set && "$L" check --cast "$@" --format json lps.asset sergei.asset bottle.asset \
		inf_col.exr odd_col.png dark_col.png untitled.png >"../$n.json" 2>/dev/null)
	(cd set && "$L" check --cast "$@" --format junit lps.asset sergei.asset bottle.asset \
		inf_col.exr odd_col.png dark_col.png untitled.png >"../$n.xml" 2>/dev/null)
}
same_reports() { # A B: every report of run A is byte for byte the one of run B
	for ext in txt html json xml rc err; do
		cmp -s "$1.$ext" "$2.$ext" || { echo "  $1.$ext and $2.$ext differ"; return 1; }
	done
}

run_all plain --no-cache
check "--no-cache writes no cache" [ ! -e xdg/lightable ]
# what -v says each check measured, so the comparisons below cover them all
for w in hygiene.nonfinite hygiene.power_of_two histogram.p50 'below 0.0126' 'effective resolution' \
	'baked AO k .* (quick bake)' 'baked AO k .* (asset orm map (R))' 'normals mean length' \
	'AO layout rank correlation' 'layout fits' 'metal left out' 'consistency' 'not checked'; do
	check "the set runs the check that reports '$w'" grep -q "$w" plain.txt
done
check "no sanitizer report" sh -c "! grep -q 'AddressSanitizer\|runtime error' plain.err"

run_all first
check "outside a repository the entries go to \$XDG_CACHE_HOME/lightable" \
	sh -c "[ \$(ls xdg/lightable | wc -l) -ge 10 ]"
check "the run that fills the cache reports as --no-cache does (text, HTML, JSON, JUnit)" same_reports plain first
run_all cached
check "the run that reads the cache reports the same, byte for byte" same_reports plain cached

# -- corrupt entries: each ignored, checked again, written again ----------------
ls xdg/lightable >entries.txt
nent=$(grep -c . entries.txt)
mkdir -p saved && cp xdg/lightable/* saved/
i=0
for e in $(cat entries.txt); do
	f=xdg/lightable/$e
	case $((i % 5)) in
	0) head -c 100 "saved/$e" >"$f" ;;				# cut inside the payload
	1) : >"$f" ;;							# empty
	2) python3 -c "import sys; d = bytearray(open(sys.argv[1], 'rb').read()); d[len(d) // 2] ^= 1; open(sys.argv[2], 'wb').write(d)" "saved/$e" "$f" ;;	# one bit flipped
	3) cp "saved/$(sed -n 1p entries.txt)" "$f" ;;			# another key's entry
	4) printf 'garbage' >"$f" ;;
	esac
	i=$((i + 1))
done
run_all corrupt
check "with $nent corrupt entries (cut, empty, flipped, swapped, garbage) the reports are the same" same_reports plain corrupt
rewritten=0
for e in $(cat entries.txt); do cmp -s "saved/$e" "xdg/lightable/$e" && rewritten=$((rewritten + 1)); done
check "every corrupt entry was written again, as it was ($rewritten of $nent)" [ "$rewritten" = "$nent" ]
check "no temporary file is left among the entries" sh -c "! ls xdg/lightable | grep -q tmp"

# -- a change is a miss: another rule value, another map ------------------------
printf '[rule tweak]\nmatch = *\ndarkness.level = 0.02\n' >tweak.rules
(cd set && "$L" check --no-cache --rules ../tweak.rules dark_col.png >../t1.txt 2>&1)
(cd set && "$L" check --rules ../tweak.rules dark_col.png >../t2.txt 2>&1)
check "a rule file over the defaults is a new key, and its result the --no-cache one" \
	sh -c "cmp -s t1.txt t2.txt && grep -q 'tweak.rules' t2.txt"

# -- runs at once: one cache, several writers -------------------------------------
# each entry is written to a temporary file and renamed (check/cache.c), so
# three runs filling the same folder at once leave whole entries only: the
# run after them finds every one valid and replaces none (the same inodes)
conc() { # OPTIONS...: a check of part of the set against the cache in conc/
	(cd set && XDG_CACHE_HOME="$top/conc" "$L" check "$@" bottle.asset inf_col.exr odd_col.png dark_col.png 2>&1
	echo "status $?")
}
conc --no-cache >c_plain.txt
for k in 1 2 3; do conc >"c_$k.txt" & done
wait
ls -i conc/lightable | sort >c_inodes1.txt
conc >c_read.txt
ls -i conc/lightable | sort >c_inodes2.txt
check "three runs at once filling one cache each report as --no-cache does" \
	sh -c 'cmp -s c_plain.txt c_1.txt && cmp -s c_plain.txt c_2.txt && cmp -s c_plain.txt c_3.txt'
check "they leave whole entries and no temporary file" \
	sh -c "[ \$(grep -c . c_inodes1.txt) -ge 4 ] && ! grep -q tmp c_inodes1.txt"
check "the run after them reads every entry: the same report, no entry written again" \
	sh -c 'cmp -s c_plain.txt c_read.txt && cmp -s c_inodes1.txt c_inodes2.txt'

# -- --staged: entries in .git/lightable/cache, keyed by the staged blob -------------
mkdir repo && cd repo && git init -q . && mkdir textures
for k in 1 2 3; do
	oiiotool --pattern constant:color=0.$((k + 3)),0.4,0.3 128x128 3 -d uint8 -o "textures/map${k}_col.png"
done
cp ../set/dark_col.png textures/dark_col.png
git add textures
"$L" check --staged --no-cache --format json >../s_plain.json 2>&1
"$L" check --staged --format json >../s_first.json 2>&1
check "--staged: the entries are in .git/lightable/cache" sh -c "[ \$(ls .git/lightable/cache | wc -l) = 4 ]"
"$L" check --staged --format json >../s_cached.json 2>&1
check "--staged: filled and read from the cache, the report is the --no-cache one" \
	sh -c "cmp -s ../s_plain.json ../s_first.json && cmp -s ../s_plain.json ../s_cached.json"
cmp -s ../s_plain.json ../s_first.json || diff ../s_plain.json ../s_first.json | head -n 20
cmp -s ../s_plain.json ../s_cached.json || diff ../s_plain.json ../s_cached.json | head -n 20
oiiotool --pattern constant:color=0.02,0.02,0.02 128x128 3 -d uint8 -o textures/map2_col.png
git add textures/map2_col.png
"$L" check --staged >../s_changed.txt 2>&1
check "--staged: a map staged again is checked again (now too dark)" grep -q '^textures/map2_col.png: error: darkness' ../s_changed.txt
check "--staged: one new entry for it, the others reused" sh -c "[ \$(ls .git/lightable/cache | wc -l) = 5 ]"
cp ../set/maps/lps_col.png textures/map3_col.png
"$L" check --staged >../s_worktree.txt 2>&1
check "--staged: a change in the working copy only is not what is checked" \
	sh -c "[ \$(ls .git/lightable/cache | wc -l) = 5 ] && ! grep -q 'map3_col.png: error' ../s_worktree.txt"
# -- --cache-size: the least recently used go, never this run's ------------------
# 5 entries, of which the first of map2 is no longer staged; every one made
# two days old, map1 staged again, so this run writes one and reads 3: a cap
# of 0 keeps those 4 only (the old map1 and map2 go), and -v says so
ls .git/lightable/cache >../s_five.txt
touch -d '2 days ago' .git/lightable/cache/*
oiiotool --pattern constant:color=0.6,0.5,0.4 128x128 3 -d uint8 -o textures/map1_col.png
git add textures/map1_col.png
"$L" check --staged -v --cache-size 0 >../s_pruned.txt 2>&1
ls .git/lightable/cache >../s_four.txt
check "--cache-size 0: the 4 entries this run used are left, the 2 others removed" \
	sh -c "[ \$(grep -c . ../s_four.txt) = 4 ] && [ \$(grep -c -v -x -F -f ../s_four.txt ../s_five.txt) = 2 ]"
check "--cache-size: -v says what it removed" grep -q 'cache: 2 results used least recently removed' ../s_pruned.txt
oiiotool --pattern constant:color=0.6,0.5,0.3 128x128 3 -d uint8 -o textures/map1_col.png
git add textures/map1_col.png
"$L" check --staged >../s_pruned2.txt 2>&1
check "--cache-size: the default (1024 MiB) keeps every entry" sh -c "[ \$(ls .git/lightable/cache | wc -l) = 5 ]"
cd "$top"
expect_error "--cache-size -1 is a usage error" cache-size "" -- check --cache-size -1 set/odd_col.png
finish
