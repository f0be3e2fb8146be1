/*
 * layout_cost.c - what the layout check adds to checking a map
 * (docs/benchmarks.md, section 'layout'), measured in one process so no
 * start-up or page-cache noise falls on the difference.
 *
 *   layout_cost RULES_WITH RULES_WITHOUT RUNS MESH MATERIAL ROLE MAP [CHANNEL]
 *
 * Runs check_map() on MAP (as map role ROLE of the mesh's MATERIAL, '-'
 * for every triangle; CHANNEL picks a packed map's channel) RUNS times
 * under each rule file in turns, on one thread, and image_read() of MAP as
 * many times; prints the least CPU time of each call over the runs (the
 * best of N: a load from other processes only ever adds time):
 *   MAP decode D ms check_without A ms check_with B ms layout B-A ms
 * RULES_WITH and RULES_WITHOUT should differ only in the layout check.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "check/checks.h"
#include "io/color.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/rules.h"

static double cpu_ms(void)
{
	struct timespec t;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
	return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static int compare_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

static double least(double *v, int n)
{
	qsort(v, (size_t)n, sizeof(double), compare_double);
	return v[0];
}

int main(int argc, char **argv)
{
	struct rules rules[2];
	struct rule_values values[2];
	struct check_input in;
	struct mesh mesh;
	struct color_config *color;
	struct error err = ERROR_INIT;
	uint8_t *sel = NULL;
	double *t[3];
	int runs, r, k, mat;
	size_t i;

	if (argc < 8) {
		fprintf(stderr, "usage: layout_cost RULES_WITH RULES_WITHOUT RUNS MESH MATERIAL ROLE MAP [CHANNEL]\n");
		return 2;
	}
	runs = atoi(argv[3]);
	if (runs < 1 || rules_load(argv[1], &rules[0], &err) || rules_load(argv[2], &rules[1], &err) ||
	    mesh_read(argv[4], &mesh, &err) || !(color = color_config_load(NULL, &err))) {
		fprintf(stderr, "layout_cost: %s\n", err.msg[0] ? err.msg : "RUNS must be at least 1");
		return 1;
	}
	mat = strcmp(argv[5], "-") ? mesh_find_material(&mesh, argv[5]) : -1;
	if (mat >= 0) {
		sel = calloc(mesh.ntris, 1);
		for (i = 0; i < mesh.ntris; i++)
			sel[i] = mesh.tri_material[i] == mat;
	}
	memset(&in, 0, sizeof(in));
	in.role = map_role_parse(argv[6]);
	for (k = 0; k < 2; k++)
		in.nrules = rules_resolve(&rules[k], argv[7], in.role, MATERIAL_ROLE_NONE, &values[k]);
	in.path = in.display = argv[7];
	in.material_role = MATERIAL_ROLE_NONE;
	in.color = color;
	in.channel = argc > 8 ? atoi(argv[8]) : -1;
	in.mesh = &mesh;
	in.tri_selected = sel;
	in.threads = 1;
	for (k = 0; k < 3; k++)
		t[k] = malloc((size_t)runs * sizeof(double));
	for (r = 0; r < runs; r++) {
		struct image img = { 0, 0, 0, NULL };
		double t0;

		/* in turns: with, without, decode */
		for (k = 0; k < 2; k++) {
			struct check_file out;

			memset(&out, 0, sizeof(out));
			in.rules = &values[k];
			t0 = cpu_ms();
			if (check_map(&in, &out, &err)) {
				fprintf(stderr, "layout_cost: %s\n", err.msg);
				return 1;
			}
			t[k][r] = cpu_ms() - t0;
			check_file_release(&out);
		}
		t0 = cpu_ms();
		if (image_read(argv[7], NULL, &img, NULL, &err)) {
			fprintf(stderr, "layout_cost: %s\n", err.msg);
			return 1;
		}
		t[2][r] = cpu_ms() - t0;
		image_release(&img);
	}
	{
		double with = least(t[0], runs), without = least(t[1], runs), dec = least(t[2], runs);

		printf("%s decode %.1f ms check_without %.1f ms check_with %.1f ms layout %.1f ms\n", argv[7], dec,
		       without, with, with - without);
	}
	for (k = 0; k < 3; k++)
		free(t[k]);
	free(sel);
	mesh_release(&mesh);
	rules_release(&rules[0]);
	rules_release(&rules[1]);
	color_config_free(color);
	return 0;
}
