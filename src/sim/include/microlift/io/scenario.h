/* microlift/io/scenario.h: reading a scenario into a model; the built-in files (part of
 * microlift.h). */
#ifndef MICROLIFT_IO_SCENARIO_H
#define MICROLIFT_IO_SCENARIO_H

#include "microlift/core/model.h"
#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A scenario: a built-in name (see ml_builtin_scenario_names) or a path to an INI file.
 * sets[] are "section.key=value" overrides applied after the file and checked like it. */
ml_status ml_model_load(ml_model *m, const char *name_or_path, const char *const *sets, int n_sets,
                        ml_error *err);

/* Parse scenario text; source names it in messages. */
ml_status ml_model_parse(ml_model *m, const char *text, const char *source, const char *const *sets,
                         int n_sets, ml_error *err);

/* NULL-terminated list of built-in scenario names; the default is the first. */
const char *const *ml_builtin_scenario_names(void);

/* The text of a compiled-in file by its path in the repository ("assets/ghosts/...",
 * "scenarios/..."), or NULL. Loaders read through ml_file_read. */
const char *ml_builtin_file(const char *path);

/* Read a whole text file into a malloc'd, NUL-terminated string (the caller frees it);
 * NULL with err filled (ML_EINPUT: cannot open or read, larger than 64 MiB, a NUL byte;
 * ML_ERUNTIME: out of memory). */
char *ml_read_file(const char *path, ml_error *err);

#ifdef __cplusplus
}
#endif

#endif
