/* test_view.c: the out-the-window view's cells (view.c: the scene through OSMesa and
 * libchafa), without a terminal. Truecolor cells, so each colour is the RGB drawn. */
#include "mlrender.h"
#include "tui_test.h"

static int is_sky(int32_t rgb) {
  int r = (rgb >> 16) & 255, b = rgb & 255;
  return b > r + 25 && b > 120;
}
/* the field: grey-green, or orange / blue where the air rises / sinks, darker than the sky */
static int is_ground(int32_t rgb) {
  int r = (rgb >> 16) & 255, g = (rgb >> 8) & 255, b = rgb & 255;
  return (b <= r + 10 || b <= g) && r + g + b < 600;
}
static int32_t cell_rgb(const tui_otw_cell *c) { return c->bg; } /* spaces only: bg is all */

/* the first row from the top, in column x, where the ground begins (rows if none) */
static int horizon_row(const tui_otw_cell *cells, int cols, int rows, int x) {
  for (int y = 0; y < rows; y++)
    if (is_ground(cell_rgb(&cells[y * cols + x]))) return y;
  return rows;
}

/* the flight gust-practice at its start, at bank phi_deg (level wings: 0), cockpit camera */
static int view_of(tui_flight *f, tui_otw *o, double phi_deg, int cols, int rows) {
  ml_error err;
  double r[3] = {f->ss.s.x.r[0], f->ss.s.x.r[1], f->ss.s.x.r[2]}, w[3] = {0, 0, 0};
  ml_state_set(f->ss.model, &f->ss.s, r, f->ss.d0.V, f->ss.d0.alpha, 0, phi_deg * M_PI / 180,
               f->ss.d0.theta, f->ss.d0.psi, w);
  ml_derive(f->ss.model, &f->ss.s, &f->ss.d);
  f->ss.s.t += 0.5; /* a new moment: the view draws again */
  if (tui_otw_render(o, f, cols, rows, 0, 0, &err) != ML_OK) {
    fprintf(stderr, "view: %s\n", err.msg);
    return -1;
  }
  return 0;
}

/* gust-practice at its start with the view full screen from camera (0 cockpit, 1 chase),
 * and (o not NULL) a truecolor symbols view of it, block symbols if utf8; NULL after a
 * message */
static tui_flight *view_flight(int camera, int utf8, tui_otw **o) {
  tui_flight *f = open_flight("gust-practice", 0);
  if (!f) return NULL;
  f->view = TUI_VIEW_FULL;
  f->view_camera = camera;
  if (o && !(*o = tui_otw_new(1 << 24, utf8, TUI_OUT_SYMBOLS))) {
    close_flight(f);
    return NULL;
  }
  return f;
}

/* If this fails, the cockpit view does not show the world the glider is in: in level flight
 * the sky must fill the top of the view and the ground its bottom, with the horizon level;
 * banked right the horizon must tilt (the ground higher on the right, as the right wing goes
 * down), banked left the other way, by about tan(bank) of the width. */
TEST(cockpit_view_sky_above_ground_and_bank_tilts_horizon) {
  tui_otw *o = NULL;
  tui_flight *f = view_flight(0, 0, &o);
  ENSURE(f && tui_otw_output(o) == TUI_OUT_SYMBOLS);
  const int cols = 80, rows = 30;
  ENSURE(view_of(f, o, 0, cols, rows) == 0);
  const tui_otw_cell *c = tui_otw_cells(o);
  ENSURE(c);
  int sky = 0, ground = 0;
  for (int x = 0; x < cols; x++) {
    sky += is_sky(cell_rgb(&c[x])) + is_sky(cell_rgb(&c[cols + x]));
    ground += is_ground(cell_rgb(&c[(rows - 1) * cols + x])) +
              is_ground(cell_rgb(&c[(rows - 2) * cols + x]));
  }
  int hl = horizon_row(c, cols, rows, 5), hr = horizon_row(c, cols, rows, cols - 6);
  fprintf(stderr, "level: %d/%d sky cells on top, %d/%d ground at the bottom, horizon rows %d %d\n",
          sky, 2 * cols, ground, 2 * cols, hl, hr);
  ENSURE(sky == 2 * cols);
  ENSURE(ground == 2 * cols);
  ENSURE(hl > 2 && hl < rows - 2);
  ENSURE(abs(hl - hr) <= 1);
  /* banked 20 deg right, then left */
  ENSURE(view_of(f, o, 20, cols, rows) == 0);
  c = tui_otw_cells(o);
  int rl = horizon_row(c, cols, rows, 5), rr = horizon_row(c, cols, rows, cols - 6);
  ENSURE(view_of(f, o, -20, cols, rows) == 0);
  c = tui_otw_cells(o);
  int ll = horizon_row(c, cols, rows, 5), lr = horizon_row(c, cols, rows, cols - 6);
  fprintf(stderr, "bank right: horizon rows %d (left) %d (right); left: %d %d\n", rl, rr, ll, lr);
  /* 70 columns between the samples are 35 cell heights: tan 20 deg of that is 13 rows */
  ENSURE(rl - rr >= 8 && rl - rr <= 18);
  ENSURE(lr - ll >= 8 && lr - ll <= 18);
  tui_otw_free(o);
  close_flight(f);
}

/* If this fails, the view does not say what it needs: without OSMesa the render fails with a
 * message naming the package, short enough for the status line. */
TEST(view_without_osmesa_says_what_to_install) {
  tui_flight *f = open_flight("gust-practice", 0);
  ENSURE(f);
  setenv("ML_OSMESA_LIBRARY", "libOSMesa-not-installed.so.8", 1);
  tui_otw *o = tui_otw_new(256, 1, TUI_OUT_SYMBOLS);
  ENSURE(o);
  ml_error err;
  ml_status st = tui_otw_render(o, f, 40, 20, 0, 0, &err);
  unsetenv("ML_OSMESA_LIBRARY");
  tui_otw_free(o);
  close_flight(f);
  ENSURE(st != ML_OK);
  ENSURE(strstr(err.msg, "libosmesa6") != NULL);
  ENSURE(strlen(err.msg) < 60);
}

/* If this fails, --view sixel or kitty does not give the terminal a picture: the bytes must
 * be one image in that protocol (a sixel DCS "ESC P ... q", or a kitty APC "ESC _G"), not
 * cells. The terminal's entry is xterm's (which libchafa's database gives both). */
TEST(graphics_output_is_one_image_in_its_protocol) {
  tui_flight *f = open_flight("gust-practice", 0);
  ENSURE(f);
  setenv("TERM", "xterm-256color", 1);
  unsetenv("TMUX");
  ml_error err;
  for (int k = 0; k < 2; k++) {
    tui_view_output out = k ? TUI_OUT_KITTY : TUI_OUT_SIXEL;
    tui_otw *o = tui_otw_new(256, 1, out);
    ENSURE(o && tui_otw_output(o) == out);
    ENSURE(tui_otw_render(o, f, 40, 12, 8, 16, &err) == ML_OK);
    size_t n = 0;
    const char *g = tui_otw_graphics(o, &n);
    ENSURE(tui_otw_cells(o) == NULL);
    ENSURE(g && n > 100);
    fprintf(stderr, "%s: %zu bytes, starts %02x %02x\n", k ? "kitty" : "sixel", n,
            (unsigned char)g[0], (unsigned char)g[1]);
    ENSURE(g[0] == 0x1b && g[1] == (k ? '_' : 'P'));
    tui_otw_free(o);
  }
  close_flight(f);
}

/* the two colours of a cell, top and bottom, from its symbol; 0 for a symbol that is not a
 * space or a half or full block */
static int cell_halves(const tui_otw_cell *c, int32_t *top, int32_t *bottom) {
  switch (c->ch) {
  case ' ':
    *top = *bottom = c->bg;
    return 1;
  case 0x2580:
    *top = c->fg, *bottom = c->bg;
    return 1; /* upper half block */
  case 0x2584:
    *top = c->bg, *bottom = c->fg;
    return 1; /* lower half block */
  case 0x2588:
    *top = *bottom = c->fg;
    return 1; /* full block */
  default:
    return 0;
  }
}

/* If this fails, the view's own half blocks are not the picture libchafa's symbol fitter
 * makes of the same frame (the fitter was the first way the view made its cells, and is the
 * independent computation here): at two pixels a cell both must give every cell the top
 * pixel's colour above the bottom pixel's. Cells are compared by those two colours, since
 * the fitter may say the same thing with the lower half block and the colours swapped. With
 * dithering and preprocessing off, the fitter's 8 x 8 scaling of a 1 x 2 cell only repeats
 * pixels, so the two must agree exactly, cell for cell. */
TEST(half_blocks_are_the_picture_libchafa_fits) {
  tui_flight *f = view_flight(0, 1, NULL);
  ENSURE(f);
  for (int cam = 0; cam < 2; cam++) {
    f->view_camera = cam;
    const int cols = 100, rows = 34, n = cols * rows;
    tui_otw *a = tui_otw_new(1 << 24, 1, TUI_OUT_SYMBOLS),
            *b = tui_otw_new(1 << 24, 1, TUI_OUT_SYMBOLS);
    ENSURE(a && b);
    tui_otw_fit_with_chafa(b, 1);
    ENSURE(view_of(f, a, 10, cols, rows) == 0);
    f->ss.s.t -= 0.5; /* the same moment for both */
    ENSURE(view_of(f, b, 10, cols, rows) == 0);
    const tui_otw_cell *ca = tui_otw_cells(a), *cb = tui_otw_cells(b);
    ENSURE(ca && cb);
    int same = 0, two = 0;
    for (int i = 0; i < n; i++) {
      int32_t at, ab, bt, bb;
      ENSURE(cell_halves(&ca[i], &at, &ab)); /* the view's own: spaces and upper halves */
      ENSURE(ca[i].ch == ' ' || ca[i].ch == 0x2580);
      two += ca[i].ch != ' ';
      if (!cell_halves(&cb[i], &bt, &bb)) continue;
      same += at == bt && ab == bb;
    }
    fprintf(stderr, "%s: %d of %d cells the same colours; %d cells of two colours\n",
            cam ? "chase" : "cockpit", same, n, two);
    ENSURE(same == n);
    ENSURE(two > cols / 2); /* the frame has edges inside cells (the horizon at least) */
    tui_otw_free(a);
    tui_otw_free(b);
  }
  close_flight(f);
}

/* cells of the view whose top or bottom colour is within tol a channel of rgb */
static int cells_of_colour(const tui_otw_cell *c, int n, const float rgb[3], int tol) {
  int k = 0;
  for (int i = 0; i < n; i++) {
    int32_t h[2] = {c[i].ch == ' ' ? c[i].bg : c[i].fg, c[i].bg};
    int hit = 0;
    for (int j = 0; j < 2; j++) {
      int ok = 1;
      for (int q = 0; q < 3; q++)
        ok &= abs(((h[j] >> (16 - 8 * q)) & 255) - (int)lroundf(255 * rgb[q])) <= tol;
      hit |= ok;
    }
    k += hit;
  }
  return k;
}

/* If this fails, the chase view does not show the microlift force as it acts: flown
 * hands-off into gust-practice's bands, at the first moment |F_m| exceeds a tenth of the
 * weight with C_Lm negative (leaving a band: the updraft falls along the track) the arrow
 * must appear in the full-strength colour of negative C_Lm, and not at 5 s in calm air
 * (F_m = 0) nor from the cockpit, where it is not drawn. */
TEST(chase_view_shows_the_microlift_force) {
  tui_otw *o = NULL;
  tui_flight *f = view_flight(1, 1, &o);
  ENSURE(f);
  const int cols = 100, rows = 34;
  float neg[3];
  mlv_clm_color(-1, 1, neg);
  ml_error err;
  int calm = -1, gust = -1, cockpit = -1;
  double weight = f->ss.model->ac.mass_kg * ML_G0;
  while (!f->ss.ended && !(f->ss.d.Fm_N > 0.1 * weight && f->ss.d.CLm < 0)) {
    tui_flight_step(f);
    tui_otw_follow(o, f);
    if (calm < 0 && f->ss.s.t >= 5.0) {
      ENSURE(f->ss.d.Fm_N < 1e-6);
      ENSURE(tui_otw_render(o, f, cols, rows, 0, 0, &err) == ML_OK);
      calm = cells_of_colour(tui_otw_cells(o), cols * rows, neg, 12);
    }
  }
  fprintf(stderr, "t = %.2f s: |F_m| = %.1f N (weight %.0f N), C_Lm %+.4f\n", f->ss.s.t,
          f->ss.d.Fm_N, weight, f->ss.d.CLm);
  ENSURE(f->ss.d.Fm_N > 0.1 * weight && f->ss.d.CLm < 0);
  ENSURE(tui_otw_render(o, f, cols, rows, 0, 0, &err) == ML_OK);
  gust = cells_of_colour(tui_otw_cells(o), cols * rows, neg, 12);
  f->view_camera = 0;
  ENSURE(tui_otw_render(o, f, cols, rows, 0, 0, &err) == ML_OK);
  cockpit = cells_of_colour(tui_otw_cells(o), cols * rows, neg, 12);
  fprintf(stderr, "cells of the arrow's colour: calm %d, in the gust %d, cockpit %d\n", calm, gust,
          cockpit);
  ENSURE(calm == 0);
  ENSURE(gust >= 8);
  ENSURE(cockpit == 0);
  tui_otw_free(o);
  close_flight(f);
}
