/*
 * number.h - one decimal float token of a text mesh format (OBJ, ASCII
 * OFF and PLY), read as the C++ stream extraction OpenMesh used reads it:
 * the grammar [+-](digits[.digits]|.digits)([eE][+-]digits), then the
 * value rounded to nearest as strtof rounds it.  "nan", "inf" and values
 * that round beyond FLT_MAX are non-finite.  io/obj.c reads its numbers
 * with it, io/mesh_openmesh.cpp checks OFF and PLY numbers with it before
 * OpenMesh reads them.
 */
#ifndef LT_NUMBER_H
#define LT_NUMBER_H

#include <stddef.h>
#include "core/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NUMBER_TOKEN_MAX 63	/* a longer token is malformed (as OpenMesh's path had it: a 64-byte buffer) */

enum number_status { NUMBER_OK, NUMBER_MISSING, NUMBER_MALFORMED, NUMBER_NONFINITE };

/*
 * The token tok (len bytes, followed by white space or NUL: strtof may
 * read it in place) into *out; *out is set only for NUMBER_OK and
 * NUMBER_NONFINITE of an overflowing value.
 */
enum number_status number_parse_float(const char *tok, size_t len, float *out) LT_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
