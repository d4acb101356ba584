/* lesson.h: the [lesson] section of a scenario file: what a built-in lesson asks of the
 * pilot and how its flight is judged. The scenario itself (aircraft, air, start) is the
 * model's; ml_model_load() leaves [lesson] to this reader. */
#ifndef MICROLIFT_LESSON_H
#define MICROLIFT_LESSON_H

#include "microlift/core/status.h"

/* What a lesson measures over its time window (peaks and means over the steps inside the
 * aerodynamic data only: beyond it the model extrapolates). */
typedef enum ml_lesson_measure {
  ML_LM_MICROLIFT_M, /* microlift_m: h_t gained from microlift (the work of F_m), m */
  ML_LM_ML_VARIO_PK, /* ml_vario_peak_mps: largest P_microlift / (m g), m/s */
  ML_LM_CLM_PEAK,    /* clm_peak: largest signed C_Lm */
  ML_LM_CROSS_DEG,   /* cross_deg: mean crossing angle of the track with the iso-updraft
                      * lines, weighted by the gradient's size and time, deg */
  ML_LM_HT_GAIN_M,   /* ht_gain_m: h_t gained, m */
  ML_LM_CLM_MEAN,    /* clm_mean: mean C_Lm (a held sideslip's steady microlift) */
  ML_LM_REVERSAL,    /* reversal_beta_deg: mean |beta| over the window, deg; a value only once
                      * the bank has gone from beyond ML_REVERSAL_BANK_DEG on one side to
                      * beyond it on the other (a roll reversal) inside the window */
  ML_LM_COUNT
} ml_lesson_measure;

enum { ML_LESSON_HINTS = 3 };
/* the bank a turn must pass on each side for a roll reversal to count, deg */
#define ML_REVERSAL_BANK_DEG 12.0

typedef struct ml_lesson {
  int present; /* the file has a [lesson] section */
  int order;   /* place in the course, 1, 2, ... */
  char title[96];
  char task[400]; /* what to do: shown at the start and kept in a panel */
  char hint[ML_LESSON_HINTS][200];
  int n_hints;
  ml_lesson_measure measure;
  double from_s, to_s; /* the window of simulated time (to_s 0: to the end) */
  int at_least;        /* pass when the value >= threshold (1) or <= threshold (0) */
  double threshold;
  char reference[300]; /* where the threshold comes from, with the model's figures */
  char next[300];      /* what to try next after a fail */
  char ghost[160];     /* a control law for the ghost (built-in path or file), "" none */
  int assist_allowed;  /* the rudder assist may fly (assist = allowed, the default) or not
                        * (assist = off: the lesson is about the feet) */
} ml_lesson;

/* The [lesson] of a scenario (built-in name or .ini path). A scenario without one gives
 * ML_OK with present = 0. Bad or unknown keys: "file:line: [lesson] key = value: ...". */
ml_status ml_lesson_load(ml_lesson *l, const char *name_or_path, ml_error *err);
/* Parse from text (source names it in messages). */
ml_status ml_lesson_parse(ml_lesson *l, const char *text, const char *source, ml_error *err);
const char *ml_lesson_measure_key(ml_lesson_measure m);   /* "microlift_m", ... */
const char *ml_lesson_measure_unit(ml_lesson_measure m);  /* "m", "m/s", "", "deg" */
const char *ml_lesson_measure_words(ml_lesson_measure m); /* "h_t from microlift", ... */
/* The built-in lessons in course order: up to max names; returns how many. */
int ml_lesson_builtin(const char **names, int max);
/* Whether value passes lesson l. */
int ml_lesson_passed(const ml_lesson *l, double value);

#endif
