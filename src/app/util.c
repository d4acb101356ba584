/* util.c: option parsing and safe output files for the commands. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "app.h"

int app_usage_error(const char *cmd, const char *fmt, ...) {
  char raw[1024], shown[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(raw, sizeof raw, fmt, ap);
  va_end(ap);
  ml_escape(shown, sizeof shown, raw, strlen(raw)); /* it quotes the command line */
  fprintf(stderr, "microlift %s: %s\n", cmd, shown);
  return 2;
}

int app_parse_num(const char *cmd, const char *opt, const char *text, double lo, double hi,
                  double *out) {
  double v;
  if (ml_parse_number(text, &v)) return app_usage_error(cmd, "%s %s: expected a number", opt, text);
  if (v < lo || v > hi)
    return app_usage_error(cmd, "%s %s: expected a number from %g to %g", opt, text, lo, hi);
  *out = v;
  return 0;
}

int app_opt_word(const char *cmd, const app_opt *o, const char *text, const char *const *words,
                 int n, int *pick) {
  char list[256] = "";
  for (int i = 0; i < n; i++) {
    if (strcmp(text, words[i]) == 0) {
      *pick = i;
      return 0;
    }
    size_t at = strlen(list);
    snprintf(list + at, sizeof list - at, "%s%s",
             i == 0      ? ""
             : i + 1 < n ? ", "
                         : " or ",
             words[i]);
  }
  return app_usage_error(cmd, "%s %s: expected %s", o->name, text, list);
}

int app_opt_file_ending(const char *cmd, const app_opt *o, const char *text, const char *ending) {
  size_t n = strlen(text), k = strlen(ending);
  if (n <= k || strcasecmp(text + n - k, ending) != 0)
    return app_usage_error(cmd, "%s %s: expected a file name ending in %s", o->name, text, ending);
  *(const char **)o->dst = text;
  return 0;
}

const char *app_opt_value(const char *cmd, int argc, char **argv, int *i) {
  if (*i + 1 >= argc) {
    app_usage_error(cmd, "%s: missing value", argv[*i]);
    return NULL;
  }
  (*i)++;
  return argv[*i];
}

int app_load_model(const char *cmd, ml_model *m, const char *scenario, const char *const *sets,
                   int n_sets) {
  ml_error err;
  int rc = app_report(cmd, ml_model_load(m, scenario, sets, n_sets, &err), &err);
  if (!rc) app_warn_model(cmd, m);
  return rc;
}

void app_warn_model(const char *cmd, const ml_model *m) {
  if (!m->ac.damping) fprintf(stderr, "microlift %s: warning: %s\n", cmd, ml_damping_off_note);
}

int app_every_steps(const char *cmd, double every_s, double step_s, long *n) {
  *n = lround(every_s / step_s);
  if (*n < 1 || fabs((double)*n * step_s - every_s) > 1e-9 * fmax(1.0, every_s))
    return app_usage_error(cmd, "--every %g: expected a whole multiple of the step %g s", every_s,
                           step_s);
  return 0;
}

#if ML_WITH_PLOT
ml_status app_plot_file(const mlp_figure *fig, const char *path, ml_error *err) {
  ml_outfile out;
  ml_status st = ml_outfile_open_named(&out, path, err);
  if (st != ML_OK) return st;
  char msg[512];
  if (mlp_write_png(fig, out.tmp, msg, sizeof msg) != 0) {
    ml_outfile_abort(&out);
    /* PLplot's message names the temporary file: name the output instead */
    return ml_fail(err, ML_ERUNTIME, "%s: %s", path,
                   strstr(msg, ": ") ? strstr(msg, ": ") + 2 : msg);
  }
  return ml_outfile_commit(&out, err);
}

int app_write_plot(const char *cmd, const mlp_figure *fig, const char *path) {
  ml_error err;
  ml_status st = app_plot_file(fig, path, &err);
  if (st != ML_OK) fprintf(stderr, "microlift %s: %s\n", cmd, err.msg);
  return (int)st;
}
#endif

int app_check_output(const char *cmd, const char *opt, const char *path) {
  ml_error err;
  ml_status st = ml_outfile_check(path, &err);
  if (st == ML_OK) return 0;
  fprintf(stderr, "microlift %s: %s %s\n", cmd, opt, err.msg);
  return (int)st;
}
