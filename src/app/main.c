/* main.c: microlift's command line: dispatch to the commands. */
#include <stdio.h>
#include <string.h>

#include "app.h"

/* The commands of a part this build leaves out (ML_WITH_TUI, ML_WITH_RENDER) run nothing:
 * usage does not list them and they are unknown commands. */
#if ML_WITH_TUI
#define TUI_PART(run) run
#else
#define TUI_PART(run) NULL
#endif
#if ML_WITH_RENDER
#define RENDER_PART(run) run
#else
#define RENDER_PART(run) NULL
#endif

static const app_command k_commands[] = {
    {"fly", TUI_PART(cmd_fly), "fly a scenario by keyboard in the terminal"},
    {"replay", TUI_PART(cmd_replay), "fly a scenario from a key script, headless"},
    {"lessons", cmd_lessons, "the built-in lessons, in order, with your best results"},
    {"sim", cmd_sim, "run a scenario headless with given control laws"},
    {"scenarios", cmd_scenarios, "list the built-in scenarios"},
    {"show", cmd_show, "print a scenario file"},
    {"render", RENDER_PART(cmd_render),
     "PNG frames of a recorded flight (trajectory CSV), off-screen"},
    {"trim", cmd_trim, "steady glide trim in an updraft gradient, one point or sweeps"},
    {"polar", cmd_polar, "drag polars and hodographs with a microlift coefficient"},
    {"derivatives", cmd_derivatives, "rotary derivatives of the aircraft's geometry against alpha"},
    {"modes", cmd_modes, "linear modes (flying qualities) of the glide, per airspeed"},
    {"optimize", cmd_optimize, "optimal manoeuvre of a scenario's goal, M = 0 vs M != 0"},
    {"study", cmd_study, "a command over a study's grid of parameters, resumable, sharded"},
    {"uvlm", cmd_uvlm, "vortex-lattice check of the microlift model (the paper's Fig. 2)"},
};
static const int k_n_commands = (int)(sizeof k_commands / sizeof k_commands[0]);

/* What bare `microlift` runs: the main job on the default scenario (headless when the
 * terminal flight is not built). */
#if ML_WITH_TUI
#define APP_DEFAULT_COMMAND "fly"
#else
#define APP_DEFAULT_COMMAND "sim"
#endif

static void usage(FILE *f) {
  fprintf(f,
          "microlift %s: fly an ultralight sailplane through gusts, with microlift.\n\n"
          "usage: microlift [COMMAND] [ARGS]   (no command: %s %s)\n\ncommands:\n",
          ML_VERSION, APP_DEFAULT_COMMAND, ML_DEFAULT_SCENARIO);
  for (int i = 0; i < k_n_commands; i++)
    if (k_commands[i].run) fprintf(f, "  %-10s %s\n", k_commands[i].name, k_commands[i].summary);
  fprintf(f, "\nPhysics: a 6-DOF glider with apparent mass M, the microlift force and the lagged\n"
             "reduced wind gradient; aerodynamics extended beyond the data to every attitude\n"
             "(dissipative, weathercocking). How M enters the equations is the scenario's\n"
             "[aircraft] apparent_mass_model: translational (energy-consistent, the default),\n"
             "paper (the paper's equations, used by paper-case1..3; its omega x (M v_r) term\n"
             "does work no moment balances) or kirchhoff (paper plus the Munk moment); e.g.\n"
             "--set aircraft.apparent_mass_model=paper. Scores count physical sources only.\n"
             "\n`microlift COMMAND --help` shows a command's options, with units and defaults.\n"
             "Exit status: 0 success, 1 runtime failure, 2 bad usage or input.\n");
}

int main(int argc, char **argv) {
  ml_init(); /* the library's one start-up call (GSL's error handler off) */
  if (argc < 2) {
    char *args[] = {(char *)APP_DEFAULT_COMMAND, NULL};
    for (int i = 0; i < k_n_commands; i++)
      if (strcmp(k_commands[i].name, APP_DEFAULT_COMMAND) == 0) return k_commands[i].run(1, args);
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
      strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return 0;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("microlift %s\n", ML_VERSION);
    return 0;
  }
  for (int i = 0; i < k_n_commands; i++)
    if (k_commands[i].run && strcmp(k_commands[i].name, argv[1]) == 0)
      return k_commands[i].run(argc - 1, argv + 1);
  fprintf(stderr, "microlift: %s: unknown command\n\n", argv[1]);
  usage(stderr);
  return 2;
}
