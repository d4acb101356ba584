/* microlift/core/status.h: status, errors and the library's version (part of microlift.h). */
#ifndef MICROLIFT_CORE_STATUS_H
#define MICROLIFT_CORE_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ML_VERSION "0.1.0"
#define ML_G0 9.80665 /* standard gravity, m/s^2 */

typedef enum ml_status {
  ML_OK = 0,
  ML_ERUNTIME = 1, /* a runtime failure: non-finite state, solver failure, I/O mid-run */
  ML_EINPUT = 2,   /* bad input or usage: the message names file, line and field */
} ml_status;

typedef struct ml_error {
  char msg[1024];
  ml_status code; /* the status the message goes with (set by ml_fail) */
} ml_error;

/* Call once at program start, before any other ml_ function and before any thread: turns
 * GSL's error handler off (by default it aborts the process). The library checks the status
 * of every GSL call itself and reports failures as an ml_status with a message, so it
 * expects the handler off; it never changes it itself (process-wide state). */
void ml_init(void);

/* Fill err (if not NULL) with code and a printf-style message; returns code for chaining.
 * Control bytes and broken UTF-8 in the message are escaped (as ml_escape does). */
ml_status ml_fail(ml_error *err, ml_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* size bytes of zeros (calloc), or NULL after "out of memory" (ML_ERUNTIME) in err: the
 * allocation of an object a constructor returns. */
void *ml_zalloc(size_t size, ml_error *err);

/* The first len bytes of in (up to a NUL) into out as printable text: control bytes and
 * bytes that are not valid UTF-8 become \xNN. Truncated to fit size. */
void ml_escape(char *out, size_t size, const char *in, size_t len);

#ifdef __cplusplus
}
#endif

#endif
