/* view.c: the out-the-window view of the terminal flight. The renderer's scene (sky, the
 * coloured field, gust columns, the ribbon of the track, the glider) is drawn off-screen into
 * an RGBA buffer with OSMesa, then libchafa turns it into character cells (block symbols and
 * colours, which curses.c puts on the screen through curses's colour pairs) or into sixel /
 * kitty graphics. Nothing here writes the flight; the view only reads it.
 *
 * Cost: the frame is drawn at 1 x 2 pixels a cell (square pixels on 1:2 cells, one for each
 * half block) for symbols, without the scene's text overlay, and not at all while the state
 * has not moved (paused). At two pixels a cell the best block symbol is known without a
 * search: the upper half block in the top pixel's colour over the bottom's (a space when the
 * two are one colour), so symbols are made here (half_blocks) rather than by libchafa's
 * symbol fitter, which scales every cell to 8 x 8 pixels and tries symbols on it: the same
 * picture at about 1/30 of the CPU (bench_view prints both; test_view compares them).
 * libchafa stays for what only it does: the terminal's graphics protocols (sixel, kitty)
 * and its terminal database. */
#include <chafa.h>
#include <stdlib.h>
#include <string.h>

#include "mlrender.h"
#include "tui.h"

extern char **environ;

struct tui_otw {
  int colours, utf8;
  tui_view_output out;
  /* the scene, made again for a new flight or model */
  const ml_model *model;
  int flight_no;
  mlv_scene *scene;
  mlr_context *ctx;
  int px_w, px_h;
  unsigned char *rgba, *rows; /* as GL leaves it (bottom row first), and top row first */
  mlv_track track;
  int track_flight; /* the flight the track is of (flight_no; 0: none yet) */
  const ml_model *track_model;
  /* what the last picture was of (nothing is drawn again while it stays the same) */
  double drawn_t;
  int drawn_flight, drawn_cam, drawn_cols, drawn_rows, have_drawn;
  unsigned long pictures; /* pictures drawn so far (tui_otw_picture) */
  /* chafa */
  ChafaSymbolMap *symbols;
  ChafaCanvasConfig *config;
  ChafaCanvas *canvas;
  ChafaTermInfo *term;
  int cols, rows_n, cell_w, cell_h;
  tui_otw_cell *cells;
  int chafa_symbols; /* symbols through libchafa's fitter (tui_otw_fit_with_chafa) */
  GString *gfx;
  unsigned char *lut; /* RGB (5 bits each) -> 256-colour palette index */
};

/* An RGB colour (0xRRGGBB) as the terminal takes it: itself in truecolor, else the nearest
 * entry of the xterm 256-colour palette (the 6x6x6 cube and the grey ramp, through a lookup
 * table), or of the 16 or 8 ANSI colours (xterm's defaults). Ours rather than chafa's indexed
 * modes: one mapping for every mode, in constant time a cell. */
static int nearest(int r, int g, int b, const unsigned char (*pal)[3], int n, int first) {
  int best = first, bd = 1 << 30;
  for (int i = 0; i < n; i++) {
    int dr = r - pal[i][0], dg = g - pal[i][1], db = b - pal[i][2];
    int dd = 3 * dr * dr + 4 * dg * dg + 2 * db * db;
    if (dd < bd) bd = dd, best = first + i;
  }
  return best;
}

static const unsigned char k_ansi[16][3] = {
    {0, 0, 0},     {205, 0, 0},     {0, 205, 0},     {205, 205, 0},  {0, 0, 238}, {205, 0, 205},
    {0, 205, 205}, {229, 229, 229}, {127, 127, 127}, {255, 0, 0},    {0, 255, 0}, {255, 255, 0},
    {92, 92, 255}, {255, 0, 255},   {0, 255, 255},   {255, 255, 255}};

/* the 256-colour lookup: 32 levels a channel -> palette index, made on first use */
static int make_lut(tui_otw *o) {
  static const int level[6] = {0, 95, 135, 175, 215, 255};
  unsigned char pal[240][3];
  for (int i = 0; i < 216; i++) {
    pal[i][0] = (unsigned char)level[i / 36];
    pal[i][1] = (unsigned char)level[(i / 6) % 6];
    pal[i][2] = (unsigned char)level[i % 6];
  }
  for (int i = 0; i < 24; i++)
    pal[216 + i][0] = pal[216 + i][1] = pal[216 + i][2] = (unsigned char)(8 + 10 * i);
  if (!(o->lut = malloc(32 * 32 * 32))) return -1;
  for (int k = 0; k < 32 * 32 * 32; k++) {
    int r = ((k >> 10) & 31) * 8 + 4, g = ((k >> 5) & 31) * 8 + 4, b = (k & 31) * 8 + 4;
    o->lut[k] = (unsigned char)nearest(r, g, b, pal, 240, 16);
  }
  return 0;
}

static int palette(tui_otw *o, int rgb) {
  if (o->colours >= (1 << 24)) return rgb;
  int r = (rgb >> 16) & 255, g = (rgb >> 8) & 255, b = rgb & 255;
  if (o->colours < 256) return nearest(r, g, b, k_ansi, o->colours >= 16 ? 16 : 8, 0);
  if (!o->lut && make_lut(o) != 0) return nearest(r, g, b, k_ansi, 16, 0);
  return o->lut[((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3)];
}

static tui_view_output resolve(tui_view_output out, ChafaTermInfo *ti) {
  if (out != TUI_OUT_AUTO) return out;
  const char *tmux = getenv("TMUX"), *term = getenv("TERM");
  /* a multiplexer passes graphics on badly or not at all: cells there */
  if ((tmux && *tmux) ||
      (term && (strncmp(term, "screen", 6) == 0 || strncmp(term, "tmux", 4) == 0)))
    return TUI_OUT_SYMBOLS;
  if (ti && chafa_term_info_have_seq(ti, CHAFA_TERM_SEQ_BEGIN_KITTY_IMMEDIATE_IMAGE_V1))
    return TUI_OUT_KITTY;
  if (ti && chafa_term_info_have_seq(ti, CHAFA_TERM_SEQ_BEGIN_SIXELS)) return TUI_OUT_SIXEL;
  return TUI_OUT_SYMBOLS;
}

tui_otw *tui_otw_new(int colours, int utf8, tui_view_output output) {
  tui_otw *o = calloc(1, sizeof *o);
  if (!o) return NULL;
  o->colours = colours;
  o->utf8 = utf8;
  o->track.min_dt = 0.099;
  o->term = chafa_term_db_detect(chafa_term_db_get_default(), environ);
  o->out = resolve(output, o->term);
  if (o->out != TUI_OUT_SYMBOLS && o->term) {
    /* asked for graphics the terminal's entry does not list: the protocols' standard
     * sequences from libchafa's fallback entry (the user said the terminal has them) */
    ChafaTermInfo *fb = chafa_term_db_get_fallback_info(chafa_term_db_get_default());
    if (fb) {
      chafa_term_info_supplement(o->term, fb);
      chafa_term_info_unref(fb);
    }
  }
  o->symbols = chafa_symbol_map_new();
  /* upper and lower half blocks: two pixels a cell, one above the other, which is what a
   * horizon needs (quadrants and the rest cost about half as much again in libchafa for
   * little to see at this size); without a UTF-8 locale only spaces, a cell one colour */
  if (utf8)
    chafa_symbol_map_add_by_tags(o->symbols, CHAFA_SYMBOL_TAG_SPACE | CHAFA_SYMBOL_TAG_SOLID |
                                                 CHAFA_SYMBOL_TAG_VHALF);
  else
    chafa_symbol_map_add_by_tags(o->symbols, CHAFA_SYMBOL_TAG_SPACE);
  /* one thread: at a few thousand cells libchafa's threads cost more CPU than they save */
  chafa_set_n_threads(1);
  o->gfx = g_string_new(NULL);
  return o;
}

void tui_otw_free(tui_otw *o) {
  if (!o) return;
  if (o->canvas) chafa_canvas_unref(o->canvas);
  if (o->config) chafa_canvas_config_unref(o->config);
  chafa_symbol_map_unref(o->symbols);
  if (o->term) chafa_term_info_unref(o->term);
  g_string_free(o->gfx, TRUE);
  mlr_context_free(o->ctx);
  mlv_scene_free(o->scene);
  mlv_track_free(&o->track);
  free(o->rgba);
  free(o->rows);
  free(o->cells);
  free(o->lut);
  free(o);
}

tui_view_output tui_otw_output(const tui_otw *o) { return o->out; }

void tui_otw_follow(tui_otw *o, const tui_flight *f) {
  if (!o) return;
  if (f->flight_no != o->track_flight || f->ss.model != o->track_model) {
    mlv_track_free(&o->track); /* a new flight: a new ribbon */
    o->track.min_dt = 0.099;
    o->track_flight = f->flight_no;
    o->track_model = f->ss.model;
  }
  mlv_pose p;
  mlv_pose_of(&p, &f->ss.s, &f->ss.d);
  mlv_track_add(&o->track, &p);
}

/* the cells for cols x rows, and the chafa canvas for them when chafa is used */
static int canvas_for(tui_otw *o, int cols, int rows, int cell_w, int cell_h, int chafa) {
  if (o->cells && o->cols == cols && o->rows_n == rows && o->cell_w == cell_w &&
      o->cell_h == cell_h && (o->canvas || !chafa))
    return 0;
  tui_otw_cell *q = realloc(o->cells, sizeof *q * (size_t)(cols * rows));
  if (!q) return -1;
  o->cells = q;
  o->cols = cols, o->rows_n = rows, o->cell_w = cell_w, o->cell_h = cell_h;
  if (o->canvas) chafa_canvas_unref(o->canvas);
  if (o->config) chafa_canvas_config_unref(o->config);
  o->canvas = NULL, o->config = NULL;
  if (!chafa) return 0;
  o->config = chafa_canvas_config_new();
  ChafaCanvasConfig *c = o->config;
  chafa_canvas_config_set_geometry(c, cols, rows);
  chafa_canvas_config_set_cell_geometry(c, cell_w, cell_h);
  /* chafa picks symbols and colours in RGB; palette() maps them for the terminal */
  chafa_canvas_config_set_canvas_mode(c, CHAFA_CANVAS_MODE_TRUECOLOR);
  chafa_canvas_config_set_pixel_mode(c, o->out == TUI_OUT_SIXEL   ? CHAFA_PIXEL_MODE_SIXELS
                                        : o->out == TUI_OUT_KITTY ? CHAFA_PIXEL_MODE_KITTY
                                                                  : CHAFA_PIXEL_MODE_SYMBOLS);
  chafa_canvas_config_set_symbol_map(c, o->symbols);
  chafa_canvas_config_set_dither_mode(c, CHAFA_DITHER_MODE_NONE);
  chafa_canvas_config_set_work_factor(c, 0.2f); /* a few symbols tried a cell: cheap, good */
  chafa_canvas_config_set_preprocessing_enabled(c, FALSE);
  o->canvas = chafa_canvas_new(c);
  return o->canvas ? 0 : -1;
}

void tui_otw_fit_with_chafa(tui_otw *o, int on) {
  o->chafa_symbols = on;
  o->have_drawn = 0;
}

/* the cells of a pw x ph picture (GL's rows: the bottom row first; pw = cols and ph =
 * 2 rows unless the frame was held at its smallest size), a cell two pixels one above the
 * other: the upper half block in the top pixel's colour on the bottom pixel's, a space when
 * they are one colour in the terminal's palette; without UTF-8, a space in the mean of the
 * two */
static void half_blocks(tui_otw *o, const unsigned char *rgba, int pw, int ph, int cols, int rows) {
  size_t stride = (size_t)pw * 4;
  for (int y = 0; y < rows; y++) {
    const unsigned char *top_row = rgba + (size_t)(ph - 1 - 2 * y * ph / (2 * rows)) * stride;
    const unsigned char *bot_row = rgba + (size_t)(ph - 1 - (2 * y + 1) * ph / (2 * rows)) * stride;
    for (int x = 0; x < cols; x++) {
      const unsigned char *top = top_row + (size_t)(x * pw / cols) * 4;
      const unsigned char *bot = bot_row + (size_t)(x * pw / cols) * 4;
      tui_otw_cell *c = &o->cells[y * cols + x];
      int a = (top[0] << 16) | (top[1] << 8) | top[2];
      int b = (bot[0] << 16) | (bot[1] << 8) | bot[2];
      if (!o->utf8) {
        int m = (((top[0] + bot[0] + 1) / 2) << 16) | (((top[1] + bot[1] + 1) / 2) << 8) |
                ((top[2] + bot[2] + 1) / 2);
        c->ch = ' ', c->fg = c->bg = palette(o, m);
        continue;
      }
      c->fg = palette(o, a), c->bg = palette(o, b);
      c->ch = c->fg == c->bg ? ' ' : 0x2580; /* U+2580 UPPER HALF BLOCK */
    }
  }
}

/* the cells through libchafa's symbol fitter: the picture is in o->rows (top row first) */
static void chafa_cells(tui_otw *o, int cols, int rows) {
  for (int y = 0; y < rows; y++)
    for (int x = 0; x < cols; x++) {
      tui_otw_cell *c = &o->cells[y * cols + x];
      gint fg, bg;
      c->ch = chafa_canvas_get_char_at(o->canvas, x, y);
      chafa_canvas_get_colors_at(o->canvas, x, y, &fg, &bg);
      if (bg < 0) bg = fg < 0 ? 0 : fg;
      if (fg < 0) fg = bg;
      c->fg = palette(o, fg), c->bg = palette(o, bg);
      if (c->fg == c->bg) c->ch = ' '; /* one colour: a blank sends less, looks the same */
    }
}

/* A GL context and pixel buffers of pw x ph, in place of the ones there were. */
static ml_status context_for(tui_otw *o, int pw, int ph, ml_error *err) {
  mlr_context_free(o->ctx);
  free(o->rgba);
  free(o->rows);
  o->rgba = malloc((size_t)pw * (size_t)ph * 4);
  o->rows = malloc((size_t)pw * (size_t)ph * 4);
  o->ctx = NULL;
  if (!o->rgba || !o->rows) return ml_fail(err, ML_ERUNTIME, "out of memory");
  ml_error e2;
  if (!(o->ctx = mlr_context_new(pw, ph, &e2))) {
    /* say what to install in a line the status bar can hold */
    if (strstr(e2.msg, "OSMesa"))
      return ml_fail(err, ML_ERUNTIME, "the view needs OSMesa: install libosmesa6");
    return ml_fail(err, ML_ERUNTIME, "view: %s", e2.msg);
  }
  o->px_w = pw, o->px_h = ph;
  return ML_OK;
}

ml_status tui_otw_render(tui_otw *o, const tui_flight *f, int cols, int rows, int cell_w,
                         int cell_h, ml_error *err) {
  if (cols < 2 || rows < 2) return ml_fail(err, ML_EINPUT, "view: no room");
  int graphics = o->out == TUI_OUT_SIXEL || o->out == TUI_OUT_KITTY;
  if (cell_w <= 0 || cell_h <= 0) cell_w = 10, cell_h = 20; /* the terminal did not say */
  /* nothing moved: the last picture stands */
  if (o->have_drawn && o->drawn_t == f->ss.s.t && o->drawn_flight == f->flight_no &&
      o->model == f->ss.model && o->drawn_cam == f->view_camera && o->drawn_cols == cols &&
      o->drawn_rows == rows)
    return ML_OK;
  /* pixels: 1 x 2 a cell for symbols (all that half blocks show); for graphics the cells'
   * size, at most 960 across */
  int pw = cols, ph = 2 * rows;
  if (graphics) {
    double k = cols * cell_w > 960 ? 960.0 / (cols * cell_w) : 1.0;
    pw = (int)(cols * cell_w * k), ph = (int)(rows * cell_h * k);
  }
  if (pw < 16) pw = 16;
  if (ph < 16) ph = 16;
  if (!o->scene || o->model != f->ss.model || o->flight_no != f->flight_no) {
    mlv_scene_free(o->scene);
    o->scene = NULL;
    mlv_options vo = mlv_default_options();
    vo.width = pw, vo.height = ph;
    vo.overlay = 0; /* the instruments are the terminal's; the text would be unreadable */
    vo.coarse = !graphics;
    vo.force_arrow = 1; /* the microlift force, as it acts (chase camera) */
    if (!(o->scene = mlv_scene_new(f->ss.model, &vo, err))) return ML_ERUNTIME;
    o->model = f->ss.model;
    o->flight_no = f->flight_no;
  }
  if ((!o->ctx || o->px_w != pw || o->px_h != ph) && context_for(o, pw, ph, err) != ML_OK)
    return ML_ERUNTIME;
  mlv_scene *sc = o->scene;
  sc->opt.width = pw, sc->opt.height = ph;
  sc->opt.camera = f->view_camera ? MLV_CAMERA_CHASE : MLV_CAMERA_COCKPIT;
  tui_otw_follow(o, f);
  mlv_pose p;
  mlv_pose_of(&p, &f->ss.s, &f->ss.d);
  if (mlv_scene_build(sc, &p, &o->track) != 0)
    return ml_fail(err, ML_ERUNTIME, "view: out of memory");
  if (mlr_render(o->ctx, sc, o->rgba, err) != ML_OK) return ML_ERUNTIME;
  if (canvas_for(o, cols, rows, cell_w, cell_h, graphics || o->chafa_symbols) != 0)
    return ml_fail(err, ML_ERUNTIME, "view: out of memory");
  if (!graphics && !o->chafa_symbols) {
    half_blocks(o, o->rgba, pw, ph, cols, rows);
  } else {
    /* chafa takes the top row first, and opaque: GL leaves alpha below 1 where translucent
     * things were blended (the haze, the ribbon; some 40 % of a cockpit frame), which
     * libchafa's graphics took for transparency: the terminal's background, or the last
     * picture, showed through along the horizon */
    size_t stride = (size_t)pw * 4;
    for (int y = 0; y < ph; y++) {
      unsigned char *row = o->rows + (size_t)y * stride;
      memcpy(row, o->rgba + (size_t)(ph - 1 - y) * stride, stride);
      for (int x = 0; x < pw; x++) row[4 * x + 3] = 255;
    }
    chafa_canvas_draw_all_pixels(o->canvas, CHAFA_PIXEL_RGBA8_UNASSOCIATED, o->rows, pw, ph,
                                 (gint)stride);
    if (graphics) {
      GString *g = chafa_canvas_print(o->canvas, o->term);
      g_string_assign(o->gfx, g->str);
      g_string_free(g, TRUE);
    } else {
      chafa_cells(o, cols, rows);
    }
  }
  o->have_drawn = 1;
  o->pictures++;
  o->drawn_t = f->ss.s.t;
  o->drawn_flight = f->flight_no;
  o->drawn_cam = f->view_camera;
  o->drawn_cols = cols, o->drawn_rows = rows;
  return ML_OK;
}

const tui_otw_cell *tui_otw_cells(const tui_otw *o) {
  return o && o->out == TUI_OUT_SYMBOLS && o->have_drawn ? o->cells : NULL;
}

unsigned long tui_otw_picture(const tui_otw *o) { return o ? o->pictures : 0; }

const char *tui_otw_graphics(const tui_otw *o, size_t *len) {
  if (!o || o->out == TUI_OUT_SYMBOLS || !o->have_drawn) return NULL;
  *len = o->gfx->len;
  return o->gfx->str;
}
