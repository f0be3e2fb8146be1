#!/bin/sh
# resolution_heldout.sh - the '## resolution_heldout' section of
# docs/benchmarks.md: the effective resolution (issue 9.1) on real maps
# that are not in ../shared and that the rules were not written for, from
# three Debian packages 'make bench' installs (DEPS_BENCH_DATA): KDE's and
# UKUI's wallpapers (photos and digital paintings) and colobot's game
# textures (painted and hard-surface maps, character faces).
#
# Two sets, kept apart on purpose:
#   TUNE      the 9 maps first run at 085e900, on which false sources were
#             found and then cut (stop 18): no longer unseen;
#   VALIDATE  18 maps first run at 5d91f32, after that stop's rules for
#             false and soft sources were final; the rounding-noise floor
#             (sharpness_blur.c, NOISE_MARGIN) came after, knowing them.
# For each, BUILD/bench/resolution 256 (the confusion table on the centre
# 256 crop, summarised per map: size, what the original reads, readings
# off of 120) and BUILD/bench/resolution sweep (originals at 256, 512,
# 1024 crops on a 3 x 3 grid: how many read under 0.9, how many are
# found enlarged, which).  The truth of an enlarged axis is 1 / factor, so
# a map whose original already reads soft (photos with depth of field,
# soft paintings) misses cells by its own softness: the table shows what
# its original reads next to the count, and the count against the
# content's truth (min(1 / factor, what the original reads along the
# axis); resolution.c).
#
#   sh tests/bench/resolution_heldout.sh BUILD FRAGMENT.md      (run.sh calls it)
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

BIN=$BUILD/bench/resolution
[ -x "$BIN" ] || bench_die "no '$BIN'; run 'make bench'"
S=/usr/share
WP=$S/wallpapers
TX=$S/games/colobot/textures
TUNE="$WP/Path/contents/images/2560x1600.jpg
$WP/Autumn/contents/images/2560x1600.jpg
$WP/FallenLeaf/contents/images/2560x1600.jpg
$WP/Kite/contents/images/2560x1600.jpg
$WP/ColorfulCups/contents/images/2560x1600.jpg
$TX/objects/wood01.png
$TX/objects/human.png
$TX/objects/face01.png
$S/games/colobot/mods/AltTextures/textures/objects/roller.png"
VALIDATE="$WP/summer_1am/contents/images/2560x1600.jpg
$WP/ColdRipple/contents/images/2560x1600.jpg
$WP/OneStandsOut/contents/images/2560x1600.jpg
$WP/EveningGlow/contents/images/2560x1600.jpg
$WP/DarkestHour/contents/images/2560x1600.jpg
$WP/PastelHills/contents/images/3200x2000.jpg
$S/backgrounds/string.jpg
$S/backgrounds/the-mouse.jpg
$S/backgrounds/rhythm.jpg
$TX/objects/cellar01.png
$TX/mix01.png
$TX/desert4.png
$TX/roca2.png
$TX/rocb2.png
$TX/green01.png
$TX/objects/kid.png
$TX/objects/mother.png
$TX/objects/face02.png"
if [ "$BENCH_QUICK" = 1 ]; then
	TUNE=$(echo "$TUNE" | head -n 2)
	VALIDATE=$(echo "$VALIDATE" | head -n 2)
fi
for f in $TUNE $VALIDATE; do
	[ -f "$f" ] || bench_die "no map '$f' (run 'make deps-bench' as root: it installs $(
		echo "$f" | sed 's|.*/wallpapers/.*|plasma-workspace-wallpapers|; s|.*/backgrounds/.*|ukui-wallpapers|; s|.*/colobot/.*|colobot-common-textures|'))"
done

W=$BENCH_SECTION_WORK
t0=$(date +%s)
for set in TUNE VALIDATE; do
	eval "maps=\$$set"
	bench_log "resolution_heldout: $set, the confusion table on 256 crops"
	# shellcheck disable=SC2086
	"$BIN" 256 $maps >"$W/$set.table.md"
	bench_log "resolution_heldout: $set, the originals sweep"
	# shellcheck disable=SC2086
	"$BIN" sweep $maps >"$W/$set.sweep.md"
done
t1=$(date +%s)

# One row per map: the bench prints each map's heading ('#### NAME (...;
# the original reads U / V)') and its count, in the order given; the name
# shown is the path below /usr/share, since the wallpapers' files are all
# called by their size.
summary() {
	echo "$1" | awk -v s="$S/" 'FNR == NR { sub(s, ""); path[++n] = $0; next }
		/^#### / { i++; orig = $0; sub(/.*the original reads /, "", orig); sub(/\).*/, "", orig)
			   crop = $0; sub(/.*centre /, "", crop); sub(/;.*/, "", crop) }
		/readings \(u and v apart\) of this map outside/ { c = $0; sub(/.*\(/, "", c); sub(/ of the content.*/, "", c)
			   printf "| %s | %s | %s | %s of %s | %s |\n", path[i], crop, orig, $1, $3, c }' \
		- "$2"
}
# The sweep's crops found enlarged, named by path: its lines for a map
# ('- NAME CROP: U / V (found enlarged)') come before that map's count line
# ('NAME: K of N crops under ...').
found() {
	echo "$1" | awk -v s="$S/" 'FNR == NR { sub(s, ""); path[++n] = $0; next }
		/^- .*\(found enlarged\)/ { sub(/^- [^ ]* /, ""); held[++h] = $0; next }
		/ crops under 0\.90 on an axis/ { i++; for (k = 1; k <= h; k++) printf "- %s %s\n", path[i], held[k]; h = 0 }' \
		- "$2"
}
{
	echo "## resolution_heldout"
	echo
	echo "The effective resolution on real maps outside \`../shared\`, from Debian's"
	echo "\`plasma-workspace-wallpapers\`, \`ukui-wallpapers\` and \`colobot-common-textures\`"
	echo "(installed by \`make deps-bench\`). *Tune*: the 9 maps on which false sources were"
	echo "found (stop 18) and cut from 4 to 2. *Validate*: 18 maps first run after those rules"
	echo "were final, at 5d91f32; the rounding-noise floor was made after that run, knowing"
	echo "it (\`docs/measurements.md\`, \"Held-out maps\"). Per map, the centre 256 crop's"
	echo "confusion table (as in \`## resolution\`: 6 filters x 5 factors, both axes and v"
	echo "only, truth 1 / factor) summarised as the readings off of the 120 less those not"
	echo "measurable (no detail above the 8-bit rounding noise), and against the content's"
	echo "truth (an enlarged axis: min(1 / factor, what the original reads along it)); then"
	echo "the originals sweep. $((t1 - t0)) s; commands:"
	echo
	echo "    build/bench/resolution 256 MAP ...      # tests/bench/resolution_heldout.sh"
	echo "    build/bench/resolution sweep MAP ..."
	for set in TUNE VALIDATE; do
		eval "maps=\$$set"
		echo
		if [ $set = TUNE ]; then echo "### Tune"; else echo "### Validate"; fi
		echo
		echo "| map (below /usr/share) | crop | the original reads (u / v) | readings off, of those measured | against the content's truth |"
		echo "|---|---|---|---:|---:|"
		summary "$maps" "$W/$set.table.md"
		echo
		grep 'enlargement cells outside' "$W/$set.table.md" || true
		echo
		echo "Originals sweep:"
		echo
		grep -E '^[0-9]+ of [0-9]+ crops of originals' "$W/$set.sweep.md" || true
		if grep -q '(found enlarged)' "$W/$set.sweep.md"; then
			echo
			echo "Crops found enlarged:"
			echo
			found "$maps" "$W/$set.sweep.md"
		fi
	done
} >"$FRAG"
