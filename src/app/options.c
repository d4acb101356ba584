/* options.c: the one option parser of the commands, and their help, from one table each. */
#include "options.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

enum { HELP_WIDTH = 92 }; /* help lines are wrapped to this many columns */

/* ------------------------------------------------------------------ values */

/* Store text (a value given, or the default) into the option's destination. */
static int store(const char *cmd, const app_opt *o, const char *text) {
  double v;
  switch (o->kind) {
  case APP_STR:
    *(const char **)o->dst = text;
    return 0;
  case APP_NUM:
    return app_parse_num(cmd, o->name, text, o->lo, o->hi, o->dst);
  case APP_INT:
    if (app_parse_num(cmd, o->name, text, o->lo, o->hi, &v)) return 2;
    if (v != floor(v)) return app_usage_error(cmd, "%s %s: expected a whole number", o->name, text);
    *(int *)o->dst = (int)v;
    return 0;
  case APP_LIST: {
    app_values *out = o->dst, nv;
    if (app_parse_values(cmd, o->name, text, o->lo, o->hi, &nv)) return 2;
    app_values_free(out); /* the default, or an earlier --name */
    *out = nv;
    return 0;
  }
  case APP_FN:
    return o->fn(cmd, o, text);
  default:
    return 0;
  }
}

static const app_opt *find(const app_opt *opts, const char *name, size_t len) {
  for (const app_opt *o = opts; o->kind != APP_END; o++)
    if (strlen(o->name) == len && strncmp(o->name, name, len) == 0) return o;
  return NULL;
}

int app_opts_without(const app_opt *in, const char *const *omit, app_opt *out, int cap) {
  int n = 0;
  for (const app_opt *o = in;; o++) {
    int skip = 0;
    for (int k = 0; o->kind != APP_END && omit && omit[k] && !skip; k++)
      skip = strcmp(o->name, omit[k]) == 0;
    if (skip) continue;
    if (n == cap) return -1;
    out[n++] = *o;
    if (o->kind == APP_END) return n;
  }
}

/* app_parse of spec without the rows spec->omit names, through a copy of the table */
static int parse_without(const app_cmd_spec *spec, int argc, char **argv, app_args *a) {
  int n = 1;
  for (const app_opt *o = spec->opts; o->kind != APP_END; o++) n++;
  app_opt *rows = malloc((size_t)n * sizeof *rows);
  if (!rows) {
    memset(a, 0, sizeof *a);
    return 1;
  }
  app_opts_without(spec->opts, spec->omit, rows, n);
  app_cmd_spec less = *spec;
  less.opts = rows;
  less.omit = NULL;
  int rc = app_parse(&less, argc, argv, a);
  free(rows);
  return rc;
}

int app_parse(const app_cmd_spec *spec, int argc, char **argv, app_args *a) {
  if (spec->omit) return parse_without(spec, argc, argv, a);
  const char *cmd = spec->name;
  memset(a, 0, sizeof *a);
  for (const app_opt *o = spec->opts; o->kind != APP_END; o++)
    if (o->kind == APP_LIST) {
      if (a->n_lists == APP_MAX_LISTS) return app_usage_error(cmd, "too many list options");
      memset(o->dst, 0, sizeof(app_values));
      a->lists[a->n_lists++] = o->dst;
    }
  for (const app_opt *o = spec->opts; o->kind != APP_END; o++)
    if (o->def && store(cmd, o, o->def)) return 1; /* a default the table cannot parse */
  a->sets = calloc((size_t)argc + 1, sizeof *a->sets);
  if (!a->sets) return 1;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      app_print_help(spec, stdout);
      return APP_HELP;
    }
    if (arg[0] != '-' || arg[1] == '\0') { /* a positional argument ("-" included) */
      if (!spec->positional)
        return app_usage_error(cmd, "%s: unexpected argument (see microlift %s --help)", arg, cmd);
      if (a->positional)
        return app_usage_error(cmd, "%s: unexpected argument (one %s only)", arg, spec->positional);
      a->positional = arg;
      continue;
    }
    const char *eq = strchr(arg, '=');
    const app_opt *o = find(spec->opts, arg, eq ? (size_t)(eq - arg) : strlen(arg));
    if (!o) return app_usage_error(cmd, "%s: unknown option (see microlift %s --help)", arg, cmd);
    if (o->kind == APP_FLAG) {
      if (eq) return app_usage_error(cmd, "%s: takes no value", o->name);
      *(int *)o->dst = o->flag;
      continue;
    }
    const char *value = eq ? eq + 1 : app_opt_value(cmd, argc, argv, &i);
    if (!value) return 2;
    if (!*value) return app_usage_error(cmd, "%s: empty value", o->name);
    if (o->kind == APP_SET)
      a->sets[a->n_sets++] = value;
    else if (store(cmd, o, value))
      return 2;
  }
  if (spec->example && !a->positional)
    return app_usage_error(cmd, "missing %s (e.g. %s; see microlift %s --help)", spec->positional,
                           spec->example, cmd);
  return 0;
}

int app_args_end(app_args *a, int rc) {
  for (int i = 0; i < a->n_lists; i++) app_values_free(a->lists[i]);
  a->n_lists = 0;
  free(a->sets);
  a->sets = NULL;
  a->n_sets = 0;
  return rc == APP_HELP ? 0 : rc;
}

/* ------------------------------------------------------------------ help */

/* Print text from column col to HELP_WIDTH, continuation lines indented to col; the first
 * line starts at column *at (where the caller left off). */
static void wrap(FILE *f, const char *text, int col, int at) {
  const char *p = text;
  while (*p == ' ') p++;
  if (at > col) { /* the rest of the caller's line, after a space, if a word fits there */
    const char *next;
    size_t room = HELP_WIDTH - at - 1 > 0 ? (size_t)(HELP_WIDTH - at - 1) : 0;
    size_t len = room > 0 ? mlu_wrap_line(p, room, &next) : 0;
    if (len > 0 && (p[len] == ' ' || p[len] == '\0')) {
      fprintf(f, " %.*s", (int)len, p);
      p = next;
    }
    if (*p) fprintf(f, "\n%*s", col, "");
  }
  while (*p) {
    const char *next;
    size_t len = mlu_wrap_line(p, (size_t)(HELP_WIDTH - col), &next);
    fprintf(f, "%.*s", (int)len, p);
    p = next;
    if (*p) fprintf(f, "\n%*s", col, "");
  }
  fputc('\n', f);
}

void app_print_help(const app_cmd_spec *spec, FILE *f) {
  fprintf(f, "usage: microlift %s %s\n", spec->name, spec->usage);
  if (spec->about) fputs(spec->about, f);
  int col = 20;
  for (const app_opt *o = spec->opts; o->kind != APP_END; o++) {
    int w = 2 + (int)strlen(o->name) + (o->meta ? 1 + (int)strlen(o->meta) : 0) + 2;
    if (w > col && w <= 26) col = w;
  }
  if (spec->opts[0].kind != APP_END) fputs("options:\n", f);
  for (const app_opt *o = spec->opts; o->kind != APP_END; o++) {
    char head[96], text[1024];
    int n = snprintf(head, sizeof head, "  %s%s%s", o->name, o->meta ? " " : "",
                     o->meta ? o->meta : "");
    size_t len = (size_t)snprintf(text, sizeof text, "%s", o->help);
    if (o->unit && len < sizeof text)
      len += (size_t)snprintf(text + len, sizeof text - len, " [%s]", o->unit);
    if (len < sizeof text && (o->note || o->def))
      snprintf(text + len, sizeof text - len, o->note ? " (default: %s)" : " (default %s)",
               o->note ? o->note : o->def);
    fputs(head, f);
    if (n + 2 > col) { /* a long name: the help on the next line */
      fprintf(f, "\n%*s", col, "");
      n = col;
    } else {
      fprintf(f, "%*s", col - n, "");
      n = col;
    }
    wrap(f, text, col, n);
  }
  if (spec->epilog) fputs(spec->epilog, f);
}

/* ------------------------------------------------------------------ value lists */

static int parse_one(const char *cmd, const char *opt, const char *whole, const char *s, size_t len,
                     double *out) {
  char buf[64];
  if (len == 0 || len >= sizeof buf)
    return app_usage_error(cmd, "%s %s: expected numbers as a, a,b,c or start:stop:step", opt,
                           whole);
  memcpy(buf, s, len);
  buf[len] = '\0';
  double v;
  if (ml_parse_number(buf, &v))
    return app_usage_error(cmd,
                           "%s %s: '%s' is not a number (expected a, a,b,c or "
                           "start:stop:step)",
                           opt, whole, buf);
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
    double a = 0.0, b = 0.0, st = 0.0; /* set by parse_one when it returns 0 */
    if ((rc = parse_one(cmd, opt, text, text, (size_t)(colon - text), &a)) ||
        (rc = parse_one(cmd, opt, text, colon + 1, (size_t)(c2 - colon - 1), &b)) ||
        (rc = parse_one(cmd, opt, text, c2 + 1, strlen(c2 + 1), &st)))
      return rc;
    if (st == 0.0) return app_usage_error(cmd, "%s %s: the step must not be 0", opt, text);
    if ((b - a) * st < 0.0)
      return app_usage_error(cmd, "%s %s: the step %g leads away from the stop value %g", opt, text,
                             st, b);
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
      double v = 0.0;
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

int app_parse_size(const char *text, int w_lo, int w_hi, int h_lo, int h_hi, int *w, int *h) {
  char *e;
  errno = 0;
  long wl = strtol(text, &e, 10);
  if (e == text || *e != 'x') return -1;
  const char *p = e + 1;
  long hl = strtol(p, &e, 10);
  if (e == p || *e != '\0' || errno == ERANGE) return -1;
  if (wl < w_lo || wl > w_hi || hl < h_lo || hl > h_hi) return -1;
  *w = (int)wl;
  *h = (int)hl;
  return 0;
}

/* ------------------------------------------------------------------ results */

int app_is_stdout(const char *path) { return path && strcmp(path, "-") == 0; }

FILE *app_summary_stream(const char *csv_path) { return app_is_stdout(csv_path) ? stderr : stdout; }

int app_report(const char *cmd, ml_status st, const ml_error *err) {
  if (st == ML_OK) return 0;
  fprintf(stderr, "microlift %s: %s\n", cmd, err->msg);
  return st == ML_EINPUT ? 2 : 1;
}
