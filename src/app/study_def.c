/* study_def.c: a study's definition (INI) and its points, the product of its axes.
 *
 *   [study]
 *   name = paper-claims
 *   description = ...
 *   command = optimize            ; or sim, modes, trim
 *   scenario = paper-case2        ; when no axis varies the scenario
 *   options = --nodes 10          ; the command's options (repeatable: joined)
 *   figure = improvement_pct      ; the column table.txt pivots and study.png plots
 *   rows = case model             ; the axes of the table's rows (default: all but the last)
 *   columns = M33                 ; the axis of its columns (default: the last)
 *   [axis NAME]                   ; one per axis, in order (the last varies fastest)
 *   param = scenario | --OPTION | SEC.KEY
 *   values = a, b, start:stop:step, ... (a list; a range expands to its values)
 *   VALUE = SEC.KEY=V ...         ; optional: the overrides VALUE stands for
 *   [claims]
 *   WORDS = TEXT                  ; printed beside the rows whose values include all WORDS
 *
 * The reader is inih's (Debian's libinih), fed line by line so that a message names the line
 * (the packaged library is built without line numbers for the handler). */
#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "study.h"

/* the built-in studies, compiled in (src/sim/CMakeLists.txt, ML_EMBEDDED) */
static const char *const k_builtins[] = {"paper-claims", "m33-sweep", NULL};

const char *const *study_builtin_names(void) { return k_builtins; }

typedef struct reader {
  const char *p;
  int line;
} reader;

static char *read_line(char *str, int num, void *stream) {
  reader *r = stream;
  if (!*r->p) return NULL;
  int n = 0;
  while (r->p[n] && r->p[n] != '\n' && n < num - 1) n++;
  memcpy(str, r->p, (size_t)n);
  str[n] = '\0';
  r->p += n;
  if (*r->p == '\n') r->p++;
  r->line++;
  return str;
}

typedef struct parse_ctx {
  study_def *d;
  reader rd;
  int failed;
  int cur_axis; /* -1: not in an axis section */
  char values[STUDY_MAX_AXES][2048];
  char rows[128], cols[64];
  /* alias keys met before the axis' values: checked at the end */
  char alias_key[64][64], alias_val[64][160];
  int alias_axis[64], alias_line[64], n_alias;
} parse_ctx;

static int def_error(parse_ctx *c, int line, const char *fmt, const char *a, const char *b) {
  fprintf(stderr, "microlift study: %s:%d: ", c->d->source, line);
  fprintf(stderr, fmt, a, b);
  fputc('\n', stderr);
  c->failed = 1;
  return 0;
}

static void append(char *dst, size_t len, const char *sep, const char *s) {
  size_t n = strlen(dst);
  snprintf(dst + n, len - n, "%s%s", n ? sep : "", s);
}

static int study_key(parse_ctx *c, const char *key, const char *value) {
  study_def *d = c->d;
  int line = c->rd.line;
  if (strcmp(key, "name") == 0) {
    snprintf(d->name, sizeof d->name, "%s", value);
  } else if (strcmp(key, "description") == 0) {
    append(d->description, sizeof d->description, " ", value);
  } else if (strcmp(key, "command") == 0) {
    int k = 0;
    while (k < STUDY_NCMD && strcmp(value, study_cmd_name((study_cmd)k)) != 0) k++;
    if (k == STUDY_NCMD)
      return def_error(c, line, "[study] command = %s: expected optimize, sim, modes or trim%s",
                       value, "");
    d->cmd = (study_cmd)k;
  } else if (strcmp(key, "scenario") == 0) {
    snprintf(d->scenario, sizeof d->scenario, "%s", value);
  } else if (strcmp(key, "options") == 0) {
    append(d->options, sizeof d->options, " ", value);
  } else if (strcmp(key, "figure") == 0) {
    snprintf(d->main_fig, sizeof d->main_fig, "%s", value);
  } else if (strcmp(key, "rows") == 0) {
    snprintf(c->rows, sizeof c->rows, "%s", value);
  } else if (strcmp(key, "columns") == 0) {
    snprintf(c->cols, sizeof c->cols, "%s", value);
  } else {
    return def_error(c, line, "[study] %s: unknown key%s", key, "");
  }
  return 1;
}

static int axis_key(parse_ctx *c, const char *key, const char *value) {
  study_axis *a = &c->d->axes[c->cur_axis];
  int line = c->rd.line;
  if (strcmp(key, "param") == 0) {
    snprintf(a->param, sizeof a->param, "%s", value);
    if (strcmp(value, "scenario") != 0 && strncmp(value, "--", 2) != 0 && !strchr(value, '.'))
      return def_error(c, line, "[axis %s] param = %s: expected scenario, --OPTION or SEC.KEY",
                       a->name, value);
  } else if (strcmp(key, "values") == 0) {
    append(c->values[c->cur_axis], sizeof c->values[0], ",", value);
    a->line = line;
  } else {
    if (c->n_alias == 64) return def_error(c, line, "[axis %s] %s: too many aliases", a->name, key);
    int k = c->n_alias++;
    snprintf(c->alias_key[k], sizeof c->alias_key[k], "%s", key);
    snprintf(c->alias_val[k], sizeof c->alias_val[k], "%s", value);
    c->alias_axis[k] = c->cur_axis;
    c->alias_line[k] = line;
  }
  return 1;
}

static int handler(void *user, const char *section, const char *key, const char *value) {
  parse_ctx *c = user;
  study_def *d = c->d;
  if (strcmp(section, "study") == 0) return study_key(c, key, value);
  if (strncmp(section, "axis ", 5) == 0) {
    const char *name = section + 5;
    if (c->cur_axis < 0 || strcmp(d->axes[c->cur_axis].name, name) != 0) {
      for (int i = 0; i < d->n_axes; i++)
        if (strcmp(d->axes[i].name, name) == 0)
          return def_error(c, c->rd.line, "[axis %s]: a second section of that axis%s", name, "");
      if (d->n_axes == STUDY_MAX_AXES)
        return def_error(c, c->rd.line, "[axis %s]: more than 8 axes%s", name, "");
      c->cur_axis = d->n_axes++;
      snprintf(d->axes[c->cur_axis].name, sizeof d->axes[0].name, "%s", name);
    }
    return axis_key(c, key, value);
  }
  if (strcmp(section, "claims") == 0) {
    if (d->n_claims == STUDY_MAX_CLAIMS)
      return def_error(c, c->rd.line, "[claims] %s: more than 16 claims%s", key, "");
    study_claim *cl = &d->claims[d->n_claims++];
    snprintf(cl->match, sizeof cl->match, "%s", key);
    snprintf(cl->text, sizeof cl->text, "%s", value);
    return 1;
  }
  return def_error(c, c->rd.line, "[%s]: unknown section (expected study, axis NAME, claims)%s",
                   section, "");
}

static char *trimmed_dup(const char *s, size_t n) {
  while (n && isspace((unsigned char)*s)) s++, n--;
  while (n && isspace((unsigned char)s[n - 1])) n--;
  char *r = malloc(n + 1);
  if (r) {
    memcpy(r, s, n);
    r[n] = '\0';
  }
  return r;
}

static int push_value(study_axis *a, const char *s, size_t n, int *cap) {
  if (a->n == *cap) {
    *cap = *cap ? 2 * *cap : 8;
    char **v = realloc(a->value, (size_t)*cap * sizeof *v);
    if (!v) return -1;
    a->value = v;
  }
  a->value[a->n] = trimmed_dup(s, n);
  if (!a->value[a->n]) return -1;
  a->n++;
  return 0;
}

/* one item of a values list: a range start:stop:step (parsed as the commands parse their
 * ranges) expands to its values */
static int axis_range(parse_ctx *c, study_axis *a, const char *item, int *cap) {
  char opt[96];
  snprintf(opt, sizeof opt, "%s:%d: [axis %s] values", c->d->source, a->line, a->name);
  app_values v;
  if (app_parse_values("study", opt, item, -1e300, 1e300, &v)) return 2;
  for (int i = 0; i < v.n; i++) {
    char buf[32];
    snprintf(buf, sizeof buf, "%.10g", v.v[i]);
    if (push_value(a, buf, strlen(buf), cap)) return app_values_free(&v), 1;
  }
  app_values_free(&v);
  return 0;
}

/* "a, b, start:stop:step, c" */
static int axis_values(parse_ctx *c, study_axis *a, const char *text) {
  int cap = 0, rc;
  for (const char *s = text;;) {
    const char *comma = strchr(s, ',');
    size_t n = comma ? (size_t)(comma - s) : strlen(s);
    char *item = trimmed_dup(s, n);
    if (!item) return 1;
    if (!item[0])
      rc = (def_error(c, a->line, "[axis %s] values: an empty value in '%s'", a->name, text), 2);
    else if (strchr(item, ':'))
      rc = axis_range(c, a, item, &cap);
    else
      rc = push_value(a, item, strlen(item), &cap) ? 1 : 0;
    free(item);
    if (rc) return rc;
    if (!comma) return 0;
    s = comma + 1;
  }
}

static int find_axis(const study_def *d, const char *name, size_t n) {
  for (int i = 0; i < d->n_axes; i++)
    if (strlen(d->axes[i].name) == n && strncmp(d->axes[i].name, name, n) == 0) return i;
  return -1;
}

/* rows = A B, columns = C: the table's layout (defaults: the last axis across) */
static int table_axes(parse_ctx *c) {
  study_def *d = c->d;
  d->col_axis = c->cols[0] ? find_axis(d, c->cols, strlen(c->cols)) : d->n_axes - 1;
  if (d->col_axis < 0)
    return def_error(c, 0, "[study] columns = %s: no such axis%s", c->cols, ""), 2;
  d->n_row_axes = 0;
  if (!c->rows[0]) {
    for (int i = 0; i < d->n_axes; i++)
      if (i != d->col_axis) d->row_axes[d->n_row_axes++] = i;
    return 0;
  }
  for (const char *s = c->rows; *s;) {
    while (*s == ' ') s++;
    size_t n = strcspn(s, " ");
    if (!n) break;
    int a = find_axis(d, s, n);
    if (a < 0 || a == d->col_axis)
      return def_error(c, 0, "[study] rows = %s: not an axis (or the columns' axis)%s", c->rows,
                       ""),
             2;
    d->row_axes[d->n_row_axes++] = a;
    s += n;
  }
  return 0;
}

/* FNV-1a, 64 bits: a change of the definition's results-deciding text changes the hash
 * (a checksum against accidents, not an adversary) */
static uint64_t fnv(uint64_t h, const char *s) {
  h = mlu_fnv1a(h, s, strlen(s));
  return mlu_fnv1a(h, "\xff", 1); /* a separator: "ab","c" differs from "a","bc" */
}

static void def_hash(study_def *d) {
  uint64_t h = 14695981039346656037ull;
  h = fnv(h, study_cmd_name(d->cmd));
  h = fnv(h, d->scenario);
  h = fnv(h, d->options);
  for (int i = 0; i < d->n_axes; i++) {
    const study_axis *a = &d->axes[i];
    h = fnv(h, a->name);
    h = fnv(h, a->param);
    for (int k = 0; k < a->n; k++) {
      h = fnv(h, a->value[k]);
      h = fnv(h, a->alias[k] ? a->alias[k] : "");
    }
  }
  d->hash = h;
}

static int attach_aliases(parse_ctx *c) {
  for (int k = 0; k < c->n_alias; k++) {
    study_axis *a = &c->d->axes[c->alias_axis[k]];
    int found = 0;
    for (int i = 0; i < a->n; i++)
      if (strcmp(a->value[i], c->alias_key[k]) == 0) {
        free(a->alias[i]);
        a->alias[i] = strdup(c->alias_val[k]);
        found = 1;
      }
    if (!found)
      def_error(c, c->alias_line[k], "[axis %s] %s: unknown key (not param, values or a value)",
                a->name, c->alias_key[k]);
    else if (!strchr(c->alias_val[k], '='))
      def_error(c, c->alias_line[k], "[axis %s] %s: expected SEC.KEY=V overrides", a->name,
                c->alias_key[k]);
  }
  return c->failed ? 2 : 0;
}

static int finish_axes(parse_ctx *c) {
  study_def *d = c->d;
  d->n_points = 1;
  int rc;
  for (int i = 0; i < d->n_axes; i++) {
    study_axis *a = &d->axes[i];
    if (!a->param[0]) return def_error(c, 0, "[axis %s]: no param%s", a->name, ""), 2;
    if (!c->values[i][0]) return def_error(c, 0, "[axis %s]: no values%s", a->name, ""), 2;
    if ((rc = axis_values(c, a, c->values[i]))) return rc;
    a->alias = calloc((size_t)a->n, sizeof *a->alias);
    if (!a->alias) return 1;
    d->n_points *= a->n;
    if (d->n_points > 1000000)
      return def_error(c, a->line, "[axis %s]: more than 1000000 points%s", a->name, ""), 2;
  }
  return attach_aliases(c);
}

int study_def_parse(study_def *d, const char *text, const char *source) {
  memset(d, 0, sizeof *d);
  snprintf(d->source, sizeof d->source, "%s", source);
  snprintf(d->main_fig, sizeof d->main_fig, "%s", "");
  parse_ctx *c = calloc(1, sizeof *c);
  if (!c) return 1;
  c->d = d;
  c->rd.p = text;
  c->cur_axis = -1;
  int rc = ini_parse_stream(read_line, &c->rd, handler, c);
  if (rc > 0 && !c->failed)
    def_error(c, rc, "malformed line (expected [section] or key = value)%s%s", "", "");
  if (rc < 0 && !c->failed) def_error(c, 0, "cannot read the definition%s%s", "", "");
  rc = c->failed ? 2 : 0;
  if (!rc && !d->name[0]) rc = (def_error(c, 0, "[study] name: missing%s%s", "", ""), 2);
  if (!rc && !d->n_axes) rc = (def_error(c, 0, "no [axis NAME] section%s%s", "", ""), 2);
  if (!rc) rc = finish_axes(c);
  if (!rc) rc = table_axes(c);
  if (!rc && !d->main_fig[0])
    snprintf(d->main_fig, sizeof d->main_fig, "%s", study_default_figure(d->cmd));
  free(c);
  if (!rc) {
    d->text = strdup(text);
    if (!d->text) rc = 1;
  }
  if (!rc) def_hash(d);
  if (rc) study_def_free(d);
  return rc;
}

int study_def_load(study_def *d, const char *name_or_path) {
  ml_file_text f;
  ml_error err;
  ml_status st = ml_file_read(&f, ML_FILE_STUDY, name_or_path, NULL, &err);
  if (st != ML_OK) {
    fprintf(stderr, "microlift study: %s\n", err.msg);
    return st == ML_EINPUT ? 2 : 1;
  }
  int rc = study_def_parse(d, f.text, f.source);
  ml_file_text_free(&f);
  return rc;
}

void study_def_free(study_def *d) {
  for (int i = 0; i < d->n_axes; i++) {
    study_axis *a = &d->axes[i];
    for (int k = 0; k < a->n; k++) {
      free(a->value[k]);
      if (a->alias) free(a->alias[k]);
    }
    free(a->value);
    free(a->alias);
    a->value = a->alias = NULL;
    a->n = 0;
  }
  free(d->text);
  d->text = NULL;
}

int study_point_value(const study_def *d, long p, int a) {
  long stride = 1;
  for (int i = d->n_axes - 1; i > a; i--) stride *= d->axes[i].n;
  return (int)((p / stride) % d->axes[a].n);
}

void study_point_key(const study_def *d, long p, char *buf, size_t len) {
  buf[0] = '\0';
  for (int i = 0; i < d->n_axes; i++) {
    size_t n = strlen(buf);
    snprintf(buf + n, len - n, "%s%s=%s", i ? " " : "", d->axes[i].name,
             d->axes[i].value[study_point_value(d, p, i)]);
  }
}

static int push_arg(char ***v, int *n, int *cap, const char *s, size_t len) {
  if (*n + 2 > *cap) {
    *cap = *cap ? 2 * *cap : 32;
    char **nv = realloc(*v, (size_t)*cap * sizeof *nv);
    if (!nv) return -1;
    *v = nv;
  }
  (*v)[*n] = trimmed_dup(s, len);
  if (!(*v)[*n]) return -1;
  (*v)[++*n] = NULL;
  return 0;
}

/* words of s (split on spaces) onto the argument vector, each after prefix if not NULL */
static int push_words(char ***v, int *n, int *cap, const char *prefix, const char *s) {
  for (;;) {
    while (*s == ' ' || *s == '\t') s++;
    size_t len = strcspn(s, " \t");
    if (!len) return 0;
    if (prefix && push_arg(v, n, cap, prefix, strlen(prefix))) return -1;
    if (push_arg(v, n, cap, s, len)) return -1;
    s += len;
  }
}

int study_point_argv(const study_def *d, long p, char ***argv_out) {
  char **v = NULL;
  int n = 0, cap = 0, bad = 0;
  const char *cmd = study_cmd_name(d->cmd);
  const char *scenario = d->scenario;
  bad |= push_arg(&v, &n, &cap, cmd, strlen(cmd));
  for (int i = 0; i < d->n_axes && !bad; i++) {
    const study_axis *a = &d->axes[i];
    int k = study_point_value(d, p, i);
    char kv[400];
    if (a->alias[k]) {
      bad |= push_words(&v, &n, &cap, "--set", a->alias[k]);
    } else if (strcmp(a->param, "scenario") == 0) {
      scenario = a->value[k];
    } else if (a->param[0] == '-') {
      bad |= push_arg(&v, &n, &cap, a->param, strlen(a->param));
      bad |= push_arg(&v, &n, &cap, a->value[k], strlen(a->value[k]));
    } else {
      snprintf(kv, sizeof kv, "%s=%s", a->param, a->value[k]);
      bad |= push_arg(&v, &n, &cap, "--set", 5);
      bad |= push_arg(&v, &n, &cap, kv, strlen(kv));
    }
  }
  if (!bad) bad |= push_words(&v, &n, &cap, NULL, d->options);
  if (!bad && scenario[0]) bad |= push_arg(&v, &n, &cap, scenario, strlen(scenario));
  if (bad) {
    study_argv_free(v);
    return 1;
  }
  *argv_out = v;
  return 0;
}

void study_argv_free(char **argv) {
  if (!argv) return;
  for (int i = 0; argv[i]; i++) free(argv[i]);
  free(argv);
}
