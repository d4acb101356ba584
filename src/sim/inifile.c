/* inifile.c: INI entries with line numbers (see inifile.h). inih does the parsing; its
 * stream interface reads one line per reader call, which is how we know each key's line
 * (Debian's inih is built without INI_HANDLER_LINENO). */
#include "inifile.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "embedded.h"

typedef struct reader_ctx {
  const char *p;
  int line;
} reader_ctx;

typedef struct parse_ctx {
  mli_ini *ini;
  reader_ctx *rd;
  const char *source;
} parse_ctx;

static char *string_reader(char *str, int num, void *stream) {
  reader_ctx *r = stream;
  if (*r->p == '\0') return NULL;
  int i = 0;
  while (i < num - 1 && r->p[i] != '\0') {
    str[i] = r->p[i];
    i++;
    if (str[i - 1] == '\n') break;
  }
  str[i] = '\0';
  r->p += i;
  r->line++;
  return str;
}

static int add_entry(mli_ini *ini, const char *section, const char *key, const char *value,
                     const char *source, int line) {
  if (ini->n == ini->cap) {
    int cap = ini->cap ? 2 * ini->cap : 64;
    mli_ini_entry *e = realloc(ini->e, (size_t)cap * sizeof *e);
    if (!e) return 0;
    ini->e = e;
    ini->cap = cap;
  }
  mli_ini_entry *e = &ini->e[ini->n];
  if (strlen(section) >= sizeof e->section || strlen(key) >= sizeof e->key ||
      strlen(value) >= sizeof e->value) {
    ml_fail(ini->err, ML_EINPUT, "%s:%d: [%s] %s: section, key or value too long", source, line,
            section, key);
    return 0;
  }
  memset(e, 0, sizeof *e);
  snprintf(e->section, sizeof e->section, "%s", section);
  snprintf(e->key, sizeof e->key, "%s", key);
  snprintf(e->value, sizeof e->value, "%s", value);
  snprintf(e->source, sizeof e->source, "%s", source);
  e->line = line;
  ini->n++;
  return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  parse_ctx *c = user;
  if (c->ini->status != ML_OK) return 0;
  /* a continuation line (indented, inih's multi-line values) extends the previous value */
  if (c->ini->n > 0) {
    mli_ini_entry *last = &c->ini->e[c->ini->n - 1];
    if (last->line == c->rd->line - 1 && strcmp(last->section, section) == 0 &&
        strcmp(last->key, name) == 0 && strcmp(last->source, c->source) == 0) {
      size_t have = strlen(last->value);
      if (have + 1 + strlen(value) < sizeof last->value) {
        last->value[have] = ' ';
        strcpy(last->value + have + 1, value);
        last->line = c->rd->line;
        return 1;
      }
    }
  }
  if (!add_entry(c->ini, section, name, value, c->source, c->rd->line)) {
    /* add_entry says what was wrong with the input; without a message, memory ran out (a
     * run-time failure, exit 1, not bad input) */
    int no_memory = !c->ini->err || c->ini->err->msg[0] == '\0';
    if (no_memory && c->ini->err) ml_fail(c->ini->err, ML_ERUNTIME, "%s: out of memory", c->source);
    c->ini->status = no_memory ? ML_ERUNTIME : ML_EINPUT;
    return 0;
  }
  return 1;
}

ml_status mli_ini_parse(mli_ini *ini, const char *text, const char *source, ml_error *err) {
  ini->err = err;
  ini->status = ML_OK;
  if (err) err->msg[0] = '\0';
  snprintf(ini->source, sizeof ini->source, "%s", source);
  reader_ctx rd = {text, 0};
  parse_ctx c = {ini, &rd, source};
  int r = ini_parse_stream(string_reader, &rd, handler, &c);
  if (ini->status != ML_OK) return ini->status;
  if (r > 0)
    return ml_fail(err, ML_EINPUT,
                   "%s:%d: syntax error: expected [section], key = value, or a ; comment", source,
                   r);
  if (r < 0) return ml_fail(err, ML_ERUNTIME, "%s: could not be parsed (out of memory)", source);
  return ML_OK;
}

ml_status mli_ini_add_sets(mli_ini *ini, const char *const *sets, int n, ml_error *err) {
  ini->err = err;
  for (int i = 0; i < n; i++) {
    const char *s = sets[i];
    const char *eq = strchr(s, '=');
    const char *dot = NULL;
    for (const char *p = s; eq && p < eq; p++)
      if (*p == '.') dot = p;
    if (!eq || !dot || dot == s || dot + 1 == eq)
      return ml_fail(err, ML_EINPUT, "--set %s: expected SECTION.KEY=VALUE", s);
    char section[64], key[64];
    size_t ls = (size_t)(dot - s), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof section || lk >= sizeof key)
      return ml_fail(err, ML_EINPUT, "--set %s: section or key too long", s);
    memcpy(section, s, ls);
    section[ls] = '\0';
    memcpy(key, dot + 1, lk);
    key[lk] = '\0';
    char src[300];
    snprintf(src, sizeof src, "--set %s", s);
    if (err) err->msg[0] = '\0';
    if (!add_entry(ini, section, key, eq + 1, src, 0)) { /* too long, or out of memory */
      if (err && err->msg[0]) return ml_fail(err, ML_EINPUT, "--set %s: too long", s);
      return ml_fail(err, ML_ERUNTIME, "--set %s: out of memory", s);
    }
  }
  return ML_OK;
}

void mli_ini_free(mli_ini *ini) {
  free(ini->e);
  ini->e = NULL;
  ini->n = ini->cap = 0;
}

int mli_ini_has_section(const mli_ini *ini, const char *section) {
  for (int i = 0; i < ini->n; i++)
    if (strcmp(ini->e[i].section, section) == 0) return 1;
  return 0;
}

mli_ini_entry *mli_ini_find(mli_ini *ini, const char *section, const char *key) {
  mli_ini_entry *found = NULL;
  for (int i = 0; i < ini->n; i++) {
    mli_ini_entry *e = &ini->e[i];
    if (strcmp(e->section, section) == 0 && strcmp(e->key, key) == 0) {
      e->used = 1;
      found = e;
    }
  }
  return found;
}

static void where(const mli_ini_entry *e, char *buf, size_t n) {
  if (e->line > 0)
    snprintf(buf, n, "%s:%d: [%s] %s = %s", e->source, e->line, e->section, e->key, e->value);
  else
    snprintf(buf, n, "%s", e->source);
}

ml_status mli_ini_error(mli_ini *ini, const mli_ini_entry *e, const char *fmt, ...) {
  char at[900], what[512];
  where(e, at, sizeof at);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  ini->status = ML_EINPUT;
  return ml_fail(ini->err, ML_EINPUT, "%s: %s", at, what);
}

int mli_ini_num(mli_ini *ini, const char *section, const char *key, double lo, double hi,
                const char *unit, double *out) {
  mli_ini_entry *e = mli_ini_find(ini, section, key);
  if (!e) return 0;
  double v;
  if (ml_parse_number(e->value, &v)) {
    mli_ini_error(ini, e, "expected a number (%s)", unit);
    return -1;
  }
  if (v < lo || v > hi) {
    mli_ini_error(ini, e, "expected a number from %g to %g %s", lo, hi, unit);
    return -1;
  }
  *out = v;
  return 1;
}

int mli_ini_bool(mli_ini *ini, const char *section, const char *key, int *out) {
  mli_ini_entry *e = mli_ini_find(ini, section, key);
  if (!e) return 0;
  static const char *const yes[] = {"true", "yes", "on", "1"}, *const no[] = {"false", "no", "off",
                                                                              "0"};
  for (int i = 0; i < 4; i++) {
    if (strcasecmp(e->value, yes[i]) == 0) {
      *out = 1;
      return 1;
    }
    if (strcasecmp(e->value, no[i]) == 0) {
      *out = 0;
      return 1;
    }
  }
  mli_ini_error(ini, e, "expected true or false");
  return -1;
}

int mli_ini_str(mli_ini *ini, const char *section, const char *key, char *out, size_t n) {
  mli_ini_entry *e = mli_ini_find(ini, section, key);
  if (!e) return 0;
  if (strlen(e->value) >= n) {
    mli_ini_error(ini, e, "expected at most %zu characters", n - 1);
    return -1;
  }
  snprintf(out, n, "%s", e->value);
  return 1;
}

int mli_ini_choice(mli_ini *ini, const char *section, const char *key, const char *const *choices,
                   int *out) {
  mli_ini_entry *e = mli_ini_find(ini, section, key);
  if (!e) return 0;
  for (int i = 0; choices[i]; i++)
    if (strcasecmp(e->value, choices[i]) == 0) {
      *out = i;
      return 1;
    }
  char list[400] = "";
  for (int i = 0; choices[i]; i++) {
    if (i) strncat(list, ", ", sizeof list - strlen(list) - 1);
    strncat(list, choices[i], sizeof list - strlen(list) - 1);
  }
  mli_ini_error(ini, e, "expected one of: %s", list);
  return -1;
}

ml_status mli_ini_check_unused(mli_ini *ini) {
  for (int i = 0; i < ini->n; i++)
    if (!ini->e[i].used) return mli_ini_error(ini, &ini->e[i], "unknown key");
  return ML_OK;
}

char *ml_read_file(const char *path, ml_error *err) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    ml_fail(err, ML_EINPUT, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (n < cap - 1) break;
    if (cap > (64u << 20)) {
      free(buf);
      buf = NULL;
      fclose(f);
      ml_fail(err, ML_EINPUT, "%s: larger than 64 MiB", path);
      return NULL;
    }
    char *nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int bad = ferror(f);
  fclose(f);
  if (!buf) {
    ml_fail(err, ML_ERUNTIME, "%s: out of memory", path);
    return NULL;
  }
  if (bad) {
    free(buf);
    ml_fail(err, ML_EINPUT, "%s: read error", path);
    return NULL;
  }
  buf[n] = '\0';
  if (strlen(buf) != n) {
    free(buf);
    ml_fail(err, ML_EINPUT, "%s: not a text file (contains a NUL byte)", path);
    return NULL;
  }
  return buf;
}

void mli_dirname(const char *path, char *out, size_t n) {
  const char *slash = strrchr(path, '/');
  if (!slash)
    snprintf(out, n, ".");
  else if (slash == path)
    snprintf(out, n, "/");
  else
    snprintf(out, n, "%.*s", (int)(slash - path), path);
}

void mli_join(const char *dir, const char *rel, char *out, size_t n) {
  if (rel[0] == '/' || strcmp(dir, ".") == 0)
    snprintf(out, n, "%s", rel);
  else
    snprintf(out, n, "%s/%s", dir, rel);
}

const char *mli_embedded(const char *path) {
  for (const ml_embedded_file *f = ml_embedded_files; f->path; f++)
    if (strcmp(f->path, path) == 0) return f->text;
  return NULL;
}
