#!/bin/sh
# test_precommit.sh - the pre-commit hook end to end in a throw-away git
# repository: 'lightable hook install', a commit with a map too dark to light
# refused with a message naming the file, accepted once the map is fixed;
# the staged blob is checked, not the working copy (both ways, and a
# 'git commit PATH' that commits the working copy through a temporary
# index); a foreign hook is never replaced without --force; the same
# through the pre-commit framework and .pre-commit-hooks.yaml; the index's
# assets, and OBJs with their MTL, give roles to the maps staged alone.
. "$LIGHTABLE_ROOT/tests/cli/lib.sh"

# keep the user's git configuration and any outer hook's environment out
unset GIT_DIR GIT_INDEX_FILE GIT_WORK_TREE GIT_PREFIX
export GIT_CONFIG_NOSYSTEM=1 GIT_CONFIG_GLOBAL=/dev/null
export GIT_AUTHOR_NAME=artist GIT_AUTHOR_EMAIL=artist@example.com
export GIT_COMMITTER_NAME=artist GIT_COMMITTER_EMAIL=artist@example.com
top=$PWD

# sRGB 20/255 everywhere: linear 0.0070, below the talk's unlightable 0.0126.
oiiotool --pattern constant:color=0.0784,0.0784,0.0784 512x512 3 -d uint8 -o bad_diffuse.png
# the real scanned face map (Lee Perry-Smith), which the default rules pass
good=$DATA/lee-perry-smith-head/original/Map-COL.jpg
require_data "$good"
oiiotool "$good" -d uint8 -o good_diffuse.png
[ -s bad_diffuse.png ] && [ -s good_diffuse.png ] || { fail "oiiotool made the test maps"; finish; exit 1; }

# -- the plain hook -----------------------------------------------------------
mkdir repo && cd repo && git init -q . && mkdir textures
"$LIGHTABLE" hook install >install.out 2>&1
rc=$?
hooks=$(git rev-parse --git-path hooks)
check "hook install exits 0" [ "$rc" = 0 ]
check "hook is executable" [ -x "$hooks/pre-commit" ]
check "hook runs this lightable by absolute path" grep -q "^lightable='$LIGHTABLE'\$" "$hooks/pre-commit"
check "hook runs check --staged" grep -q '"$lightable" check --staged$' "$hooks/pre-commit"
"$LIGHTABLE" hook install >again.out 2>&1
rc=$?
check "installing the same hook again is fine" \
	sh -c "[ $rc = 0 ] && grep -q 'already installed' again.out"
rm -f install.out again.out

cp "$top/good_diffuse.png" textures/head_diffuse.png
cp "$top/bad_diffuse.png" textures/hero_diffuse.png
git add textures
git commit -q -m "bad and good maps" >commit.out 2>&1
rc=$?
check "commit with a too-dark map is refused" [ "$rc" != 0 ]
check "no commit was made" sh -c '! git rev-parse -q --verify HEAD >/dev/null'
check "refusal names the bad file" grep -q 'textures/hero_diffuse.png.*error' commit.out
check "refusal names the rule it broke" grep -q 'darkness' commit.out
check "refusal says the commit was refused and how to go on" \
	sh -c "grep -q 'commit refused' commit.out && grep -q 'no-verify' commit.out"
check "good map is not blamed" sh -c "! grep -q 'head_diffuse.png.*: error' commit.out"
check "no sanitizer report in the hook" sh -c "! grep -q 'AddressSanitizer\|runtime error' commit.out"
echo "--- what the artist saw:"; cat commit.out; echo "---"

# the fix: a lighter version of the map, staged
oiiotool --pattern constant:color=0.55,0.45,0.4 512x512 3 -d uint8 -o "$top/fixed_diffuse.png"
oiiotool --pattern constant:color=0.5,0.42,0.38 512x512 3 -d uint8 -o "$top/fixed2_diffuse.png"
cp "$top/fixed_diffuse.png" textures/hero_diffuse.png
git add textures/hero_diffuse.png
git commit -q -m "fixed map" >commit.out 2>&1
rc=$?
check "commit accepted after the fix" [ "$rc" = 0 ]
check "the commit exists" sh -c 'git rev-parse -q --verify HEAD >/dev/null'
[ "$rc" = 0 ] || cat commit.out

# staged bad, working copy good: the index is what gets committed
cp "$top/bad_diffuse.png" textures/hero_diffuse.png
git add textures/hero_diffuse.png
cp "$top/fixed_diffuse.png" textures/hero_diffuse.png
git commit -q -m "staged bad, working copy good" >commit.out 2>&1
rc=$?
check "bad blob in the index refused though the working copy is good" [ "$rc" != 0 ]
check "...naming the file" grep -q 'textures/hero_diffuse.png' commit.out
"$LIGHTABLE" check --staged >staged.out 2>&1
rc=$?
check "check --staged alone exits 1 on the staged blob" [ "$rc" = 1 ]
check "check --staged reports the repository path, not a temp file" \
	sh -c "grep -q '^textures/hero_diffuse.png' staged.out && ! grep -q 'lightable-staged' staged.out"

# staged good (a new good version), working copy bad: accepted
cp "$top/fixed2_diffuse.png" textures/hero_diffuse.png
git add textures/hero_diffuse.png
cp "$top/bad_diffuse.png" textures/hero_diffuse.png
git commit -q -m "staged good, working copy bad" >commit.out 2>&1
rc=$?
check "good blob in the index accepted though the working copy is bad" [ "$rc" = 0 ]
[ "$rc" = 0 ] || cat commit.out

# 'git commit PATH' commits the working copy through a temporary index
# ($GIT_INDEX_FILE): the hook must check that, the bad working copy
git commit -q -m "commit the bad working copy by path" textures/hero_diffuse.png >commit.out 2>&1
rc=$?
check "'git commit PATH' of a bad working copy is refused" [ "$rc" != 0 ]
check "no-verify still bypasses the hook" \
	sh -c 'git commit -q --no-verify -m bypass textures/hero_diffuse.png >/dev/null 2>&1'
check "...and commits the bad map" sh -c 'git show HEAD:textures/hero_diffuse.png | cmp -s - "$0"' "$top/bad_diffuse.png"

# a hook that lightable did not write is left alone
printf '#!/bin/sh\necho studio hook\n' >"$hooks/pre-commit"
cp "$hooks/pre-commit" foreign.hook
"$LIGHTABLE" hook install >install.out 2>&1
rc=$?
check "foreign hook: install refuses with exit >= 2" [ "$rc" -ge 2 ]
check "foreign hook: the message says why" grep -q "not written by lightable" install.out
check "foreign hook: unchanged" cmp -s foreign.hook "$hooks/pre-commit"
"$LIGHTABLE" hook uninstall >install.out 2>&1
rc=$?
check "foreign hook: uninstall refuses too" sh -c "[ $rc -ge 2 ] && cmp -s foreign.hook '$hooks/pre-commit'"
"$LIGHTABLE" hook install --force >install.out 2>&1
rc=$?
check "--force replaces it" sh -c "[ $rc = 0 ] && grep -q 'check --staged' '$hooks/pre-commit'"
"$LIGHTABLE" hook uninstall >install.out 2>&1
rc=$?
check "uninstall removes our hook" sh -c "[ $rc = 0 ] && [ ! -e '$hooks/pre-commit' ]"
rm -f foreign.hook install.out commit.out staged.out
cd "$top"

# -- the hook sees the whole asset, and the repository's rules ------------------
# An asset committed earlier names its maps by names no rule knows; its skin
# map is darkened later and staged alone: the index's asset gives it its role.
mkdir repo2 && cd repo2 && git init -q . && mkdir -p chars/drake maps art
cp "$top/good_diffuse.png" maps/drake_body.png
printf '[material skin]\nrole = skin\ndiffuse = ../../maps/drake_body.png\n' >chars/drake/drake.asset
git add . && git commit -q -m "drake" >/dev/null 2>&1
cp "$top/bad_diffuse.png" maps/drake_body.png
git add maps/drake_body.png
"$LIGHTABLE" check --staged >staged.out 2>&1
rc=$?
check "committed asset, edited map: refused, with the asset's roles" \
	sh -c "[ $rc = 1 ] && grep -q '^maps/drake_body.png: error: darkness' staged.out"
"$LIGHTABLE" check maps/drake_body.png >plain.out 2>&1
rc=$?
check "...while the map alone has no role: not checked (exit 1), never passed" \
	sh -c "[ $rc = 1 ] && grep -q '1 not checked' plain.out"
(cd chars && "$LIGHTABLE" check --staged) >staged.out 2>&1
check "...also from a subdirectory, named as git status shows it there" \
	grep -q '^../maps/drake_body.png: error: darkness' staged.out

# The same through a committed OBJ and its MTL (no .asset): the MTL names the
# map, the OBJ beside it gives the material and UVs.
(
	mkdir "$top/repo3" && cd "$top/repo3" && git init -q . && mkdir -p model tex loose
	printf 'mtllib hero.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl body\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n' >model/hero.obj
	printf 'newmtl body\nmap_Kd ../tex/hero_tex.png\n' >model/hero.mtl
	printf 'newmtl body\nmap_Kd stray_tex.png\n' >loose/stray.mtl	# an MTL with no OBJ beside it
	cp "$top/good_diffuse.png" tex/hero_tex.png
	cp "$top/good_diffuse.png" loose/stray_tex.png
	git add . && git commit -q -m "hero" >/dev/null 2>&1
	cp "$top/bad_diffuse.png" tex/hero_tex.png
	cp "$top/bad_diffuse.png" loose/stray_tex.png
	git add tex loose
	"$LIGHTABLE" check --staged --format json >"$top/mtl.json" 2>"$top/mtl.err"
	echo $? >"$top/mtl.rc"
)
check "committed OBJ and MTL, edited map: refused, as the diffuse of the OBJ's material" \
	test "$(cat "$top/mtl.rc") $(python3 -c "import json, sys; r=json.load(open(sys.argv[1])); print([(f['path'], f['role'], f.get('material'), f.get('asset'), [d['check'] for d in f['findings'] if d['severity'] == 'error']) for f in r['files']])" "$top/mtl.json")" = \
	"1 [('loose/stray_tex.png', None, None, None, []), ('tex/hero_tex.png', 'diffuse', 'body', 'model/hero.obj', ['darkness'])]"

# docs/precommit.md's example: a studio file of three lines changes three
# things and keeps every default (the too-dark map still fails darkness)
printf '[rule studio]\nrole = diffuse\nhistogram.p50_min = 0.001\n' >art/lightable.rules
"$LIGHTABLE" hook install -- --rules art/lightable.rules >install.out 2>&1
check "hook install -- --rules art/lightable.rules (the docs' example)" [ $? = 0 ]
git commit -q -m "dark" >commit.out 2>&1
rc=$?
check "studio overrides: the commit is still refused by the defaults' darkness rule" \
	sh -c "[ $rc != 0 ] && grep -q 'maps/drake_body.png: error: darkness' commit.out"
check "studio overrides: their one key took effect (no p50 warning)" sh -c "! grep -q 'histogram.p50' commit.out"
check "studio overrides: the summary names both layers" grep -q "(rules '.*/rules' + 'art/lightable.rules')" commit.out

# the repository's rules/ come from the index: staged, they apply; the
# working copy's later edit does not
mkdir rules
printf '[rule relaxed]\nrole = skin diffuse\ndarkness.severity = warning\n' >rules/10-studio.rules
git add rules
printf '[rule relaxed]\nrole = skin diffuse\ndarkness.severity = error\n' >rules/10-studio.rules
"$LIGHTABLE" check --staged >staged.out 2>&1
rc=$?
check "repository rules/ from the index: the staged relaxation applies (exit 0, a warning)" \
	sh -c "[ $rc = 0 ] && grep -q 'maps/drake_body.png: warning: darkness' staged.out"
"$LIGHTABLE" check maps/drake_body.png chars/drake/drake.asset >plain.out 2>&1
check "repository rules/ outside --staged: picked up from the working copy" \
	grep -q "(rules '.*' + 'rules')" plain.out

# an option the hook could never run is refused at install, and no hook is written
rm -f "$(git rev-parse --git-path hooks)/pre-commit"
"$LIGHTABLE" hook install -- --rulez x >install.out 2>&1
rc=$?
check "hook install -- --rulez x: refused (exit 2) naming the option" \
	sh -c "[ $rc = 2 ] && grep -q \"unknown option '--rulez'\" install.out && grep -q 'not installed' install.out"
check "...and no hook written" sh -c "[ ! -e \"\$(git rev-parse --git-path hooks)/pre-commit\" ]"
printf '[rule x]\nmatch = *\ndarkness.lvl = 1\n' >art/typo.rules
"$LIGHTABLE" hook install -- --rules art/typo.rules >install.out 2>&1
rc=$?
check "hook install with a rule file with a typo: refused with its line" \
	sh -c "[ $rc = 3 ] && grep -q 'art/typo.rules:3: unknown key' install.out"
cd "$top"

# outside a repository: a one-line error, exit >= 2
mkdir norepo && cd norepo
expect_error "hook install outside a repository" "not a git repository" "" -- hook install
expect_error "check --staged outside a repository" "not a git repository" "" -- check --staged
cd "$top"

# -- the pre-commit framework --------------------------------------------------
# A local copy of lightable's hook definition as the framework's "remote"
# repository (cloned offline from a path), and 'lightable' on PATH, as the
# framework's 'language: system' expects.
if command -v pre-commit >/dev/null 2>&1; then
	export PRE_COMMIT_HOME="$top/pre-commit-cache"
	mkdir bin hooksrepo
	ln -s "$LIGHTABLE" bin/lightable
	cp "$LIGHTABLE_ROOT/.pre-commit-hooks.yaml" hooksrepo/
	(cd hooksrepo && git init -q . && git add . && git commit -q -m hooks)
	rev=$(cd hooksrepo && git rev-parse HEAD)
	mkdir fw && cd fw && git init -q . && mkdir textures
	printf 'repos:\n- repo: %s\n  rev: %s\n  hooks:\n  - id: lightable-check\n' "$top/hooksrepo" "$rev" \
		>.pre-commit-config.yaml
	PATH="$top/bin:$PATH" pre-commit install >install.out 2>&1
	rc=$?
	check "pre-commit install" [ "$rc" = 0 ]
	cp "$top/bad_diffuse.png" textures/hero_diffuse.png
	cp "$top/good_diffuse.png" textures/head_diffuse.png
	git add .pre-commit-config.yaml textures
	PATH="$top/bin:$PATH" git commit -q -m "framework: bad map" >commit.out 2>&1
	rc=$?
	check "framework: commit with a too-dark map refused" [ "$rc" != 0 ]
	check "framework: names the hook and the file" \
		sh -c "grep -q 'lightable check (texture maps)' commit.out && grep -q 'textures/hero_diffuse.png.*darkness' commit.out"
	echo "--- what the artist saw (framework):"; cat commit.out; echo "---"
	cp "$top/fixed_diffuse.png" textures/hero_diffuse.png
	git add textures/hero_diffuse.png
	PATH="$top/bin:$PATH" git commit -q -m "framework: fixed" >commit.out 2>&1
	rc=$?
	check "framework: accepted after the fix" [ "$rc" = 0 ]
	[ "$rc" = 0 ] || cat commit.out
	cd "$top"
else
	fail "the pre-commit framework is not installed (make deps-test installs Debian's pre-commit)"
fi

finish
