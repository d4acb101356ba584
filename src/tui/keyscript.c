/* keyscript.c: key scripts for replays: one event a line, `TIME KEY [xCOUNT]` or
 * `TIME mouse press|drag|release COL ROW`, time in simulated seconds (non-decreasing), key
 * names as the keymap names them, # comments. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tui.h"

void tui_keyscript_free(tui_keyscript *ks) {
  free(ks->ev);
  ks->ev = NULL;
  ks->n = 0;
}

void tui_printable(char *out, size_t n, const char *s, size_t max_chars) {
  size_t k = 0;
  if (n == 0) return;
  for (size_t i = 0; s[i] && i < max_chars && k + 5 < n; i++) {
    unsigned char c = (unsigned char)s[i];
    if (c >= 32 && c < 127)
      out[k++] = (char)c;
    else
      k += (size_t)snprintf(out + k, n - k, "\\x%02x", c);
  }
  out[k] = '\0';
}

static ml_status bad(tui_keyscript *ks, ml_error *err, const char *source, int line,
                     const char *what) {
  tui_keyscript_free(ks);
  return ml_fail(err, ML_EINPUT, "%s:%d: %s", source, line, what);
}

/* The mouse event of a line, TIME mouse press|drag|release COL ROW, into ev; 0, or -1 with
 * what is wrong in msg. */
static int mouse_event(char **tok, int nt, tui_key_event *ev, char *msg, size_t n) {
  static const char *const kinds[] = {"press", "drag", "release"};
  char shown[200], *e;
  ev->mouse = 0;
  for (int k = 0; k < 3; k++)
    if (nt > 2 && strcmp(tok[2], kinds[k]) == 0) ev->mouse = (tui_mouse_kind)(TUI_MOUSE_PRESS + k);
  if (!ev->mouse) {
    tui_printable(shown, sizeof shown, nt > 2 ? tok[2] : "", 40);
    snprintf(msg, n, "mouse: expected press, drag or release, found '%s'", shown);
    return -1;
  }
  if (nt != 5) {
    snprintf(msg, n, "mouse: expected TIME mouse press|drag|release COL ROW");
    return -1;
  }
  for (int k = 0; k < 2; k++) {
    errno = 0;
    long v = strtol(tok[3 + k], &e, 10);
    if (e == tok[3 + k] || *e || errno || v < -1000 || v > 1000) {
      tui_printable(shown, sizeof shown, tok[3 + k], 40);
      snprintf(msg, n, "mouse: %s: expected a whole number of cells from -1000 to 1000, found '%s'",
               k ? "ROW" : "COL", shown);
      return -1;
    }
    *(k ? &ev->row : &ev->col) = (int)v;
  }
  return 0;
}

/* The key event of a line, TIME KEY [xCOUNT], into ev; 0, or -1 with what is wrong in msg. */
static int key_event(char **tok, int nt, tui_key_event *ev, char *msg, size_t n) {
  char shown[200], *e;
  if (nt > 3) {
    snprintf(msg, n, "expected TIME KEY [xCOUNT], found more");
    return -1;
  }
  if (strlen(tok[1]) >= sizeof ev->key || tui_key_action(tok[1]) == TUI_ACT_NONE) {
    tui_printable(shown, sizeof shown, tok[1], 40);
    snprintf(msg, n,
             "key: '%s' is not a key of the keymap (microlift fly --help lists them) or mouse",
             shown);
    return -1;
  }
  snprintf(ev->key, sizeof ev->key, "%s", tok[1]);
  if (nt == 3) {
    errno = 0;
    long count = (tok[2][0] == 'x') ? strtol(tok[2] + 1, &e, 10) : 0;
    if (tok[2][0] != 'x' || e == tok[2] + 1 || *e || errno || count < 1 || count > 1000) {
      tui_printable(shown, sizeof shown, tok[2], 40);
      snprintf(msg, n, "count: expected xN with N from 1 to 1000, found '%s'", shown);
      return -1;
    }
    ev->count = (int)count;
  }
  return 0;
}

/* The event of one line's tokens (at least two) after the previous event's time last_t into
 * ev; 0, or -1 with what is wrong in msg. */
static int line_event(char **tok, int nt, double last_t, tui_key_event *ev, char *msg, size_t n) {
  char shown[200];
  memset(ev, 0, sizeof *ev);
  ev->count = 1;
  if (ml_parse_number(tok[0], &ev->t) || ev->t < 0) {
    tui_printable(shown, sizeof shown, tok[0], 40);
    snprintf(msg, n, "time: expected seconds >= 0, found '%s'", shown);
    return -1;
  }
  if (ev->t < last_t) {
    snprintf(msg, n, "time: %g is before the previous event (%g): times must not decrease", ev->t,
             last_t);
    return -1;
  }
  return strcmp(tok[1], "mouse") == 0 ? mouse_event(tok, nt, ev, msg, n)
                                      : key_event(tok, nt, ev, msg, n);
}

ml_status tui_keyscript_parse(tui_keyscript *ks, const char *text, const char *source,
                              ml_error *err) {
  ks->n = 0;
  ks->ev = NULL;
  int cap = 0, line = 0;
  double last_t = 0;
  const char *p = text;
  if (strncmp(p, "\xef\xbb\xbf", 3) == 0) p += 3; /* a UTF-8 byte-order mark, as editors write */
  while (*p) {
    line++;
    char buf[512];
    if (ml_text_line(&p, buf, sizeof buf) >= sizeof buf)
      return bad(ks, err, source, line, "line too long");
    char *hash = strchr(buf, '#');
    if (hash) *hash = '\0';
    char *tok[6];
    int nt = 0;
    for (char *s = strtok(buf, " \t\r"); s; s = strtok(NULL, " \t\r")) {
      if (nt == 5) return bad(ks, err, source, line, "expected TIME KEY [xCOUNT], found more");
      tok[nt++] = s;
    }
    if (nt == 0) continue;
    if (nt == 1) return bad(ks, err, source, line, "expected TIME KEY [xCOUNT]: no key");
    tui_key_event ev;
    char msg[320];
    if (line_event(tok, nt, last_t, &ev, msg, sizeof msg)) return bad(ks, err, source, line, msg);
    if (ks->n == cap) {
      int nc = cap ? 2 * cap : 64;
      tui_key_event *q = realloc(ks->ev, (size_t)nc * sizeof *q);
      if (!q) { /* not the script's fault: a run-time failure (exit 1), not bad input */
        tui_keyscript_free(ks);
        return ml_fail(err, ML_ERUNTIME, "%s:%d: out of memory", source, line);
      }
      ks->ev = q;
      cap = nc;
    }
    ev.line = line;
    ks->ev[ks->n++] = ev;
    last_t = ev.t;
  }
  return ML_OK;
}

int64_t tui_key_step(double t, double step_s) {
  /* in steps as ml_time_at counts them: t times the steps a second where that is whole, so a
   * decimal time halfway between two steps (1.0025 s at 200 steps a second) is 200.5 to the
   * bit, whose earlier step is 200 */
  const double n = 1.0 / step_s;
  const double x = (n == nearbyint(n) ? t * n : t / step_s) - 0.5;
  if (!(x < 0x1p62)) return INT64_MAX; /* (and NaN) due never within a flight */
  return x <= 0 ? 0 : (int64_t)ceil(x);
}

ml_status tui_keyscript_load(tui_keyscript *ks, const char *path, ml_error *err) {
  ks->n = 0;
  ks->ev = NULL;
  char *text = ml_read_file(path, err);
  if (!text) return err ? err->code : ML_EINPUT; /* ML_ERUNTIME when memory ran out */
  ml_status st = tui_keyscript_parse(ks, text, path, err);
  free(text);
  return st;
}
