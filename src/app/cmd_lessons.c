/* cmd_lessons.c: microlift lessons: the built-in lessons in course order, what each asks and
 * measures, and the best result so far (lesson_store.c). */
#include <math.h>
#include <string.h>

#include "app_lessons.h"
#include "options.h"

/* "passed" only for a pass of the built-in lesson; the best is the best valid value (a flight
 * voided outside the data is none); practice flights (--set, a changed copy) apart. */
static void print_result(const app_lesson_result *r, const ml_lesson *l, const char *name) {
  const char *unit = ml_lesson_measure_unit(l->measure);
  if (!r) {
    printf("   best: not flown yet (microlift fly %s)\n", name);
    return;
  }
  uint64_t now;
  int older = r->text_hash && ml_builtin_scenario_hash(name, &now) == 0 && r->text_hash != now;
  if (isfinite(r->best))
    printf("   best: %+.4g%s%s in %d flight%s: %s%s\n", r->best, unit[0] ? " " : "", unit,
           r->flights, r->flights == 1 ? "" : "s", r->passed ? "PASSED" : "not passed yet",
           older ? " (on an earlier version of the lesson)" : "");
  else if (r->flights)
    printf("   best: none valid in %d flight%s: %s\n", r->flights, r->flights == 1 ? "" : "s",
           r->passed ? "PASSED" : "not passed yet");
  else
    printf("   best: no flight of the lesson as built in: not passed yet\n");
  if (r->practice)
    printf("   and %d practice flight%s (with --set or a changed copy: never a pass)\n",
           r->practice, r->practice == 1 ? "" : "s");
}

int cmd_lessons(int argc, char **argv) {
  const app_opt opts[] = {APP_OPT_END};
  const app_cmd_spec spec = {
      .name = "lessons",
      .usage = "",
      .about = "List the built-in lessons in course order: what each measures, its pass mark\n"
               "and your best result so far (kept in $XDG_DATA_HOME/microlift/lessons.txt, or\n"
               "~/.local/share/microlift). Fly one with microlift fly LESSON.\n",
      .opts = opts,
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  app_args_end(&args, rc);
  if (rc) return rc == APP_HELP ? 0 : rc;
  app_lesson_store st;
  ml_error err, store_err;
  int warn = app_lesson_store_load(&st, &store_err) != 0;
  const char *names[64];
  int n = ml_lesson_builtin(names, 64);
  for (int i = 0; i < n; i++) {
    ml_lesson l;
    if (ml_lesson_load(&l, names[i], &err) != ML_OK) {
      printf("%-22s (broken: %s)\n", names[i], err.msg);
      continue;
    }
    const char *unit = ml_lesson_measure_unit(l.measure);
    printf("%d. %-22s %s\n", l.order, names[i], l.title);
    printf("   pass: %s %s %g%s%s\n", ml_lesson_measure_words(l.measure),
           l.at_least ? ">=" : "<=", l.threshold, unit[0] ? " " : "", unit);
    const app_lesson_result *r = app_lesson_store_find(&st, names[i]);
    print_result(r, &l, names[i]);
  }
  if (warn) fprintf(stderr, "microlift lessons: warning: %s\n", store_err.msg);
  return 0;
}
