/* error.c: how the library reports a failure: a status and a message a person can act on
 * (file:line: what, why), never a print or an exit. */
#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "microlift/core/status.h"

void ml_init(void) { gsl_set_error_handler_off(); }

/* The length of the valid UTF-8 sequence at s (a printable character, not a C1 control),
 * or 0 */
static size_t utf8_length(const unsigned char *s, size_t left) {
  size_t n = s[0] >= 0xF0 && s[0] <= 0xF4 ? 4 : s[0] >= 0xE0 ? 3 : s[0] >= 0xC2 ? 2 : 0;
  if (n == 0 || n > left || s[0] > 0xF4) return 0;
  for (size_t i = 1; i < n; i++)
    if ((s[i] & 0xC0) != 0x80) return 0;
  if (n == 2 && s[0] == 0xC2 && s[1] < 0xA0) return 0; /* C1 controls */
  if ((n == 3 && s[0] == 0xE0 && s[1] < 0xA0) || (n == 4 && s[0] == 0xF0 && s[1] < 0x90))
    return 0; /* overlong */
  if ((n == 3 && s[0] == 0xED && s[1] >= 0xA0) || (n == 4 && s[0] == 0xF4 && s[1] >= 0x90))
    return 0; /* surrogates, past U+10FFFF */
  return n;
}

void ml_escape(char *out, size_t size, const char *in, size_t len) {
  if (size == 0) return;
  size_t o = 0;
  const unsigned char *s = (const unsigned char *)in;
  for (size_t i = 0; i < len && s[i];) {
    size_t n = s[i] >= 0x20 && s[i] < 0x7F ? 1 : s[i] >= 0x80 ? utf8_length(s + i, len - i) : 0;
    if (n == 0) { /* a control byte or a broken sequence: shown, never sent to the terminal */
      if (o + 4 >= size) break;
      snprintf(out + o, size - o, "\\x%02X", s[i]);
      o += 4;
      i++;
      continue;
    }
    if (o + n >= size) break;
    memcpy(out + o, s + i, n);
    o += n;
    i += n;
  }
  out[o] = '\0';
}

ml_status ml_fail(ml_error *err, ml_status code, const char *fmt, ...) {
  if (err) {
    char raw[sizeof err->msg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    /* messages quote their input (a value, a file name): what a file holds reaches the
     * terminal only as printable text */
    ml_escape(err->msg, sizeof err->msg, raw, strlen(raw));
    err->code = code;
  }
  return code;
}

void *ml_zalloc(size_t size, ml_error *err) {
  void *p = calloc(1, size);
  if (!p) ml_fail(err, ML_ERUNTIME, "out of memory");
  return p;
}
