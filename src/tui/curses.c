/* curses.c: the only file that talks to curses. It takes the terminal, turns keys into
 * keymap names, renders the screen model, and gives the terminal back on every path: a
 * normal close, an exit() anywhere (atexit), the terminating signals (SIGINT, SIGTERM,
 * SIGHUP: the loop sees them and returns) and the fatal ones (SIGSEGV, SIGABRT, SIGFPE,
 * SIGBUS: the handler restores the terminal, then the signal takes its default course). A
 * terminal that goes away without a SIGHUP reaching us (its input hung up) ends the flight
 * as a SIGHUP would. */
#include <curses.h>
#include <langinfo.h>
#include <locale.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include "tui.h"

/* Colour pairs of the view: (fg, bg) -> pair number, above the pairs of the roles. A pair
 * is made once and kept while the table has room; when a frame could overflow it, the table
 * starts again (curses repaints cells whose pair changes definition). */
enum { VIEW_PAIRS_SLOTS = 1 << 17 };
typedef struct view_pairs {
  uint64_t key[VIEW_PAIRS_SLOTS]; /* (fg << 32 | bg) + 1; 0: empty */
  int pair[VIEW_PAIRS_SLOTS];
  int next, first, last; /* next free pair number; the range usable */
} view_pairs;

struct tui_term {
  int open;
  int colour;
  int resized;
  int mouse;                 /* the terminal reports the mouse (drags too) */
  tui_mouse_kind mouse_kind; /* the last event tui_term_key returned, if a mouse one */
  int mouse_x, mouse_y;
  int sgr_key;        /* SGR mouse reports arrive as k_sgr_code and the rest as characters */
  tui_screen *last;   /* what the terminal shows now, to send only what changed */
  int vx, vy, vw, vh; /* where the view was drawn last (w 0: nowhere) */
  view_pairs *vp;
  int hung_up; /* the terminal went away (its input reports a hang-up) */
  /* the graphics picture on the terminal now: its number (0: none) and its cells */
  unsigned long gfx_gen;
  int gfx_x, gfx_y, gfx_w, gfx_h;
  double gfx_sent_s; /* when it was sent (monotonic clock) */
};

/* A signal handler can reach nothing else: the one piece of process-wide state. */
static volatile sig_atomic_t g_signal;
static volatile sig_atomic_t g_curses_on;

/* xterm's button-event tracking (1002: drags reported while a button is down) and SGR
 * coordinates (1006), as xterm, tmux and most emulators understand them; curses asks for
 * presses and releases only. */
static const char k_mouse_on[] = "\033[?1002h\033[?1006h";
static const char k_mouse_off[] = "\033[?1002l\033[?1006l";
static volatile sig_atomic_t g_mouse_on;
/* the key code curses returns for "ESC [ <" where we decode SGR reports ourselves */
enum { k_sgr_code = KEY_MAX + 1 };

static void restore_terminal(void) {
  if (g_curses_on) {
    g_curses_on = 0;
    if (g_mouse_on) {
      g_mouse_on = 0;
      if (write(STDOUT_FILENO, k_mouse_off, sizeof k_mouse_off - 1) < 0) {
        /* nothing to do: the terminal is going away */
      }
    }
    endwin();
  }
}

static void on_terminate(int sig) { g_signal = sig; }

static void on_fatal(int sig) {
  restore_terminal(); /* not async-signal-safe, but the process is going down anyway */
  signal(sig, SIG_DFL);
  raise(sig);
}

static void install_handlers(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sigemptyset(&sa.sa_mask);
  sa.sa_handler = on_terminate; /* no SA_RESTART: the wait for a key returns at once */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
  sa.sa_handler = on_fatal;
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGSEGV, &sa, NULL);
  sigaction(SIGABRT, &sa, NULL);
  sigaction(SIGFPE, &sa, NULL);
  sigaction(SIGBUS, &sa, NULL);
}

static const short k_pairs[TUI_R_COUNT][2] = {
    /* foreground, background (-1: the terminal's default) */
    [TUI_R_NORMAL] = {-1, -1},
    [TUI_R_LABEL] = {COLOR_CYAN, -1},
    [TUI_R_VALUE] = {-1, -1},
    [TUI_R_UNIT] = {-1, -1},
    [TUI_R_TITLE] = {COLOR_YELLOW, -1},
    [TUI_R_FRAME] = {COLOR_BLUE, -1},
    [TUI_R_GOOD] = {COLOR_GREEN, -1},
    [TUI_R_BAD] = {COLOR_RED, -1},
    [TUI_R_WARN] = {COLOR_YELLOW, -1},
    [TUI_R_ALERT] = {COLOR_WHITE, COLOR_RED},
    [TUI_R_SKY] = {COLOR_WHITE, COLOR_BLUE},
    [TUI_R_GROUND] = {COLOR_BLACK, COLOR_YELLOW},
    [TUI_R_AIRCRAFT] = {COLOR_YELLOW, COLOR_BLACK},
    [TUI_R_TRACK] = {COLOR_WHITE, -1},
    [TUI_R_GHOST] = {COLOR_MAGENTA, -1},
    [TUI_R_LIFT1] = {COLOR_GREEN, -1},
    [TUI_R_LIFT2] = {COLOR_BLACK, COLOR_GREEN},
    [TUI_R_LIFT3] = {COLOR_BLACK, COLOR_YELLOW},
    [TUI_R_SINK1] = {COLOR_BLUE, -1},
    [TUI_R_HILITE] = {-1, -1},
};

static chtype attr_of(const tui_term *t, uint8_t a) {
  int role = a & TUI_ROLE_MASK;
  chtype c = (a & TUI_BOLD) ? A_BOLD : A_NORMAL;
  if (role == TUI_R_HILITE) c |= A_REVERSE;
  if (role == TUI_R_UNIT) c |= A_DIM;
  if (t->colour && role > 0 && role < TUI_R_COUNT && role != TUI_R_HILITE)
    c |= COLOR_PAIR(role);
  else if (!t->colour && role == TUI_R_ALERT)
    c |= A_REVERSE;
  return c;
}

tui_term *tui_term_open(ml_error *err) {
  if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
    ml_fail(err, ML_EINPUT,
            "standard input and output must be a terminal (for a flight without "
            "one, use microlift replay SCENARIO --keys FILE)");
    return NULL;
  }
  tui_term *t = calloc(1, sizeof *t);
  if (t) t->last = calloc(1, sizeof *t->last);
  if (!t || !t->last) {
    if (t) free(t);
    ml_fail(err, ML_ERUNTIME, "out of memory");
    return NULL;
  }
  /* the locale's character set (UTF-8: the view's block symbols); numbers keep the C format */
  setlocale(LC_CTYPE, "");
  if (!initscr()) {
    free(t->last);
    free(t);
    ml_fail(err, ML_ERUNTIME, "cannot start curses (is TERM set?)");
    return NULL;
  }
  g_curses_on = 1;
  atexit(restore_terminal);
  install_handlers();
  cbreak();
  noecho();
  nonl();
  keypad(stdscr, TRUE);
  set_escdelay(25);
  curs_set(0);
  /* the mouse: presses, releases and drags of the first button, no click detection (a
   * press must reach the stick at once, not after the click interval) */
  mouseinterval(0);
  if (mousemask(BUTTON1_PRESSED | BUTTON1_RELEASED | REPORT_MOUSE_POSITION, NULL) != 0 &&
      has_mouse()) {
    t->mouse = 1;
    /* we ask for SGR reports below; where the terminfo names the older X10 format (tmux,
     * screen), curses would pass an SGR report on as loose characters: it gets a key code
     * of its own, and tui_term_key reads and decodes the rest */
    const char *kmous = tigetstr("kmous");
    if (kmous == NULL || kmous == (char *)-1 || strcmp(kmous, "\033[<") != 0)
      t->sgr_key = define_key("\033[<", k_sgr_code) == OK;
    fflush(stdout);
    if (write(STDOUT_FILENO, k_mouse_on, sizeof k_mouse_on - 1) > 0) g_mouse_on = 1;
  }
  if (has_colors() && start_color() == OK) {
    use_default_colors();
    t->colour = 1;
    for (short i = 1; i < TUI_R_COUNT; i++) init_pair(i, k_pairs[i][0], k_pairs[i][1]);
  }
  t->open = 1;
  t->last->w = t->last->h = 0;
  return t;
}

void tui_term_close(tui_term *t) {
  if (!t) return;
  restore_terminal();
  t->open = 0;
  free(t->last);
  free(t->vp);
  free(t);
}

void tui_term_size(tui_term *t, int *w, int *h) {
  (void)t;
  *w = COLS;
  *h = LINES;
}

int tui_term_signal(const tui_term *t) {
  if (g_signal) return (int)g_signal;
  return t->hung_up ? SIGHUP : 0;
}

/* 1 when standard input reports a hang-up or an error: the terminal is gone (its window
 * closed), and curses's reads end at once with nothing. */
static int input_hung_up(void) {
  struct pollfd p = {.fd = STDIN_FILENO, .events = POLLIN};
  return poll(&p, 1, 0) == 1 && (p.revents & (POLLHUP | POLLERR | POLLNVAL));
}

/* The names (keymap.c's, as key scripts write them) of the keys that are not one printable
 * character. */
static const struct {
  int code;
  const char *name;
} k_key_names[] = {{KEY_UP, "Up"},       {KEY_DOWN, "Down"},   {KEY_LEFT, "Left"},
                   {KEY_RIGHT, "Right"}, {' ', "Space"},       {'\n', "Enter"},
                   {'\r', "Enter"},      {KEY_ENTER, "Enter"}, {27, "Esc"}};

int tui_sgr_mouse_decode(const char *body, tui_mouse_kind *kind, int *x, int *y) {
  int b, cx, cy, n = 0;
  char end;
  if (sscanf(body, "%d;%d;%d%c%n", &b, &cx, &cy, &end, &n) != 4 || body[n] != '\0' ||
      (end != 'M' && end != 'm') || b < 0 || cx < 1 || cy < 1)
    return -1;
  if ((b & ~32) != 0) return 0; /* another button, the wheel, or a modifier held */
  *kind = end == 'm' ? TUI_MOUSE_RELEASE : b & 32 ? TUI_MOUSE_DRAG : TUI_MOUSE_PRESS;
  *x = cx - 1;
  *y = cy - 1;
  return 1;
}

/* The rest of an SGR report after "ESC [ <", read from curses: digits and ';' up to the
 * final M or m (a report arrives in one write, so a short wait suffices). */
static void read_sgr_mouse(tui_term *t) {
  char body[32];
  size_t n = 0;
  wtimeout(stdscr, 50);
  for (;;) {
    int c = wgetch(stdscr);
    if (c == ERR || n + 2 > sizeof body) return;
    body[n++] = (char)c;
    if (c == 'M' || c == 'm') break;
    if (!(c == ';' || (c >= '0' && c <= '9'))) return;
  }
  body[n] = '\0';
  if (tui_sgr_mouse_decode(body, &t->mouse_kind, &t->mouse_x, &t->mouse_y) != 1) t->mouse_kind = 0;
}

int tui_term_key(tui_term *t, int timeout_ms, char name[16]) {
  if (g_signal || t->hung_up) return -1;
  wtimeout(stdscr, timeout_ms < 0 ? 0 : timeout_ms);
  int c = wgetch(stdscr);
  if (g_signal) return -1;
  if (c == ERR) {
    if (!input_hung_up()) return 0;
    t->hung_up = 1;
    return -1;
  }
  name[0] = '\0';
  t->mouse_kind = 0;
  if (t->sgr_key && c == k_sgr_code) {
    read_sgr_mouse(t);
    return 1;
  }
  switch (c) {
  case KEY_MOUSE: {
    MEVENT me;
    if (getmouse(&me) != OK) break;
    t->mouse_x = me.x;
    t->mouse_y = me.y;
    if (me.bstate & BUTTON1_RELEASED)
      t->mouse_kind = TUI_MOUSE_RELEASE;
    else if (me.bstate & REPORT_MOUSE_POSITION)
      t->mouse_kind = TUI_MOUSE_DRAG;
    else if (me.bstate & BUTTON1_PRESSED)
      t->mouse_kind = TUI_MOUSE_PRESS;
    break;
  }
  case KEY_RESIZE:
    t->resized = 1;
    break;
  default:
    for (size_t i = 0; i < sizeof k_key_names / sizeof k_key_names[0]; i++)
      if (c == k_key_names[i].code) {
        strcpy(name, k_key_names[i].name);
        return 1;
      }
    if (c > 32 && c < 127) {
      name[0] = (char)c;
      name[1] = '\0';
    }
  }
  return 1;
}

int tui_term_mouse(const tui_term *t, tui_mouse_kind *kind, int *x, int *y) {
  if (!t->mouse_kind) return 0;
  *kind = t->mouse_kind;
  *x = t->mouse_x;
  *y = t->mouse_y;
  return 1;
}

static double mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void put_screen(tui_term *t, const tui_screen *sc) {
  tui_screen *last = t->last;
  if (t->resized || last->w != sc->w || last->h != sc->h) {
    t->resized = 0;
    t->gfx_gen = 0; /* the screen is cleared: a picture on it is sent again */
    clearok(curscr, TRUE);
    werase(stdscr);
    last->w = sc->w;
    last->h = sc->h;
    for (int y = 0; y < sc->h; y++)
      for (int x = 0; x < sc->w; x++) last->cell[y][x] = (tui_cell){0, 0xff};
  }
  for (int y = 0; y < sc->h && y < LINES; y++)
    for (int x = 0; x < sc->w && x < COLS; x++) {
      tui_cell c = sc->cell[y][x];
      if (c.ch == last->cell[y][x].ch && c.attr == last->cell[y][x].attr) continue;
      last->cell[y][x] = c;
      /* the bottom-right cell: addch would scroll; insert it instead */
      if (y == LINES - 1 && x == COLS - 1) {
        mvwinsch(stdscr, y, x, (chtype)(unsigned char)c.ch | attr_of(t, c.attr));
      } else {
        mvwaddch(stdscr, y, x, (chtype)(unsigned char)c.ch | attr_of(t, c.attr));
      }
    }
}

void tui_term_view_caps(tui_term *t, int *colours, int *utf8, int *cell_w, int *cell_h,
                        int *multiplexer) {
  (void)t;
  /* truecolor needs both: the terminal saying so (COLORTERM) and a terminfo entry with
   * direct colour (e.g. TERM=xterm-direct), so that curses can send it */
  const char *ct = getenv("COLORTERM");
  int says_rgb = ct && (strcmp(ct, "truecolor") == 0 || strcmp(ct, "24bit") == 0);
  int n = has_colors() ? COLORS : 0;
  *colours = n >= (1 << 24) && says_rgb ? (1 << 24) : n >= 256 ? 256 : n >= 16 ? 16 : 8;
  const char *cs = nl_langinfo(CODESET);
  *utf8 = cs && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0);
  struct winsize ws;
  *cell_w = *cell_h = 0;
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col && ws.ws_row && ws.ws_xpixel) {
    *cell_w = ws.ws_xpixel / ws.ws_col;
    *cell_h = ws.ws_ypixel / ws.ws_row;
  }
  const char *tmux = getenv("TMUX"), *term = getenv("TERM");
  *multiplexer = (tmux && *tmux) ||
                 (term && (strncmp(term, "screen", 6) == 0 || strncmp(term, "tmux", 4) == 0));
}

/* the pair of (fg, bg), made on first use; 0 when there is none left this frame */
static int view_pair(tui_term *t, int fg, int bg) {
  view_pairs *p = t->vp;
  uint64_t key = (((uint64_t)(uint32_t)fg << 32) | (uint32_t)bg) + 1;
  uint32_t h = (uint32_t)((key * 0x9E3779B97F4A7C15ull) >> 47) & (VIEW_PAIRS_SLOTS - 1);
  while (p->key[h] && p->key[h] != key) h = (h + 1) & (VIEW_PAIRS_SLOTS - 1);
  if (p->key[h]) return p->pair[h];
  if (p->next > p->last) return 0;
  if (init_extended_pair(p->next, fg, bg) != OK) return 0;
  p->key[h] = key;
  p->pair[h] = p->next;
  return p->next++;
}

static void put_view(tui_term *t, const tui_screen *sc, const tui_otw *o) {
  const tui_otw_cell *cells = tui_otw_cells(o);
  if (!cells || !t->colour) return;
  int cols = sc->view_w, rows = sc->view_h;
  if (!t->vp) {
    if (!(t->vp = calloc(1, sizeof *t->vp))) return;
    t->vp->first = t->vp->next = TUI_R_COUNT;
  }
  view_pairs *p = t->vp;
  p->last = (COLOR_PAIRS < VIEW_PAIRS_SLOTS / 2 ? COLOR_PAIRS : VIEW_PAIRS_SLOTS / 2) - 1;
  if (p->next + cols * rows > p->last) { /* this frame might not fit: start again */
    memset(p->key, 0, sizeof p->key);
    p->next = p->first;
  }
  for (int y = 0; y < rows; y++)
    for (int x = 0; x < cols; x++) {
      int sx = sc->view_x + x, sy = sc->view_y + y;
      if (sx >= COLS || sy >= LINES || (sx == COLS - 1 && sy == LINES - 1)) continue;
      const tui_otw_cell *c = &cells[y * cols + x];
      int pair = view_pair(t, c->fg, c->bg);
      wchar_t wc[2] = {(wchar_t)c->ch, 0};
      cchar_t cc;
      setcchar(&cc, wc, A_NORMAL, 0, &pair); /* extended pair number through opts */
      mvwadd_wch(stdscr, sy, sx, &cc);
    }
}

void tui_term_present_view(tui_term *t, const tui_screen *sc, const tui_otw *o) {
  /* where the view was: the screen model takes those cells back (the view draws over them
   * again below if it is still there) */
  for (int y = t->vy; y < t->vy + t->vh && y < t->last->h; y++)
    for (int x = t->vx; x < t->vx + t->vw && x < t->last->w; x++)
      t->last->cell[y][x] = (tui_cell){0, 0xff};
  t->vw = t->vh = 0;
  put_screen(t, sc);
  int on = o && sc->view_w > 0 && sc->view_h > 0;
  if (on && tui_otw_cells(o)) {
    put_view(t, sc, o);
    t->vx = sc->view_x, t->vy = sc->view_y, t->vw = sc->view_w, t->vh = sc->view_h;
  }
  size_t len = 0;
  const char *g = on ? tui_otw_graphics(o, &len) : NULL;
  int gfx = g && len > 0;
  /* a picture leaves the terminal only with the cells under it: where it goes away or
   * moves, curses (which holds those cells blank) clears the screen and draws it all again */
  if (t->gfx_gen && (!gfx || sc->view_x != t->gfx_x || sc->view_y != t->gfx_y ||
                     sc->view_w != t->gfx_w || sc->view_h != t->gfx_h)) {
    clearok(curscr, TRUE);
    t->gfx_gen = 0;
  }
  wnoutrefresh(stdscr);
  doupdate();
  if (!gfx) return;
  /* a picture is sent when it is new, or the screen was cleared, and once a second besides (which
   * mends anything the terminal drew over it): a paused flight does not send the same 100 kB again
   * at every frame */
  unsigned long gen = tui_otw_picture(o);
  double now = mono_s();
  if (gen == t->gfx_gen && now < t->gfx_sent_s + 1.0) return;
  t->gfx_gen = gen, t->gfx_sent_s = now;
  t->gfx_x = sc->view_x, t->gfx_y = sc->view_y, t->gfx_w = sc->view_w, t->gfx_h = sc->view_h;
  /* graphics go past curses, over cells it keeps blank; the cursor is saved and restored
   * so that curses's idea of it stays right */
  printf("\0337\033[%d;%dH", sc->view_y + 1, sc->view_x + 1);
  fwrite(g, 1, len, stdout);
  printf("\0338");
  fflush(stdout);
}

void tui_term_present(tui_term *t, const tui_screen *sc) { tui_term_present_view(t, sc, NULL); }
