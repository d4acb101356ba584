/* plot.c: figures of line plots and shaded fields: PLplot's memcairo device draws them into
 * memory, src/png encodes them (PLplot's pngcairo device left the encoding to cairo, at zlib's
 * default level and libpng's adaptive filters: a figure of 1400 x 1900 took 0.15 to 0.24 s
 * there, 0.07 to 0.09 s here, the drawing included).
 *
 * Layout is done here rather than with PLplot's subpages, so that a figure title, colour bars
 * and legends have room: every panel gets a cell of the page (normalized device coordinates)
 * and a viewport inside it with fixed margins for the labels. */
#include "plot.h"

#include "png_encode.h"

#include <math.h>
#include <plplot.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* PLplot keeps one global state: one figure at a time. */
static pthread_mutex_t g_plot_lock = PTHREAD_MUTEX_INITIALIZER;

/* colour map 0: fixed entries, then one per curve of the panel being drawn */
/* text size relative to PLplot's default, which is large for a multi-panel page */
#define TEXT_SCALE 0.62

enum { COL_BG = 0, COL_FG = 1, COL_GRID = 2, COL_CURVE0 = 3, MAX_CURVES = 64 };

static void set_err(char *err, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void set_err(char *err, size_t n, const char *fmt, ...) {
  if (!err || n == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, n, fmt, ap);
  va_end(ap);
}

unsigned mlp_color(int i) {
  static const unsigned k[10] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd,
                                 0x8c564b, 0xe377c2, 0x17becf, 0x7f7f7f, 0xbcbd22};
  return k[((i % 10) + 10) % 10];
}

unsigned mlp_color_family(int family, int i, int n) {
  /* dark and light end of each family, as RGB 0..255 */
  static const int k[5][2][3] = {
      {{8, 48, 107}, {120, 180, 230}}, /* blue */
      {{120, 0, 10}, {250, 140, 120}}, /* red */
      {{0, 80, 30}, {130, 210, 120}},  /* green */
      {{130, 50, 0}, {253, 180, 80}},  /* orange */
      {{60, 0, 100}, {190, 160, 230}}, /* purple */
  };
  int f = ((family % 5) + 5) % 5;
  double t = n > 1 ? (double)i / (double)(n - 1) : 0.0;
  t = fmax(0.0, fmin(1.0, t));
  unsigned rgb = 0;
  for (int c = 0; c < 3; c++) {
    double v = k[f][0][c] + t * (k[f][1][c] - k[f][0][c]);
    rgb = (rgb << 8) | (unsigned)lround(v);
  }
  return rgb;
}

static void set_col0(int index, unsigned rgb) {
  plscol0(index, (PLINT)((rgb >> 16) & 0xff), (PLINT)((rgb >> 8) & 0xff), (PLINT)(rgb & 0xff));
}

/* PLplot's predefined line styles: 1 continuous, 2 short dashes, 3 long dashes */
static PLINT line_style(mlp_style s) { return s == MLP_DASHED ? 3 : s == MLP_DOTTED ? 2 : 1; }

static int has_line(mlp_style s) { return s != MLP_POINTS; }
static int has_points(mlp_style s) { return s == MLP_POINTS || s == MLP_LINE_POINTS; }

static const char k_marker[] = "\u2022"; /* a bullet (cairo draws Unicode text) */

static void range_add(double *lo, double *hi, double v) {
  if (!isfinite(v)) return;
  if (v < *lo) *lo = v;
  if (v > *hi) *hi = v;
}

/* Finish an automatic range: a little padding, and a sensible span when the data is flat. */
static void range_finish(double *lo, double *hi) {
  if (!(*lo <= *hi)) {
    *lo = 0.0;
    *hi = 1.0;
    return;
  }
  double span = *hi - *lo;
  if (span <= 1e-12 * fmax(1.0, fmax(fabs(*lo), fabs(*hi)))) {
    double d = fabs(*lo) > 0.0 ? 0.1 * fabs(*lo) : 1.0;
    *lo -= d;
    *hi += d;
    return;
  }
  *lo -= 0.04 * span;
  *hi += 0.04 * span;
}

/* Draw the runs of finite points of a curve as lines and/or markers. */
static void draw_curve(const mlp_curve *c) {
  if (!c->x || !c->y || c->n <= 0) return;
  PLFLT *xs = malloc((size_t)c->n * sizeof *xs), *ys = malloc((size_t)c->n * sizeof *ys);
  if (!xs || !ys) {
    free(xs);
    free(ys);
    return;
  }
  plwidth(c->width > 0.0 ? c->width : 2.0);
  pllsty(line_style(c->style));
  int k = 0;
  for (int i = 0; i <= c->n; i++) {
    int ok = i < c->n && isfinite(c->x[i]) && isfinite(c->y[i]);
    if (ok) {
      xs[k] = c->x[i];
      ys[k] = c->y[i];
      k++;
      continue;
    }
    if (k > 0) {
      if (has_line(c->style) && k > 1) plline(k, xs, ys);
      if (has_points(c->style) || k == 1) plstring(k, xs, ys, k_marker);
    }
    k = 0;
  }
  pllsty(1);
  plwidth(1.0);
  free(xs);
  free(ys);
}

static void field_palette(mlp_palette p) {
  if (p == MLP_PAL_DIVERGING) {
    PLFLT pos[3] = {0.0, 0.5, 1.0};
    PLFLT r[3] = {0.23, 0.97, 0.71}, g[3] = {0.30, 0.97, 0.02}, b[3] = {0.75, 0.97, 0.15};
    plscmap1l(1, 3, pos, r, g, b, NULL);
  } else {
    PLFLT pos[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
    PLFLT r[5] = {0.27, 0.23, 0.13, 0.37, 0.99};
    PLFLT g[5] = {0.00, 0.32, 0.57, 0.79, 0.91};
    PLFLT b[5] = {0.33, 0.55, 0.55, 0.38, 0.14};
    plscmap1l(1, 5, pos, r, g, b, NULL);
  }
}

static void draw_field(const mlp_field *f, PLFLT vp_right_ndc) {
  (void)vp_right_ndc;
  int nlev = f->n_levels > 0 ? f->n_levels : 24;
  double zlo = f->zmin, zhi = f->zmax;
  if (!(zlo < zhi)) {
    zlo = INFINITY;
    zhi = -INFINITY;
    for (int i = 0; i < f->nx * f->ny; i++) range_add(&zlo, &zhi, f->z[i]);
    if (!(zlo <= zhi)) zlo = zhi = 0.0;
    if (f->palette == MLP_PAL_DIVERGING) {
      double a = fmax(fabs(zlo), fabs(zhi));
      zlo = -a;
      zhi = a;
    }
    if (!(zlo < zhi)) {
      zlo -= 1.0;
      zhi += 1.0;
    }
  }
  const PLFLT **rows = malloc((size_t)f->nx * sizeof *rows);
  PLFLT *edges = malloc((size_t)(nlev + 1) * sizeof *edges);
  if (!rows || !edges) {
    free(rows);
    free(edges);
    return;
  }
  for (int i = 0; i < f->nx; i++) rows[i] = f->z + (size_t)i * (size_t)f->ny;
  for (int i = 0; i <= nlev; i++) edges[i] = zlo + (zhi - zlo) * i / nlev;
  field_palette(f->palette);
  plpsty(0);
  plshades((PLFLT_MATRIX)rows, f->nx, f->ny, NULL, f->xmin, f->xmax, f->ymin, f->ymax, edges,
           nlev + 1, 1.0, 0, 0.0, plfill, 1, NULL, NULL);

  /* colour bar to the right of the viewport */
  PLFLT cb_w, cb_h;
  PLINT label_opts[1] = {PL_COLORBAR_LABEL_TOP}; /* above: beside it the tick labels collide */
  const char *labels[1] = {f->label ? f->label : ""};
  const char *axis_opts[1] = {"bcvtm"};
  PLFLT ticks[1] = {0.0};
  PLINT sub_ticks[1] = {0};
  PLINT n_values[1] = {nlev + 1};
  const PLFLT *values[1] = {edges};
  plschr(0.0, 0.85 * TEXT_SCALE);
  plcolorbar(&cb_w, &cb_h, PL_COLORBAR_SHADE,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.015, 0.0, 0.03, 1.0,
             COL_BG, COL_FG, 1, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1, axis_opts, ticks,
             sub_ticks, n_values, values);
  plschr(0.0, TEXT_SCALE);
  plcol0(COL_FG);
  free(rows);
  free(edges);
}

static void draw_legend(const mlp_panel *p) {
  int n = 0;
  for (int k = 0; k < p->n_curves && k < MAX_CURVES; k++)
    if (p->curves[k].label && p->curves[k].label[0]) n++;
  if (n == 0 || p->legend == MLP_LEGEND_NONE) return;
  PLINT opt[MAX_CURVES], text_col[MAX_CURVES], line_col[MAX_CURVES], line_sty[MAX_CURVES];
  PLINT sym_col[MAX_CURVES], sym_num[MAX_CURVES];
  PLFLT line_w[MAX_CURVES], sym_scale[MAX_CURVES];
  const char *text[MAX_CURVES], *sym[MAX_CURVES];
  PLINT box_col[MAX_CURVES], box_pat[MAX_CURVES];
  PLFLT box_scale[MAX_CURVES], box_lw[MAX_CURVES];
  int j = 0;
  for (int k = 0; k < p->n_curves && k < MAX_CURVES; k++) {
    const mlp_curve *c = &p->curves[k];
    if (!c->label || !c->label[0]) continue;
    opt[j] =
        (has_line(c->style) ? PL_LEGEND_LINE : 0) | (has_points(c->style) ? PL_LEGEND_SYMBOL : 0);
    text_col[j] = COL_FG;
    text[j] = c->label;
    line_col[j] = sym_col[j] = COL_CURVE0 + k;
    line_sty[j] = line_style(c->style);
    line_w[j] = c->width > 0.0 ? c->width : 2.0;
    sym_scale[j] = TEXT_SCALE;
    sym_num[j] = 3;
    sym[j] = k_marker;
    box_col[j] = COL_BG;
    box_pat[j] = 0;
    box_scale[j] = 1.0;
    box_lw[j] = 1.0;
    j++;
  }
  PLINT pos = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT;
  switch (p->legend) {
  case MLP_LEGEND_TOP_LEFT:
    pos |= PL_POSITION_TOP | PL_POSITION_LEFT;
    break;
  case MLP_LEGEND_BOTTOM_RIGHT:
    pos |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
    break;
  case MLP_LEGEND_BOTTOM_LEFT:
    pos |= PL_POSITION_BOTTOM | PL_POSITION_LEFT;
    break;
  case MLP_LEGEND_TOP_CENTER:
    pos |= PL_POSITION_TOP;
    break;
  case MLP_LEGEND_BOTTOM_CENTER:
    pos |= PL_POSITION_BOTTOM;
    break;
  default:
    pos |= PL_POSITION_TOP | PL_POSITION_RIGHT;
    break;
  }
  int ncol = p->legend_columns > 0 ? p->legend_columns : 1;
  int nrow = (n + ncol - 1) / ncol;
  PLFLT lw, lh;
  plschr(0.0, 0.85 * TEXT_SCALE);
  pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, 0.02, 0.02, 0.07, COL_BG,
           COL_FG, 1, nrow, ncol, n, opt, 0.8, 0.9 * TEXT_SCALE, 2.0, 0.0, text_col,
           (PLCHAR_MATRIX)text, box_col, box_pat, box_scale, box_lw, line_col, line_sty, line_w,
           sym_col, sym_scale, sym_num, (PLCHAR_MATRIX)sym);
  plschr(0.0, TEXT_SCALE);
}

/* Widen the x or the y range about its centre so that a metre is as long across as up on a
 * viewport of wpx x hpx pixels. */
static void equal_aspect(double wpx, double hpx, double *xlo, double *xhi, double *ylo,
                         double *yhi) {
  double sx = (*xhi - *xlo) / wpx, sy = (*yhi - *ylo) / hpx;
  if (sx > sy) {
    double c = 0.5 * (*ylo + *yhi), half = 0.5 * sx * hpx;
    *ylo = c - half;
    *yhi = c + half;
  } else {
    double c = 0.5 * (*xlo + *xhi), half = 0.5 * sy * wpx;
    *xlo = c - half;
    *xhi = c + half;
  }
}

static void draw_panel(const mlp_panel *p, PLFLT cx0, PLFLT cx1, PLFLT cy0, PLFLT cy1, int width_px,
                       int height_px) {
  /* margins in character heights (the text's size grows with the page): room for tick
   * labels and the axis label left (at 4.6) and below (at 2.8), the title above (at 1.2),
   * and the colour bar to the right when there is a field */
  PLFLT def_mm, ht_mm, sx0, sx1, sy0, sy1;
  plgchr(&def_mm, &ht_mm);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  double cw = ht_mm / (sx1 - sx0), ch = ht_mm / (sy1 - sy0);
  double right = p->field ? fmax(90.0 / width_px, 6.5 * cw) : fmax(28.0 / width_px, 2.0 * cw);
  PLFLT vx0 = cx0 + fmax(88.0 / width_px, 6.4 * cw), vx1 = cx1 - right;
  PLFLT vy0 = cy0 + fmax(62.0 / height_px, 4.4 * ch), vy1 = cy1 - fmax(40.0 / height_px, 2.8 * ch);

  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (int k = 0; k < p->n_curves; k++) {
    const mlp_curve *c = &p->curves[k];
    for (int i = 0; i < c->n && c->x && c->y; i++) {
      if (!isfinite(c->x[i]) || !isfinite(c->y[i])) continue;
      range_add(&xlo, &xhi, c->x[i]);
      range_add(&ylo, &yhi, c->y[i]);
    }
  }
  if (p->field) {
    range_add(&xlo, &xhi, p->field->xmin);
    range_add(&xlo, &xhi, p->field->xmax);
    range_add(&ylo, &yhi, p->field->ymin);
    range_add(&ylo, &yhi, p->field->ymax);
  }
  if (p->x_fixed && p->xmin < p->xmax) {
    xlo = p->xmin;
    xhi = p->xmax;
  } else if (p->field && !(p->n_curves > 0 && xlo < p->field->xmin)) {
    /* a field fills its panel: no padding beyond it unless a curve leaves it */
    if (!(xlo <= xhi)) range_finish(&xlo, &xhi);
  } else {
    range_finish(&xlo, &xhi);
  }
  if (p->y_fixed && p->ymin < p->ymax) {
    ylo = p->ymin;
    yhi = p->ymax;
  } else if (!p->field) {
    range_finish(&ylo, &yhi);
  } else if (!(ylo <= yhi)) {
    range_finish(&ylo, &yhi);
  }
  if (p->equal_aspect)
    equal_aspect((vx1 - vx0) * width_px, (vy1 - vy0) * height_px, &xlo, &xhi, &ylo, &yhi);

  plvpor(vx0, vx1, vy0, vy1);
  plwind(xlo, xhi, ylo, yhi);
  for (int k = 0; k < p->n_curves && k < MAX_CURVES; k++)
    set_col0(COL_CURVE0 + k, p->curves[k].rgb);
  if (p->field && p->field->z && p->field->nx >= 2 && p->field->ny >= 2) draw_field(p->field, vx1);
  plcol0(COL_GRID);
  plwidth(0.5);
  plbox("g", 0.0, 0, "g", 0.0, 0);
  plwidth(1.0);
  for (int k = 0; k < p->n_curves; k++) {
    plcol0(k < MAX_CURVES ? COL_CURVE0 + k : COL_FG);
    draw_curve(&p->curves[k]);
  }
  plcol0(COL_FG);
  plwidth(1.0);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  if (p->xlabel) plmtex("b", 2.8, 0.5, 0.5, p->xlabel);
  if (p->ylabel) plmtex("l", 4.6, 0.5, 0.5, p->ylabel);
  if (p->title) {
    plschr(0.0, 1.15 * TEXT_SCALE);
    plmtex("t", 1.2, 0.5, 0.5, p->title);
    plschr(0.0, TEXT_SCALE);
  }
  draw_legend(p);
}

int mlp_write_png(const mlp_figure *fig, const char *path, char *err, size_t err_len) {
  if (!fig || fig->rows < 1 || fig->cols < 1 || fig->n_panels < 0 ||
      fig->n_panels > fig->rows * fig->cols) {
    set_err(err, err_len,
            "%s: plot: a figure needs rows, cols >= 1 and at most rows x cols "
            "panels",
            path ? path : "(null)");
    return -1;
  }
  for (int k = 0; k < fig->n_panels; k++)
    if (fig->panels[k].n_curves > MAX_CURVES) {
      set_err(err, err_len, "%s: plot: panel %d has %d curves (at most %d)", path, k + 1,
              fig->panels[k].n_curves, MAX_CURVES);
      return -1;
    }
  int W = fig->width_px > 0 ? fig->width_px : 700 * fig->cols;
  int H = fig->height_px > 0 ? fig->height_px : 520 * fig->rows;
  if (W > 8000 || H > 8000) {
    set_err(err, err_len, "%s: plot: %dx%d pixels is too large", path, W, H);
    return -1;
  }
  FILE *probe = fopen(path, "wb");
  if (!probe) {
    set_err(err, err_len, "%s: cannot create the file (does its folder exist?)", path);
    return -1;
  }

  /* memcairo draws over what the buffer holds (R, G, B, A bytes): opaque white */
  unsigned char *rgba = malloc((size_t)W * (size_t)H * 4);
  if (!rgba) {
    fclose(probe);
    set_err(err, err_len, "%s: plot: out of memory for %dx%d pixels", path, W, H);
    return -1;
  }
  memset(rgba, 0xff, (size_t)W * (size_t)H * 4);
  pthread_mutex_lock(&g_plot_lock);
  plsdev("memcairo");
  plsmema(W, H, rgba);
  plscolbg(255, 255, 255);
  plinit();
  plschr(0.0, TEXT_SCALE);
  plscmap0n(COL_CURVE0 + MAX_CURVES);
  set_col0(COL_BG, 0xffffff);
  set_col0(COL_FG, 0x000000);
  set_col0(COL_GRID, 0xd0d0d0);
  pladv(0);
  plvpor(0.0, 1.0, 0.0, 1.0);
  plwind(0.0, 1.0, 0.0, 1.0);
  PLFLT top = 1.0;
  if (fig->title && fig->title[0]) {
    top = 1.0 - 44.0 / H;
    plcol0(COL_FG);
    plschr(0.0, 1.3 * TEXT_SCALE);
    plmtex("t", -1.6, 0.5, 0.5, fig->title);
    plschr(0.0, TEXT_SCALE);
  }
  for (int k = 0; k < fig->n_panels; k++) {
    int r = k / fig->cols, c = k % fig->cols;
    PLFLT cx0 = (PLFLT)c / fig->cols, cx1 = (PLFLT)(c + 1) / fig->cols;
    PLFLT cy1 = top - top * r / fig->rows, cy0 = top - top * (r + 1) / fig->rows;
    draw_panel(&fig->panels[k], cx0, cx1, cy0, cy1, W, H);
  }
  plend();
  pthread_mutex_unlock(&g_plot_lock);
  char msg[256] = "";
  int rc = mlpng_encode(probe, rgba, W, H, 0, msg, sizeof msg);
  free(rgba);
  if (fclose(probe) != 0 && rc == 0) {
    rc = -1;
    snprintf(msg, sizeof msg, "the file could not be written");
  }
  if (rc) set_err(err, err_len, "%s: plot: write failed: %s", path, msg);
  return rc;
}
