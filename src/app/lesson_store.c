/* lesson_store.c: the best result of each lesson, kept between sessions in
 * $XDG_DATA_HOME/microlift/lessons.txt (~/.local/share when XDG_DATA_HOME is unset): after a
 * `# microlift lesson results 2` line, one line a lesson,
 *   NAME BEST_VALUE PASSED FLIGHTS PRACTICE TEXT_HASH
 * BEST_VALUE is the best valid value (a flight voided outside the data is no best), `none`
 * while no flight has one; FLIGHTS counts the flights of the built-in lesson as it is,
 * PRACTICE those flown with --set or from another text (never a pass, never a best);
 * TEXT_HASH is the FNV-1a hash of the lesson's text the best was flown on (`-`: none yet),
 * so a pass on a lesson since changed is told apart. Files of version 1 (the first four
 * fields) read as such, with no practice flights and no hash.
 * Written under a temporary name and renamed (ml_outfile), so a crash leaves the old file
 * whole. A file that does not read back is never overwritten: its name and line are
 * reported and this session's results are not saved. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "app_lessons.h"

static const char k_magic[] = "# microlift lesson results 2";
static const char k_magic_v1[] = "# microlift lesson results 1";

int app_lesson_store_path(char *out, size_t n) {
  const char *x = getenv("XDG_DATA_HOME"), *home = getenv("HOME");
  if (x && x[0] == '/')
    snprintf(out, n, "%s/microlift", x);
  else if (home && home[0])
    snprintf(out, n, "%s/.local/share/microlift", home);
  else
    return -1;
  return 0;
}

/* One line of the file (of version 1 or 2) into st; 0, or -1 if it is not a results line. */
static int read_result(app_lesson_store *st, const char *line, int version) {
  if (st->n == APP_LESSON_MAX) return -1;
  app_lesson_result *r = &st->r[st->n];
  char name[128], best[64], hash[32] = "-";
  double v = NAN;
  int passed, flights, practice = 0, got;
  char tail;
  if (version == 1)
    got = sscanf(line, "%127s %63s %d %d %c", name, best, &passed, &flights, &tail) == 4;
  else
    got = sscanf(line, "%127s %63s %d %d %d %31s %c", name, best, &passed, &flights, &practice,
                 hash, &tail) == 6;
  uint64_t h = 0;
  char *end = hash;
  if (strcmp(hash, "-") != 0) h = strtoull(hash, &end, 16);
  if (!got || (strcmp(best, "none") != 0 && (ml_parse_number(best, &v) || !isfinite(v))) ||
      (passed != 0 && passed != 1) || flights < 0 || practice < 0 || flights + practice < 1 ||
      (passed && !isfinite(v)) || (strcmp(hash, "-") != 0 && (*end || strlen(hash) != 16)))
    return -1;
  snprintf(r->name, sizeof r->name, "%s", name);
  r->best = v;
  r->passed = passed;
  r->flights = flights;
  r->practice = practice;
  r->text_hash = h;
  st->n++;
  return 0;
}

int app_lesson_store_read(app_lesson_store *st, FILE *f, const char *path, ml_error *err) {
  memset(st, 0, sizeof *st);
  snprintf(st->path, sizeof st->path, "%s", path);
  char *line = NULL; /* a whole line whatever its length (getline), so no tail reads as a line */
  size_t cap = 0;
  ssize_t got;
  int ln = 0, bad = 0, version = 0;
  while (!bad && (got = getline(&line, &cap, f)) >= 0) {
    ln++;
    size_t len = (size_t)got;
    if (len && line[len - 1] == '\n') line[--len] = '\0';
    if (strlen(line) != len) /* a NUL byte */
      bad = 1;
    else if (ln == 1)
      bad = !(version = strcmp(line, k_magic) == 0 ? 2 : strcmp(line, k_magic_v1) == 0 ? 1 : 0);
    else if (line[0])
      bad = read_result(st, line, version) != 0;
  }
  free(line);
  if (!bad && ln > 0) return 0;
  st->broken = 1;
  return ml_fail(err, ML_EINPUT,
                 "%s:%d: not a lesson results line (the file is left as it "
                 "is; move it away to start afresh)",
                 st->path, ln);
}

int app_lesson_store_load(app_lesson_store *st, ml_error *err) {
  memset(st, 0, sizeof *st);
  char dir[900], path[1024];
  if (app_lesson_store_path(dir, sizeof dir)) {
    st->broken = 1;
    return ml_fail(err, ML_EINPUT, "no place for lesson results (set XDG_DATA_HOME or HOME)");
  }
  snprintf(path, sizeof path, "%s/lessons.txt", dir);
  snprintf(st->path, sizeof st->path, "%s", path);
  FILE *f = fopen(path, "r");
  if (!f)
    return errno == ENOENT
               ? 0
               : (st->broken = 1, ml_fail(err, ML_EINPUT, "%s: %s", st->path, strerror(errno)));
  int rc = app_lesson_store_read(st, f, path, err);
  fclose(f);
  return rc;
}

const app_lesson_result *app_lesson_store_find(const app_lesson_store *st, const char *name) {
  for (int i = 0; i < st->n; i++)
    if (strcmp(st->r[i].name, name) == 0) return &st->r[i];
  return NULL;
}

void app_lesson_store_add(app_lesson_store *st, const ml_lesson *l, const app_lesson_flight *fl) {
  app_lesson_result *r = (app_lesson_result *)app_lesson_store_find(st, fl->name);
  if (!r) {
    if (st->n == APP_LESSON_MAX) return;
    r = &st->r[st->n++];
    memset(r, 0, sizeof *r);
    snprintf(r->name, sizeof r->name, "%s", fl->name);
    r->best = NAN;
  }
  st->dirty = 1;
  if (fl->practice) { /* counted, never a pass nor a best */
    r->practice++;
    return;
  }
  r->flights++;
  /* the best of the valid values (a void flight or one that measured nothing has none); a
   * pass is better than any value that did not pass */
  double v = fl->valid_value;
  int better =
      isfinite(v) && (!isfinite(r->best) || (fl->passed && !r->passed) ||
                      ((fl->passed || !r->passed) && (l->at_least ? v > r->best : v < r->best)));
  if (better) {
    r->best = v;
    r->text_hash = fl->text_hash;
  }
  r->passed |= fl->passed;
}

int app_lesson_store_save(app_lesson_store *st, ml_error *err) {
  if (!st->dirty) return 0;
  if (st->broken)
    return ml_fail(err, ML_EINPUT, "%s: not saved (the file did not read back)", st->path);
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", st->path);
  char *slash = strrchr(dir, '/');
  if (slash) *slash = '\0';
  /* make the folder and its parent if missing */
  char *p = dir + 1;
  while ((p = strchr(p, '/'))) {
    *p = '\0';
    mkdir(dir, 0755);
    *p++ = '/';
  }
  if (mkdir(dir, 0755) != 0 && errno != EEXIST)
    return ml_fail(err, ML_ERUNTIME, "%s: cannot make it: %s", dir, strerror(errno));
  ml_outfile out;
  if (ml_outfile_open(&out, st->path, err)) return ML_ERUNTIME;
  fprintf(out.f, "%s\n", k_magic);
  for (int i = 0; i < st->n; i++) {
    char best[32] = "none";
    if (isfinite(st->r[i].best)) snprintf(best, sizeof best, "%.17g", st->r[i].best);
    char hash[24] = "-";
    if (st->r[i].text_hash) snprintf(hash, sizeof hash, "%016" PRIx64, st->r[i].text_hash);
    fprintf(out.f, "%s %s %d %d %d %s\n", st->r[i].name, best, st->r[i].passed, st->r[i].flights,
            st->r[i].practice, hash);
  }
  if (ml_outfile_commit(&out, err)) return ML_ERUNTIME;
  st->dirty = 0;
  return 0;
}
