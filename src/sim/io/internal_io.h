/* internal_io.h: what the readers of files share and the library's users do not need. */
#ifndef MICROLIFT_INTERNAL_IO_H
#define MICROLIFT_INTERNAL_IO_H

#include "internal_core.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include "microlift/io/lesson.h"

/* The scenario reader (scenario.c): the one test of "a built-in name or a path", giving the
 * text (built-in, or read into *owned, which the caller frees) and the source name for
 * messages; one INI parse of a text into the model and (l not NULL) its [lesson]; both. */
struct mli_ini;
ml_status mli_scenario_text(const char *name_or_path, const char **text, char **owned, char *source,
                            size_t n, ml_error *err);
ml_status mli_scenario_parse(ml_model *m, ml_lesson *l, const char *text, const char *source,
                             const char *const *sets, int n_sets, ml_error *err);
ml_status mli_scenario_load(ml_model *m, ml_lesson *l, const char *name_or_path,
                            const char *const *sets, int n_sets, ml_error *err);
/* Read the [lesson] entries of a parsed scenario into l (lesson.c). */
ml_status mli_lesson_read(ml_lesson *l, struct mli_ini *ini);

#endif
