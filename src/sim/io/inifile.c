/* inifile.c: INI entries with line numbers (see inifile.h). inih does the parsing; its
 * stream interface reads one line per reader call, which is how we know each key's line
 * (Debian's inih is built without INI_HANDLER_LINENO). */
#include "inifile.h"
#include "microlift/core/status.h"
#include "microlift/core/text.h"
#include "microlift/io/scenario.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "embedded.h"

/* What the reader knows of the text: inih sees one line per call, so the line number is ours.
 * Debian's libinih is built with its defaults (INI_MAX_LINE 200 on the stack, no realloc),
 * fixed in the shared library whatever our headers say: a longer line would reach inih in
 * pieces, the tail read as a line of its own. So the reader gives inih whole lines only:
 * comments of any length as ";", a trailing inline comment cut off, and any other line that
 * does not fit is refused as "line N too long". Repeated sections are found here too (inih
 * calls us only for keys). */
typedef struct section_seen {
  char name[64];
  int line;
} section_seen;

typedef struct reader_ctx {
  const char *p;
  const char *source;
  mli_ini *ini;
  int line;
  int indented;  /* the current line is an indented continuation of the previous key */
  int after_key; /* a key was read since the last section (inih's prev_name) */
  section_seen *sections;
  int n_sections, cap_sections;
} reader_ctx;

static ml_status reader_fail(reader_ctx *r, ml_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static ml_status reader_fail(reader_ctx *r, ml_status code, const char *fmt, ...) {
  char what[600];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  r->ini->status = code;
  return ml_fail(r->ini->err, code, "%s:%d: %s", r->source, r->line, what);
}

/* A section header: refused if this text named it before. 0, or -1 after the error. */
static int note_section(reader_ctx *r, const char *name, size_t len) {
  if (len >= sizeof r->sections[0].name) return 0; /* too long: the entry says so */
  for (int i = 0; i < r->n_sections; i++)
    if (strlen(r->sections[i].name) == len && memcmp(r->sections[i].name, name, len) == 0) {
      reader_fail(r, ML_EINPUT, "[%.*s] repeated (first at line %d): one section of a name",
                  (int)len, name, r->sections[i].line);
      return -1;
    }
  if (r->n_sections == r->cap_sections) {
    int cap = r->cap_sections ? 2 * r->cap_sections : 16;
    section_seen *s = realloc(r->sections, (size_t)cap * sizeof *s);
    if (!s) {
      reader_fail(r, ML_ERUNTIME, "out of memory");
      return -1;
    }
    r->sections = s;
    r->cap_sections = cap;
  }
  memcpy(r->sections[r->n_sections].name, name, len);
  r->sections[r->n_sections].name[len] = '\0';
  r->sections[r->n_sections++].line = r->line;
  return 0;
}

/* The length of line (len bytes) without an inline comment (";" after a space, as inih
 * reads it) and trailing white space. */
static size_t meaningful_length(const char *line, size_t len) {
  for (size_t i = 1; i < len; i++)
    if (line[i] == ';' && (line[i - 1] == ' ' || line[i - 1] == '\t')) {
      len = i;
      break;
    }
  while (len > 0 && strchr(" \t\r", line[len - 1])) len--;
  return len;
}

/* Classify the line at r->p (len bytes, no newline) and put what inih is to read into str.
 * 0, or -1 after the error. */
static int prepare_line(reader_ctx *r, const char *line, size_t len, char *str, int num) {
  size_t skip = 0;
  if (r->line == 1 && len >= 3 && memcmp(line, "\xEF\xBB\xBF", 3) == 0) skip = 3; /* BOM */
  size_t lead = skip;
  while (lead < len && (line[lead] == ' ' || line[lead] == '\t')) lead++;
  size_t keep = meaningful_length(line, len);
  r->indented = 0;
  if (lead >= keep || line[lead] == ';' || line[lead] == '#') { /* blank or a comment */
    snprintf(str, (size_t)num, "\n");
    return 0;
  }
  int indented = lead > skip;
  if (indented && r->after_key) {
    r->indented = 1;
  } else if (line[lead] == '[') {
    const char *close = memchr(line + lead, ']', keep - lead);
    if (close && note_section(r, line + lead + 1, (size_t)(close - line - lead - 1))) return -1;
    r->after_key = 0;
  } else {
    r->after_key = 1;
  }
  if (keep + 2 > (size_t)num) {
    reader_fail(r, ML_EINPUT, "line too long (%zu characters; at most %d outside comments)", keep,
                num - 2);
    return -1;
  }
  memcpy(str, line, keep);
  str[keep] = '\n';
  str[keep + 1] = '\0';
  return 0;
}

static char *string_reader(char *str, int num, void *stream) {
  reader_ctx *r = stream;
  if (*r->p == '\0' || r->ini->status != ML_OK) return NULL;
  size_t len = strcspn(r->p, "\n");
  const char *line = r->p;
  r->p += len + (r->p[len] == '\n');
  r->line++;
  return prepare_line(r, line, len, str, num) ? NULL : str;
}

/* 1 added, 0 out of memory, -1 bad input (with the message, when err is not NULL) */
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
    return -1;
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

/* An indented line after a key (inih's multi-line value) extends that key's value. */
static int continue_value(reader_ctx *r, const char *value) {
  mli_ini_entry *last = &r->ini->e[r->ini->n - 1];
  size_t have = strlen(last->value);
  if (have + 1 + strlen(value) >= sizeof last->value) {
    reader_fail(r, ML_EINPUT, "[%s] %s: value too long (at most %zu characters)", last->section,
                last->key, sizeof last->value - 1);
    return 0;
  }
  last->value[have] = ' ';
  strcpy(last->value + have + 1, value);
  return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  reader_ctx *r = user;
  mli_ini *ini = r->ini;
  if (ini->status != ML_OK) return 0;
  if (r->indented && ini->n > 0) return continue_value(r, value);
  for (int i = 0; i < ini->n; i++) {
    const mli_ini_entry *e = &ini->e[i];
    if (e->line > 0 && strcmp(e->source, r->source) == 0 && strcmp(e->section, section) == 0 &&
        strcmp(e->key, name) == 0) {
      reader_fail(r, ML_EINPUT, "[%s] %s repeated (first at line %d): one value a key", e->section,
                  e->key, e->line);
      return 0;
    }
  }
  int added = add_entry(ini, section, name, value, r->source, r->line);
  if (added <= 0) ini->status = added == 0 ? ML_ERUNTIME : ML_EINPUT;
  if (added == 0) ml_fail(ini->err, ML_ERUNTIME, "%s: out of memory", r->source);
  return added > 0;
}

ml_status mli_ini_parse(mli_ini *ini, const char *text, const char *source, ml_error *err) {
  ini->err = err;
  ini->status = ML_OK;
  if (err) err->msg[0] = '\0';
  snprintf(ini->source, sizeof ini->source, "%s", source);
  reader_ctx rd = {.p = text, .source = source, .ini = ini};
  int r = ini_parse_stream(string_reader, &rd, handler, &rd);
  free(rd.sections);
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
    int added = add_entry(ini, section, key, eq + 1, src, 0);
    if (added < 0) return ml_fail(err, ML_EINPUT, "--set %s: too long", s);
    if (added == 0) return ml_fail(err, ML_ERUNTIME, "--set %s: out of memory", s);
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
    mli_ini_error(ini, e, unit[0] ? "expected a number (%s)" : "expected a number%s", unit);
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
