/*
 * compare_write.c - the compare's sheet and sweep page (see
 * compare_write.h).
 *
 * Invariant: every displayed frame and heat map is released on every
 * path; a failure leaves no output (the page goes into the caller's
 * temporary, which the caller removes).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "render/compare_write.h"
#include "render/sheet.h"
#include "render/sweep_html.h"

static void release_images(struct image *imgs, int n)
{
	int k;

	for (k = 0; imgs && k < n; k++)
		image_release(&imgs[k]);
}

/* The approaches' frames of sun k, displayed, into shown[COMPARE_APPROACHES]. */
static int display_sun(const struct compare_result *res, int k, const struct render_picture *pic,
		       struct image *shown, struct error *err)
{
	int a;

	for (a = 0; a < COMPARE_APPROACHES; a++)
		if (display_apply(pic->display, &res->approach[a].res.sun[k], &shown[a], err))
			return -1;
	return 0;
}

int compare_write_sheet(const struct compare_result *res, const struct render_picture *pic,
			struct image *out, struct error *err)
{
	const int n = 2 * COMPARE_APPROACHES - 1;	/* the frames, then a heat map under all but the reference */
	struct image shown[2 * COMPARE_APPROACHES];
	struct sheet_cell cells[2 * COMPARE_APPROACHES];
	char labels[2 * COMPARE_APPROACHES][96], high_text[32];
	const struct image *ref = &res->approach[COMPARE_REFERENCE].res.sun[0];
	double high = compare_heat_scale(res);
	struct sheet_scale scale;
	struct sheet_options so;
	int a, rc = -1;

	memset(shown, 0, sizeof(shown));
	out->width = out->height = out->channels = 0;
	out->data = NULL;
	if (display_sun(res, 0, pic, shown, err))
		goto done;
	for (a = 0; a < COMPARE_APPROACHES; a++) {
		const struct compare_approach *ap = &res->approach[a];

		snprintf(labels[a], sizeof(labels[a]), "%s, %.0f ms", shading_model_name(ap->model), ap->total_ms);
		cells[a] = (struct sheet_cell){ &shown[a], labels[a] };
	}
	for (a = 0; a < COMPARE_REFERENCE; a++) {
		const struct compare_approach *ap = &res->approach[a];
		struct image *h = &shown[COMPARE_APPROACHES + a];

		if (compare_heat_map(&ap->res.sun[0], ref, high, pic->display->background, h, err))
			goto done;
		snprintf(labels[COMPARE_APPROACHES + a], sizeof(labels[0]), "- reference: rmse %.4f",
			 ap->rmse_vs_reference);
		cells[COMPARE_APPROACHES + a] = (struct sheet_cell){ h, labels[COMPARE_APPROACHES + a] };
	}
	snprintf(high_text, sizeof(high_text), "%g", high);
	scale = (struct sheet_scale){ &compare_ramp[0][0], COMPARE_RAMP_STOPS, "0", high_text,
				      "|approach - skin.reference|, the largest channel, linear" };
	so = (struct sheet_options){ pic->title, pic->caption, COMPARE_APPROACHES, 0, &scale };
	rc = sheet_compose(cells, n, &so, out, err);
done:
	release_images(shown, n);
	return rc;
}

int compare_write_sweep_html_into(const char *tmp, const char *path, const struct compare_result *res,
				  int nsuns, const char *const *labels, const struct render_picture *pic,
				  struct error *err)
{
	static const char *const names[COMPARE_REFERENCE] = {
		"skin.lambert rmse", "skin.sog rmse", "skin.12tap_separate rmse",
		"skin.12tap_combined rmse", "skin.bent_normals rmse", "skin.blended_normals rmse"
	};
	struct image *sheets = calloc((size_t)nsuns, sizeof(*sheets));
	struct sweep_html_frame *pf = calloc((size_t)nsuns, sizeof(*pf));
	double *values = calloc((size_t)nsuns * COMPARE_REFERENCE, sizeof(double));
	struct image shown[COMPARE_APPROACHES];
	struct sheet_cell cells[COMPARE_APPROACHES];
	struct sweep_html_page page;
	char subtitle[400];
	int k, a, rc = -1;

	memset(shown, 0, sizeof(shown));
	if (!sheets || !pf || !values) {
		error_set(err, ERR_NOMEM, "cannot write '%s': out of memory", path);
		goto done;
	}
	for (k = 0; k < nsuns; k++) {
		struct sheet_options so = { NULL, NULL, COMPARE_APPROACHES, 0, NULL };

		if (display_sun(res, k, pic, shown, err))
			goto done;
		for (a = 0; a < COMPARE_APPROACHES; a++)
			cells[a] = (struct sheet_cell){ &shown[a], shading_model_name(res->approach[a].model) };
		if (sheet_compose(cells, COMPARE_APPROACHES, &so, &sheets[k], err))
			goto done;
		release_images(shown, COMPARE_APPROACHES);
		for (a = 0; a < COMPARE_REFERENCE; a++)
			values[(size_t)k * COMPARE_REFERENCE + a] =
				compare_rmse(&res->approach[a].res.sun[k], &res->approach[COMPARE_REFERENCE].res.sun[k]);
		pf[k] = (struct sweep_html_frame){ &sheets[k], labels[k], values + (size_t)k * COMPARE_REFERENCE };
	}
	display_describe(pic->display, subtitle, sizeof(subtitle));
	page = (struct sweep_html_page){ pic->title ? pic->title : "lightable render --compare",
					 subtitle, pf, nsuns, names, COMPARE_REFERENCE };
	rc = sweep_html_write_into(tmp, path, &page, err);
done:
	release_images(shown, COMPARE_APPROACHES);
	release_images(sheets, nsuns);
	free(sheets);
	free(pf);
	free(values);
	return rc;
}
