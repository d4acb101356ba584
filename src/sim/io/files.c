/* files.c: the one reader of "a file or its built-in copy". Scenarios, the aircraft, its aero
 * table, the ghosts' control laws and the studies are compiled into the program
 * (cmake/embed.cmake) and can be read from a path as well; every loader asks here. */
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "embedded.h"
#include "inifile.h"
#include "internal_io.h"
#include "microlift/core/status.h"
#include "microlift/io/files.h"
#include "microlift/io/scenario.h"

/* Where a kind's built-ins are in the tree, their ending, and what a message calls them. */
static const struct {
  const char *folder, *ending, *what;
} k_kinds[] = {
    [ML_FILE_SCENARIO] = {"scenarios", ".ini", "scenario"},
    [ML_FILE_AIRCRAFT] = {"assets/aircraft", ".ini", "aircraft"},
    [ML_FILE_AERO_TABLE] = {"assets/aero", ".csv", "aero table"},
    [ML_FILE_CONTROLS] = {"assets/ghosts", ".csv", "control law"},
    [ML_FILE_STUDY] = {"studies", ".ini", "study"},
};

static int ends_with(const char *s, const char *end) {
  size_t n = strlen(s), k = strlen(end);
  return n >= k && strcmp(s + n - k, end) == 0;
}

int ml_file_is_name(ml_file_kind kind, const char *name_or_path) {
  return !strchr(name_or_path, '/') && !ends_with(name_or_path, k_kinds[kind].ending);
}

/* "a/b/../c" as "a/c" and "a/./c" as "a/c": the built-ins' table holds tidy tree paths. */
static void tidy_path(const char *path, char *out, size_t n) {
  char buf[ML_FILE_PATH];
  const char *part[64];
  int np = 0;
  snprintf(buf, sizeof buf, "%s", path);
  char *save = NULL;
  for (char *p = strtok_r(buf, "/", &save); p && np < 64; p = strtok_r(NULL, "/", &save)) {
    if (strcmp(p, ".") == 0) continue;
    if (strcmp(p, "..") == 0 && np > 0 && strcmp(part[np - 1], "..") != 0)
      np--;
    else
      part[np++] = p;
  }
  size_t at = 0;
  out[0] = '\0';
  for (int i = 0; i < np && at < n; i++)
    at += (size_t)snprintf(out + at, n - at, "%s%s", i ? "/" : "", part[i]);
}

/* "a, b, c": the kind's built-in names, for a message. */
static void builtin_list(ml_file_kind kind, char *out, size_t n) {
  size_t at = 0, fl = strlen(k_kinds[kind].folder), el = strlen(k_kinds[kind].ending);
  out[0] = '\0';
  for (const ml_embedded_file *f = ml_embedded_files; f->path && at < n; f++) {
    const char *name = f->path + fl + 1;
    if (strncmp(f->path, k_kinds[kind].folder, fl) != 0 || f->path[fl] != '/' ||
        strchr(name, '/') || !ends_with(name, k_kinds[kind].ending))
      continue;
    at += (size_t)snprintf(out + at, n - at, "%s%.*s", at ? ", " : "", (int)(strlen(name) - el),
                           name);
  }
}

static ml_status set_builtin(ml_file_text *f, const char *tree_path, const char *source) {
  f->text = mli_embedded(tree_path);
  if (!f->text) return ML_EINPUT;
  f->builtin = 1;
  snprintf(f->path, sizeof f->path, "%s", tree_path);
  snprintf(f->source, sizeof f->source, "%s", source);
  return ML_OK;
}

ml_status ml_file_read(ml_file_text *f, ml_file_kind kind, const char *name_or_path,
                       const ml_file_text *beside, ml_error *err) {
  memset(f, 0, sizeof *f);
  char list[600], path[ML_FILE_PATH];
  const char *what = k_kinds[kind].what;
  if (ml_file_is_name(kind, name_or_path)) {
    char tree[ML_FILE_PATH], source[ML_FILE_PATH];
    snprintf(tree, sizeof tree, "%s/%s%s", k_kinds[kind].folder, name_or_path,
             k_kinds[kind].ending);
    snprintf(source, sizeof source, "builtin:%s", name_or_path);
    if (set_builtin(f, tree, source) == ML_OK) return ML_OK;
    builtin_list(kind, list, sizeof list);
    return ml_fail(err, ML_EINPUT, "%s: unknown %s (built-in: %s; or give a path to a %s file)",
                   name_or_path, what, list, k_kinds[kind].ending);
  }
  if (beside) {
    char dir[ML_FILE_PATH];
    mli_dirname(beside->path, dir, sizeof dir);
    mli_join(dir, name_or_path, path, sizeof path);
  } else {
    snprintf(path, sizeof path, "%s", name_or_path);
  }
  if (beside && beside->builtin) { /* a built-in file names built-in files only */
    char tree[ML_FILE_PATH];
    tidy_path(path, tree, sizeof tree);
    if (set_builtin(f, tree, tree) == ML_OK) return ML_OK;
    return ml_fail(err, ML_EINPUT, "%s: %s %s: not built in", beside->source, what, name_or_path);
  }
  /* no file there, but the place of a built-in one in the tree: the program's copy */
  if (path[0] != '/' && access(path, F_OK) != 0 && errno == ENOENT) {
    char tree[ML_FILE_PATH];
    tidy_path(path, tree, sizeof tree);
    if (set_builtin(f, tree, path) == ML_OK) return ML_OK;
  }
  f->owned = ml_read_file(path, err);
  if (!f->owned) {
    int missing = err && err->code == ML_EINPUT && access(path, F_OK) != 0 && errno == ENOENT;
    if (missing) {
      builtin_list(kind, list, sizeof list);
      return ml_fail(err, ML_EINPUT, "%s: cannot open: no such file (built-in %s names: %s)", path,
                     what, list);
    }
    return err ? err->code : ML_EINPUT; /* ML_ERUNTIME when memory ran out */
  }
  f->text = f->owned;
  snprintf(f->path, sizeof f->path, "%s", path);
  snprintf(f->source, sizeof f->source, "%s", path);
  return ML_OK;
}

void ml_file_text_free(ml_file_text *f) {
  free(f->owned);
  f->owned = NULL;
  f->text = NULL;
}

void *ml_library_open(const ml_library *lib, const char *const *syms, void **const *dst,
                      const char **name, ml_error *err) {
  const char *file = getenv(lib->env);
  if (!file || !*file) file = lib->dflt;
  *name = file;
  void *h = dlopen(file, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *why = dlerror();
    ml_fail(err, ML_ERUNTIME,
            "%s, which could not be loaded (%s); on Debian install the package %s", lib->needs,
            why ? why : file, lib->package);
    return NULL;
  }
  for (int i = 0; syms[i]; i++)
    if (!(*dst[i] = dlsym(h, syms[i]))) {
      dlclose(h);
      ml_fail(err, ML_ERUNTIME, "%s: not %s (entry points missing)", file, lib->api);
      return NULL;
    }
  return h;
}
