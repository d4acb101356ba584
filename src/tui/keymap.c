/* keymap.c: the key-to-action table, shared by the keyboard and key scripts. */
#include <string.h>

#include "tui.h"

/* One row per key; several keys may share an action. The help overlay and the README list
 * this table as it is, so a key that is here is a key that works. */
static const tui_keybinding k_keymap[] = {
    {"Down", TUI_ACT_PULL, "pull: nose up (0.5 deg)"},
    {"Up", TUI_ACT_PUSH, "push: nose down"},
    {"Left", TUI_ACT_ROLL_LEFT, "stick left: roll left (2 deg)"},
    {"Right", TUI_ACT_ROLL_RIGHT, "stick right: roll right"},
    {"z", TUI_ACT_YAW_LEFT, "left pedal: yaw left"},
    {"x", TUI_ACT_YAW_RIGHT, "right pedal: yaw right"},
    {"c", TUI_ACT_CENTRE, "centre stick and pedals"},
    {"y", TUI_ACT_ASSIST, "rudder assist on/off"},
    {"t", TUI_ACT_TRIM, "trim: hold present elevator"},
    {"Space", TUI_ACT_PAUSE, "pause / resume"},
    {"n", TUI_ACT_STEP, "one 5 ms step while paused"},
    {"+", TUI_ACT_FASTER, "time scale x2 (up to 8x)"},
    {"=", TUI_ACT_FASTER, "time scale x2 (up to 8x)"},
    {"-", TUI_ACT_SLOWER, "time scale /2 (down to 1/4x)"},
    {"r", TUI_ACT_RESTART, "restart the scenario"},
    {"o", TUI_ACT_CHOOSER, "choose a scenario"},
    {"R", TUI_ACT_RECORD, "recording on/off (CSV, PNG)"},
    {"]", TUI_ACT_ZOOM_IN, "map: zoom in"},
    {"[", TUI_ACT_ZOOM_OUT, "map: zoom out"},
    {"g", TUI_ACT_GHOST, "ghost track: show/hide"},
    {"v", TUI_ACT_VIEW, "view: off, panel, full"},
    {"V", TUI_ACT_VIEW_CAMERA, "view camera: cockpit / chase"},
    {"a", TUI_ACT_AUDIO, "audio vario: sound on/off"},
    {"A", TUI_ACT_AUDIO_SOURCE, "audio vario: te, netto, ml"},
    {"h", TUI_ACT_HELP, "help on/off"},
    {"?", TUI_ACT_HELP, "help on/off"},
    {"Enter", TUI_ACT_SELECT, "chooser: fly the selection"},
    {"Esc", TUI_ACT_BACK, "close help or chooser"},
    {"q", TUI_ACT_QUIT, "quit"},
    {NULL, TUI_ACT_NONE, NULL},
};

const tui_keybinding *tui_keymap(void) { return k_keymap; }

tui_action tui_key_action(const char *key) {
  for (const tui_keybinding *b = k_keymap; b->key; b++)
    if (strcmp(b->key, key) == 0) return b->action;
  return TUI_ACT_NONE;
}
