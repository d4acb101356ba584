/* draw.c: instruments and layout. Each instrument is an update/draw pair (after htop's
 * meters): update reads the flight and computes what the instrument shows into the view;
 * draw puts the view into a rectangle of the screen model. Nothing here writes the flight. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "modes_help.h"
#include "tui.h"

#define R2D (180.0 / M_PI)

typedef struct tui_rect {
  int x, y, w, h;
} tui_rect;

/* What the instruments show, computed by the update functions. */
typedef struct tui_view {
  const tui_flight *f;
  const ml_derived *d;
  double V, h, vario, te, netto, ht, alpha_deg, beta_deg, LD, nz, turn_dps;
  double phi_deg, theta_deg, psi_deg;
  double U, dUdx, dUdy, G_x, G_y, Fm, Fm_pct, CLm;
  tui_coach coach;
  ml_controls ctl;
  double lim[3]; /* |deflection| limits */
  int warn_table, warn_limit[3], warn_ground, warn_speed, warn_bank;
  double ground_s;  /* seconds to the ground at the present sink rate, or -1 */
  double score;     /* h_t gained against the best still-air glide so far, m */
  ml_score sc;      /* the score's parts (physical sources, artefact, outside the data) */
  double ghost_dht; /* h_t gained by the ghost so far (NAN without one) */
} tui_view;

typedef struct tui_instrument {
  const char *name;
  void (*update)(tui_view *v, const tui_flight *f);
  void (*draw)(const tui_view *v, tui_screen *sc, tui_rect r);
} tui_instrument;

/* ------------------------------------------------------------------ helpers */

static double clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

static int iround(double v) { return (int)lround(v); }

/* A horizontal bar of width w (odd) centred on zero: value in [-full, full]. */
static void bar(tui_screen *sc, int x, int y, int w, double value, double full, uint8_t pos,
                uint8_t neg) {
  int c = w / 2;
  int n = isfinite(value) ? iround(clampd(value / full, -1, 1) * c) : 0;
  tui_screen_put(sc, x - 1, y, '[', TUI_R_FRAME);
  for (int i = 0; i < w; i++) {
    int k = i - c;
    char ch = k == 0 ? '|' : '.';
    uint8_t a = TUI_R_UNIT;
    if ((n > 0 && k > 0 && k <= n) || (n < 0 && k < 0 && k >= n)) {
      ch = '=';
      a = n > 0 ? pos : neg;
    }
    tui_screen_put(sc, x + i, y, ch, a);
  }
  tui_screen_put(sc, x + w, y, ']', TUI_R_FRAME);
}

/* The same bar with the peak of the hold marked '*' (when it lies beyond the bar's end). */
static void bar_peak(tui_screen *sc, int x, int y, int w, double value, double peak, double full,
                     uint8_t pos, uint8_t neg) {
  bar(sc, x, y, w, value, full, pos, neg);
  int c = w / 2;
  int n = isfinite(value) ? iround(clampd(value / full, -1, 1) * c) : 0;
  int k = isfinite(peak) ? iround(clampd(peak / full, -1, 1) * c) : 0;
  if (k != 0 && abs(k) > abs(n) * (k * n > 0))
    tui_screen_put(sc, x + c + k, y, '*', (k > 0 ? pos : neg) | TUI_BOLD);
}

static uint8_t sign_role(double v, double dead) {
  return v > dead ? TUI_R_GOOD : v < -dead ? TUI_R_BAD : TUI_R_VALUE;
}

/* label value unit on one line */
static void readout_w(tui_screen *sc, int x, int y, int w, int lw, const char *label,
                      const char *value, uint8_t vattr, const char *unit) {
  tui_screen_text(sc, x, y, lw, TUI_R_LABEL, label);
  int n = tui_screen_text(sc, x + lw, y, w - lw, vattr | TUI_BOLD, value);
  tui_screen_text(sc, x + lw + n + 1, y, w - lw - n - 1, TUI_R_UNIT, unit);
}

static void readout(tui_screen *sc, int x, int y, int w, const char *label, const char *value,
                    uint8_t vattr, const char *unit) {
  readout_w(sc, x, y, w, 7, label, value, vattr, unit);
}

/* the microlift panel's labels are a character longer */
static void readout8(tui_screen *sc, int x, int y, int w, const char *label, const char *value,
                     uint8_t vattr, const char *unit) {
  readout_w(sc, x, y, w, 8, label, value, vattr, unit);
}

/* A value that prints as zero prints without a minus sign: "-0.00" reads as sinking air. */
static void unsign_zero(char *buf, int plus) {
  char *minus = strchr(buf, '-');
  if (!minus) return;
  for (const char *p = minus + 1; *p; p++)
    if (*p >= '1' && *p <= '9') return;
  *minus = plus ? '+' : ' ';
}

/* One number by a one-conversion format such as "%+5.2f", kept within the format's width:
 * a wider value loses decimals, and beyond that prints as ">999" or "<-99", so an extreme
 * value never runs into the next field. */
static void lesson_line(const tui_flight *f, char *buf, size_t n, int words);

static void fmt(char *buf, size_t n, const char *f, double v) {
  if (!isfinite(v)) {
    snprintf(buf, n, "--");
    return;
  }
  const char *p = strchr(f, '%');
  int plus = 0, width = 0, prec = 6;
  if (p) {
    for (p++; *p == '+' || *p == ' ' || *p == '-' || *p == '0'; p++) plus |= *p == '+';
    for (; *p >= '0' && *p <= '9'; p++) width = 10 * width + (*p - '0');
    if (*p == '.') {
      prec = 0;
      for (p++; *p >= '0' && *p <= '9'; p++) prec = 10 * prec + (*p - '0');
    }
  }
  for (;;) {
    snprintf(buf, n, plus ? "%+*.*f" : "%*.*f", width, prec, v);
    if (width == 0 || (int)strlen(buf) <= width || prec == 0) break;
    prec--;
  }
  if (width > 1 && (int)strlen(buf) > width) {
    int k = 0;
    buf[k++] = v > 0 ? '>' : '<';
    if (v < 0) buf[k++] = '-';
    while (k < width && (size_t)k + 1 < n) buf[k++] = '9';
    buf[k] = '\0';
    return;
  }
  unsign_zero(buf, plus);
}

/* ------------------------------------------------------------------ update: the numbers */

static void upd_flight(tui_view *v, const tui_flight *f) {
  const ml_derived *d = &f->ss.d;
  v->V = d->V;
  v->h = d->h;
  v->vario = d->vario;
  v->te = d->te_vario;
  v->netto = d->netto;
  v->ht = d->ht;
  v->alpha_deg = d->alpha * R2D;
  v->beta_deg = d->beta * R2D;
  v->LD = d->LD;
  v->nz = d->nz;
  /* turn rate: heading rate from the Euler-angle rates (docs/model.md section 2) */
  double sF = sin(d->phi), cF = cos(d->phi), cT = cos(d->theta);
  v->turn_dps =
      fabs(cT) > 1e-6 ? (f->ss.s.x.omega[1] * sF + f->ss.s.x.omega[2] * cF) / cT * R2D : 0.0;
  v->phi_deg = d->phi * R2D;
  v->theta_deg = d->theta * R2D;
  v->psi_deg = fmod(fmod(d->psi * R2D, 360.0) + 360.0, 360.0);
}

static void upd_microlift(tui_view *v, const tui_flight *f) {
  const ml_derived *d = &f->ss.d;
  v->U = d->updraft;
  v->dUdx = d->dUdx;
  v->dUdy = d->dUdy;
  /* the reduced gradient G as an updraft gradient (G is d w / d x in NED: updraft = -w_z) */
  v->G_x = -f->ss.s.x.G[2][0];
  v->G_y = -f->ss.s.x.G[2][1];
  v->Fm = d->Fm_N;
  v->Fm_pct = 100.0 * d->Fm_N / (f->ss.model->ac.mass_kg * ML_G0);
  v->CLm = d->CLm;
  tui_coach_of(f, &v->coach);
}

static void upd_controls(tui_view *v, const tui_flight *f) {
  const ml_aircraft *ac = &f->ss.model->ac;
  v->ctl = f->ss.s.ctl;
  v->lim[0] = ac->de_max_deg;
  v->lim[1] = ac->da_max_deg;
  v->lim[2] = ac->dr_max_deg;
  double c[3] = {v->ctl.de, v->ctl.da, v->ctl.dr};
  for (int i = 0; i < 3; i++) v->warn_limit[i] = fabs(c[i]) >= v->lim[i] - 1e-9;
}

static void upd_warnings(tui_view *v, const tui_flight *f) {
  const ml_derived *d = &f->ss.d;
  v->warn_table = d->out_of_table || f->ss.s.out_of_table;
  v->ground_s = d->sink > 0.05 ? d->h / d->sink : -1;
  v->warn_ground = d->h < 60.0 || (v->ground_s >= 0 && v->ground_s < 10.0);
  v->warn_speed = d->V > 40.0; /* an ultralight's never-exceed speed is about here */
  v->warn_bank = fabs(d->phi) > 60.0 / R2D;
}

/* The score as the result screen will give it, live: h_t gained against what a hands-off
 * glide at the starting speed would have lost in still air by now. */
static void upd_score(tui_view *v, const tui_flight *f) {
  ml_session_score(&f->ss, &v->sc);
  v->score = v->sc.score;
  const ml_ghost *g = &f->ss.ghost;
  v->ghost_dht = g->loaded && strcmp(g->scenario, f->ss.model->name) == 0 ? g->d.ht - g->ht0 : NAN;
}

/* ------------------------------------------------------------------ draw: flight panel */

/* Attitude indicator: the horizon seen from the cockpit, 5 deg of pitch a row, 2.5 deg a
 * column (a character is about twice as tall as wide). */
/* The yaw string, a thread taped to the canopy on the centre line: its head at (x, y), its
 * tail on the row below streaming with the air, one cell aside per 3 deg of sideslip (up to
 * half_w cells). Air from the right (beta > 0) blows the tail left; the cure is the pedal on
 * the head's side ("step on the head"): here right pedal, or less left stick. Once the tail
 * is blown, that pedal's key is named beside the head, on the side away from the tail
 * ("step x" right of it, "step z" left of it), so no first-timer has to work the sense out. */
static void draw_yaw_string(tui_screen *sc, int x, int y, int half_w, double beta_deg) {
  double cells = clampd(-beta_deg / 3.0, -half_w, half_w);
  int k = iround(cells);
  uint8_t a = (abs(k) >= 2 ? TUI_R_WARN : TUI_R_GOOD) | TUI_BOLD;
  tui_screen_put(sc, x, y, 'o', a);
  if (k == 0) {
    tui_screen_put(sc, x, y + 1, '|', a);
    return;
  }
  if (half_w >= 8) /* tail right (k > 0): the left pedal, z; tail left: x */
    tui_screen_text(sc, k > 0 ? x - 7 : x + 2, y, 6, a, k > 0 ? "step z" : "step x");
  int dir = k > 0 ? 1 : -1;
  tui_screen_put(sc, x + dir, y + 1, dir > 0 ? '\\' : '/', a);
  for (int i = 2; i <= abs(k); i++) tui_screen_put(sc, x + dir * i, y + 1, '_', a);
}

static void draw_attitude(const tui_view *v, tui_screen *sc, tui_rect r) {
  tui_screen_box(sc, r.x, r.y, r.w, r.h, "ATTITUDE");
  int iw = r.w - 2, ih = r.h - 3; /* last inner row: the numbers */
  double sF = sin(v->phi_deg / R2D), cF = cos(v->phi_deg / R2D);
  const double deg_row = 5.0, deg_col = 2.5;
  double cx = (iw - 1) / 2.0, cy = (ih - 1) / 2.0;
  for (int j = 0; j < ih; j++)
    for (int i = 0; i < iw; i++) {
      double X = (i - cx) * deg_col, Y = (cy - j) * deg_row;
      /* elevation of this line of sight above the horizon, deg */
      double e = Y * cF - X * sF + v->theta_deg;
      char ch = e > 0 ? ' ' : '.';
      uint8_t a = e > 0 ? TUI_R_SKY : TUI_R_GROUND;
      tui_screen_put(sc, r.x + 1 + i, r.y + 1 + j, ch, a);
    }
  /* the horizon line: in each column, the row where the elevation is zero */
  if (fabs(cF) > 0.5) {
    double slope = -deg_col * sF / (deg_row * cF); /* rows down per column to the right */
    char ch = fabs(slope) < 0.25 ? '-' : slope < 0 ? '/' : '\\';
    for (int i = 0; i < iw; i++) {
      double X = (i - cx) * deg_col;
      int j = iround(cy + (v->theta_deg - X * sF) / (deg_row * cF));
      if (j >= 0 && j < ih)
        tui_screen_put(sc, r.x + 1 + i, r.y + 1 + j, ch, TUI_R_GROUND | TUI_BOLD);
    }
  }
  /* the pitch ladder: short rungs every 10 deg above and below the horizon, labelled */
  if (fabs(cF) > 0.5) {
    for (int k = -30; k <= 30; k += 10) {
      if (k == 0) continue;
      for (int i = iround(cx) - 4; i <= iround(cx) + 4; i++) {
        if (abs(i - iround(cx)) < 2) continue;
        double X = (i - cx) * deg_col;
        int j = iround(cy + (v->theta_deg - k - X * sF) / (deg_row * cF));
        if (j >= 0 && j < ih && i >= 0 && i < iw)
          tui_screen_put(sc, r.x + 1 + i, r.y + 1 + j, '-', (k > 0 ? TUI_R_SKY : TUI_R_GROUND));
      }
      int il = iround(cx) + 6;
      double X = (il - cx) * deg_col;
      int j = iround(cy + (v->theta_deg - k - X * sF) / (deg_row * cF));
      if (j >= 0 && j < ih && il + 1 < iw)
        tui_screen_printf(sc, r.x + 1 + il, r.y + 1 + j, 2, k > 0 ? TUI_R_SKY : TUI_R_GROUND, "%d",
                          abs(k));
    }
  }
  /* the aircraft symbol, fixed in the middle */
  int mx = r.x + 1 + iround(cx), my = r.y + 1 + iround(cy);
  tui_screen_text(sc, mx - 5, my, 4, TUI_R_AIRCRAFT | TUI_BOLD, "====");
  tui_screen_text(sc, mx - 1, my, 3, TUI_R_AIRCRAFT | TUI_BOLD, "-o-");
  tui_screen_text(sc, mx + 2, my, 4, TUI_R_AIRCRAFT | TUI_BOLD, "====");
  draw_yaw_string(sc, mx, r.y + 1, iw / 2 - 1, v->beta_deg);
  /* bank marks every 10 deg, and pitch */
  double bank = v->phi_deg;
  char buf[40];
  snprintf(buf, sizeof buf, "pitch %+5.1f  bank %3.0f%c", v->theta_deg, fabs(bank),
           fabs(bank) < 0.5 ? ' '
           : bank > 0       ? 'R'
                            : 'L');
  tui_screen_fill(sc, r.x + 1, r.y + r.h - 2, iw, 1, ' ', TUI_R_NORMAL);
  tui_screen_text(sc, r.x + 1, r.y + r.h - 2, iw, TUI_R_VALUE, buf);
}

static const char *compass_label(int deg) {
  switch (deg) {
  case 0:
    return "N";
  case 90:
    return "E";
  case 180:
    return "S";
  case 270:
    return "W";
  case 30:
    return "3";
  case 60:
    return "6";
  case 120:
    return "12";
  case 150:
    return "15";
  case 210:
    return "21";
  case 240:
    return "24";
  case 300:
    return "30";
  case 330:
    return "33";
  default:
    return NULL;
  }
}

/* Heading tape: 5 deg a column, labels every 30 deg, and the heading in figures. */
static void draw_heading(const tui_view *v, tui_screen *sc, tui_rect r) {
  int c = r.w / 2;
  double psi = v->psi_deg;
  for (int i = 0; i < r.w; i++) {
    double hd = psi + (i - c) * 5.0;
    int h5 = (int)lround(hd / 5.0) * 5;
    int hn = ((h5 % 360) + 360) % 360;
    char ch = hn % 10 == 0 ? '.' : ' ';
    tui_screen_put(sc, r.x + i, r.y, ch, TUI_R_UNIT);
  }
  for (int i = 0; i < r.w; i++) {
    double hd = psi + (i - c) * 5.0;
    int h5 = (int)lround(hd / 5.0) * 5;
    int hn = ((h5 % 360) + 360) % 360;
    const char *lab = compass_label(hn);
    if (lab && fabs(hd - h5) < 2.5) tui_screen_text(sc, r.x + i, r.y, r.w - i, TUI_R_VALUE, lab);
  }
  char buf[32];
  snprintf(buf, sizeof buf, "HDG %03d", (int)lround(psi) % 360);
  tui_screen_fill(sc, r.x, r.y + 1, r.w, 1, ' ', TUI_R_NORMAL);
  tui_screen_put(sc, r.x + c, r.y + 1, '^', TUI_R_AIRCRAFT | TUI_BOLD);
  tui_screen_text(sc, r.x, r.y + 1, c - 1, TUI_R_LABEL, "heading");
  tui_screen_text(sc, r.x + c + 2, r.y + 1, r.w - c - 2, TUI_R_VALUE | TUI_BOLD, buf);
}

/* Slip (beta) and turn rate on scales of +-8 deg (2 deg a cell) and +-10 deg/s. The slip
 * ball's tube ends in the pedals' keys, z left and x right: the ball rolls towards the pedal
 * that centres it ("step on the ball"; beta > 0, air from the right: the ball right, x), and
 * that key lights up once the ball is outside the marks. */
static void draw_slip_turn(const tui_view *v, tui_screen *sc, tui_rect r) {
  char buf[32];
  int bw = 11;
  tui_screen_text(sc, r.x, r.y, 6, TUI_R_LABEL, "slip");
  int c = bw / 2 - 1; /* the ball's 9 cells inside the tube, the keys outside it */
  int b = iround(clampd(v->beta_deg / 2.0, -c, c));
  uint8_t lit = TUI_R_WARN | TUI_BOLD;
  tui_screen_put(sc, r.x + 5, r.y, 'z', b <= -2 ? lit : TUI_R_LABEL);
  tui_screen_put(sc, r.x + 6, r.y, '(', TUI_R_FRAME);
  for (int i = -c; i <= c; i++)
    tui_screen_put(sc, r.x + 6 + bw / 2 + i, r.y,
                   i == b                ? 'o'
                   : (i == -1 || i == 1) ? '|'
                                         : ' ',
                   i == b ? TUI_R_VALUE | TUI_BOLD : TUI_R_FRAME);
  tui_screen_put(sc, r.x + 6 + bw - 1, r.y, ')', TUI_R_FRAME);
  tui_screen_put(sc, r.x + 6 + bw, r.y, 'x', b >= 2 ? lit : TUI_R_LABEL);
  fmt(buf, sizeof buf, "%+5.1f", v->beta_deg);
  tui_screen_text(sc, r.x + 8 + bw, r.y, r.w - 8 - bw, TUI_R_VALUE, buf);
  tui_screen_text(sc, r.x, r.y + 1, 6, TUI_R_LABEL, "turn");
  bar(sc, r.x + 6, r.y + 1, bw, v->turn_dps, 10.0, TUI_R_VALUE, TUI_R_VALUE);
  fmt(buf, sizeof buf, "%+5.1f", v->turn_dps);
  tui_screen_text(sc, r.x + 8 + bw, r.y + 1, r.w - 8 - bw, TUI_R_VALUE, buf);
  tui_screen_text(sc, r.x + 14 + bw, r.y + 1, r.w - 14 - bw, TUI_R_UNIT, "d/s");
}

static void draw_numbers(const tui_view *v, tui_screen *sc, tui_rect r) {
  char b1[32], b2[32];
  int y = r.y;
  fmt(b1, sizeof b1, "%5.1f", v->V);
  char kmh[16];
  fmt(kmh, sizeof kmh, "%3.0f", v->V * 3.6);
  snprintf(b2, sizeof b2, "m/s %s km/h", kmh);
  readout(sc, r.x, y++, r.w, "speed", b1, TUI_R_VALUE, b2);
  fmt(b1, sizeof b1, "%5.0f", v->h);
  readout(sc, r.x, y++, r.w, "alt", b1, TUI_R_VALUE, "m");
  fmt(b1, sizeof b1, "%+5.2f", v->vario);
  readout(sc, r.x, y, r.w, "vario", b1, sign_role(v->vario, 0.1), "");
  bar(sc, r.x + 14, y++, 9, v->vario, 4.0, TUI_R_GOOD, TUI_R_BAD);
  fmt(b1, sizeof b1, "%+5.2f", v->te);
  readout(sc, r.x, y, r.w, "TE", b1, sign_role(v->te, 0.1), "");
  bar(sc, r.x + 14, y++, 9, v->te, 4.0, TUI_R_GOOD, TUI_R_BAD);
  fmt(b1, sizeof b1, "%+5.2f", v->netto);
  readout(sc, r.x, y, r.w, "netto", b1, sign_role(v->netto, 0.1), "");
  bar(sc, r.x + 14, y++, 9, v->netto, 4.0, TUI_R_GOOD, TUI_R_BAD);
  fmt(b1, sizeof b1, "%5.1f", v->ht);
  readout(sc, r.x, y++, r.w, "h_t", b1, TUI_R_VALUE, "m energy ht");
  fmt(b1, sizeof b1, "%5.1f", v->alpha_deg);
  char ld[16];
  fmt(ld, sizeof ld, "%3.0f", v->LD);
  snprintf(b2, sizeof b2, "deg  L/D %s", ld);
  readout(sc, r.x, y++, r.w, "alpha", b1, TUI_R_VALUE, b2);
  fmt(b1, sizeof b1, "%5.2f", v->nz);
  readout(sc, r.x, y++, r.w, "load", b1, (v->nz > 3 || v->nz < 0) ? TUI_R_WARN : TUI_R_VALUE, "g");
}

/* ------------------------------------------------------------------ microlift panel */

/* The microlift panel: the air around the glider, what it does to the wing, the coach's cues
 * and the energy budget. A taller panel adds the lagged gradient G and the microlift gain. */
static void draw_microlift(const tui_view *v, tui_screen *sc, tui_rect r) {
  tui_screen_box(sc, r.x, r.y, r.w, r.h, "MICROLIFT");
  int x = r.x + 1, w = r.w - 2, y = r.y + 1, tall = r.h >= 14;
  const tui_coach *c = &v->coach;
  char b1[40], b2[40];
  fmt(b1, sizeof b1, "%+5.2f", v->U);
  readout8(sc, x, y++, w, "updraft", b1, sign_role(v->U, 0.05), "m/s at c.g.");
  fmt(b1, sizeof b1, "%+6.3f", v->dUdx);
  fmt(b2, sizeof b2, "%+6.3f", v->dUdy);
  snprintf(b1 + strlen(b1), sizeof b1 - strlen(b1), " %s", b2);
  readout8(sc, x, y++, w, "dU/dxy", b1, TUI_R_VALUE, "1/s");
  if (tall) {
    fmt(b1, sizeof b1, "%+6.3f", v->G_x);
    fmt(b2, sizeof b2, "%+6.3f", v->G_y);
    snprintf(b1 + strlen(b1), sizeof b1 - strlen(b1), " %s", b2);
    readout8(sc, x, y++, w, "G", b1, TUI_R_VALUE, "1/s");
  }
  /* where the updraft grows, from the nose, and how square the track crosses it */
  if (c->flat) {
    snprintf(b1, sizeof b1, "flat");
  } else {
    double a = c->grad_rel_deg;
    if (fabs(a) < 7.5)
      snprintf(b1, sizeof b1, "ahead");
    else if (fabs(a) > 172.5)
      snprintf(b1, sizeof b1, "behind");
    else
      snprintf(b1, sizeof b1, "%c%3.0f", a > 0 ? 'R' : 'L', fabs(a));
  }
  readout8(sc, x, y, w, "grad", b1, TUI_R_VALUE, "");
  tui_screen_text(sc, x + 15, y, w - 15, TUI_R_LABEL, "cross");
  fmt(b2, sizeof b2, "%3.0f", c->cross_deg);
  tui_screen_text(
      sc, x + 21, y++, w - 21,
      (isfinite(c->cross_deg) && c->cross_deg >= 60 ? TUI_R_GOOD : TUI_R_VALUE) | TUI_BOLD, b2);
  fmt(b1, sizeof b1, "%5.1f", v->Fm);
  fmt(b2, sizeof b2, "%4.1f", v->Fm_pct);
  char unit[24];
  snprintf(unit, sizeof unit, "N %s%%W", b2);
  readout8(sc, x, y++, w, "F_m", b1, TUI_R_VALUE, unit);
  fmt(b1, sizeof b1, "%+6.3f", v->CLm);
  readout8(sc, x, y, w, "C_Lm", b1, sign_role(v->CLm, 0.002), "");
  bar_peak(sc, x + 15, y++, 9, v->CLm, c->clm_pk, 0.2, TUI_R_GOOD, TUI_R_BAD);
  /* microlift's share of the climb; the number holds its 2 s peak, the bar is the present */
  fmt(b1, sizeof b1, "%+6.2f", c->ml_vario_pk_mps);
  readout8(sc, x, y, w, "ML vario", b1, sign_role(c->ml_vario_pk_mps, 0.005), "");
  bar_peak(sc, x + 15, y++, 9, c->ml_vario_mps, c->ml_vario_pk_mps, 0.5, TUI_R_GOOD, TUI_R_BAD);
  fmt(b1, sizeof b1, "%+5.1f", c->beta_star_deg);
  if (c->beta_star_clipped && !c->flat) b1[0] = c->beta_star_deg > 0 ? '>' : '<';
  readout8(sc, x, y++, w, "beta*", b1, TUI_R_VALUE, c->slip);
  /* the energy budget, metres of h_t so far */
  if (tall) {
    fmt(b1, sizeof b1, "%+6.2f", c->ml_m);
    readout8(sc, x, y++, w, "ML gain", b1, sign_role(c->ml_m, 0.005), "m h_t");
  }
  fmt(b1, sizeof b1, "%+6.1f", c->air_m);
  readout8(sc, x, y++, w, "air work", b1, sign_role(c->air_m, 0.05), "m h_t");
  fmt(b1, sizeof b1, "%+6.1f", c->drag_m);
  readout8(sc, x, y++, w, "drag", b1, TUI_R_VALUE, "m h_t");
  if (c->paper) { /* the paper model's term no moment balances: shown, never scored */
    fmt(b1, sizeof b1, "%+6.2f", c->artefact_m);
    readout8(sc, x, y++, w, "artefact", b1, TUI_R_UNIT, "m unscored");
  } else {
    fmt(b1, sizeof b1, "%+6.2f", c->flow_m);
    readout8(sc, x, y++, w, "flow", b1, TUI_R_VALUE, "m app.mass");
  }
}

static void draw_controls(const tui_view *v, tui_screen *sc, tui_rect r) {
  const tui_stick *st = &v->f->stick;
  char title[32];
  /* a short box carries the trim in its title */
  if (r.h < 7)
    snprintf(title, sizeof title, "CONTROLS  trim %+.1f", st->de_trim);
  else
    snprintf(title, sizeof title, "CONTROLS");
  tui_screen_box(sc, r.x, r.y, r.w, r.h, title);
  int x = r.x + 1, w = r.w - 2, y = r.y + 1;
  const char *names[3] = {"elev", "ail", "rudder"};
  /* bars in the pilot's sense: pull, stick right, right pedal to the right */
  double pilot[3] = {st->pull, st->right, st->pedal};
  double surf[3] = {v->ctl.de, v->ctl.da, v->ctl.dr};
  for (int i = 0; i < 3; i++) {
    char b[24];
    snprintf(b, sizeof b, "%+5.1f", surf[i]);
    tui_screen_text(sc, x, y, 7, TUI_R_LABEL, names[i]);
    tui_screen_text(sc, x + 7, y, 6, (v->warn_limit[i] ? TUI_R_ALERT : TUI_R_VALUE) | TUI_BOLD, b);
    bar(sc, x + 14, y++, 9, pilot[i], v->lim[i], TUI_R_VALUE, TUI_R_VALUE);
  }
  if (r.h >= 7) {
    char b[48];
    snprintf(b, sizeof b, "%+5.1f", st->de_trim);
    readout(sc, x, y++, w, "trim", b, TUI_R_VALUE, "deg trimmed");
    tui_screen_text(sc, x, y++, w, TUI_R_UNIT,
                    st->grabbed ? "mouse holds the stick" : "bars: pull, right >; drag");
  }
}

/* The score so far: h_t gained against the best still-air glide, microlift's part of it,
 * and the ghost. */
static void draw_score(const tui_view *v, tui_screen *sc, tui_rect r) {
  tui_screen_box(sc, r.x, r.y, r.w, r.h, "SCORE so far");
  int x = r.x + 1, w = r.w - 2, y = r.y + 1;
  char b[128];
  if (v->f->ss.lesson.present) { /* the lesson's measure first: what this flight is judged on */
    lesson_line(v->f, b, sizeof b, 0);
    int pass = ml_session_verdict(&v->f->ss);
    tui_screen_text(sc, x, y, 8, TUI_R_LABEL, "lesson");
    tui_screen_text(sc, x + 8, y++, w - 8, (pass == 1 ? TUI_R_GOOD : TUI_R_VALUE) | TUI_BOLD, b);
    double out = v->f->ss.lr.outside_s;
    if (out > 0.0 && y < r.y + r.h - 1) { /* the out-of-data rule, live: void past its limit */
      /* short enough for the column (25 characters): "VOID: 12.3 s off the data" */
      snprintf(b, sizeof b, "%s%.1f s off the data", out > ML_LESSON_OUTSIDE_S ? "VOID: " : "",
               out);
      tui_screen_text(sc, x, y++, w,
                      (out > ML_LESSON_OUTSIDE_S ? TUI_R_ALERT : TUI_R_WARN) | TUI_BOLD, b);
    }
  }
  fmt(b, 32, "%+6.1f", v->score);
  if (y < r.y + r.h - 1) readout8(sc, x, y++, w, "score", b, sign_role(v->score, 0.05), "m h_t");
  fmt(b, 32, "%+6.2f", v->coach.ml_m);
  if (y < r.y + r.h - 1)
    readout8(sc, x, y++, w, "ML gain", b, sign_role(v->coach.ml_m, 0.005), "m h_t");
  if (isfinite(v->ghost_dht) && y < r.y + r.h - 1) {
    fmt(b, 32, "%+6.1f", (v->d->ht - v->f->ss.d0.ht) - v->ghost_dht);
    readout8(sc, x, y++, w, "vs ghost", b, TUI_R_GHOST, "m h_t");
  }
  if (v->sc.outside > 0.05 && y < r.y + r.h - 1) { /* energy made beyond the data: flag it */
    fmt(b, 32, "%+6.1f", v->sc.outside);
    readout8(sc, x, y++, w, "off data", b, TUI_R_ALERT, "m h_t");
  }
}

/* The rows text takes word-wrapped to w columns (mlu_wrap_line, the help's wrapper too). */
static int wrap_rows(const char *text, int w) {
  int rows = 0;
  while (*text && w > 0) {
    const char *next;
    mlu_wrap_line(text, (size_t)w, &next);
    text = next;
    rows++;
  }
  return rows;
}

/* Text word-wrapped into the rectangle (x, y, w) from row y when it fits in max_rows rows,
 * else nothing (a sentence is shown whole or not at all); returns the rows used. */
static int wrap_text(tui_screen *sc, int x, int y, int w, int max_rows, uint8_t attr,
                     const char *text) {
  if (w <= 0 || wrap_rows(text, w) > max_rows) return 0;
  int row = 0;
  while (*text) {
    const char *next;
    int cut = (int)mlu_wrap_line(text, (size_t)w, &next);
    tui_screen_printf(sc, x, y + row, w, attr, "%.*s", cut, text);
    text = next;
    row++;
  }
  return row;
}

/* A box's text as paragraphs, word-wrapped when drawn; the box is sized to them, so no
 * sentence is cut. An empty paragraph is a blank line, spared when the box would not fit. */
enum { PARA_MAX = 24, PARA_LEN = 420 };
typedef struct tui_paras {
  int n;
  struct {
    uint8_t attr;
    char text[PARA_LEN];
  } p[PARA_MAX];
} tui_paras;

static void para_add(tui_paras *ps, uint8_t attr, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void para_add(tui_paras *ps, uint8_t attr, const char *fmt, ...) {
  if (ps->n == PARA_MAX) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(ps->p[ps->n].text, PARA_LEN, fmt, ap);
  va_end(ap);
  ps->p[ps->n++].attr = attr;
}

/* Rows of ps at width w, with its blank lines or without. */
static int paras_rows(const tui_paras *ps, int w, int blanks) {
  int rows = 0;
  for (int i = 0; i < ps->n; i++) rows += ps->p[i].text[0] ? wrap_rows(ps->p[i].text, w) : blanks;
  return rows;
}

/* Draw ps from (x, y) at width w; returns the rows used. */
static int paras_draw(const tui_paras *ps, tui_screen *sc, int x, int y, int w, int blanks) {
  int rows = 0;
  for (int i = 0; i < ps->n; i++)
    if (ps->p[i].text[0])
      rows += wrap_text(sc, x, y + rows, w, PARA_LEN, ps->p[i].attr, ps->p[i].text);
    else
      rows += blanks;
  return rows;
}

/* A box of width w (at most the screen's less two columns) centred on the screen, titled,
 * holding ps above a footer line: as tall as its text, its blank lines dropped when that is
 * taller than the screen. */
static void paras_box(tui_screen *sc, int w, const char *title, const tui_paras *ps,
                      uint8_t footer_attr, const char *footer) {
  if (w > sc->w - 2) w = sc->w - 2;
  int blanks = paras_rows(ps, w - 4, 1) + 4 <= sc->h;
  int h = paras_rows(ps, w - 4, blanks) + (blanks ? 4 : 3);
  if (h > sc->h) h = sc->h;
  int x = (sc->w - w) / 2, y = (sc->h - h) / 2;
  tui_screen_fill(sc, x, y, w, h, ' ', TUI_R_NORMAL);
  tui_screen_box(sc, x, y, w, h, title);
  paras_draw(ps, sc, x + 2, y + 1, w - 4, blanks);
  tui_screen_text(sc, x + 2, y + h - 2, w - 4, footer_attr, footer);
}

/* The lesson's measure so far, "h_t from microlift +0.12 m (pass >= 0.20)", into buf. */
static void lesson_line(const tui_flight *f, char *buf, size_t n, int words) {
  const ml_lesson *l = &f->ss.lesson;
  const char *unit = ml_lesson_measure_unit(l->measure);
  char val[24];
  if (isfinite(f->ss.lr.value))
    snprintf(val, sizeof val, "%+.3g", f->ss.lr.value);
  else
    snprintf(val, sizeof val, "--");
  if (words)
    snprintf(buf, n, "%s %s%s%s (pass %s %g)", ml_lesson_measure_words(l->measure), val,
             unit[0] ? " " : "", unit, l->at_least ? ">=" : "<=", l->threshold);
  else /* the score panel's short form */
    snprintf(buf, n, "%s %s%g", val, l->at_least ? ">=" : "<=", l->threshold);
}

/* The lesson's page: task, hints, the criterion, the window, the start (the start overlay
 * and help page 3) */
static void lesson_page_paras(const tui_flight *f, tui_paras *ps) {
  const ml_lesson *l = &f->ss.lesson;
  para_add(ps, TUI_R_VALUE | TUI_BOLD, "%s", l->task);
  para_add(ps, 0, "%s", "");
  for (int i = 0; i < l->n_hints; i++) para_add(ps, TUI_R_LABEL, "- %s", l->hint[i]);
  para_add(ps, 0, "%s", "");
  const char *unit = ml_lesson_measure_unit(l->measure);
  para_add(ps, TUI_R_TITLE, "Pass: %s %s %g%s%s%s.", ml_lesson_measure_words(l->measure),
           l->at_least ? "at least" : "at most", l->threshold, unit[0] ? " " : "", unit,
           l->to_s > 0 ? " in the window" : "");
  /* what is judged: the window, and the out-of-data rule inside it */
  char to[32] = "the end";
  if (l->to_s > 0) snprintf(to, sizeof to, "%g s", l->to_s);
  const ml_model *m = f->ss.model;
  para_add(ps, TUI_R_UNIT,
           "Measured from %g s to %s; more than %g s of it well outside the aerodynamic data "
           "(alpha past %.0f deg: a stall; or a slip past %.0f deg) voids the flight.",
           l->from_s, to, ML_LESSON_OUTSIDE_S,
           ml_aero_alpha_max(&m->ac.aero) + ML_WELL_OUTSIDE_MARGIN_DEG,
           ml_aero_beta_max(&m->ac.aero) + ML_WELL_OUTSIDE_MARGIN_DEG);
  /* where the flight starts, in the pilot's reference speeds */
  double h0 = m->init.h_m, VS = ml_stall_speed(m, h0), Vms = NAN;
  double sink = ml_min_sink(m, h0, &Vms);
  if (isfinite(VS) && isfinite(sink))
    para_add(ps, TUI_R_UNIT,
             "Start: trimmed at %.1f m/s, %.1f times the stall speed (%.1f m/s); minimum sink "
             "%.2f m/s at %.1f m/s.",
             f->ss.d0.V, f->ss.d0.V / VS, VS, sink, Vms);
}

/* The lesson's task before the flight: as wide as the screen allows up to 96 columns. */
static void draw_lesson_intro(const tui_flight *f, tui_screen *sc) {
  char title[128];
  snprintf(title, sizeof title, "LESSON %d: %s", f->ss.lesson.order, f->ss.lesson.title);
  tui_paras ps = {0};
  lesson_page_paras(f, &ps);
  paras_box(sc, 96, title, &ps, TUI_R_TITLE, "Any key flies; h then the arrows shows this again.");
}

/* The coach: the lesson and the cues in plain words (tall terminals). The lesson's title
 * goes inside when the frame cannot hold it; its measure comes first (what the flight is
 * judged on), the task where it fits whole (else where to read it); each text whole or not
 * at all. */
static void draw_coach(const tui_view *v, tui_screen *sc, tui_rect r) {
  const tui_flight *f = v->f;
  const ml_lesson *l = &f->ss.lesson;
  char title[128] = "COACH";
  if (l->present) snprintf(title, sizeof title, "LESSON %d: %s", l->order, l->title);
  int inside = l->present && (int)strlen(title) > r.w - 4;
  if (inside) snprintf(title, sizeof title, "LESSON %d", l->order);
  tui_screen_box(sc, r.x, r.y, r.w, r.h, title);
  char adv[6][96];
  int n = tui_coach_advice(f, &v->coach, adv, 6);
  int x = r.x + 1, w = r.w - 2, y = r.y + 1, end = r.y + r.h - 1;
  if (l->present) {
    if (inside) y += wrap_text(sc, x, y, w, end - y, TUI_R_TITLE | TUI_BOLD, l->title);
    char b[160];
    lesson_line(f, b, sizeof b, 1);
    y += wrap_text(sc, x, y, w, end - y, TUI_R_TITLE | TUI_BOLD, b);
    if (y < end) y++;
    int rows = wrap_text(sc, x, y, w, end - y, TUI_R_VALUE, l->task);
    if (!rows) rows = wrap_text(sc, x, y, w, end - y, TUI_R_UNIT, "The task: h, then the arrows.");
    y += rows;
    if (y < end) y++;
  }
  for (int i = 0; i < n && y < end; i++) {
    y += wrap_text(sc, x, y, w, end - y, TUI_R_LABEL, adv[i]);
    if (y < end && i + 1 < n) y++; /* a blank line between */
  }
}

/* ------------------------------------------------------------------ map and side view */

static double updraft_at(const ml_model *m, double x, double y, double h) {
  double r[3] = {x, y, -h}, w[3], g[3][3];
  ml_wind_at(m, r, w, g);
  return -w[2];
}

static char heading_char(double psi_deg) {
  static const char k[8] = {'^', '/', '>', '\\', 'v', '/', '<', '\\'};
  int i = ((int)lround(psi_deg / 45.0) % 8 + 8) % 8;
  return k[i];
}

typedef struct map_frame {
  double x0, y0;   /* NED at the centre cell */
  double mpr, mpc; /* metres per row (north) and per column (east) */
  int cx, cy;      /* centre cell, inner coordinates */
} map_frame;

static int map_cell(const map_frame *mf, double x, double y, int *i, int *j) {
  *j = mf->cy - iround((x - mf->x0) / mf->mpr);
  *i = mf->cx + iround((y - mf->y0) / mf->mpc);
  return 1;
}

static void draw_map_track(const ml_track *tr, const map_frame *mf, tui_screen *sc, tui_rect in,
                           char ch, uint8_t attr) {
  for (int k = 0; k < tr->n; k++) {
    int i, j;
    map_cell(mf, tr->x[k], tr->y[k], &i, &j);
    if (i >= 0 && j >= 0 && i < in.w && j < in.h) tui_screen_put(sc, in.x + i, in.y + j, ch, attr);
  }
}

/* The map frame of a map of inner size in at mpr metres a row, centred ahead of the
 * aircraft at (x, y) heading psi (rad): the aircraft sits back from the centre, against its
 * heading; the centre is snapped to the grid, so the field does not shimmer as it moves. */
static map_frame map_frame_at(tui_rect in, double mpr, double x, double y, double psi) {
  map_frame mf = {.mpr = mpr, .mpc = mpr / 2, .cx = in.w / 2, .cy = in.h / 2};
  double ax = x + 0.35 * cos(psi) * mf.cy * mf.mpr;
  double ay = y + 0.35 * sin(psi) * mf.cx * mf.mpc;
  mf.x0 = round(ax / mf.mpr) * mf.mpr;
  mf.y0 = round(ay / mf.mpc) * mf.mpc;
  return mf;
}

int tui_map_start_zoom(const tui_flight *f, int w, int h) {
  const ml_model *m = f->ss.model;
  /* the start: the initial state, whatever the flight has done since */
  ml_state s0;
  ml_error err;
  if (ml_state_init(m, &s0, &err) != ML_OK) return 1;
  double x0 = s0.x.r[0], y0 = s0.x.r[1], h0 = -s0.x.r[2];
  ml_derived d0;
  ml_derive(m, &s0, &d0);
  double u0 = updraft_at(m, x0, y0, h0);
  /* the nearest point where the updraft differs from the start's by 0.5 m/s: rings of
   * 10 m out to 1 km, 72 bearings a ring */
  double near = -1, bx = 0, by = 0;
  for (double rr = 10; rr <= 1000 && near < 0; rr += 10)
    for (int k = 0; k < 72; k++) {
      double b = k * (2 * M_PI / 72);
      double px = x0 + rr * cos(b), py = y0 + rr * sin(b);
      if (fabs(updraft_at(m, px, py, h0) - u0) >= 0.5) {
        near = rr;
        bx = cos(b);
        by = sin(b);
        break;
      }
    }
  if (near < 0) return 1;
  tui_rect in = {0, 0, w, h};
  for (int z = 1; z <= 3; z++) {
    map_frame mf = map_frame_at(in, 10.0 * ldexp(1.0, z), x0, y0, d0.psi);
    int i, j;
    map_cell(&mf, x0 + 1.5 * near * bx, y0 + 1.5 * near * by, &i, &j);
    if (i >= 0 && j >= 0 && i < w && j < h) return z;
  }
  return 3;
}

/* The zoom the map draws at: the start zoom of this flight and size, and the pilot's steps */
static int map_zoom(const tui_flight *f, tui_screen *sc, tui_rect in) {
  tui_map_cache *mc = &sc->map;
  if (mc->zoom_flight_no != f->flight_no || mc->zoom_model != (const void *)f->ss.model ||
      mc->zoom_w != in.w || mc->zoom_h != in.h) {
    mc->start_zoom = tui_map_start_zoom(f, in.w, in.h);
    mc->zoom_flight_no = f->flight_no;
    mc->zoom_model = f->ss.model;
    mc->zoom_w = in.w;
    mc->zoom_h = in.h;
  }
  int z = mc->start_zoom + f->map_zoom;
  return z < -1 ? -1 : z > 5 ? 5 : z;
}

static void draw_map(const tui_view *v, tui_screen *sc, tui_rect r) {
  const tui_flight *f = v->f;
  char title[80];
  tui_rect in = {r.x + 1, r.y + 1, r.w - 2, r.h - 2};
  double mpr = 10.0 * ldexp(1.0, map_zoom(f, sc, in));
  /* the title carries the scale and the position; narrow, in short */
  if (in.w >= 40)
    snprintf(title, sizeof title, "MAP  N up  %g m/row  x %.0f y %.0f m", mpr, f->ss.s.x.r[0],
             f->ss.s.x.r[1]);
  else
    snprintf(title, sizeof title, "MAP N up %gm/row x%.0f y%.0f", mpr, f->ss.s.x.r[0],
             f->ss.s.x.r[1]);
  tui_screen_box(sc, r.x, r.y, r.w, r.h, title);
  map_frame mf = map_frame_at(in, mpr, f->ss.s.x.r[0], f->ss.s.x.r[1], v->psi_deg / R2D);
  /* the updraft at the aircraft's altitude band (10 m), from the cache when it still fits */
  tui_map_cache *mc = &sc->map;
  double h_band = (floor(v->h / 10.0) + 0.5) * 10.0;
  if (!(mc->valid && mc->flight_no == f->flight_no && mc->model == (const void *)f->ss.model &&
        mc->w == in.w && mc->h == in.h && mc->x0 == mf.x0 && mc->y0 == mf.y0 && mc->mpr == mf.mpr &&
        mc->h_band == h_band)) {
    for (int j = 0; j < in.h; j++)
      for (int i = 0; i < in.w; i++) {
        double xn = mf.x0 + (mf.cy - j) * mf.mpr, ye = mf.y0 + (i - mf.cx) * mf.mpc;
        /* strongest updraft over three samples along north, where the bands vary */
        double u = 0;
        for (int k = -1; k <= 1; k++) {
          double uk = updraft_at(f->ss.model, xn + k * mf.mpr / 3, ye, h_band);
          if (fabs(uk) > fabs(u)) u = uk;
        }
        tui_cell c = {' ', TUI_R_NORMAL};
        if (u >= 3.0)
          c = (tui_cell){'#', TUI_R_LIFT3};
        else if (u >= 1.5)
          c = (tui_cell){'+', TUI_R_LIFT2};
        else if (u >= 0.5)
          c = (tui_cell){':', TUI_R_LIFT1};
        else if (u >= 0.1)
          c = (tui_cell){'.', TUI_R_LIFT1};
        else if (u <= -0.5)
          c = (tui_cell){'-', TUI_R_SINK1};
        mc->cell[j][i] = c;
      }
    mc->valid = 1;
    mc->flight_no = f->flight_no;
    mc->model = f->ss.model;
    mc->w = in.w;
    mc->h = in.h;
    mc->x0 = mf.x0;
    mc->y0 = mf.y0;
    mc->mpr = mf.mpr;
    mc->h_band = h_band;
  }
  for (int j = 0; j < in.h; j++)
    for (int i = 0; i < in.w; i++)
      tui_screen_put(sc, in.x + i, in.y + j, mc->cell[j][i].ch, mc->cell[j][i].attr);
  if (f->ghost_visible && ml_session_ghost_flies(&f->ss)) {
    draw_map_track(&f->ss.ghost.track, &mf, sc, in, 'o', TUI_R_GHOST);
    int i, j;
    map_cell(&mf, f->ss.ghost.s.x.r[0], f->ss.ghost.s.x.r[1], &i, &j);
    if (i >= 0 && j >= 0 && i < in.w && j < in.h)
      tui_screen_put(sc, in.x + i, in.y + j, 'G', TUI_R_GHOST | TUI_BOLD);
  }
  draw_map_track(&f->ss.track, &mf, sc, in, '*', TUI_R_TRACK);
  int i, j;
  map_cell(&mf, f->ss.s.x.r[0], f->ss.s.x.r[1], &i, &j);
  if (i >= 0 && j >= 0 && i < in.w && j < in.h)
    tui_screen_put(sc, in.x + i, in.y + j, heading_char(v->psi_deg), TUI_R_AIRCRAFT | TUI_BOLD);
  /* the legend of the shading, in the bottom edge */
  const char *legend = in.w >= 50   ? " updraft m/s: # >3  + >1.5  : >0.5  . >0.1  - sink "
                       : in.w >= 36 ? " updraft m/s # 3 + 1.5 : .5 . .1 - sink "
                                    : "#3 +1.5 :.5 .1 -sink m/s";
  int ln = (int)strlen(legend);
  tui_screen_text(sc, r.x + 1 + (in.w > ln ? (in.w - ln) / 2 : 0), r.y + r.h - 1, in.w, TUI_R_UNIT,
                  legend);
}

static void draw_side(const tui_view *v, tui_screen *sc, tui_rect r) {
  const tui_flight *f = v->f;
  tui_screen_box(sc, r.x, r.y, r.w, r.h, "SIDE VIEW  altitude");
  tui_rect in = {r.x + 1, r.y + 1, r.w - 2, r.h - 2};
  const ml_track *tr = &f->ss.track;
  const ml_track *gt =
      (f->ghost_visible && ml_session_ghost_flies(&f->ss)) ? &f->ss.ghost.track : NULL;
  double hmin = v->h, hmax = v->h, smax = fmax(tr->dist, 200.0);
  for (int k = 0; k < tr->n; k++) hmin = fmin(hmin, tr->h[k]), hmax = fmax(hmax, tr->h[k]);
  if (gt) {
    for (int k = 0; k < gt->n; k++) hmin = fmin(hmin, gt->h[k]), hmax = fmax(hmax, gt->h[k]);
    smax = fmax(smax, gt->dist);
  }
  if (hmax - hmin < 10) {
    double mid = 0.5 * (hmax + hmin);
    hmin = mid - 5;
    hmax = mid + 5;
  }
  int lw = 5; /* altitude labels on the left */
  int pw = in.w - lw;
  for (int pass = 0; pass < 2; pass++) {
    const ml_track *t = pass == 0 ? gt : tr;
    if (!t) continue;
    /* a line through the samples, so the track stays solid however far apart they lie */
    int pi = 0, pj = 0;
    for (int k = 0; k < t->n; k++) {
      int i = iround(t->s[k] / smax * (pw - 1));
      int j = iround((hmax - t->h[k]) / (hmax - hmin) * (in.h - 1));
      int steps = k == 0 ? 0 : abs(i - pi) > abs(j - pj) ? abs(i - pi) : abs(j - pj);
      for (int q = 0; q <= steps; q++) {
        int ii = steps ? pi + iround((double)(i - pi) * q / steps) : i;
        int jj = steps ? pj + iround((double)(j - pj) * q / steps) : j;
        if (ii >= 0 && ii < pw && jj >= 0 && jj < in.h)
          tui_screen_put(sc, in.x + lw + ii, in.y + jj, pass == 0 ? 'o' : '*',
                         pass == 0 ? TUI_R_GHOST : TUI_R_TRACK);
      }
      pi = i;
      pj = j;
    }
  }
  int i = iround(tr->dist / smax * (pw - 1));
  int j = iround((hmax - v->h) / (hmax - hmin) * (in.h - 1));
  tui_screen_put(sc, in.x + lw + i, in.y + j, '>', TUI_R_AIRCRAFT | TUI_BOLD);
  tui_screen_printf(sc, in.x, in.y, lw, TUI_R_UNIT, "%4.0f", hmax);
  tui_screen_printf(sc, in.x, in.y + in.h - 1, lw, TUI_R_UNIT, "%4.0f", hmin);
  char flown[32];
  int nf = snprintf(flown, sizeof flown, " %.0f m flown ", tr->dist);
  tui_screen_text(sc, r.x + r.w - 1 - nf, r.y + r.h - 1, nf, TUI_R_UNIT, flown);
}

/* ------------------------------------------------------------------ status and warnings */

static void draw_status(const tui_view *v, tui_screen *sc, tui_rect r) {
  const tui_flight *f = v->f;
  tui_screen_fill(sc, r.x, r.y, r.w, 1, ' ', TUI_R_HILITE);
  char scale[16];
  double ts = tui_flight_time_scale(f);
  if (ts >= 1)
    snprintf(scale, sizeof scale, "x%g", ts);
  else
    snprintf(scale, sizeof scale, "x1/%g", 1 / ts);
  char buf[256];
  int n = snprintf(buf, sizeof buf, " microlift  %s  t %6.*f / %.0f s  %s", f->ss.model->name,
                   f->paused ? 3 : 1, f->ss.s.t, f->ss.model->duration_s, scale);
  if (f->paused) n += snprintf(buf + n, sizeof buf - (size_t)n, "  PAUSED");
  if (f->stick.assist) /* the rudder assist: flying the rudder, or left to the feet */
    n += snprintf(buf + n, sizeof buf - (size_t)n, "  %s",
                  f->stick.pedal != 0.0 ? "assist:feet" : "ASSIST");
  if (f->audio) /* the audio vario: what it follows, or off */
    n += snprintf(buf + n, sizeof buf - (size_t)n, "  audio %s",
                  f->audio_muted ? "off" : mla_source_name(f->audio_source));
  /* the apparent-mass model in use, where the line has room for it */
  const char *amm = ml_apparent_mass_model_name(f->ss.model->ac.apparent_mass_model);
  int no_damping = !f->ss.model->ac.damping; /* the budget does not close: said where the eye is */
  int room = r.w - n - 16 - (f->recording ? 7 : 0) - (no_damping ? 14 : 0);
  if (room >= (int)strlen(amm) + 5)
    snprintf(buf + n, sizeof buf - (size_t)n, "  M:%s", amm);
  else if (room >= 9) /* "M:trans", "M:paper", "M:kirch" */
    snprintf(buf + n, sizeof buf - (size_t)n, "  M:%.5s", amm);
  tui_screen_text(sc, r.x, r.y, r.w, TUI_R_HILITE | TUI_BOLD, buf);
  int x = (int)strlen(buf);
  if (no_damping) {
    tui_screen_text(sc, x + 2, r.y, r.w - x - 2, TUI_R_ALERT | TUI_BOLD, " NO DAMPING ");
    x += 14;
  }
  if (f->recording) tui_screen_text(sc, x + 2, r.y, r.w - x - 2, TUI_R_ALERT | TUI_BOLD, " REC ");
  const char *right = "h help  q quit ";
  tui_screen_text(sc, r.x + r.w - (int)strlen(right), r.y, -1, TUI_R_HILITE, right);
}

static void draw_warnings(const tui_view *v, tui_screen *sc, tui_rect r) {
  int x = r.x;
  char buf[64];
  static const char *const names[3] = {"ELEVATOR", "AILERON", "RUDDER"};
  if (v->warn_table)
    x += 1 + tui_screen_text(sc, x, r.y, r.w - x, TUI_R_ALERT | TUI_BOLD, "!OUTSIDE AERO DATA");
  for (int i = 0; i < 3; i++)
    if (v->warn_limit[i]) {
      snprintf(buf, sizeof buf, "!%s AT LIMIT", names[i]);
      x += 1 + tui_screen_text(sc, x, r.y, r.x + r.w - x, TUI_R_WARN | TUI_BOLD, buf);
    }
  if (v->warn_speed) {
    snprintf(buf, sizeof buf, "!OVERSPEED %.0f km/h", v->V * 3.6);
    x += 1 + tui_screen_text(sc, x, r.y, r.x + r.w - x, TUI_R_ALERT | TUI_BOLD, buf);
  }
  if (v->warn_bank) {
    snprintf(buf, sizeof buf, "!BANK %.0f", fabs(v->phi_deg));
    x += 1 + tui_screen_text(sc, x, r.y, r.x + r.w - x, TUI_R_WARN | TUI_BOLD, buf);
  }
  if (v->warn_ground) {
    if (v->ground_s >= 0)
      snprintf(buf, sizeof buf, "!GROUND %.0f m, %.0f s", v->h, v->ground_s);
    else
      snprintf(buf, sizeof buf, "!GROUND %.0f m", v->h);
    x += 1 + tui_screen_text(sc, x, r.y, r.x + r.w - x, TUI_R_ALERT | TUI_BOLD, buf);
  }
  const tui_flight *f = v->f;
  if (f->message[0] && f->ss.s.t - f->message_t <= 4.0 && f->ss.s.t >= f->message_t)
    tui_screen_text(sc, x + 1, r.y, r.x + r.w - x - 1, TUI_R_TITLE, f->message);
}

static void draw_hints(const tui_view *v, tui_screen *sc, tui_rect r) {
  (void)v;
  tui_screen_text(sc, r.x, r.y, r.w, TUI_R_UNIT,
                  " arrows stick  z/x pedals  c centre  t trim  Space pause  +/- time  r restart");
}

/* ------------------------------------------------------------------ the instruments */

enum {
  I_STATUS,
  I_ATTITUDE,
  I_HEADING,
  I_SLIP,
  I_NUMBERS,
  I_MICROLIFT,
  I_CONTROLS,
  I_SCORE,
  I_COACH,
  I_MAP,
  I_SIDE,
  I_WARN,
  I_HINTS,
  I_COUNT
};

static const tui_instrument k_instruments[I_COUNT] = {
    [I_STATUS] = {"status", NULL, draw_status},
    [I_ATTITUDE] = {"attitude", upd_flight, draw_attitude},
    [I_HEADING] = {"heading", NULL, draw_heading},
    [I_SLIP] = {"slip and turn", NULL, draw_slip_turn},
    [I_NUMBERS] = {"flight numbers", NULL, draw_numbers},
    [I_MICROLIFT] = {"microlift", upd_microlift, draw_microlift},
    [I_CONTROLS] = {"controls", upd_controls, draw_controls},
    [I_SCORE] = {"score", upd_score, draw_score},
    [I_COACH] = {"coach", NULL, draw_coach},
    [I_MAP] = {"map", NULL, draw_map},
    [I_SIDE] = {"side view", NULL, draw_side},
    [I_WARN] = {"warnings", upd_warnings, draw_warnings},
    [I_HINTS] = {"hints", NULL, draw_hints},
};

/* Where each instrument goes: fixed-width side columns, the map takes what is left. Taller
 * terminals grow the attitude indicator, the microlift and controls panels (their long
 * forms, from 30 lines) and, from 34 lines, add the coach panel under the score. */
static void layout(int w, int h, tui_rect rect[I_COUNT]) {
  /* the side columns widen by a quarter of the columns beyond 120, to 40 */
  int grow = w > 120 ? (w - 120) / 4 : 0;
  int aw = 27 + (grow > 13 ? 13 : grow), cw = aw, bw = w - aw - cw;
  /* status line on top; at 24 lines the warnings take the last line, taller screens have
   * a line of key hints below the warnings */
  int bottom = h == TUI_MIN_H ? h - 2 : h - 3; /* last row of the panels */
  int side_h = h >= 34 ? 10 : 7;
  int ah = bottom - 12; /* the attitude box takes what the readouts below it leave */
  rect[I_STATUS] = (tui_rect){0, 0, w, 1};
  rect[I_ATTITUDE] = (tui_rect){0, 1, aw, ah};
  rect[I_HEADING] = (tui_rect){1, 1 + ah, aw - 2, 2};
  rect[I_SLIP] = (tui_rect){1, 3 + ah, aw - 2, 2};
  rect[I_NUMBERS] = (tui_rect){1, 5 + ah, aw - 2, 8};
  /* the right column: microlift, controls, score, coach; at 24 lines the short forms (no G,
   * the trim in the controls' title), from 30 lines the tall ones */
  int tall = bottom >= 28;
  int mh = tall ? 14 : 12, ch = tall ? 7 : 5;
  int sh = bottom >= 33 ? 5 : bottom - mh - ch; /* score: 3 lines, or what is left */
  rect[I_MICROLIFT] = (tui_rect){w - cw, 1, cw, mh};
  rect[I_CONTROLS] = (tui_rect){w - cw, 1 + mh, cw, ch};
  rect[I_SCORE] = (tui_rect){w - cw, 1 + mh + ch, cw, sh};
  int coach_y = 1 + mh + ch + sh;
  rect[I_COACH] =
      (tui_rect){w - cw, coach_y, cw, bottom - coach_y + 1 >= 4 ? bottom - coach_y + 1 : 0};
  rect[I_MAP] = (tui_rect){aw, 1, bw, bottom - side_h};
  rect[I_SIDE] = (tui_rect){aw, bottom - side_h + 1, bw, side_h};
  rect[I_WARN] = (tui_rect){1, h == TUI_MIN_H ? h - 1 : h - 2, w - 1, 1};
  rect[I_HINTS] = (tui_rect){0, h - 1, w, 1};
}

void tui_controls_box(int w, int h, int *x, int *y, int *bw, int *bh) {
  tui_rect rect[I_COUNT];
  layout(w, h, rect);
  *x = rect[I_CONTROLS].x;
  *y = rect[I_CONTROLS].y;
  *bw = rect[I_CONTROLS].w;
  *bh = rect[I_CONTROLS].h;
}

/* ------------------------------------------------------------------ overlays */

/* The symbols of the microlift and score panels, one line each: what it is, which way is
 * good. The help's second page; the README's glossary says the same at more length. */
static const char *const k_glossary[] = {
    "updraft  vertical air speed at the c.g., m/s: + rising (good), - sink.",
    "dU/dxy   how fast the updraft grows to the north (x), east (y), 1/s.",
    "G        the gradient the wing feels: dU/dxy lagged as it passes.",
    "grad     where the updraft grows, from the nose: R 40 = 40 deg right.",
    "cross    track across the lines of equal updraft, deg: 90 is best.",
    "F_m      microlift force (the air's apparent mass), N and % weight.",
    "C_Lm     microlift as a lift coefficient: + is good; * its 2 s peak.",
    "ML vario microlift's share of the climb, m/s, its 2 s peak: + good.",
    "beta*    the sideslip that gives most microlift (Eq. 22), to 15 deg.",
    "slip     beta, + air from the right; the ball rolls to the pedal: z, x.",
    "ML gain  energy height from microlift so far, m: the technique's part.",
    "air work energy height the moving air gave (mostly the updraft), m.",
    "drag     energy height lost to drag so far, m (always negative).",
    "flow     energy height exchanged with the flow's apparent mass, m.",
    "artefact the paper model's work no moment balances: not scored, m.",
    "score    h_t gained against the best still-air glide so far, m.",
    "h_t      energy height: altitude + V^2/2g (+ rotation), m; TE: its rate.",
};

static void draw_help(const tui_flight *f, tui_screen *sc) {
  tui_modes_text modes; /* the keys' page: the glider's modes at the scenario's speed, as far
                         * as room allows */
  tui_modes_help_text(f->ss.model, f->ss.scenario, f->help == 1 ? sc->h - 21 : 0, &modes);
  int w = 78, h = modes.n_lines ? 19 + modes.n_lines : 20;
  int x = (sc->w - w) / 2, y = (sc->h - h) / 2;
  if (y < 0) y = 0;
  int pages = f->ss.lesson.present ? 3 : 2;
  char title[128];
  if (f->help == 3)
    snprintf(title, sizeof title, "HELP 3/3: LESSON %d: %s", f->ss.lesson.order,
             f->ss.lesson.title);
  else
    snprintf(title, sizeof title,
             f->help == 2 ? "HELP 2/%d: the symbols  (h or Esc closes)"
                          : "HELP 1/%d: keys  (h or Esc closes; time is held)",
             pages);
  if (f->help == 3) { /* the lesson's page, in a box sized to it */
    tui_paras ps = {0};
    lesson_page_paras(f, &ps);
    paras_box(sc, 96, title, &ps, TUI_R_UNIT, "arrows: the keys, the symbols.");
    return;
  }
  tui_screen_fill(sc, x, y, w, h, ' ', TUI_R_NORMAL);
  tui_screen_box(sc, x, y, w, h, title);
  if (f->help == 2) {
    int n = (int)(sizeof k_glossary / sizeof k_glossary[0]);
    for (int i = 0; i < n && i < h - 3; i++) {
      const char *g = k_glossary[i]; /* the symbol in the first 9 characters */
      tui_screen_printf(sc, x + 2, y + 1 + i, 9, TUI_R_VALUE | TUI_BOLD, "%.9s", g);
      tui_screen_text(sc, x + 11, y + 1 + i, w - 13, TUI_R_LABEL, g + 9);
    }
    tui_screen_text(sc, x + 2, y + h - 2, w - 4, TUI_R_UNIT,
                    pages == 3 ? "arrows: the lesson, the keys." : "arrows: back to the keys.");
    return;
  }
  const tui_keybinding *km = tui_keymap();
  /* one line per action, keys that share it together */
  int row = 0;
  for (int i = 0; km[i].key; i++) {
    int first = 1;
    for (int k = 0; k < i; k++)
      if (km[k].action == km[i].action) first = 0;
    if (!first) continue;
    char keys[32] = "";
    for (int k = i; km[k].key; k++)
      if (km[k].action == km[i].action) {
        if (keys[0]) strncat(keys, " ", sizeof keys - strlen(keys) - 1);
        strncat(keys, km[k].key, sizeof keys - strlen(keys) - 1);
      }
    int col = row % 2, line = row / 2;
    int cx = x + 2 + col * 38, cy = y + 1 + line;
    tui_screen_text(sc, cx, cy, 7, TUI_R_VALUE | TUI_BOLD, keys);
    tui_screen_text(sc, cx + 8, cy, 29, TUI_R_LABEL, km[i].help);
    row++;
  }
  /* the notes below the keys, after a blank line where that still leaves a blank line
   * between them and the glider's modes (row 18) */
  int ly = y + 1 + (row + 1) / 2;
  if (ly + 3 < y + 17) ly++;
  static const char *const notes[] = {
      "A press moves the stick a step (elevator 0.5, aileron 2, rudder 2.5 deg);",
      "it stays (--stick spring recentres). Mouse: drag CONTROLS. Arrows: pages.",
  };
  for (int i = 0; i < 2 && ly + i < y + h - 1; i++)
    tui_screen_text(sc, x + 2, ly + i, w - 4, TUI_R_UNIT, notes[i]);
  tui_modes_help_draw(sc, &modes, x + 2, y + 18);
}

/* The chooser: the built-in scenarios, and the selected one's description line whole below
 * them (the box as tall as it needs). */
static void draw_chooser(const tui_flight *f, tui_screen *sc) {
  const char *const *names = ml_builtin_scenario_names();
  int n = 0;
  while (names[n]) n++;
  /* the description line of the selected scenario's text (no parse: a frame is cheap) */
  char desc[PARA_LEN] = "";
  ml_file_text file; /* a built-in name: no allocation */
  const char *text =
      ml_file_read(&file, ML_FILE_SCENARIO, names[f->chooser_sel], NULL, NULL) == ML_OK ? file.text
                                                                                        : NULL;
  const char *d = text ? strstr(text, "\ndescription") : NULL;
  if (d) d = strchr(d, '=');
  if (d) {
    d += strspn(d + 1, " ") + 1;
    snprintf(desc, sizeof desc, "%.*s", (int)strcspn(d, "\n"), d);
  }
  int w = 66, h = n + 3 + wrap_rows(desc, w - 4);
  if (h > sc->h) h = sc->h;
  int x = (sc->w - w) / 2, y = (sc->h - h) / 2;
  tui_screen_fill(sc, x, y, w, h, ' ', TUI_R_NORMAL);
  tui_screen_box(sc, x, y, w, h, "SCENARIOS  (Up/Down, Enter flies, Esc)");
  for (int i = 0; i < n; i++) {
    uint8_t a = i == f->chooser_sel ? TUI_R_HILITE | TUI_BOLD : TUI_R_VALUE;
    tui_screen_fill(sc, x + 2, y + 1 + i, w - 4, 1, ' ', i == f->chooser_sel ? TUI_R_HILITE : 0);
    tui_screen_printf(sc, x + 2, y + 1 + i, w - 4, a, "%s %s", i == f->chooser_sel ? ">" : " ",
                      names[i]);
  }
  wrap_text(sc, x + 2, y + n + 2, w - 4, h - n - 3, TUI_R_LABEL, desc);
}

/* The result box's flight figures: height, energy, its sources, the peaks. */
static void result_flight_paras(const tui_flight *f, const ml_score *sco, tui_paras *ps) {
  const ml_derived *d = &f->ss.d, *d0 = &f->ss.d0;
  para_add(ps, TUI_R_VALUE, "altitude     %7.1f -> %7.1f m   gained %+7.1f m", d0->h, d->h,
           d->h - d0->h);
  para_add(ps, TUI_R_VALUE, "energy h_t   %7.1f -> %7.1f m   gained %+7.1f m", d0->ht, d->ht,
           d->ht - d0->ht);
  para_add(ps, TUI_R_LABEL, "h_t from: air %+.1f  microlift %+.2f  flow %+.2f  drag %+.1f m",
           sco->air, sco->microlift, sco->flow, sco->drag);
  para_add(ps, TUI_R_LABEL, "max C_Lm %+.3f   max F_m %.0f N   distance %.0f m", f->ss.st.max_clm,
           f->ss.st.max_fm, f->ss.track.dist);
  para_add(ps, 0, "%s", "");
}

/* The lesson's verdict: value against the mark, where the mark comes from, what next. */
static void result_lesson_paras(const tui_flight *f, tui_paras *ps) {
  const ml_lesson *l = &f->ss.lesson;
  int pass = ml_session_verdict(&f->ss);
  char crit[160];
  lesson_line(f, crit, sizeof crit, 1);
  para_add(ps, (pass == 1 ? TUI_R_GOOD : TUI_R_BAD) | TUI_BOLD, "LESSON %s: %s",
           pass == 1 ? "PASSED" : "NOT PASSED", crit);
  if (pass != 1 && f->ss.lr.outside_s > ML_LESSON_OUTSIDE_S) /* why a value past the mark fails */
    para_add(ps, TUI_R_ALERT | TUI_BOLD,
             "VOID: %.1f s of the window well outside the aerodynamic data (more than %g s "
             "voids the flight), so its value does not count.",
             f->ss.lr.outside_s, ML_LESSON_OUTSIDE_S);
  if (f->ss.practice) /* a changed lesson's pass would prove nothing of the built-in one */
    para_add(ps, TUI_R_WARN | TUI_BOLD,
             "A practice flight (%s): kept as practice, never recorded as a pass.", f->ss.practice);
  para_add(ps, TUI_R_UNIT, "%s", l->reference);
  if (pass == 1) {
    const char *names[32];
    int n = ml_lesson_builtin(names, 32), k = 0;
    while (k < n && strcmp(names[k], f->ss.model->name) != 0) k++;
    if (k + 1 < n)
      para_add(ps, TUI_R_TITLE, "Next: o, then %s.", names[k + 1]);
    else
      para_add(ps, TUI_R_TITLE, "%s", "The last lesson: free practice in gust-practice.");
  } else if (f->ss.st.left_data) { /* a stall or a slip beyond the data spoils any technique */
    para_add(ps, TUI_R_TITLE,
             "You left the aerodynamic data (a stall, or a slip beyond %.0f deg): gentler "
             "inputs, watch alpha and beta, and fly again (r).",
             ml_aero_beta_max(&f->ss.model->ac.aero));
  } else {
    para_add(ps, TUI_R_TITLE, "%s",
             l->next[0] ? l->next : "Read the task again (h, arrows) and fly again (r).");
  }
  para_add(ps, 0, "%s", "");
}

/* The score against the best still-air glide, what it leaves out, the ghost. */
static void result_score_paras(const tui_flight *f, const ml_score *sco, tui_paras *ps) {
  const ml_derived *d = &f->ss.d, *d0 = &f->ss.d0;
  double Vms = NAN, sink0 = ml_min_sink(f->ss.model, fmin(d0->h, d->h), &Vms);
  if (isfinite(sco->score)) {
    para_add(ps, sign_role(sco->score, 0.05) | TUI_BOLD,
             "SCORE %+.1f m: h_t gained against the best still-air glide", sco->score);
    para_add(ps, TUI_R_UNIT, "(best glide: minimum sink %.2f m/s at %.1f m/s, %.1f m in %.0f s)",
             sink0, Vms, sink0 * f->ss.s.t, f->ss.s.t);
  }
  if (f->ss.model->ac.apparent_mass_model == ML_AMM_PAPER)
    para_add(ps, TUI_R_UNIT, "model artefact %+.1f m h_t (the paper's omega x M v_r): not scored",
             sco->artefact);
  if (sco->outside > 0.05)
    para_add(ps, TUI_R_ALERT | TUI_BOLD,
             "%+.1f m of h_t gained outside the aerodynamic data: not trustworthy", sco->outside);
  if (!f->ss.model->ac.damping)
    para_add(ps, TUI_R_ALERT | TUI_BOLD, "%s",
             "rotary damping off: the table's moments do work, h_t is not conserved");
  const ml_ghost *g = &f->ss.ghost;
  if (g->loaded && strcmp(g->scenario, f->ss.model->name) == 0) {
    double ght = g->d.ht - g->ht0;
    para_add(ps, TUI_R_GHOST, "ghost (control law): gained %+.1f m h_t, %+.1f m alt", ght,
             g->d.h - g->h0);
    para_add(ps, sign_role(d->ht - d0->ht - ght, 0.05) | TUI_BOLD,
             "you against the ghost: %+.1f m of h_t", d->ht - d0->ht - ght);
  } else {
    para_add(ps, TUI_R_UNIT, "%s", "(fly --ghost FILE to compare with an optimal manoeuvre)");
  }
}

/* The result box: every line word-wrapped, the box as tall as its text. */
static void draw_result(const tui_flight *f, tui_screen *sc) {
  const char *why = f->ss.ended == ML_END_GROUND      ? "GROUND CONTACT"
                    : f->ss.ended == ML_END_NONFINITE ? "SIMULATION DIVERGED"
                    : f->ss.ended == ML_END_OVERSPEED ? "AIRFRAME OVERSPEED"
                    : f->ss.ended == ML_END_OUTSIDE   ? "TOO LONG OUTSIDE THE DATA"
                                                      : "END OF SCENARIO";
  char title[64];
  snprintf(title, sizeof title, "FLIGHT OVER: %s at t = %.1f s", why, f->ss.s.t);
  /* the score counts physical sources only, against the best still-air glide over the same
   * time */
  ml_score sco;
  ml_session_score(&f->ss, &sco);
  tui_paras ps = {0};
  result_flight_paras(f, &sco, &ps);
  if (f->ss.lesson.present) result_lesson_paras(f, &ps);
  result_score_paras(f, &sco, &ps);
  paras_box(sc, 84, title, &ps, TUI_R_TITLE, "r fly again   o other scenario   q quit");
}

static void draw_too_small(tui_screen *sc, int w, int h) {
  char buf[96];
  snprintf(buf, sizeof buf, "Terminal too small: %dx%d.", w, h);
  int y = sc->h / 2 - 1;
  tui_screen_text(sc, 1, y, sc->w - 2, TUI_R_ALERT | TUI_BOLD, buf);
  snprintf(buf, sizeof buf, "microlift needs %dx%d; enlarge it.", TUI_MIN_W, TUI_MIN_H);
  tui_screen_text(sc, 1, y + 1, sc->w - 2, TUI_R_VALUE, buf);
  tui_screen_text(sc, 1, y + 2, sc->w - 2, TUI_R_UNIT, "q quits");
}

void tui_draw(const tui_flight *f, tui_screen *sc, int w, int h) {
  tui_screen_clear(sc, w, h);
  if (w < TUI_MIN_W || h < TUI_MIN_H) {
    draw_too_small(sc, w, h);
    return;
  }
  tui_view v = {.f = f, .d = &f->ss.d};
  for (int i = 0; i < I_COUNT; i++)
    if (k_instruments[i].update) k_instruments[i].update(&v, f);
  tui_rect rect[I_COUNT];
  layout(sc->w, sc->h, rect);
  /* the out-the-window view (hud.c) in place of the map and side view, or full screen */
  int view = f->ss.ended || f->chooser || f->help || f->lesson_intro ? TUI_VIEW_OFF : f->view;
  sc->view_w = sc->view_h = 0;
  for (int i = 0; i < I_COUNT && view != TUI_VIEW_FULL; i++) {
    if (i == I_HINTS && sc->h == TUI_MIN_H) continue; /* 24 lines: warnings take the last */
    if (rect[i].w <= 0 || rect[i].h <= 0) continue;   /* not in this layout */
    if (view == TUI_VIEW_PANEL && (i == I_MAP || i == I_SIDE)) continue;
    k_instruments[i].draw(&v, sc, rect[i]);
  }
  if (view == TUI_VIEW_FULL) k_instruments[I_STATUS].draw(&v, sc, rect[I_STATUS]);
  if (view != TUI_VIEW_OFF)
    tui_view_layout(f, sc, rect[I_MAP].x, rect[I_MAP].y, rect[I_MAP].w,
                    rect[I_SIDE].y + rect[I_SIDE].h - rect[I_MAP].y);
  if (f->ss.ended) draw_result(f, sc);
  if (f->chooser) draw_chooser(f, sc);
  if (f->lesson_intro && !f->help && !f->chooser) draw_lesson_intro(f, sc);
  if (f->help) draw_help(f, sc);
}
