#!/bin/sh
# startup.sh - the '## start-up' section of docs/benchmarks.md: what a start
# of lightable costs, where that time goes, and what the link options and
# loading OpenImageIO on demand (io/image_io_plugin.h) change.
#
#   sh tests/bench/startup.sh BUILD FRAGMENT.md      (run.sh calls it)
#
# 'linked' variants are this build's own objects linked the way lightable
# was before OpenImageIO became a module: libOpenImageIO a DT_NEEDED of the
# executable, so its libraries load at every start (the module is then
# dlopen'ed over libraries already there); with each set of link options.
# So 'before' and 'after' are the same code, and only the linking differs.
set -eu
BUILD=$1
FRAG=$2
. "$BENCH_ROOT/tests/bench/lib.sh"

LT=$BUILD/lightable
DEC=$BUILD/bench/decode_only
W=$BENCH_SECTION_WORK
OBJ=$BENCH_ROOT/build
REPEAT=15
[ "$BENCH_QUICK" = 1 ] && REPEAT=3
for f in "$LT" "$DEC" "$OBJ/obj/tool/cli/main.o"; do
	[ -e "$f" ] || bench_die "no '$f'; run 'make bench'"
done
command -v oiiotool >/dev/null 2>&1 || bench_die "no oiiotool (Debian package 'openimageio-tools')"
have_perf=0
command -v perf >/dev/null 2>&1 && perf stat -o /dev/null true >/dev/null 2>&1 && have_perf=1
: >"$W/commands"
sec_started=$(date -u '+%Y-%m-%d %H:%M:%S UTC')
sec_t0=$(date +%s)
sec_load0=$(cut -d' ' -f1-3 /proc/loadavg)

# the objects lightable is made of (--version reads no image: the module is never looked for)
# (only those whose source is in the tree: a build folder can hold objects of files since moved)
objs=
for o in $(find "$OBJ/obj/tool" -name '*.o' ! -path '*/cli/main.o' ! -name image_oiio.o | sort); do	# image_oiio.o: the module's (pic/)
	src=$BENCH_ROOT/${o#"$OBJ/obj/"}
	src=${src%.o}
	[ -f "$src.c" ] || [ -f "$src.cpp" ] || continue
	objs="$objs $o"
done
# the tool's own link line (the Makefile's LDLIBS), with OpenImageIO before it
tool_libs=$(make -s -C "$BENCH_ROOT" print-ldlibs) || bench_die "cannot read the Makefile's LDLIBS"
libs="-Wl,--no-as-needed $(pkg-config --libs OpenImageIO) -Wl,--as-needed $tool_libs"
link() { # NAME FLAGS...: W/NAME, linked with OpenImageIO at start
	_n=$1
	shift
	# shellcheck disable=SC2086
	c++ "$@" -o "$W/$_n" "$OBJ/obj/tool/cli/main.o" $objs $libs || bench_die "cannot link the '$_n' variant"
}
link linked-plain
link linked-O1-as-needed -Wl,-O1 -Wl,--as-needed
link linked-now -Wl,-z,now
link linked-lazy -Wl,-z,lazy
oiiotool --pattern constant:color=0.5,0.5,0.5 16x16 3 -d uint8 -o "$W/tiny.png"

# runs: NAME CMD... each REPEAT times, in turns with the others (one list per name)
VARIANTS="plain O1-as-needed now lazy"
r=0
while [ $r -lt "$REPEAT" ]; do
	r=$((r + 1))
	for v in $VARIANTS; do
		/usr/bin/time -f '%e %U %S %M %R' -a -o "$W/linked-$v.runs" "$W/linked-$v" --version >/dev/null
	done
	/usr/bin/time -f '%e %U %S %M %R' -a -o "$W/module-version.runs" "$LT" --version >/dev/null
	/usr/bin/time -f '%e %U %S %M %R' -a -o "$W/module-decode.runs" "$DEC" "$W/tiny.png" >/dev/null
	/usr/bin/time -f '%e %U %S %M %R' -a -o "$W/module-png.runs" "$DEC" --png "$W/tiny.png" >/dev/null
done
med() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
wall() { awk '{ print $1 }' "$1" | med; }
cpu() { awk '{ printf "%.3f\n", $2 + $3 }' "$1" | med; }
rss() { awk '{ printf "%.0f\n", $4 / 1024 }' "$1" | med; }
faults() { awk '{ print $5 }' "$1" | med; }
row() { # LABEL RUNS LIBS
	echo "| $1 | $(wall "$2") | $(cpu "$2") | $(rss "$2") MiB | $(faults "$2") | $3 |"
}
nlibs() { ldd "$1" | grep -c '=>' || true; }
nreloc=$(LD_DEBUG=statistics "$W/linked-plain" --version 2>&1 >/dev/null | sed -n 's/.*final number of relocations: *\([0-9]*\).*/\1/p' | tail -n 1)
nreloc_new=$(LD_DEBUG=statistics "$LT" --version 2>&1 >/dev/null | sed -n 's/.*final number of relocations: *\([0-9]*\).*/\1/p' | tail -n 1)
# where the time of a start with OpenImageIO goes
if [ "$have_perf" = 1 ]; then
	perf record -q -F 20000 -o "$W/perf.data" -- "$W/linked-plain" --version >/dev/null 2>"$W/perf.err" || have_perf=0
fi
if [ "$have_perf" = 1 ]; then
	perf report -i "$W/perf.data" --no-children --sort dso,sym -g none 2>/dev/null |
		awk '/%/ && !/^#/ { p = $1; sub(/%/, "", p); d = $2; $1 = ""; $2 = ""; $3 = ""; print p "\t" d "\t" $0 }' >"$W/perf.tsv"
	awk -F'\t' '
	{
		p = $1; d = $2; s = $3; c = "constructors and the rest of the libraries";
		if (d ~ /^ld-linux/ && s ~ /(do_lookup_x|_dl_lookup_symbol_x|check_match|_dl_relocate_object|strcmp|_dl_name_match)/) c = "relocation: symbol lookups (ld.so)";
		else if (d ~ /^ld-linux/) c = "loading the objects (ld.so: mapping, dependencies)";
		else if (d ~ /kernel/ && s ~ /(fault|clear_page|alloc_pages|filemap|do_wp_page|folio)/) c = "page faults (kernel)";
		else if (d ~ /kernel/) c = "system calls: mmap, mprotect, open (kernel)";
		else if (d ~ /^libc/) c = "libc (malloc in constructors, string functions)";
		sum[c] += p
	}
	END { for (c in sum) printf "%s\t%.1f\n", c, sum[c] }' "$W/perf.tsv" | sort -t'	' -k2 -rn >"$W/perf.parts"
fi
LD_DEBUG=bindings LD_DEBUG_OUTPUT="$W/bind" "$W/linked-plain" --version >/dev/null 2>&1 || true
cat "$W"/bind.* 2>/dev/null | sed -n 's/.* to \([^ ]*\) \[.*/\1/p' | sort | uniq -c | sort -rn | head -n 3 >"$W/bindings-top.txt"
nbind=$(cat "$W"/bind.* 2>/dev/null | grep -c ' to ' || true)
rm -f "$W"/bind.*
sec_load1=$(cut -d' ' -f1-3 /proc/loadavg)

{
	echo "## start-up"
	echo
	echo "This section: started $sec_started, $(($(date +%s) - sec_t0)) s; \`$("$LT" --version | head -n 1)\` of commit"
	echo "$(git -C "$BENCH_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown); load average $sec_load0 at its start, $sec_load1 at its end."
	echo
	echo "What a start of lightable costs before it does anything: \`--version\` (and, for the module,"
	echo "\`decode_only\` of a 16x16 PNG, which loads it), $REPEAT runs each in turns, medians. *linked*:"
	echo "this build's objects linked as lightable was before OpenImageIO became a module loaded on"
	echo "first use (\`io/image_io_plugin.h\`), with the link options named; the same code, linked"
	echo "differently. Minor faults: page faults served without I/O."
	echo
	echo "| run | wall s | CPU s | max RSS | minor faults | shared libraries |"
	echo "|---|---:|---:|---:|---:|---:|"
	row "linked: \`--version\`, default options" "$W/linked-plain.runs" "$(nlibs "$W/linked-plain")"
	row "linked: \`-Wl,-O1 -Wl,--as-needed\`" "$W/linked-O1-as-needed.runs" "$(nlibs "$W/linked-O1-as-needed")"
	row "linked: \`-Wl,-z,now\`" "$W/linked-now.runs" "$(nlibs "$W/linked-now")"
	row "linked: \`-Wl,-z,lazy\`" "$W/linked-lazy.runs" "$(nlibs "$W/linked-lazy")"
	row "**lightable: \`--version\`** (OpenImageIO not loaded)" "$W/module-version.runs" "$(nlibs "$LT")"
	row "lightable's first image read through OpenImageIO: \`decode_only tiny.png\`" "$W/module-decode.runs" "$(nlibs "$LT") + $(nlibs "$(dirname "$LT")/lightable-oiio.so")"
	row "the same PNG through libpng directly, as \`check\` reads it: \`decode_only --png tiny.png\`" "$W/module-png.runs" "$(nlibs "$LT")"
	echo
	echo "A start that loads OpenImageIO makes $nreloc symbol relocations (LD_DEBUG=statistics;"
	echo "$nreloc_new without it), most of them in the libraries OpenImageIO was built with; of"
	echo "the $nbind symbol bindings (LD_DEBUG=bindings) the most go to:"
	echo "$(awk '{ printf "%s%s %s", (NR > 1 ? "; " : ""), $2, $1 }' "$W/bindings-top.txt" | sed 's#/lib/x86_64-linux-gnu/##g')."
	echo "The link options change nothing that can be measured: the executable's own"
	echo "relocations are a few thousand of them, and Debian links most of those libraries with"
	echo "\`-z now\` already (their lookups happen at start whatever the executable asks; \`-z lazy\`"
	echo "only defers the executable's own). \`--hash-style=gnu\` is the toolchain's default, and"
	echo "prelinking is not something Debian supports. What helps is not loading the libraries at"
	echo "all when no image is read: \`--version\`, \`help\`, \`hook install\` and a pre-commit whose"
	echo "maps are all cached never load OpenImageIO; PNG files are read by libpng directly"
	echo "(tool/io/image_png.c), so a check of PNG maps never loads it either, and \`check\` starts"
	echo "loading it on its second core, while it reads the cache, only when a map is in another format."
	echo
	if [ "$have_perf" = 1 ]; then
		echo "Where a start with OpenImageIO goes (\`perf record\` of the linked \`--version\`, share of samples):"
		echo
		echo "| part | share |"
		echo "|---|---:|"
		awk -F'\t' '{ printf "| %s | %.1f%% |\n", $1, $2 }' "$W/perf.parts"
		echo
	fi
	echo "### Reproduce"
	echo
	echo '```'
	echo "c++ [-Wl,-O1 -Wl,--as-needed | -Wl,-z,now | -Wl,-z,lazy] -o linked build/obj/tool/*/*.o -Wl,--no-as-needed \$(pkg-config --libs OpenImageIO) -Wl,--as-needed ...    # lightable's objects, OpenImageIO at start"
	echo "/usr/bin/time ./linked --version; /usr/bin/time build/lightable --version; /usr/bin/time build/bench/decode_only tiny.png; /usr/bin/time build/bench/decode_only --png tiny.png"
	echo "LD_DEBUG=statistics ./linked --version; LD_DEBUG=bindings ./linked --version; perf record -F 20000 -- ./linked --version"
	echo '```'
} >"$FRAG"
