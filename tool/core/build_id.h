/*
 * build_id.h - which build of lightable is running: the GNU build id the
 * linker stamps into the executable (a hash of its contents), as hex.
 * Unlike the version number it changes with every change to the code,
 * so results cached by one build are never taken for another's.
 */
#ifndef LT_BUILD_ID_H
#define LT_BUILD_ID_H

/* The running executable's build id in hex, "" when it has none; static storage. */
const char *build_id(void);

#endif
