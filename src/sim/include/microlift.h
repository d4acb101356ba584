/* microlift.h: the flight-dynamics library of microlift.
 *
 * The physics is docs/model.md (the microlift model of de Divitiis): a 6-DOF
 * sailplane with an apparent-mass tensor M, the microlift force F_m and the reduced wind
 * gradient G that lags the true gradient with rate chi V / c.
 *
 * Shape of the library (after MuJoCo's model/data split):
 *   ml_model   everything fixed during a flight: aircraft, aero spline, wind fields, options,
 *              initial conditions, goal. Built once by ml_model_load(), then const and
 *              shareable between threads.
 *   ml_state   the integrated state plus time and the controls being held. Plain data, no
 *              pointers: copy it by value to save, restore or compare a flight bit by bit.
 *   ml_derived what a state implies (airspeed, alpha, forces, C_Lm, energy budget), computed
 *              on demand by ml_derive(); readers (CSV, TUI, renderer) use it.
 *   ml_step()  the only function that advances a flight: fixed-step classic RK4.
 *
 * Units are SI, angles in radians inside the state and derived quantities, except control
 * deflections, which are in degrees as in the paper's control-increment formulas. Earth axes
 * are NED (z down), body axes x forward, y right wing, z down.
 *
 * Functions that can fail return ML_OK (0) or an ml_status, and fill an ml_error with a
 * message a person can act on ("file:line: key: what was expected"). The library prints
 * nothing and keeps no process-wide state; a program calls ml_init() once at start-up.
 */
#ifndef MICROLIFT_H
#define MICROLIFT_H

/* core: physics and stepping: no files, no text */
#include "microlift/core/aero.h"
#include "microlift/core/aircraft.h"
#include "microlift/core/atmosphere.h"
#include "microlift/core/control_law.h"
#include "microlift/core/derived.h"
#include "microlift/core/mathu.h"
#include "microlift/core/model.h"
#include "microlift/core/spline_law.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/core/step.h"
#include "microlift/core/text.h"
#include "microlift/core/trim.h"
#include "microlift/core/uvlm.h"
#include "microlift/core/wind.h"

/* io: files: INI, scenarios, aircraft, control tables, CSV, lessons, output */
#include "microlift/io/aircraft_file.h"
#include "microlift/io/control_table.h"
#include "microlift/io/csv.h"
#include "microlift/io/files.h"
#include "microlift/io/lesson.h"
#include "microlift/io/outfile.h"
#include "microlift/io/scenario.h"

/* flight: a flight session: end policy, lesson verdict, score */
#include "microlift/flight/score.h"
#include "microlift/flight/session.h"

/* analyses: analyses: trim, polars, modes, handling, optimization */
#include "microlift/analyses/handling.h"
#include "microlift/analyses/modes.h"
#include "microlift/analyses/optimize.h"
#include "microlift/analyses/polar.h"
#include "microlift/analyses/uvlm_fig2.h"

#endif
