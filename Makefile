# lightable - texture pipeline tool for game characters.
#
#   make              build build/lightable (release)
#   make deps         install missing Debian packages (as root) or print the command
#   make demo         bake the bundled samples into build/demo/
#   make test         unit + end-to-end tests under ASan/UBSan (build/asan/)
#   make bench        benchmarks; tables into docs/benchmarks.md
#   make install PREFIX=/usr/local
#
# Layout of objects follows meshoptimizer: one build folder per config,
# separate C and C++ flags, -MMD -MP dependency files.

# == USER SETTINGS ==========================================================
config  ?= release
PREFIX  ?= /usr/local
CC      ?= cc
CXX     ?= c++
CWARN    = -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wno-unused-parameter
CXXWARN  = -Wall -Wextra -Werror -Wno-unused-parameter
# == END OF USER SETTINGS ===================================================

VERSION := 0.1.0
INIH_VERSION := $(shell pkg-config --modversion inih 2>/dev/null)

ifeq ($(filter $(config),release sanitize),)
$(error unknown config '$(config)': use config=release (the default) or config=sanitize)
endif

ifeq ($(config),sanitize)
BUILD    = build/asan
OPT      = -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
# The executables also load OpenImageIO at start here, so its libraries get
# their thread-local storage then: GCC 12's LeakSanitizer misreads the
# dynamic TLS of libraries dlopen'ed later ("Tracer caught signal 11" at
# exit).  The module is still dlopen'ed, through the same code.
LDSAN    = -fsanitize=address,undefined
LDSAN_OIIO = -Wl,--no-as-needed $(OIIO_LIBS) -Wl,--as-needed
else
BUILD    = build
OPT      = -O2 -g
LDSAN    =
LDSAN_OIIO =
endif

# Debian packages the tool builds against (and the font its labels use),
# and what tests and benches add.
DEPS_BUILD = build-essential pkg-config libopenimageio-dev libopencolorio-dev \
             libopenmesh-dev libembree-dev libinih-dev libcjson-dev \
             libkissfft-dev libpng-dev libopenexr-dev fonts-dejavu-core
DEPS_TEST  = $(DEPS_BUILD) git chromium chromium-driver openimageio-tools pre-commit
DEPS_BENCH = $(DEPS_TEST) blender time
# Held-out real maps for the effective resolution (tests/bench/resolution_heldout.sh):
# photos, paintings and game textures the rules were not tuned on; data only,
# installed without the packages they recommend (the game itself).
DEPS_BENCH_DATA = plasma-workspace-wallpapers ukui-wallpapers colobot-common-textures

PKG_CFLAGS := $(shell pkg-config --cflags OpenImageIO OpenColorIO inih libcjson kissfft-float zlib nettle libpng 2>/dev/null)
# OpenImageIO is linked only into the module io/image_oiio.cpp becomes
# (io/image_io_plugin.h): its ~260 libraries are loaded when an image is
# read, not at every start.
PKG_LIBS   := $(shell pkg-config --libs OpenColorIO inih libcjson kissfft-float zlib nettle libpng 2>/dev/null)
# OpenEXR's C core alone (io/image_exr.c), not the C++ libraries its .pc
# lists: libOpenEXRCore needs only libz
EXR_LIBS   := $(filter -lOpenEXRCore%,$(shell pkg-config --libs OpenEXR 2>/dev/null))
OIIO_LIBS  := $(shell pkg-config --libs OpenImageIO 2>/dev/null)
# major.minor.patch, as the headers spell it (Debian's .pc says 2.4.7.1)
OIIO_VERSION := $(shell pkg-config --modversion OpenImageIO 2>/dev/null | cut -d. -f1-3)

# One header per -dev package: a missing package is named before anything
# compiles, not left to a missing-header error (make deps installs them).
DEV_HEADERS = libopenimageio-dev:OpenImageIO/imageio.h libopencolorio-dev:OpenColorIO/OpenColorIO.h \
              libopenmesh-dev:OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh libembree-dev:embree3/rtcore.h \
              libinih-dev:ini.h libcjson-dev:cjson/cJSON.h libkissfft-dev:kissfft/kiss_fft.h \
              libpng-dev:png.h libopenexr-dev:OpenEXR/openexr.h

CPPFLAGS = -Itool -DLIGHTABLE_VERSION='"$(VERSION)"' -DLIGHTABLE_INIH_VERSION='"$(INIH_VERSION)"' \
           -DLIGHTABLE_OIIO_VERSION='"$(OIIO_VERSION)"' -D_POSIX_C_SOURCE=200809L
# -fno-math-errno -fno-trapping-math: the tool reads neither errno after
# libm calls nor FP exception flags, and GCC then compiles sqrtf inline and
# if-converts selects, so loops like the bake's ray directions vectorise.
# Values do not change: no reassociation, no contraction (no FMA at -O2
# on x86-64), signed zeros and NaN kept.
CFLAGS   = -std=c11 $(OPT) -fopenmp -fno-math-errno -fno-trapping-math $(CWARN) $(PKG_CFLAGS)
CXXFLAGS = -std=c++17 $(OPT) $(CXXWARN) $(PKG_CFLAGS)
# -O1: the linker's optimised hash tables; --as-needed: no DT_NEEDED for a
# library nothing calls (docs/benchmarks.md, "Start-up")
LDFLAGS  = -Wl,-O1 -Wl,--as-needed
LDLIBS   = $(PKG_LIBS) $(EXR_LIBS) -lOpenMeshCore -lembree3 -lgomp -lm -lpthread

TOOL_C   := $(sort $(wildcard tool/*/*.c))
TOOL_CXX := $(filter-out tool/io/image_oiio.cpp,$(sort $(wildcard tool/io/*.cpp)))
MAIN_OBJ := $(BUILD)/obj/tool/cli/main.o
LIB_OBJS := $(filter-out $(MAIN_OBJ),$(patsubst %.c,$(BUILD)/obj/%.o,$(TOOL_C)) \
            $(patsubst %.cpp,$(BUILD)/obj/%.o,$(TOOL_CXX)))
# the OpenImageIO module: the adapter and the core files it calls, as PIC
PLUGIN      := $(BUILD)/lightable-oiio.so
PLUGIN_OBJS := $(BUILD)/pic/tool/io/image_oiio.o $(BUILD)/pic/tool/io/image_format.o $(BUILD)/pic/tool/core/error.o \
               $(BUILD)/pic/tool/core/image.o $(BUILD)/pic/tool/core/fsutil.o

UNIT_SRC  := $(sort $(wildcard tests/unit/test_*.c))
UNIT_BINS := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(UNIT_SRC))
BENCH_SRC := $(sort $(wildcard tests/bench/*.c))
BENCH_BINS:= $(patsubst tests/bench/%.c,$(BUILD)/bench/%,$(BENCH_SRC))
TOOLS_SRC := $(sort $(wildcard tests/tools/*.c))
TOOLS_BINS:= $(patsubst tests/tools/%.c,$(BUILD)/tools/%,$(TOOLS_SRC))
SAMPLE_GEN:= $(BUILD)/samples/make_samples

ifndef V
QUIET_CC  = @echo '   ' CC  $@;
QUIET_CXX = @echo '   ' CXX $@;
QUIET_LD  = @echo '   ' LD  $@;
endif

all: $(BUILD)/lightable $(PLUGIN)

# what the tool links, for the start-up bench's relinked variants (tests/bench/startup.sh)
print-ldlibs:
	@echo $(LDLIBS)

$(BUILD)/lightable: $(MAIN_OBJ) $(LIB_OBJS)
	$(QUIET_LD)$(CXX) $(LDFLAGS) -o $@ $^ $(LDSAN) $(LDSAN_OIIO) $(LDLIBS)

# -Bsymbolic: the module's calls bind inside it, never to the executable's
# forwarding functions of the same names (io/image_io_load.c)
$(PLUGIN): $(PLUGIN_OBJS)
	$(QUIET_LD)$(CXX) -shared -Wl,-Bsymbolic $(LDFLAGS) -o $@ $^ $(LDSAN) $(OIIO_LIBS) -lz -lm

$(BUILD)/.dev-packages:
	@missing=; for pair in $(DEV_HEADERS); do \
		echo "#include <$${pair#*:}>" | $(CXX) -std=c++17 $(PKG_CFLAGS) -E -x c++ - >/dev/null 2>&1 || \
			missing="$$missing $${pair%%:*}"; \
	done; \
	if [ -n "$$missing" ]; then \
		echo "missing Debian packages:$$missing"; \
		echo "  run 'make deps' as root, or: apt-get update && apt-get install -y$$missing"; exit 1; \
	fi
	@mkdir -p $(dir $@) && touch $@

$(BUILD)/obj/%.o: %.c | $(BUILD)/.dev-packages
	@mkdir -p $(dir $@)
	$(QUIET_CC)$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/obj/%.o: %.cpp | $(BUILD)/.dev-packages
	@mkdir -p $(dir $@)
	$(QUIET_CXX)$(CXX) $(CPPFLAGS) $(CXXFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/pic/%.o: %.c | $(BUILD)/.dev-packages
	@mkdir -p $(dir $@)
	$(QUIET_CC)$(CC) $(CPPFLAGS) $(CFLAGS) -fPIC -MMD -MP -c -o $@ $<

$(BUILD)/pic/%.o: %.cpp | $(BUILD)/.dev-packages
	@mkdir -p $(dir $@)
	$(QUIET_CXX)$(CXX) $(CPPFLAGS) $(CXXFLAGS) -fPIC -MMD -MP -c -o $@ $<

$(BUILD)/tests/%: $(BUILD)/obj/tests/unit/%.o $(LIB_OBJS) | $(PLUGIN)
	@mkdir -p $(dir $@)
	$(QUIET_LD)$(CXX) $(LDFLAGS) -o $@ $^ $(LDSAN) $(LDSAN_OIIO) $(LDLIBS)

$(BUILD)/bench/%: $(BUILD)/obj/tests/bench/%.o $(LIB_OBJS) | $(PLUGIN)
	@mkdir -p $(dir $@)
	$(QUIET_LD)$(CXX) $(LDFLAGS) -o $@ $^ $(LDSAN) $(LDSAN_OIIO) $(LDLIBS)

# helpers the end-to-end tests run (tests/tools/*.c), linked like the unit tests
$(BUILD)/tools/%: $(BUILD)/obj/tests/tools/%.o $(LIB_OBJS) | $(PLUGIN)
	@mkdir -p $(dir $@)
	$(QUIET_LD)$(CXX) $(LDFLAGS) -o $@ $^ $(LDSAN) $(LDSAN_OIIO) $(LDLIBS)

$(SAMPLE_GEN): $(BUILD)/obj/samples/make_samples.o $(LIB_OBJS) | $(PLUGIN)
	@mkdir -p $(dir $@)
	$(QUIET_LD)$(CXX) $(LDFLAGS) -o $@ $^ $(LDSAN) $(LDSAN_OIIO) $(LDLIBS)

# -- packages ---------------------------------------------------------------
# Installs what is missing with apt-get when run as root; otherwise prints
# the exact command.  The optional second argument goes to apt-get install.
define install_missing
	@missing=$$(for p in $(1); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | \
		grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
		if [ "$$(id -u)" = 0 ]; then \
			echo "installing:" $$missing; \
			apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(2) $$missing >/dev/null || exit 1; \
		else \
			echo "missing Debian packages; run as root:"; \
			echo "  apt-get update && apt-get install -y" $(2) $$missing; exit 1; \
		fi; \
	fi
endef

deps:
	$(call install_missing,$(DEPS_BUILD))
deps-test:
	$(call install_missing,$(DEPS_TEST))
deps-bench:
	$(call install_missing,$(DEPS_BENCH))
	$(call install_missing,$(DEPS_BENCH_DATA),--no-install-recommends)

# -- samples and demo -------------------------------------------------------
samples: deps
	@$(MAKE) --no-print-directory $(SAMPLE_GEN)
	@$(SAMPLE_GEN) samples

demo: deps
	@$(MAKE) --no-print-directory all $(SAMPLE_GEN)
	@sh samples/demo.sh $(BUILD)/lightable $(SAMPLE_GEN) build/demo

# -- tests ------------------------------------------------------------------
# The whole suite runs on the sanitizer build; tests/run.sh prints the
# closing 'N passed, N failed' line and exits non-zero on any failure.
test: deps-test
	@$(MAKE) --no-print-directory config=sanitize test-bins
	@$(MAKE) --no-print-directory all
	@sh tests/run.sh build/asan

test-bins: $(BUILD)/lightable $(PLUGIN) $(UNIT_BINS) $(TOOLS_BINS) $(SAMPLE_GEN)

# -- benchmarks -------------------------------------------------------------
bench: deps-bench
	@$(MAKE) --no-print-directory all $(BENCH_BINS) $(SAMPLE_GEN)
	@sh tests/bench/run.sh $(BUILD) docs/benchmarks.md

# -- install ----------------------------------------------------------------
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/lightable $(DESTDIR)$(PREFIX)/lib/lightable
	install -m 755 $(BUILD)/lightable $(DESTDIR)$(PREFIX)/bin/lightable
	install -m 644 $(PLUGIN) $(DESTDIR)$(PREFIX)/lib/lightable/lightable-oiio.so
	cp -R rules presets $(DESTDIR)$(PREFIX)/share/lightable/

# Every header must stand alone as C11; the adapter headers also as C++17.
check-headers:
	@for h in tool/*/*.h; do \
		echo "#include \"$$h\"" | $(CC) $(CPPFLAGS) -std=c11 $(CWARN) -fsyntax-only -xc - || exit 1; \
	done; \
	for h in tool/io/*.h tool/core/error.h tool/core/image.h tool/core/mesh.h; do \
		echo "#include \"$$h\"" | $(CXX) $(CPPFLAGS) -std=c++17 $(CXXWARN) -fsyntax-only -xc++ - || exit 1; \
	done; echo "headers ok"

clean:
	rm -rf build

-include $(shell find build -name '*.d' 2>/dev/null)
.PHONY: all deps deps-test deps-bench samples demo test test-bins bench install check-headers clean print-ldlibs
.SECONDARY:
