/* internal_io.h: what the readers of files share and the library's users do not need. */
#ifndef MICROLIFT_INTERNAL_IO_H
#define MICROLIFT_INTERNAL_IO_H

#include "internal_core.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/model.h"
#include "microlift/core/status.h"
#include "microlift/io/lesson.h"

/* The scenario reader (scenario.c): one INI parse of a text into the model and (l not NULL)
 * its [lesson]; the same of a scenario read by ml_file_read. */
struct mli_ini;
ml_status mli_scenario_parse(ml_model *m, ml_lesson *l, const char *text, const char *source,
                             const char *const *sets, int n_sets, ml_error *err);
ml_status mli_scenario_load(ml_model *m, ml_lesson *l, const char *name_or_path,
                            const char *const *sets, int n_sets, ml_error *err);
/* The aircraft a scenario names (a built-in name, or a file beside the scenario whose
 * source is scenario_source: "builtin:NAME" or its path) (aircraft.c). */
ml_status mli_aircraft_load_beside(ml_aircraft *ac, const char *name_or_path,
                                   const char *scenario_source, ml_error *err);
/* Read the [lesson] entries of a parsed scenario into l (lesson.c). */
ml_status mli_lesson_read(ml_lesson *l, struct mli_ini *ini);

#endif
