/*
 * rules.c - loading rule files (through ini_file.c, for line numbers) and
 * layering them per file.  A section's end is checked when the next one
 * starts or the file ends (a rule must select something, a role section
 * must match something); two sections of the same name stay two sections.
 * Every string from a file is kept where it was read (role names become
 * enums at once); the loaded set is read-only while files are checked.
 */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <ctype.h>
#include "io/ini_file.h"
#include "io/rules.h"

struct param_def {
	const char *key;
	enum rule_type type;
	double lo, hi, builtin;
};

static const struct param_def params[RULE_NPARAMS] = {
#define RULE_DEF(e, key, type, lo, hi, builtin) { key, type, lo, hi, builtin },
	RULE_PARAMS(RULE_DEF)
#undef RULE_DEF
};

int rule_param_find(const char *key)
{
	int i;

	for (i = 0; i < RULE_NPARAMS; i++)
		if (!strcmp(params[i].key, key))
			return i;
	return -1;
}

const char *rule_param_key(enum rule_param p)
{
	return (unsigned)p < RULE_NPARAMS ? params[p].key : "?";
}

double rule_param_builtin(enum rule_param p)
{
	return (unsigned)p < RULE_NPARAMS ? params[p].builtin : NAN;
}

double rule_get(const struct rule_values *v, enum rule_param p)
{
	if ((unsigned)p >= RULE_NPARAMS)
		return NAN;
	return v->set[p] ? v->value[p] : params[p].builtin;
}

/* The parameter "NAME.severity", or -1. */
static int severity_param(const char *name)
{
	char key[96];

	if (snprintf(key, sizeof(key), "%s.severity", name) >= (int)sizeof(key))
		return -1;
	return rule_param_find(key);
}

int rule_severity(const struct rule_values *v, const char *finding)
{
	char check[64];
	const char *dot;
	int p = severity_param(finding);

	if (p >= 0 && v->set[p])
		return (int)v->value[p];
	if (p >= 0 && !isnan(params[p].builtin))
		return (int)params[p].builtin;	/* unchecked.severity: see rules.h */
	dot = strchr(finding, '.');
	if (!dot)
		return 0;
	snprintf(check, sizeof(check), "%.*s", (int)(dot - finding), finding);
	p = severity_param(check);
	if (p >= 0 && v->set[p])
		return (int)v->value[p];
	return 0;
}

void rule_origin_format(const struct rule_values *v, enum rule_param p, char *out, size_t outsize)
{
	const struct rule_origin *o;
	const char *base;

	out[0] = '\0';
	if ((unsigned)p >= RULE_NPARAMS || !v->set[p] || !v->origin[p].file)
		return;
	o = &v->origin[p];
	base = strrchr(o->file, '/');
	base = base ? base + 1 : o->file;
	snprintf(out, outsize, "rule %s, %s:%d", o->rule ? o->rule : "?", base, o->line);
}

int rule_glob_match(const char *pattern, const char *path)
{
	const char *p;

	if (!strchr(pattern, '/')) {
		const char *base = strrchr(path, '/');
		return fnmatch(pattern, base ? base + 1 : path, FNM_CASEFOLD) == 0;
	}
	/* A pattern with a directory matches the path or any tail of it after a '/'. */
	for (p = path; p; p = strchr(p, '/')) {
		if (*p == '/')
			p++;
		if (fnmatch(pattern, p, FNM_CASEFOLD) == 0)
			return 1;
	}
	return 0;
}

/* A role name as the enums: one of the two is set, or neither (unknown). */
static void parse_role(const char *name, enum map_role *map, enum material_role *material)
{
	*map = map_role_parse(name);
	if (*map != MAP_ROLE_NONE || material_role_parse(name, material))
		*material = MATERIAL_ROLE_NONE;
}

/* The material roles a [role] or 'role =' may name, after the map roles, for messages. */
#define MATERIAL_ROLE_NAMES "face skin hair cloth default"

/* ---- loading -------------------------------------------------------- */

struct load_ctx {
	struct rules *r;
	const char *file;	/* stored copy, outlives the load */
	int line;		/* line of the key being handled */
	int section_kind;	/* 0 none, 1 rule, 2 role */
	int layer;
	struct error *err;
};

static int grow(void **arr, int n, size_t elem)
{
	void *p;

	if (n & (n - 1))	/* grow at powers of two only */
		return 0;
	p = realloc(*arr, (size_t)(n ? 2 * n : 4) * elem);
	if (!p)
		return -1;
	*arr = p;
	return 0;
}

static int split_words(struct load_ctx *c, const char *value, char ***list, int *n)
{
	const char *p = value;

	while (*p) {
		size_t len;
		char *w;

		while (*p == ' ' || *p == '\t')
			p++;
		if (!*p)
			break;
		len = strcspn(p, " \t");
		if (grow((void **)list, *n, sizeof(char *)) || !(w = strndup(p, len)))
			return error_set(c->err, ERR_NOMEM, "%s: out of memory", c->file);
		(*list)[(*n)++] = w;
		p += len;
	}
	return 0;
}

static int check_section_end(struct load_ctx *c)
{
	struct rule *ru;
	struct rule_role *ro;

	if (c->section_kind == 2) {
		ro = &c->r->roles[c->r->nroles - 1];
		if (ro->nmatch == 0 && ro->nwords == 0 && ro->nalone == 0)
			return error_set(c->err, ERR_FORMAT,
					 "%s:%d: role section matches no files (give 'words', 'alone' or 'match')",
					 c->file, ro->line);
		return 0;
	}
	if (c->section_kind != 1)
		return 0;
	ru = &c->r->rules[c->r->nrules - 1];
	if (ru->nmatch == 0 && ru->map_role == MAP_ROLE_NONE && ru->material_role == MATERIAL_ROLE_NONE)
		return error_set(c->err, ERR_FORMAT,
				 "%s:%d: rule '%s' selects no files (give 'match' or 'role')",
				 c->file, ru->line, ru->name);
	return 0;
}

static int start_section(void *user, const char *section, int line, struct error *err)
{
	struct load_ctx *c = user;
	char kind[16], name[64], extra[8];
	int n;

	if (check_section_end(c))
		return -1;
	n = sscanf(section, "%15s %63s %7s", kind, name, extra);
	c->section_kind = 0;
	if (n < 1 || (strcmp(kind, "rule") && strcmp(kind, "role")))
		return error_set(c->err, ERR_FORMAT,
				 "%s:%d: unknown section '[%s]' (expected [rule NAME] or [role NAME])",
				 c->file, line, section);
	if (n != 2)
		return error_set(c->err, ERR_FORMAT, "%s:%d: section '[%s]' needs one name",
				 c->file, line, section);
	if (!strcmp(kind, "rule")) {
		struct rule *ru;

		if (grow((void **)&c->r->rules, c->r->nrules, sizeof(struct rule)))
			return error_set(c->err, ERR_NOMEM, "%s: out of memory", c->file);
		ru = &c->r->rules[c->r->nrules++];
		memset(ru, 0, sizeof(*ru));
		snprintf(ru->name, sizeof(ru->name), "%s", name);
		ru->file = c->file;
		ru->line = line;
		ru->layer = c->layer;
		ru->map_role = MAP_ROLE_NONE;
		ru->material_role = MATERIAL_ROLE_NONE;
		c->section_kind = 1;
	} else {
		struct rule_role *ro;
		enum map_role map;
		enum material_role material;

		parse_role(name, &map, &material);
		if (map == MAP_ROLE_NONE && material == MATERIAL_ROLE_NONE)
			return error_set(c->err, ERR_FORMAT, "%s:%d: unknown role '%s' (roles: %s, %s)",
					 c->file, line, name, map_role_names(), MATERIAL_ROLE_NAMES);
		if (grow((void **)&c->r->roles, c->r->nroles, sizeof(struct rule_role)))
			return error_set(c->err, ERR_NOMEM, "%s: out of memory", c->file);
		ro = &c->r->roles[c->r->nroles++];
		memset(ro, 0, sizeof(*ro));
		ro->map = map;
		ro->material = material;
		ro->file = c->file;
		ro->line = line;
		ro->layer = c->layer;
		c->section_kind = 2;
	}
	return 0;
}

static int parse_value(struct load_ctx *c, int p, const char *name, const char *value, double *out)
{
	const struct param_def *d = &params[p];
	char *end;

	switch (d->type) {
	case RULE_NUMBER:
		errno = 0;
		*out = strtod(value, &end);
		if (!*value || *end || errno || !isfinite(*out))
			return error_set(c->err, ERR_FORMAT, "%s:%d: '%s' is not a number for '%s'",
					 c->file, c->line, value, name);
		if (*out < d->lo || *out > d->hi)
			return error_set(c->err, ERR_FORMAT,
					 "%s:%d: %s = %s is out of range [%g, %g]",
					 c->file, c->line, name, value, d->lo, d->hi);
		return 0;
	case RULE_BOOL:
		if (!strcasecmp(value, "yes") || !strcasecmp(value, "true") ||
		    !strcasecmp(value, "on") || !strcmp(value, "1"))
			*out = 1;
		else if (!strcasecmp(value, "no") || !strcasecmp(value, "false") ||
			 !strcasecmp(value, "off") || !strcmp(value, "0"))
			*out = 0;
		else
			return error_set(c->err, ERR_FORMAT,
					 "%s:%d: '%s' is not yes or no for '%s'",
					 c->file, c->line, value, name);
		return 0;
	case RULE_SEVERITY:
		if (!strcmp(value, "off"))
			*out = 0;
		else if (!strcmp(value, "info"))
			*out = 1;
		else if (!strcmp(value, "warning"))
			*out = 2;
		else if (!strcmp(value, "error"))
			*out = 3;
		else
			return error_set(c->err, ERR_FORMAT,
					 "%s:%d: bad severity '%s' for '%s' (off, info, warning, error)",
					 c->file, c->line, value, name);
		return 0;
	case RULE_CHANNELS: {
		const char *s = value;
		unsigned mask = 0;

		while (*s) {
			if (*s == ' ' || *s == '\t') {
				s++;
				continue;
			}
			if (*s < '1' || *s > '4' || (s[1] && s[1] != ' ' && s[1] != '\t'))
				return error_set(c->err, ERR_FORMAT,
						 "%s:%d: '%s' is not a list of channel counts 1-4 for '%s'",
						 c->file, c->line, value, name);
			mask |= 1u << (*s - '1');
			s++;
		}
		if (!mask)
			return error_set(c->err, ERR_FORMAT, "%s:%d: '%s' needs at least one channel count",
					 c->file, c->line, name);
		*out = mask;
		return 0;
	}
	}
	return -1;
}

/* A 'words' entry as compared: lowercase letters and digits ("Base_Color" -> "basecolor"). */
static int normalise_words(struct load_ctx *c, char **list, int from, int n)
{
	int i;

	for (i = from; i < n; i++) {
		char *in = list[i], *out = list[i];
		size_t kept = 0;

		for (; *in; in++)
			kept += isalnum((unsigned char)*in) != 0;
		if (!kept || kept >= 32)
			return error_set(c->err, ERR_FORMAT,
					 "%s:%d: '%s' is no name word (letters and digits, at most 31)",
					 c->file, c->line, list[i]);
		for (in = list[i]; *in; in++)
			if (isalnum((unsigned char)*in))
				*out++ = (char)tolower((unsigned char)*in);
		*out = '\0';
	}
	return 0;
}

static int role_key(struct load_ctx *c, const char *name, const char *value)
{
	struct rule_role *ro = &c->r->roles[c->r->nroles - 1];
	int before = ro->nwords;

	if (!strcmp(name, "match"))
		return split_words(c, value, &ro->match, &ro->nmatch);
	if (!strcmp(name, "words"))
		return split_words(c, value, &ro->words, &ro->nwords) ||
		       normalise_words(c, ro->words, before, ro->nwords);
	if (!strcmp(name, "alone")) {
		before = ro->nalone;
		return split_words(c, value, &ro->alone, &ro->nalone) ||
		       normalise_words(c, ro->alone, before, ro->nalone);
	}
	if (!strcmp(name, "channels")) {
		char why[160];

		if (!map_role_is_packed(ro->map))
			return error_set(c->err, ERR_FORMAT,
					 "%s:%d: 'channels' is for packed roles (orm) only", c->file, c->line);
		if (map_packing_parse(value, &ro->packing, why, sizeof(why)))
			return error_set(c->err, ERR_FORMAT, "%s:%d: channels = %s: %s", c->file,
					 c->line, value, why);
		return 0;
	}
	return error_set(c->err, ERR_FORMAT,
			 "%s:%d: unknown key '%s' in a [role] section ('words', 'alone', 'match', 'channels')",
			 c->file, c->line, name);
}

static int rule_roles(struct load_ctx *c, struct rule *ru, const char *value)
{
	char **words = NULL;
	int n = 0, i, maps = 0, mats = 0, rc = 0;

	if (split_words(c, value, &words, &n))
		return -1;
	for (i = 0; i < n && !rc; i++) {
		enum map_role map;
		enum material_role material;

		parse_role(words[i], &map, &material);
		if (map == MAP_ROLE_NONE && material == MATERIAL_ROLE_NONE)
			rc = error_set(c->err, ERR_FORMAT, "%s:%d: unknown role '%s' (roles: %s, %s)",
				       c->file, c->line, words[i], map_role_names(), MATERIAL_ROLE_NAMES);
		else if ((map != MAP_ROLE_NONE ? ++maps : ++mats) > 1 ||
			 (map != MAP_ROLE_NONE ? ru->map_role != MAP_ROLE_NONE
					       : ru->material_role != MATERIAL_ROLE_NONE))
			rc = error_set(c->err, ERR_FORMAT,
				       "%s:%d: 'role' takes at most one map role and one material role",
				       c->file, c->line);
		else if (map != MAP_ROLE_NONE)
			ru->map_role = map;
		else
			ru->material_role = material;
	}
	for (i = 0; i < n; i++)
		free(words[i]);
	free(words);
	return rc;
}

static int rule_key(struct load_ctx *c, const char *name, const char *value)
{
	struct rule *ru = &c->r->rules[c->r->nrules - 1];
	double v = 0;
	int p;

	if (!strcmp(name, "match"))
		return split_words(c, value, &ru->match, &ru->nmatch);
	if (!strcmp(name, "role"))
		return rule_roles(c, ru, value);
	if (!strcmp(name, "colorspace")) {
		if (!*value || strlen(value) >= sizeof(ru->values.colorspace))
			return error_set(c->err, ERR_FORMAT, "%s:%d: bad colour space name '%s'",
					 c->file, c->line, value);
		snprintf(ru->values.colorspace, sizeof(ru->values.colorspace), "%s", value);
		ru->values.colorspace_origin.line = c->line;
		return 0;
	}
	p = rule_param_find(name);
	if (p < 0) {
		const char *dot = strchr(name, '.');
		char check[64];

		snprintf(check, sizeof(check), "%.*s", dot ? (int)(dot - name) : (int)strlen(name), name);
		if (!dot || severity_param(check) < 0)
			return error_set(c->err, ERR_FORMAT, "%s:%d: unknown check '%s' in key '%s'",
					 c->file, c->line, check, name);
		return error_set(c->err, ERR_FORMAT, "%s:%d: unknown key '%s'", c->file, c->line, name);
	}
	if (parse_value(c, p, name, value, &v))
		return -1;
	ru->values.value[p] = v;
	ru->values.set[p] = 1;
	ru->values.origin[p].line = c->line;
	return 0;
}

static int on_key(void *user, const char *section, const char *name, const char *value,
		  int line, struct error *err)
{
	struct load_ctx *c = user;

	c->line = line;
	if (c->section_kind == 0)
		return error_set(err, ERR_FORMAT,
				 "%s:%d: key '%s' outside a section ([rule NAME] or [role NAME])",
				 c->file, line, name);
	if (c->section_kind == 2)
		return role_key(c, name, value);
	return rule_key(c, name, value);
}

static int load_file(struct rules *r, const char *path, struct error *err)
{
	static const struct ini_callbacks cb = { start_section, on_key };
	struct load_ctx c;
	char *stored;

	memset(&c, 0, sizeof(c));
	c.layer = r->nlayers;
	if (grow((void **)&r->files, r->nfiles, sizeof(char *)) || !(stored = strdup(path)))
		return error_set(err, ERR_NOMEM, "out of memory loading '%s'", path);
	r->files[r->nfiles++] = stored;
	c.r = r;
	c.file = stored;
	c.err = err;
	if (ini_file_parse(path, &cb, &c, err))
		return -1;
	return check_section_end(&c);
}

static int compare_names(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static int load_dir(struct rules *r, const char *dir, struct error *err)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	char **names = NULL;
	int n = 0, i, rc = 0;

	if (!d)
		return error_set(err, ERR_IO, "cannot open '%s': %s", dir, strerror(errno));
	while ((e = readdir(d)) != NULL) {
		size_t len = strlen(e->d_name);
		char *full;

		if (e->d_name[0] == '.' || len < 7 || strcmp(e->d_name + len - 6, ".rules"))
			continue;
		if (grow((void **)&names, n, sizeof(char *)) ||
		    asprintf(&full, "%s/%s", dir, e->d_name) < 0) {
			rc = error_set(err, ERR_NOMEM, "out of memory listing '%s'", dir);
			break;
		}
		names[n++] = full;
	}
	closedir(d);
	if (!rc && n == 0)
		rc = error_set(err, ERR_NOTFOUND, "no *.rules files in '%s'", dir);
	if (!rc)
		qsort(names, (size_t)n, sizeof(char *), compare_names);
	for (i = 0; i < n; i++) {
		if (!rc)
			rc = load_file(r, names[i], err);
		free(names[i]);
	}
	free(names);
	return rc;
}

/* Origins were recorded as lines only: the rules array moved while it grew. */
static void fix_origins(struct rules *r)
{
	int i, p;

	for (i = 0; i < r->nrules; i++) {
		struct rule *ru = &r->rules[i];

		for (p = 0; p < RULE_NPARAMS; p++) {
			ru->values.origin[p].file = ru->file;
			ru->values.origin[p].rule = ru->name;
		}
		ru->values.colorspace_origin.file = ru->file;
		ru->values.colorspace_origin.rule = ru->name;
	}
}

static void free_words(char **w, int n);

void rules_init(struct rules *r)
{
	memset(r, 0, sizeof(*r));
}

/* Drops what a failed layer added (its rules, roles and files). */
static void drop_from(struct rules *r, int nrules, int nroles, int nfiles)
{
	while (r->nrules > nrules) {
		r->nrules--;
		free_words(r->rules[r->nrules].match, r->rules[r->nrules].nmatch);
	}
	while (r->nroles > nroles) {
		r->nroles--;
		free_words(r->roles[r->nroles].match, r->roles[r->nroles].nmatch);
		free_words(r->roles[r->nroles].words, r->roles[r->nroles].nwords);
		free_words(r->roles[r->nroles].alone, r->roles[r->nroles].nalone);
	}
	while (r->nfiles > nfiles)
		free(r->files[--r->nfiles]);
}

int rules_add(struct rules *r, const char *path, struct error *err)
{
	int nrules = r->nrules, nroles = r->nroles, nfiles = r->nfiles, rc;
	struct rule_layer *layer;
	DIR *d;
	size_t used;

	if (grow((void **)&r->layers, r->nlayers, sizeof(*r->layers)))
		return error_set(err, ERR_NOMEM, "out of memory loading '%s'", path);
	d = opendir(path);
	if (d) {
		closedir(d);
		rc = load_dir(r, path, err);
	} else {
		rc = load_file(r, path, err);
	}
	if (rc) {
		drop_from(r, nrules, nroles, nfiles);
		fix_origins(r);
		return -1;
	}
	layer = &r->layers[r->nlayers++];
	snprintf(layer->path, sizeof(layer->path), "%s", path);
	layer->first_file = nfiles;
	used = strlen(r->source);
	snprintf(r->source + used, sizeof(r->source) - used, "%s%s", used ? " + " : "", path);
	fix_origins(r);
	return 0;
}

int rules_load(const char *path, struct rules *r, struct error *err)
{
	rules_init(r);
	if (rules_add(r, path, err)) {
		rules_release(r);
		return -1;
	}
	return 0;
}

static void free_words(char **w, int n)
{
	int i;

	for (i = 0; i < n; i++)
		free(w[i]);
	free(w);
}

void rules_release(struct rules *r)
{
	int i;

	if (!r)
		return;
	for (i = 0; i < r->nrules; i++)
		free_words(r->rules[i].match, r->rules[i].nmatch);
	for (i = 0; i < r->nroles; i++) {
		free_words(r->roles[i].match, r->roles[i].nmatch);
		free_words(r->roles[i].words, r->roles[i].nwords);
		free_words(r->roles[i].alone, r->roles[i].nalone);
	}
	free_words(r->files, r->nfiles);
	free(r->rules);
	free(r->roles);
	free(r->layers);
	memset(r, 0, sizeof(*r));
}

/* ---- applying ------------------------------------------------------- */

static int any_glob(char *const *globs, int n, const char *path)
{
	int i;

	for (i = 0; i < n; i++)
		if (rule_glob_match(globs[i], path))
			return 1;
	return 0;
}

int rules_name_words(const char *path, char words[][32], int max)
{
	const char *base = strrchr(path, '/'), *dot, *p;
	int n = 0, len = 0;

	base = base ? base + 1 : path;
	dot = strrchr(base, '.');
	if (!dot || dot == base)
		dot = base + strlen(base);
	for (p = base; p < dot && n < max; p++) {
		unsigned char ch = (unsigned char)*p, prev = p > base ? (unsigned char)p[-1] : 0;
		unsigned char next = p + 1 < dot ? (unsigned char)p[1] : 0;
		int split;

		if (!isalnum(ch)) {
			if (len) {
				words[n++][len] = '\0';
				len = 0;
			}
			continue;
		}
		/* letter/digit changes, "baseColor", and "MRBase" (before the B) */
		split = len && ((isdigit(ch) != 0) != (isdigit(prev) != 0) ||
				(isupper(ch) && islower(prev)) ||
				(isupper(ch) && isupper(prev) && islower(next)));
		if (split) {
			words[n++][len] = '\0';
			len = 0;
			if (n == max)
				break;
		}
		if (len < 31)
			words[n][len++] = (char)tolower(ch);
	}
	if (len && n < max)
		words[n++][len] = '\0';
	return n;
}

/*
 * Where 'word' matches a run of name words read together: the index after
 * the run's last word in *end and its length in words in *span, for the
 * rightmost (then longest) run; 0 when nothing matches.
 */
static int words_match_at(char words[][32], int nwords, const char *word, int *end, int *span)
{
	size_t want = strlen(word);
	int i, j, found = 0;

	for (i = 0; i < nwords; i++) {
		size_t used = 0;

		for (j = i; j < nwords && used < want; j++) {
			size_t len = strlen(words[j]);

			if (used + len > want || strncmp(word + used, words[j], len))
				break;
			used += len;
		}
		if (used == want && (!found || j > *end || (j == *end && j - i > *span))) {
			*end = j;
			*span = j - i;
			found = 1;
		}
	}
	return found;
}

int rules_words_match(char words[][32], int nwords, const char *word)
{
	int end, span;

	return words_match_at(words, nwords, word, &end, &span);
}

/* The name is one of the words alone, or one of them and a number ("face", "face02"). */
static int alone_matches(char **alone, int nalone, char words[][32], int nwords)
{
	int i;

	if (nwords == 2 && words[1][strspn(words[1], "0123456789")] == '\0')
		nwords = 1;
	for (i = 0; i < nalone && nwords == 1; i++)
		if (!strcmp(alone[i], words[0]))
			return 1;
	return 0;
}

/*
 * How well a [role] section matches: 0 not at all, else *end and *span of
 * its best word run.  A glob or an 'alone' word matches the whole name, so
 * it ranks after every word (end = nwords + 1).
 */
static int role_matches(const struct rule_role *ro, const char *path, char words[][32], int nwords,
			int *end, int *span)
{
	int i, e = 0, sp = 0, found = 0;

	if (any_glob(ro->match, ro->nmatch, path) || alone_matches(ro->alone, ro->nalone, words, nwords)) {
		*end = nwords + 1;
		*span = nwords;
		return 1;
	}
	for (i = 0; i < ro->nwords; i++) {
		if (!words_match_at(words, nwords, ro->words[i], &e, &sp))
			continue;
		if (!found || e > *end || (e == *end && sp > *span)) {
			*end = e;
			*span = sp;
			found = 1;
		}
	}
	return found;
}

#define NAME_WORDS_MAX 32

struct role_pick {
	const struct rule_role *role;
	int end, span;
};

/*
 * A later layer wins; inside a layer, the match nearest the end of the
 * name (role words are suffixes in every convention docs/rules.md lists:
 * "Hero_Metal_D" is a diffuse map of a metal part), then the longer one
 * ("occlusionRoughnessMetallic" is an ORM map, not a metallic one), then
 * the first section.
 */
static void consider(struct role_pick *best, const struct rule_role *ro, int end, int span)
{
	if (best->role && best->role->layer > ro->layer)
		return;
	if (best->role && best->role->layer == ro->layer &&
	    (end < best->end || (end == best->end && span <= best->span)))
		return;
	best->role = ro;
	best->end = end;
	best->span = span;
}

static void pick_roles(const struct rules *r, const char *path, struct role_pick *map_pick,
		       struct role_pick *material_pick)
{
	char words[NAME_WORDS_MAX][32];
	int i, end = 0, span = 0, nwords = rules_name_words(path, words, NAME_WORDS_MAX);

	memset(map_pick, 0, sizeof(*map_pick));
	memset(material_pick, 0, sizeof(*material_pick));
	for (i = 0; i < r->nroles; i++) {
		const struct rule_role *ro = &r->roles[i];

		if (role_matches(ro, path, words, nwords, &end, &span))
			consider(ro->map != MAP_ROLE_NONE ? map_pick : material_pick, ro, end, span);
	}
}

void rules_assign_roles(const struct rules *r, const char *path, enum map_role *map,
			enum material_role *material)
{
	struct role_pick map_pick, material_pick;

	pick_roles(r, path, &map_pick, &material_pick);
	if (map && *map == MAP_ROLE_NONE && map_pick.role)
		*map = map_pick.role->map;
	if (material && *material == MATERIAL_ROLE_NONE && material_pick.role)
		*material = material_pick.role->material;
}

const struct map_packing *rules_packing(const struct rules *r, const char *path)
{
	struct role_pick map_pick, material_pick;

	pick_roles(r, path, &map_pick, &material_pick);
	if (!map_pick.role || !map_role_is_packed(map_pick.role->map) || !map_pick.role->packing.nchannels)
		return NULL;
	return &map_pick.role->packing;
}

static int selects(const struct rule *ru, const char *path, enum map_role map,
		   enum material_role material)
{
	if (ru->nmatch && !any_glob(ru->match, ru->nmatch, path))
		return 0;
	if (ru->map_role != MAP_ROLE_NONE && ru->map_role != map)
		return 0;
	if (ru->material_role != MATERIAL_ROLE_NONE && ru->material_role != material)
		return 0;
	return 1;
}

int rules_resolve(const struct rules *r, const char *path, enum map_role map,
		  enum material_role material, struct rule_values *out)
{
	int i, p, n = 0;

	memset(out, 0, sizeof(*out));
	for (i = 0; i < r->nrules; i++) {
		const struct rule *ru = &r->rules[i];

		if (!selects(ru, path, map, material))
			continue;
		n++;
		for (p = 0; p < RULE_NPARAMS; p++) {
			if (!ru->values.set[p])
				continue;
			out->value[p] = ru->values.value[p];
			out->set[p] = 1;
			out->origin[p] = ru->values.origin[p];
		}
		if (ru->values.colorspace[0]) {
			memcpy(out->colorspace, ru->values.colorspace, sizeof(out->colorspace));
			out->colorspace_origin = ru->values.colorspace_origin;
		}
	}
	return n;
}
