/* test_render.c: the off-screen renderer, checked by pixel. Small frames (160x90 .. 320x180)
 * keep it fast. Pixels are read from the RGBA buffer OSMesa leaves (bottom row first). */
#include <dirent.h>
#include <png.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mlrender.h"
#include "test.h"

static ml_model *load(const char *name) {
  ml_model *m = malloc(sizeof *m);
  ml_error err;
  if (!m || ml_model_load(m, name, NULL, 0, &err) != ML_OK) {
    fprintf(stderr, "%s\n", m ? err.msg : "out of memory");
    free(m);
    return NULL;
  }
  return m;
}

typedef struct frame {
  int w, h;
  unsigned char *rgba; /* bottom row first */
  mlv_scene *sc;
  mlr_context *ctx;
} frame;

/* The renderer's input from a flight's state (as the live flight gives it). */
static int track_add(mlv_track *tr, const ml_state *s, const ml_derived *d) {
  mlv_pose p;
  mlv_pose_of(&p, s, d);
  return mlv_track_add(tr, &p);
}
static ml_status recorder_step(mlr_recorder *rec, const ml_state *s, const ml_derived *d,
                               ml_error *err) {
  mlv_pose p;
  mlv_pose_of(&p, s, d);
  return mlr_recorder_step(rec, &p, err);
}

/* Draw one frame of model m at pose p with the track tr (may be NULL). */
static int draw_pose(frame *f, const ml_model *m, const mlv_options *o, const mlv_pose *p,
                     const mlv_track *tr) {
  ml_error err = {"", ML_OK};
  f->w = o->width, f->h = o->height;
  f->sc = mlv_scene_new(m, o, &err);
  f->ctx = f->sc ? mlr_context_new(f->w, f->h, &err) : NULL;
  f->rgba = malloc((size_t)f->w * (size_t)f->h * 4);
  if (!f->sc || !f->ctx || !f->rgba) {
    fprintf(stderr, "draw: %s\n", err.msg);
    return -1;
  }
  if (mlv_scene_build(f->sc, p, tr) != 0) return -1;
  if (mlr_render(f->ctx, f->sc, f->rgba, &err) != ML_OK) {
    fprintf(stderr, "draw: %s\n", err.msg);
    return -1;
  }
  return 0;
}

/* The same in state (s, d), through the pose the live flight makes of it. */
static int draw(frame *f, const ml_model *m, const mlv_options *o, const ml_state *s,
                const ml_derived *d, const mlv_track *tr) {
  mlv_pose p;
  mlv_pose_of(&p, s, d);
  return draw_pose(f, m, o, &p, tr);
}

static void frame_free(frame *f) {
  mlr_context_free(f->ctx);
  mlv_scene_free(f->sc);
  free(f->rgba);
}

/* pixel (x right, y down from the top), RGB 0..255 */
static const unsigned char *px_at(const frame *f, int x, int y) {
  return f->rgba + ((size_t)(f->h - 1 - y) * (size_t)f->w + (size_t)x) * 4;
}

/* Count the pixels of the (2r+1)^2 patch around the projection of r_ned that pass test. */
static int count_patch(const frame *f, const double r_ned[3], int r,
                       int (*test)(const unsigned char *), int *total) {
  double p[2];
  int n = 0;
  *total = 0;
  if (!mlv_project(f->sc, r_ned, p)) return 0;
  int cx = (int)p[0], cy = (int)p[1];
  for (int y = cy - r; y <= cy + r; y++)
    for (int x = cx - r; x <= cx + r; x++) {
      if (x < 0 || y < 0 || x >= f->w || y >= f->h) continue;
      (*total)++;
      n += test(px_at(f, x, y));
    }
  return n;
}

/* the test glider is pure green: lit, it stays strongly green; nothing else in the scene is */
static int is_glider(const unsigned char *c) {
  return c[1] > 60 && c[1] > 2 * c[0] && c[1] > 2 * c[2];
}
/* the updraft colour on the ground: orange, red well above blue and green */
static int is_gust(const unsigned char *c) { return c[0] > c[1] + 40 && c[0] > c[2] + 90; }

static void state_at(const ml_model *m, double x, double y, double h, double psi_deg, ml_state *s,
                     ml_derived *d) {
  ml_error err;
  ml_state_init(m, s, &err);
  double r[3] = {x, y, -h}, w[3] = {0, 0, 0};
  ml_state_set(m, s, r, 10.0, 0.1, 0.0, 0.0, 0.05, psi_deg * M_PI / 180, w);
  ml_derive(m, s, d);
}

/* If this fails, the glider is not drawn where the scene says the aircraft is (wrong
 * transform, camera or mesh), in the chase view and on the map. */
TEST(glider_covers_its_projected_position) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  for (int cam = 0; cam < 3; cam += 2) { /* chase, top */
    mlv_options o = mlv_default_options();
    o.width = 320, o.height = 180;
    o.camera = (mlv_camera_kind)cam;
    o.overlay = 0;
    o.glider_rgb[0] = 0, o.glider_rgb[1] = 1, o.glider_rgb[2] = 0;
    ml_state s;
    ml_derived d;
    state_at(m, -20, 0, 1000, 0, &s, &d);
    frame f = {0};
    ENSURE(draw(&f, m, &o, &s, &d, NULL) == 0);
    int total, n = count_patch(&f, s.x.r, 1, is_glider, &total);
    fprintf(stderr, "camera %d: %d of %d glider pixels\n", cam, n, total);
    /* and not beyond it: the ground past a wing tip (the fixed cameras draw the glider
     * glider_scale times true size) is not glider-coloured */
    double away[3] = {s.x.r[0], s.x.r[1] + 0.8 * 18.0 * f.sc->glider_scale, -f.sc->plane_h};
    int total_away, n_away = count_patch(&f, away, 1, is_glider, &total_away);
    frame_free(&f);
    ENSURE(total == 9);
    ENSURE(n >= 5);
    ENSURE(n_away == 0);
  }
  free(m);
}

/* A small map (top camera) without the text overlay, for reading colours by pixel. */
static mlv_options map_view(void) {
  mlv_options o = mlv_default_options();
  o.width = 320, o.height = 180;
  o.camera = MLV_CAMERA_TOP;
  o.overlay = 0;
  return o;
}

/* If this fails, the gust field is not drawn where the wind fields put it: Case 2's sin^2
 * gust spans x = 0..60 m at any y; outside it the ground carries no updraft colour. */
TEST(gust_colour_where_the_gust_is) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  mlv_options o = map_view();
  ml_state s;
  ml_derived d;
  state_at(m, -60, 40, 1000, 0, &s, &d); /* glider parked away from the sample points */
  frame f = {0};
  ENSURE(draw(&f, m, &o, &s, &d, NULL) == 0);
  const double z = -f.sc->plane_h;
  int total;
  for (int k = 0; k < 3; k++) {
    double y = -45 + 40 * k + 5; /* between grid lines */
    double in[3] = {25, y, z}, in2[3] = {35, y, z};
    double out_s[3] = {-35, y, z}, out_n[3] = {95, y, z};
    ENSURE(count_patch(&f, in, 2, is_gust, &total) >= 15);
    ENSURE(total == 25);
    ENSURE(count_patch(&f, in2, 2, is_gust, &total) >= 15);
    ENSURE(count_patch(&f, out_s, 2, is_gust, &total) == 0);
    ENSURE(count_patch(&f, out_n, 2, is_gust, &total) == 0);
  }
  frame_free(&f);
  free(m);
}

static uint64_t fnv(const unsigned char *p, size_t n) { return mlu_fnv1a(ML_FNV_START, p, n); }

/* If this fails, the same state does not give the same image (llvmpipe not bit-stable, or
 * the scene depends on something besides its inputs): recorded videos would not repeat. */
TEST(same_state_same_frame) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  mlv_options o = mlv_default_options();
  o.width = 160, o.height = 90;
  ml_state s;
  ml_derived d;
  ml_error err;
  ml_state_init(m, &s, &err);
  mlv_track tr = {0, 0, NULL, 0.049};
  for (int k = 0; k < 600; k++) {
    ml_step(m, &s, NULL);
    ml_derive(m, &s, &d);
    ENSURE(track_add(&tr, &s, &d) == 0);
  }
  frame a = {0}, b = {0};
  ENSURE(draw(&a, m, &o, &s, &d, &tr) == 0);
  uint64_t h1 = fnv(a.rgba, (size_t)a.w * (size_t)a.h * 4);
  ENSURE(mlr_render(a.ctx, a.sc, a.rgba, &err) == ML_OK); /* again, same context */
  uint64_t h2 = fnv(a.rgba, (size_t)a.w * (size_t)a.h * 4);
  ENSURE(draw(&b, m, &o, &s, &d, &tr) == 0); /* a new scene and context */
  uint64_t h3 = fnv(b.rgba, (size_t)b.w * (size_t)b.h * 4);
  frame_free(&a);
  frame_free(&b);
  mlv_track_free(&tr);
  ENSURE(h1 == h2);
  ENSURE(h1 == h3);
  free(m);
}

/* decode a PNG fully with libpng; returns 0 and the size and luminance variance, or -1 */
static int decode(const char *path, int *w, int *h, double *var) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path)) return -1;
  img.format = PNG_FORMAT_RGB;
  unsigned char *buf = malloc(PNG_IMAGE_SIZE(img));
  if (!buf || !png_image_finish_read(&img, NULL, buf, 0, NULL)) {
    free(buf);
    png_image_free(&img);
    return -1;
  }
  *w = (int)img.width, *h = (int)img.height;
  double s = 0, s2 = 0, n = (double)img.width * img.height;
  for (size_t i = 0; i < (size_t)n; i++) {
    double l = 0.3 * buf[3 * i] + 0.59 * buf[3 * i + 1] + 0.11 * buf[3 * i + 2];
    s += l, s2 += l * l;
  }
  *var = s2 / n - (s / n) * (s / n);
  free(buf);
  return 0;
}

/* If this fails, a recorded flight does not give a readable sequence: PNGs that libpng cannot
 * decode, of the wrong size, blank, or other files left in the folder. */
TEST(recorder_writes_whole_frames_and_overview) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  char dir[] = "/tmp/microlift-test-render-XXXXXX";
  ENSURE(mkdtemp(dir));
  mlr_recorder_opts o = mlr_recorder_default_opts();
  o.dir = dir;
  o.fps = 10;
  o.view.width = 160, o.view.height = 90;
  ml_error err;
  mlr_recorder *rec = mlr_recorder_open(m, &o, &err);
  ENSURE(rec);
  ml_state s;
  ml_derived d;
  ml_state_init(m, &s, &err);
  ml_derive(m, &s, &d);
  ENSURE(recorder_step(rec, &s, &d, &err) == ML_OK);
  for (int k = 0; k < 400; k++) { /* 2 s at 5 ms: frames at 0, 0.1, ..., 2.0 s */
    ml_step(m, &s, NULL);
    ml_derive(m, &s, &d);
    ENSURE(recorder_step(rec, &s, &d, &err) == ML_OK);
  }
  ENSURE(mlr_recorder_frames(rec) == 21);
  ENSURE(mlr_recorder_close(rec, &err) == ML_OK);
  DIR *dd = opendir(dir);
  ENSURE(dd);
  struct dirent *e;
  int n_frames = 0, n_overview = 0, n_other = 0, bad = 0;
  while ((e = readdir(dd))) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    int w = 0, h = 0, idx = -1;
    double var = 0;
    if (strcmp(e->d_name, "overview.png") == 0)
      n_overview++;
    else if (sscanf(e->d_name, "frame_%06d.png", &idx) == 1 && idx >= 0 && idx < 21)
      n_frames++;
    else
      n_other++;
    if (decode(path, &w, &h, &var) != 0 || w != 160 || h != 90 || var < 50) bad++;
    remove(path);
  }
  closedir(dd);
  rmdir(dir);
  ENSURE(n_frames == 21);
  ENSURE(n_overview == 1);
  ENSURE(n_other == 0);
  ENSURE(bad == 0);
  free(m);
}

/* If this fails, an output folder that cannot exist is not refused up front as bad input
 * (exit 2 at the command line), or the recorder leaves something behind. */
TEST(recorder_refuses_unwritable_folder) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  char file[] = "/tmp/microlift-test-render-file-XXXXXX";
  int fd = mkstemp(file);
  ENSURE(fd >= 0);
  close(fd);
  char dir[1200];
  snprintf(dir, sizeof dir, "%s/frames", file); /* under a regular file */
  mlr_recorder_opts o = mlr_recorder_default_opts();
  o.dir = dir;
  o.view.width = 160, o.view.height = 90;
  ml_error err;
  err.msg[0] = '\0';
  mlr_recorder *rec = mlr_recorder_open(m, &o, &err);
  o.dir = file; /* a regular file itself */
  ml_error err2;
  mlr_recorder *rec2 = mlr_recorder_open(m, &o, &err2);
  remove(file);
  ENSURE(rec == NULL);
  ENSURE(strstr(err.msg, dir) != NULL);
  ENSURE(rec2 == NULL);
  ENSURE(strstr(err2.msg, "expected a folder") != NULL);
  free(m);
}

/* If this fails, the built-in sailplane is not the 18 m, ~7 m long T-tail aircraft, or the
 * OBJ reader accepts broken input without naming the line. */
TEST(mesh_is_the_sailplane_and_reader_names_errors) {
  mlv_mesh me;
  ml_error err;
  ENSURE(mlv_mesh_default(&me, &err) == ML_OK);
  ENSURE_NEAR(me.bbox_max[1] - me.bbox_min[1], 18.0, 0.05); /* span */
  ENSURE_NEAR(me.bbox_max[0] - me.bbox_min[0], 7.0, 0.3);   /* length */
  ENSURE(-me.bbox_min[2] > 1.4);                            /* T-tail on top of the fin */
  ENSURE(me.n_tri > 100 && me.n_tri < 5000);                /* low-poly */
  mlv_mesh_free(&me);
  ENSURE(mlv_mesh_parse(&me, "v 0 0 0\nv 1 0 0\nf 1 2 3\n", "bad.obj", &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "bad.obj:3") != NULL);
  ENSURE(mlv_mesh_parse(&me, "v 0 0\n", "bad2.obj", &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "bad2.obj:1") != NULL);
  ENSURE(mlv_mesh_parse(&me, "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl gold\nf 1 2 3\n", "m.obj", &err) ==
         ML_EINPUT);
  ENSURE(strstr(err.msg, "m.obj:4") != NULL);
}

/* Edge pixels of the glider in a chase frame of the given anti-aliasing: the glider drawn
 * green (0,1,0) and then red (1,0,0), everything else alike, so D = green channel difference
 * is the glider's coverage of the pixel times its shading. An edge pixel touches a pixel with
 * D = 0 (background only); it is "intermediate" when D lies between 10 % and 90 % of the
 * largest D within two pixels (the full-coverage wing next to it). */
static int aa_edges(const ml_model *m, int aa, int *n_edge, int *n_mid) {
  mlv_options o = mlv_default_options();
  o.width = 320, o.height = 180;
  o.overlay = 0;
  o.aa = aa;
  ml_state s;
  ml_derived d;
  state_at(m, -20, 0, 1000, 0, &s, &d);
  frame g = {0}, r = {0};
  o.glider_rgb[0] = 0, o.glider_rgb[1] = 1, o.glider_rgb[2] = 0;
  if (draw(&g, m, &o, &s, &d, NULL) != 0) return -1;
  o.glider_rgb[0] = 1, o.glider_rgb[1] = 0, o.glider_rgb[2] = 0;
  if (draw(&r, m, &o, &s, &d, NULL) != 0) return -1;
  const int w = g.w, h = g.h;
  int *D = calloc((size_t)w * (size_t)h, sizeof *D);
  if (!D) return -1;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) D[y * w + x] = abs(px_at(&g, x, y)[1] - px_at(&r, x, y)[1]);
  *n_edge = *n_mid = 0;
  for (int y = 2; y < h - 2; y++)
    for (int x = 2; x < w - 2; x++) {
      int v = D[y * w + x];
      if (v == 0) continue;
      if (D[y * w + x - 1] && D[y * w + x + 1] && D[(y - 1) * w + x] && D[(y + 1) * w + x])
        continue;
      int full = 0;
      for (int j = -2; j <= 2; j++)
        for (int i = -2; i <= 2; i++) {
          int dv = D[(y + j) * w + x + i];
          full = full > dv ? full : dv;
        }
      if (full < 40) continue; /* a speck: no wing next to it to compare with */
      (*n_edge)++;
      *n_mid += v > 0.1 * full && v < 0.9 * full;
    }
  free(D);
  frame_free(&g);
  frame_free(&r);
  return 0;
}

/* If this fails, anti-aliasing does not smooth polygon edges: with --aa 4 most pixels along
 * the glider's outline against the ground must show partial coverage (a value between wing
 * and background), while without it the outline is a staircase of whole pixels (the check
 * that the measure can tell the two apart). */
TEST(anti_aliased_wing_edge_pixels) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  int e1, m1, e4, m4;
  ENSURE(aa_edges(m, 1, &e1, &m1) == 0);
  ENSURE(aa_edges(m, 4, &e4, &m4) == 0);
  fprintf(stderr, "aa 1: %d of %d edge pixels intermediate; aa 4: %d of %d\n", m1, e1, m4, e4);
  free(m);
  ENSURE(e1 > 50 && e4 > 50); /* the glider spans a good part of the frame */
  ENSURE(m4 > 0.6 * e4);
  ENSURE(m1 < 0.3 * e1); /* shading seams between triangles, not coverage */
  ENSURE(m4 > 3 * m1);
}

/* A straight track flown north at (x0..x1, y), h = 1000 m, with a constant C_Lm. */
static void straight_track(const ml_model *m, double y, double clm, mlv_track *tr, ml_state *s,
                           ml_derived *d) {
  tr->min_dt = 0.049;
  for (int k = 0; k <= 60; k++) {
    state_at(m, -70 + k, y, 1000, 0, s, d);
    s->t = 0.05 * k;
    d->CLm = clm;
    track_add(tr, s, d);
  }
}

/* the second glider's pale yellow body, lit from above */
static int is_glider2(const unsigned char *c) {
  return c[0] > 200 && c[1] > 170 && c[2] > 60 && c[2] < 170;
}

static int near_rgb(const unsigned char *c, const float want[3], int tol) {
  for (int i = 0; i < 3; i++)
    if (abs((int)c[i] - (int)lrintf(255 * want[i])) > tol) return 0;
  return 1;
}

/* If this fails, a comparison does not show two flights apart: on the map the ribbon of the
 * first flight must carry the first colour family at its C_Lm and the second flight's the
 * second family, each not the other's, and both gliders must be drawn where they are. */
TEST(compare_draws_two_ribbon_families) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  mlv_options o = map_view();
  o.clm_range = 0.05;
  o.glider_rgb[0] = 0, o.glider_rgb[1] = 1, o.glider_rgb[2] = 0;
  mlv_track ta = {0, 0, NULL, 0.049}, tb = {0, 0, NULL, 0.049};
  ml_state sa, sb;
  ml_derived da, db;
  straight_track(m, -25, 0.03, &ta, &sa, &da);
  straight_track(m, 25, -0.03, &tb, &sb, &db);
  ml_error err;
  frame f = {0};
  f.w = o.width, f.h = o.height;
  f.sc = mlv_scene_new(m, &o, &err);
  f.ctx = mlr_context_new(f.w, f.h, &err);
  f.rgba = malloc((size_t)f.w * (size_t)f.h * 4);
  ENSURE(f.sc && f.ctx && f.rgba);
  mlv_pose pose_a, pose_b;
  mlv_pose_of(&pose_a, &sa, &da);
  mlv_pose_of(&pose_b, &sb, &db);
  ENSURE(mlv_scene_build_pair(f.sc, &pose_a, &ta, &pose_b, &tb) == 0);
  ENSURE(mlr_render(f.ctx, f.sc, f.rgba, &err) == ML_OK);
  float a_own[3], a_other[3], b_own[3], b_other[3];
  mlv_clm_color_family(0, 0.03, 0.05, a_own);
  mlv_clm_color_family(1, 0.03, 0.05, a_other);
  mlv_clm_color_family(1, -0.03, 0.05, b_own);
  mlv_clm_color_family(0, -0.03, 0.05, b_other);
  int na = 0, nb = 0, na_x = 0, nb_x = 0, n = 0;
  for (int k = 5; k <= 45; k += 5) { /* along both ribbons, behind the gliders */
    double pa[3] = {-70 + k, -25, -1000}, pb[3] = {-70 + k, 25, -1000}, qa[2], qb[2];
    ENSURE(mlv_project(f.sc, pa, qa) && mlv_project(f.sc, pb, qb));
    const unsigned char *ca = px_at(&f, (int)qa[0], (int)qa[1]);
    const unsigned char *cb = px_at(&f, (int)qb[0], (int)qb[1]);
    na += near_rgb(ca, a_own, 6), na_x += near_rgb(ca, a_other, 40);
    nb += near_rgb(cb, b_own, 6), nb_x += near_rgb(cb, b_other, 40);
    n++;
  }
  int tot, ga = count_patch(&f, sa.x.r, 1, is_glider, &tot);
  fprintf(stderr, "ribbon A %d/%d own family (%d other), B %d/%d (%d other); glider A %d/9\n", na,
          n, na_x, nb, n, nb_x, ga);
  /* the second glider is pale yellow, not the first one's green */
  int gb_green = count_patch(&f, sb.x.r, 1, is_glider, &tot);
  int gb = count_patch(&f, sb.x.r, 1, is_glider2, &tot);
  frame_free(&f);
  mlv_track_free(&ta);
  mlv_track_free(&tb);
  free(m);
  ENSURE(na == n && nb == n);
  ENSURE(na_x == 0 && nb_x == 0);
  ENSURE(ga >= 5);
  ENSURE(gb_green == 0);
  ENSURE(gb >= 5);
}

/* If this fails, the force arrow is not the microlift force: with F_m set to a fifth of the
 * weight against z_B (positive C_Lm: upwards in level flight) the chase view must show the
 * arrow's shaft, in the full-strength colour of positive C_Lm, halfway along F_m from the
 * c.g. (the arrow is a span long at a quarter of the weight: 0.8 spans here), and nothing
 * there without --force-arrow or with F_m turned the other way. */
TEST(force_arrow_along_the_microlift_force) {
  ml_model *m = load("gust-practice");
  ENSURE(m);
  const double weight = m->ac.mass_kg * ML_G0;
  float pos[3];
  mlv_clm_color(0.05, 0.05, pos);
  int hits[3];
  for (int k = 0; k < 3; k++) { /* arrow on, off, F_m reversed */
    mlv_options o = mlv_default_options();
    o.width = 320, o.height = 180;
    o.overlay = 0;
    o.clm_range = 0.05;
    o.force_arrow = k != 1;
    ml_state s;
    ml_derived d;
    state_at(m, 0, 0, 600, 0, &s, &d);
    d.Fm_N = 0.2 * weight;
    d.F_m[0] = d.F_m[1] = 0, d.F_m[2] = k == 2 ? d.Fm_N : -d.Fm_N;
    d.CLm = k == 2 ? -0.05 : 0.05;
    frame f = {0};
    ENSURE(draw(&f, m, &o, &s, &d, NULL) == 0);
    /* halfway along the arrow: F_m from body to Earth axes (L^T), 0.4 spans from the c.g. */
    double fe[3], half = 0.4 * f.sc->glider_scale * 18.0 / (0.2 * weight);
    mlu_mat_t_vec(d.L, (double[3]){0, 0, -d.Fm_N}, fe);
    double mid[3] = {s.x.r[0] + half * fe[0], s.x.r[1] + half * fe[1], s.x.r[2] + half * fe[2]};
    double p[2];
    ENSURE(mlv_project(f.sc, mid, p));
    hits[k] = 0;
    for (int y = (int)p[1] - 1; y <= (int)p[1] + 1; y++)
      for (int x = (int)p[0] - 1; x <= (int)p[0] + 1; x++)
        if (x >= 0 && y >= 0 && x < f.w && y < f.h) hits[k] += near_rgb(px_at(&f, x, y), pos, 8);
    frame_free(&f);
  }
  free(m);
  fprintf(stderr, "arrow-coloured pixels at the shaft's middle: on %d, off %d, reversed %d\n",
          hits[0], hits[1], hits[2]);
  ENSURE(hits[0] >= 2);
  ENSURE(hits[1] == 0 && hits[2] == 0);
}

/* The yaw string from the cockpit: a red thread whose tail streams with the air. Sideslip to
 * the right (beta > 0: air from the right) blows the tail left of the head, to the left
 * (beta < 0) right of it, and with no slip it hangs under the head. Its red pixels: the
 * lowest ones (the tail, nearer the eye) against the highest (the head). A string drawn with
 * the wrong sign would tell the pilot to press the wrong pedal. */
static int is_string(const unsigned char *c) { return c[0] > 150 && c[1] < 60 && c[2] < 60; }

static int string_lean(const ml_model *m, double beta_deg, double *lean_px) {
  mlv_options o = mlv_default_options();
  o.width = 320, o.height = 180, o.camera = MLV_CAMERA_COCKPIT;
  o.overlay = 0;
  ml_state s;
  ml_derived d;
  ml_error err;
  ml_state_init(m, &s, &err);
  double r[3] = {0, 0, -800}, w[3] = {0, 0, 0};
  ml_state_set(m, &s, r, 12.0, 0.05, beta_deg * M_PI / 180, 0.0, 0.0, 0.0, w);
  ml_derive(m, &s, &d);
  frame f;
  int rc = draw(&f, m, &o, &s, &d, NULL);
  int top = f.h, bottom = -1;
  double x_top = 0, x_bottom = 0;
  for (int y = 0; rc == 0 && y < f.h; y++)
    for (int x = 0; x < f.w; x++)
      if (is_string(px_at(&f, x, y))) {
        if (y < top) top = y, x_top = x;
        if (y > bottom) bottom = y, x_bottom = x;
      }
  frame_free(&f);
  *lean_px = x_bottom - x_top;
  return rc == 0 && bottom > top + 3 ? 0 : -1;
}

TEST(cockpit_yaw_string_streams_with_the_air) {
  ml_model *m = load("calm-glide");
  ENSURE(m);
  double right, left, none;
  ENSURE(string_lean(m, 8.0, &right) == 0);
  ENSURE(string_lean(m, -8.0, &left) == 0);
  ENSURE(string_lean(m, 0.0, &none) == 0);
  fprintf(stderr, "yaw string tail - head: beta +8 %+.0f px, -8 %+.0f px, 0 %+.0f px\n", right,
          left, none);
  ENSURE(right < -3 && left > 3 && fabs(none) <= 2);
  free(m);
}

/* The scene draws a frame of any pose (the renderer's explicit input, as render's CSV reader
 * fills it): a glider at 1e8 m crashed inside OSMesa, a field region out to 1e18 m never
 * finished its ground grid (x += 10 m stands still there). At 1e5 and 9e5 m, inside the
 * scene's +-1e6 m, the chase camera shows the glider where the pose puts it; at 1e6 m and
 * beyond (1e8, 1e18, -1e300 m, and a region of 1e18 m) every camera draws a frame whose
 * vertices stay within MLV_MAX_COORD_M and are no more than at the origin plus the densest
 * grid the scene draws (1000 lines a direction, minor and major, two vertices a line): the
 * work does not grow with the distance. A failure (a crash, a hang until the test's timeout,
 * a vertex out of range, a vertex count growing) means a hostile trajectory can take the
 * renderer down, or a far flight is drawn somewhere else. */
TEST(scene_draws_far_positions) {
  ml_model *m = load("paper-case2");
  ENSURE(m);
  static const double far[][3] = {{1e5, -1e5, 1000}, {9e5, 9e5, 1000},   {1e6, -1e6, 1000},
                                  {1e8, 0, 1000},    {1e18, -1e18, 1e8}, {-1e300, 5, -1e300}};
  enum { N_FAR = sizeof far / sizeof far[0], GRID_VERTICES = 2 * 2 * 2 * 1001 };
  ml_state s;
  ml_derived d;
  state_at(m, 0, 0, 1000, 0, &s, &d);
  mlv_pose home;
  mlv_pose_of(&home, &s, &d);
  for (int cam = 0; cam < 4; cam++) {
    mlv_options o = mlv_default_options();
    o.width = 160, o.height = 90;
    o.camera = (mlv_camera_kind)cam;
    o.overlay = 0;
    o.glider_rgb[0] = 0, o.glider_rgb[1] = 1, o.glider_rgb[2] = 0;
    frame f0 = {0};
    ENSURE(draw_pose(&f0, m, &o, &home, NULL) == 0);
    int n_home = f0.sc->n_vert;
    frame_free(&f0);
    for (int k = 0; k < N_FAR; k++) {
      mlv_options ok = o;
      if (k == 4) ok.region[0] = -1e18, ok.region[1] = 1e18, ok.region[2] = 0, ok.region[3] = 1e18;
      mlv_pose p = home;
      p.r[0] = far[k][0], p.r[1] = far[k][1], p.r[2] = -far[k][2], p.h = far[k][2];
      mlv_track tr = {0, 0, NULL, 0};
      ENSURE(mlv_track_add(&tr, &home) == 0);
      p.t = 1;
      ENSURE(mlv_track_add(&tr, &p) == 0);
      p.t = 2;
      frame f = {0};
      int rc = draw_pose(&f, m, &ok, &p, &tr);
      float worst = 0;
      int n_vert = f.sc ? f.sc->n_vert : 0, seen = 9, total = 9;
      for (int i = 0; i < n_vert; i++)
        for (int j = 0; j < 3; j++) worst = fmaxf(worst, fabsf(f.sc->vert[i].p[j]));
      if (rc == 0 && k < 2 && cam == MLV_CAMERA_CHASE)
        seen = count_patch(&f, p.r, 1, is_glider, &total);
      frame_free(&f);
      mlv_track_free(&tr);
      fprintf(stderr,
              "camera %d at (%g, %g, %g) m: %d vertices (%d at the origin), %d of %d glider\n", cam,
              far[k][0], far[k][1], far[k][2], n_vert, n_home, seen, total);
      ENSURE(rc == 0);
      ENSURE(worst <= (float)MLV_MAX_COORD_M);
      ENSURE(n_vert <= n_home + GRID_VERTICES);
      ENSURE(total == 9 && seen >= 5);
    }
  }
  free(m);
}
