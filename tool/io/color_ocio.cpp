/*
 * color_ocio.cpp - colour spaces through OpenColorIO 2.1 (contract: color.h).
 *
 * Invariants: no OpenColorIO type or exception leaves this file; every
 * error names the config file in use.  Nothing is cached globally: a
 * struct color_config owns its OCIO::Config, whose own processor cache
 * (guarded by OpenColorIO's mutex) makes repeated conversions cheap, so one
 * config may be used from several threads at once.  Its display and view
 * name queries are not safe that way: in OpenColorIO 2.1 getDisplay(),
 * getDefaultDisplay() and getView() return pointers into lists the config
 * rebuilds on each call, and check's parallel thumbnails read a freed name
 * (AddressSanitizer, 8 runs in 40 of a check of 35 maps); so names_lock
 * serialises every name query, and the names leave it as std::string.
 *
 * Pixels are converted in place through a CPU processor on a packed float
 * image desc of three channels whose x stride is the caller's channel
 * count, so a 4th channel and beyond (alpha) are never touched.  One- and
 * two-channel (grey, grey+alpha) pixels go through an RGB scratch buffer
 * with R = G = B and come back as the mean of the three results (equal to
 * each of them for the neutral-preserving transforms of the bundled config).
 */
#include <OpenColorIO/OpenColorIO.h>

#include <mutex>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "color.h"
#include "shim.hh"
#include "../core/fsutil.h"

namespace OCIO = OCIO_NAMESPACE;

struct color_config {
	OCIO::ConstConfigRcPtr config;
	mutable std::mutex names_lock;	/* display and view name queries (top comment) */
	std::string source;		/* path of the config file */
	std::string linear;		/* canonical name of role scene_linear */
};

namespace {

/* Pixels per row handed to OpenColorIO, and per grey scratch conversion. */
const size_t row_pixels = 4096;
const size_t grey_chunk_pixels = 4096;

int check_config_readable(const char *path, struct error *err)
{
	struct stat st;
	int fd = open(path, O_RDONLY);

	if (fd < 0)
		return error_set(err, ERR_IO, "cannot load colour config '%s': %s", path,
				 strerror(errno));
	if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
		close(fd);
		return error_set(err, ERR_IO, "cannot load colour config '%s': Is a directory", path);
	}
	close(fd);
	return 0;
}

/* OpenColorIO's messages start with "Error: "; the caller's prefix says that already. */
const char *strip_error_prefix(const char *msg)
{
	if (!strncmp(msg, "Error: ", 7))
		return msg + 7;
	return msg;
}

int load_body(const char *cli_path, struct color_config **out, struct error *err)
{
	char bundled[4096];
	const char *env = getenv("OCIO");
	const char *path;

	*out = nullptr;
	if (cli_path && *cli_path) {
		path = cli_path;
	} else if (env && *env) {
		path = env;
	} else {
		if (paths_data_file("ocio/config.ocio", bundled, sizeof(bundled), err))
			return -1;
		path = bundled;
	}
	if (check_config_readable(path, err))
		return -1;

	OCIO::ConstConfigRcPtr config;
	try {
		config = OCIO::Config::CreateFromFile(path);
		config->validate();
	} catch (const OCIO::Exception &e) {
		return error_set(err, ERR_FORMAT, "cannot load colour config '%s': %s", path,
				 strip_error_prefix(e.what()));
	}
	OCIO::ConstColorSpaceRcPtr linear = config->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
	if (!linear)
		return error_set(err, ERR_FORMAT,
				 "colour config '%s' has no scene_linear role", path);

	struct color_config *cfg = new color_config;
	cfg->config = config;
	cfg->source = path;
	cfg->linear = linear->getName();
	*out = cfg;
	return 0;
}

OCIO::ConstColorSpaceRcPtr find_space(const struct color_config *cfg, const char *name)
{
	if (!cfg || !name || !*name)
		return nullptr;
	return cfg->config->getColorSpace(name);
}

int unknown_space(const struct color_config *cfg, const char *name, struct error *err)
{
	return error_set(err, ERR_NOTFOUND, "unknown colour space '%s' in config '%s'",
			 name ? name : "", cfg->source.c_str());
}

/* Applies proc to npixels pixels of 'channels' floats, colour in channels 0..2. */
void apply_processor(const OCIO::ConstProcessorRcPtr &proc, float *pixels, size_t npixels,
		     int channels)
{
	if (proc->isNoOp() || npixels == 0)
		return;
	OCIO::ConstCPUProcessorRcPtr cpu = proc->getDefaultCPUProcessor();
	if (channels >= 3) {
		/* rows of row_pixels keep OpenColorIO's per-row scratch small */
		const ptrdiff_t fsize = (ptrdiff_t)sizeof(float);
		size_t rows = npixels / row_pixels, rest = npixels % row_pixels;
		if (rows) {
			OCIO::PackedImageDesc desc(pixels, (long)row_pixels, (long)rows, 3,
						   OCIO::BIT_DEPTH_F32, fsize, fsize * channels,
						   fsize * channels * (ptrdiff_t)row_pixels);
			cpu->apply(desc);
		}
		if (rest) {
			OCIO::PackedImageDesc desc(pixels + rows * row_pixels * (size_t)channels,
						   (long)rest, 1, 3, OCIO::BIT_DEPTH_F32, fsize,
						   fsize * channels, fsize * channels * (ptrdiff_t)rest);
			cpu->apply(desc);
		}
		return;
	}
	std::vector<float> scratch(grey_chunk_pixels * 3);
	float *rgb = scratch.data();
	for (size_t start = 0; start < npixels; start += grey_chunk_pixels) {
		size_t n = npixels - start < grey_chunk_pixels ? npixels - start : grey_chunk_pixels;
		float *p = pixels + start * (size_t)channels;
		for (size_t i = 0; i < n; i++)
			rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = p[i * (size_t)channels];
		OCIO::PackedImageDesc desc(rgb, (long)n, 1, 3);
		cpu->apply(desc);
		for (size_t i = 0; i < n; i++)
			p[i * (size_t)channels] = (rgb[3 * i] + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3.0f;
	}
}

int check_pixels(const struct color_config *cfg, const float *pixels, size_t npixels,
		 int channels, struct error *err)
{
	if (!cfg)
		return error_set(err, ERR_INVALID, "no colour config loaded");
	if (channels <= 0 || (npixels > 0 && !pixels))
		return error_set(err, ERR_INVALID, "cannot convert colours: %d channels", channels);
	if (npixels > (size_t)0x7fffffff)
		return error_set(err, ERR_LIMIT, "cannot convert colours: %zu pixels in one call",
				 npixels);
	return 0;
}

int convert_body(const struct color_config *cfg, const char *src, const char *dst,
		 float *pixels, size_t npixels, int channels, struct error *err)
{
	if (check_pixels(cfg, pixels, npixels, channels, err))
		return -1;
	OCIO::ConstColorSpaceRcPtr from = find_space(cfg, src);
	if (!from)
		return unknown_space(cfg, src, err);
	OCIO::ConstColorSpaceRcPtr to = find_space(cfg, dst);
	if (!to)
		return unknown_space(cfg, dst, err);
	try {
		apply_processor(cfg->config->getProcessor(from, to), pixels, npixels, channels);
	} catch (const OCIO::Exception &e) {
		return error_set(err, ERR_INTERNAL, "cannot convert '%s' to '%s' with config '%s': %s",
				 src, dst, cfg->source.c_str(), strip_error_prefix(e.what()));
	}
	return 0;
}

/* The config's display (or default) and view (or default), checked, with the lists in errors. */
int resolve_display(const struct color_config *cfg, const char *display, const char *view,
		    std::string *d_out, std::string *v_out, struct error *err)
{
	if (!cfg)
		return error_set(err, ERR_INVALID, "no colour config loaded");
	std::lock_guard<std::mutex> hold(cfg->names_lock);
	const OCIO::Config &c = *cfg->config;
	std::string d = display && *display ? display : c.getDefaultDisplay();
	std::string known;
	bool found = false;

	for (int i = 0; i < c.getNumDisplays(); i++) {
		known += std::string(i ? ", " : "") + c.getDisplay(i);
		found = found || d == c.getDisplay(i);
	}
	if (!found)
		return error_set(err, ERR_NOTFOUND, "unknown display '%s' in colour config '%s' (displays: %s)",
				 d.c_str(), cfg->source.c_str(), known.empty() ? "none" : known.c_str());
	std::string v = view && *view ? view : c.getDefaultView(d.c_str());
	known.clear();
	found = false;
	for (int i = 0; i < c.getNumViews(d.c_str()); i++) {
		known += std::string(i ? ", " : "") + c.getView(d.c_str(), i);
		found = found || v == c.getView(d.c_str(), i);
	}
	if (!found)
		return error_set(err, ERR_NOTFOUND,
				 "unknown view '%s' of display '%s' in colour config '%s' (views: %s)",
				 v.c_str(), d.c_str(), cfg->source.c_str(),
				 known.empty() ? "none" : known.c_str());
	*d_out = d;
	*v_out = v;
	return 0;
}

int resolve_body(const struct color_config *cfg, const char *display, const char *view,
		 char *display_out, size_t display_size, char *view_out, size_t view_size,
		 struct error *err)
{
	std::string d, v;

	if (resolve_display(cfg, display, view, &d, &v, err))
		return -1;
	if (d.size() >= display_size || v.size() >= view_size)
		return error_set(err, ERR_LIMIT, "display '%s' view '%s' of colour config '%s': name too long",
				 d.c_str(), v.c_str(), cfg->source.c_str());
	memcpy(display_out, d.c_str(), d.size() + 1);
	memcpy(view_out, v.c_str(), v.size() + 1);
	return 0;
}

int display_body(const struct color_config *cfg, const char *display, const char *view,
		 float *pixels, size_t npixels, int channels, struct error *err)
{
	std::string d, v;

	if (check_pixels(cfg, pixels, npixels, channels, err) ||
	    resolve_display(cfg, display, view, &d, &v, err))
		return -1;
	try {
		OCIO::ConstProcessorRcPtr proc;
		{
			/* a display processor is built from the display's views: under the names' lock */
			std::lock_guard<std::mutex> hold(cfg->names_lock);
			proc = cfg->config->getProcessor(cfg->linear.c_str(), d.c_str(), v.c_str(),
							 OCIO::TRANSFORM_DIR_FORWARD);
		}
		apply_processor(proc, pixels, npixels, channels);
	} catch (const OCIO::Exception &e) {
		return error_set(err, ERR_INTERNAL, "cannot apply display '%s' view '%s' of config '%s': %s",
				 d.c_str(), v.c_str(), cfg->source.c_str(),
				 strip_error_prefix(e.what()));
	}
	return 0;
}

} // namespace

extern "C" {

struct color_config *color_config_load(const char *cli_path, struct error *err) noexcept
{
	struct color_config *cfg = nullptr;

	if (shim_guard(err, "cannot load colour config",
		       [&] { return load_body(cli_path, &cfg, err); }))
		return nullptr;
	return cfg;
}

void color_config_free(struct color_config *cfg) noexcept
{
	delete cfg;
}

const char *color_config_source(const struct color_config *cfg) noexcept
{
	return cfg ? cfg->source.c_str() : "";
}

int color_space_known(const struct color_config *cfg, const char *name) noexcept
{
	struct error ignored = ERROR_INIT;

	return shim_guard(&ignored, "colour space", [&] { return find_space(cfg, name) ? 0 : -1; }) == 0;
}

int color_space_is_data(const struct color_config *cfg, const char *name) noexcept
{
	struct error ignored = ERROR_INIT;

	return shim_guard(&ignored, "colour space", [&] {
		OCIO::ConstColorSpaceRcPtr cs = find_space(cfg, name);
		return cs && cs->isData() ? 0 : -1;
	}) == 0;
}

int color_space_canonical(const struct color_config *cfg, const char *name,
			  char *out, size_t outsize, struct error *err) noexcept
{
	return shim_guard(err, "colour space", [&] {
		if (!cfg)
			return error_set(err, ERR_INVALID, "no colour config loaded");
		OCIO::ConstColorSpaceRcPtr cs = find_space(cfg, name);
		if (!cs)
			return unknown_space(cfg, name, err);
		int n = snprintf(out, outsize, "%s", cs->getName());
		if (n < 0 || (size_t)n >= outsize)
			return error_set(err, ERR_INVALID, "colour space name '%s' is too long",
					 cs->getName());
		return 0;
	});
}

const char *color_linear_space(const struct color_config *cfg) noexcept
{
	return cfg ? cfg->linear.c_str() : "";
}

int color_convert(const struct color_config *cfg, const char *src, const char *dst,
		  float *pixels, size_t npixels, int channels, struct error *err) noexcept
{
	return shim_guard(err, "colour conversion", [&] {
		return convert_body(cfg, src, dst, pixels, npixels, channels, err);
	});
}

int color_display_resolve(const struct color_config *cfg, const char *display, const char *view,
			  char *display_out, size_t display_size, char *view_out, size_t view_size,
			  struct error *err) noexcept
{
	return shim_guard(err, "display", [&] {
		return resolve_body(cfg, display, view, display_out, display_size, view_out,
				    view_size, err);
	});
}

int color_to_display(const struct color_config *cfg, const char *display, const char *view,
		     float *pixels, size_t npixels, int channels, struct error *err) noexcept
{
	return shim_guard(err, "display transform", [&] {
		return display_body(cfg, display, view, pixels, npixels, channels, err);
	});
}

const char *color_io_version(void) noexcept
{
	static const std::string version = std::string("OpenColorIO ") + OCIO::GetVersion();

	return version.c_str();
}

} // extern "C"
