/* text.c: the one number parser and CSV line reader every reader of text uses (the aero
 * table, control laws, scenarios, trajectory CSVs). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "microlift/core/text.h"

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

int ml_parse_number(const char *text, double *out) {
  while (is_blank(*text)) text++;
  char *end;
  /* errno is not looked at: ERANGE on underflow still gives the nearest subnormal or zero,
   * which is the value; overflow gives +-HUGE_VAL, which isfinite rejects */
  double v = strtod(text, &end);
  if (end == text || !isfinite(v)) return -1;
  while (is_blank(*end)) end++;
  if (*end != '\0') return -1;
  *out = v;
  return 0;
}

/* s trimmed in place: the first non-blank character, the blanks at the end cut off */
static char *trim(char *s) {
  while (is_blank(*s)) s++;
  size_t n = strlen(s);
  while (n > 0 && is_blank(s[n - 1])) s[--n] = '\0';
  return s;
}

int ml_csv_split(char *line, char **field, int max) {
  int k = 0;
  for (char *s = line;; k++) {
    char *comma = strchr(s, ',');
    if (comma) *comma = '\0';
    if (k < max) field[k] = trim(s);
    if (!comma) return k + 1;
    s = comma + 1;
  }
}

size_t ml_text_line(const char **text, char *buf, size_t size) {
  const char *p = *text, *end = strchr(p, '\n');
  size_t len = end ? (size_t)(end - p) : strlen(p);
  if (len >= size) return len;
  memcpy(buf, p, len);
  buf[len] = '\0';
  *text = end ? end + 1 : p + len;
  return len;
}
