/* plot.h: figures of line plots (and shaded 2-D fields) written to PNG: drawn by PLplot's
 * cairo "memcairo" device in memory, encoded by src/png.
 *
 * A figure is rows x cols panels; each panel has a title, axis labels (with units), any number
 * of named curves (colour, style, legend) and optionally a shaded field behind them (e.g. the
 * updraft under a flight track) with a colour bar. Ranges are automatic unless a panel fixes
 * them. Everything is described by plain structs that point at the caller's arrays; nothing
 * is kept after the call.
 *
 * PLplot keeps global state, so mlp_write_png() serializes its calls with a mutex; plots are
 * not in any hot path. The PNG is written to the path given: callers that must never leave a
 * half-written file give a temporary name and rename it (the program's ml_outfile).
 */
#ifndef MICROLIFT_PLOT_H
#define MICROLIFT_PLOT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mlp_style {
  MLP_SOLID = 0,
  MLP_DASHED,
  MLP_DOTTED,
  MLP_POINTS,      /* markers only */
  MLP_LINE_POINTS, /* solid line with markers */
} mlp_style;

typedef struct mlp_curve {
  const char *label;   /* legend entry; NULL or "" for none */
  const double *x, *y; /* n points; a non-finite x or y leaves a gap in the line */
  int n;
  unsigned rgb; /* colour 0xRRGGBB */
  mlp_style style;
  double width; /* line width; 0 = default (2) */
} mlp_curve;

typedef enum mlp_palette {
  MLP_PAL_SEQUENTIAL = 0, /* dark blue - green - yellow, for magnitudes */
  MLP_PAL_DIVERGING,      /* blue - white - red, for signed values centred on 0 */
} mlp_palette;

/* A shaded field on a regular grid: z[i * ny + j] at x_i = xmin + i (xmax - xmin) / (nx - 1),
 * y_j = ymin + j (ymax - ymin) / (ny - 1). */
typedef struct mlp_field {
  const double *z;
  int nx, ny; /* >= 2 each */
  double xmin, xmax, ymin, ymax;
  double zmin, zmax; /* colour range; zmin >= zmax: from the data (symmetric if diverging) */
  int n_levels;      /* colour levels; 0 = 24 */
  mlp_palette palette;
  const char *label; /* colour bar label, with units */
} mlp_field;

typedef enum mlp_legend {
  MLP_LEGEND_TOP_RIGHT = 0, /* inside the plot area */
  MLP_LEGEND_TOP_LEFT,
  MLP_LEGEND_BOTTOM_RIGHT,
  MLP_LEGEND_BOTTOM_LEFT,
  MLP_LEGEND_NONE,
  MLP_LEGEND_TOP_CENTER,
  MLP_LEGEND_BOTTOM_CENTER,
} mlp_legend;

typedef struct mlp_panel {
  const char *title, *xlabel, *ylabel; /* labels with units, e.g. "sideslip #gb [deg]" */
  const mlp_curve *curves;
  int n_curves;
  const mlp_field *field; /* NULL: no shaded background */
  int x_fixed, y_fixed;   /* 1: use xmin..xmax (ymin..ymax) instead of the data's range */
  double xmin, xmax, ymin, ymax;
  int equal_aspect; /* 1: same metres per pixel on both axes (maps, tracks) */
  mlp_legend legend;
  int legend_columns; /* 0 = 1 */
} mlp_panel;

typedef struct mlp_figure {
  const char *title;       /* over the whole figure; NULL for none */
  int rows, cols;          /* panels, filled row by row */
  const mlp_panel *panels; /* rows * cols entries (fewer: the rest stay empty) */
  int n_panels;
  int width_px, height_px; /* 0: 700 per column, 520 per row */
} mlp_figure;

/* Write the figure to path (PNG). Returns 0, or -1 with a message in err (if not NULL). */
int mlp_write_png(const mlp_figure *fig, const char *path, char *err, size_t err_len);

/* A qualitative colour for curve i (cycles through 10 distinct colours). */
unsigned mlp_color(int i);
/* Colour i of n in family f (0 blue, 1 red, 2 green, 3 orange, 4 purple; cycles): shades from
 * dark to light, for curves that belong together (one family per aspect ratio, say). */
unsigned mlp_color_family(int family, int i, int n);

#ifdef __cplusplus
}
#endif
#endif
