/* plot.c (app): value lists for the sweeps of the analyses' commands, and figure output. */
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int parse_one(const char *cmd, const char *opt, const char *whole, const char *s,
                     size_t len, double *out) {
  char buf[64];
  if (len == 0 || len >= sizeof buf)
    return app_usage_error(cmd, "%s %s: expected numbers as a, a,b,c or start:stop:step", opt,
                           whole);
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *end;
  errno = 0;
  double v = strtod(buf, &end);
  if (end == buf || *end != '\0' || errno == ERANGE || !isfinite(v))
    return app_usage_error(cmd, "%s %s: '%s' is not a number (expected a, a,b,c or "
                           "start:stop:step)", opt, whole, buf);
  *out = v;
  return 0;
}

static int push(app_values *o, int *cap, double v) {
  if (o->n == *cap) {
    int nc = *cap ? 2 * *cap : 16;
    double *nv = realloc(o->v, (size_t)nc * sizeof *nv);
    if (!nv) return -1;
    o->v = nv;
    *cap = nc;
  }
  o->v[o->n++] = v;
  return 0;
}

int app_parse_values(const char *cmd, const char *opt, const char *text, double lo, double hi,
                     app_values *out) {
  out->n = 0;
  out->v = NULL;
  int cap = 0, rc = 0;
  const char *colon = strchr(text, ':');
  if (colon) {
    const char *c2 = strchr(colon + 1, ':');
    if (!c2 || strchr(c2 + 1, ':') || strchr(text, ','))
      return app_usage_error(cmd, "%s %s: a range is start:stop:step", opt, text);
    double a, b, st;
    if ((rc = parse_one(cmd, opt, text, text, (size_t)(colon - text), &a)) ||
        (rc = parse_one(cmd, opt, text, colon + 1, (size_t)(c2 - colon - 1), &b)) ||
        (rc = parse_one(cmd, opt, text, c2 + 1, strlen(c2 + 1), &st)))
      return rc;
    if (st == 0.0) return app_usage_error(cmd, "%s %s: the step must not be 0", opt, text);
    if ((b - a) * st < 0.0)
      return app_usage_error(cmd, "%s %s: the step %g leads away from the stop value %g", opt,
                             text, st, b);
    double steps = floor((b - a) / st + 1e-9);
    if (steps + 1 > APP_VALUES_MAX)
      return app_usage_error(cmd, "%s %s: more than %d values", opt, text, APP_VALUES_MAX);
    for (long i = 0; i <= (long)steps; i++) {
      double v = a + (double)i * st;
      if (fabs(v) < 1e-12 * fabs(st)) v = 0.0; /* 0.1 * 3 - 0.3 and friends */
      if (push(out, &cap, v)) {
        app_values_free(out);
        return app_usage_error(cmd, "out of memory");
      }
    }
  } else {
    const char *s = text;
    for (;;) {
      const char *comma = strchr(s, ',');
      size_t len = comma ? (size_t)(comma - s) : strlen(s);
      double v;
      if ((rc = parse_one(cmd, opt, text, s, len, &v))) {
        app_values_free(out);
        return rc;
      }
      if (out->n >= APP_VALUES_MAX || push(out, &cap, v)) {
        app_values_free(out);
        return app_usage_error(cmd, "%s: too many values", opt);
      }
      if (!comma) break;
      s = comma + 1;
    }
  }
  for (int i = 0; i < out->n; i++)
    if (out->v[i] < lo || out->v[i] > hi) {
      double bad = out->v[i];
      app_values_free(out);
      return app_usage_error(cmd, "%s %s: %g is outside %g .. %g", opt, text, bad, lo, hi);
    }
  return 0;
}

void app_values_free(app_values *v) {
  free(v->v);
  v->v = NULL;
  v->n = 0;
}

int app_write_plot(const char *cmd, const mlp_figure *fig, const char *path) {
  char err[512];
  if (mlp_write_png(fig, path, err, sizeof err) != 0) {
    fprintf(stderr, "microlift %s: %s\n", cmd, err);
    return 1;
  }
  return 0;
}
