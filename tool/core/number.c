/*
 * number.c - decimal float tokens of text mesh formats (number.h).
 *
 * Invariant: a token is accepted by the grammar alone, before any
 * conversion, so every reader that uses it refuses the same tokens with
 * the same status; the value is the one strtof gives.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "core/number.h"

/* 10^0 .. 10^10: each exact in a float (5^10 < 2^24) */
static const float pow10f_exact[11] = {
	1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f, 1e10f
};

/*
 * The grammar first (number.h), then the value.  Clinger's fast path
 * (W. D. Clinger, "How to Read Floating Point Numbers Accurately", PLDI
 * 1990): when the decimal significand m is below 2^24 and the decimal
 * exponent e within +-10, m and 10^|e| are exact floats and one IEEE
 * multiplication or division rounds m * 10^e correctly, as strtof does;
 * everything else goes to strtof on the token in place (it stops where the
 * grammar does).
 */
enum number_status number_parse_float(const char *tok, size_t len, float *out)
{
	size_t i = 0, digits = 0, sig = 0;
	uint32_t m = 0;
	long e = 0, ex = 0;
	int negative = 0;

	if (!len)
		return NUMBER_MISSING;
	if (len > NUMBER_TOKEN_MAX)
		return NUMBER_MALFORMED;
	if (tok[i] == '+' || tok[i] == '-')
		negative = tok[i++] == '-';
	if (len - i >= 3 && (tok[i] == 'n' || tok[i] == 'N' || tok[i] == 'i' || tok[i] == 'I') &&
	    (!strncasecmp(tok + i, "nan", 3) || !strncasecmp(tok + i, "inf", 3)))
		return NUMBER_NONFINITE;
	for (; i < len && tok[i] >= '0' && tok[i] <= '9'; i++) {
		digits++;
		if (sig || tok[i] != '0') {
			if (++sig <= 9)
				m = 10 * m + (uint32_t)(tok[i] - '0');
			else
				e++;	/* past 9 digits the fast path is off anyway */
		}
	}
	if (i < len && tok[i] == '.')
		for (i++; i < len && tok[i] >= '0' && tok[i] <= '9'; i++) {
			digits++;
			if (!sig && tok[i] == '0') {
				e--;	/* a leading zero of the fraction */
			} else if (++sig <= 9) {
				m = 10 * m + (uint32_t)(tok[i] - '0');
				e--;
			}
		}
	if (!digits)
		return NUMBER_MALFORMED;
	if (i < len && (tok[i] == 'e' || tok[i] == 'E')) {
		size_t exp_digits = 0;
		int negative_exp = 0;

		i++;
		if (i < len && (tok[i] == '+' || tok[i] == '-'))
			negative_exp = tok[i++] == '-';
		for (; i < len && tok[i] >= '0' && tok[i] <= '9'; i++, exp_digits++)
			if (ex < 100000)
				ex = 10 * ex + (tok[i] - '0');
		if (!exp_digits)
			return NUMBER_MALFORMED;
		e += negative_exp ? -ex : ex;
	}
	if (i != len)
		return NUMBER_MALFORMED;
	if (sig <= 9 && m < (1u << 24) && e >= -10 && e <= 10) {
		float v = (float)m;

		v = e < 0 ? v / pow10f_exact[-e] : v * pow10f_exact[e];
		*out = negative ? -v : v;
		return NUMBER_OK;
	}
	*out = strtof(tok, NULL);
	return isfinite(*out) ? NUMBER_OK : NUMBER_NONFINITE;
}

