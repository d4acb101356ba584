/* microlift/core/text.h: the number parser and text line readers (part of microlift.h). */
#ifndef MICROLIFT_CORE_TEXT_H
#define MICROLIFT_CORE_TEXT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The one number parser of the library and the commands (files, options, key scripts):
 * text is one finite number, blanks around it allowed, in any form strtod reads (not inf or
 * nan). A value below the smallest normal double is the subnormal or zero strtod gives (the
 * writers print such values with %.10g); one beyond the largest is an error. Returns 0, or -1
 * with *out unchanged. */
int ml_parse_number(const char *text, double *out);

/* The one CSV line reader: split line in place at its commas into field[0 .. max-1], each
 * trimmed of blanks (spaces, tabs, a trailing carriage return); returns the number of fields
 * on the line, which may be more than max (those are not stored). No quoting: our files have
 * none. */
int ml_csv_split(char *line, char **field, int max);

/* The next line of a text: the characters at *text up to its '\n' (or the end of the text),
 * without the '\n', copied into buf (size bytes) with a terminating NUL, and *text moved past
 * the line. Returns the line's length; a length >= size means it does not fit, and then buf
 * and *text are left as they were. */
size_t ml_text_line(const char **text, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
