/* scene.c: the abstract scene (mlv_): vertex batches, a camera, texture images, built from
 * the model, a flight state and the track so far by plain C that knows no GL. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

/* ------------------------------------------------------------------ palette */

static const float k_zenith[3] = {0.24f, 0.45f, 0.78f};
static const float k_horizon[3] = {0.80f, 0.87f, 0.93f};
static const float k_haze[3] = {0.66f, 0.72f, 0.70f};
static const float k_ground[3] = {0.36f, 0.45f, 0.32f};
static const float k_up[3] = {0.97f, 0.50f, 0.10f};   /* updraft on the ground */
static const float k_down[3] = {0.22f, 0.42f, 0.85f}; /* downdraft */
static const float k_clm_neg[3] = {0.10f, 0.55f, 1.00f};
static const float k_clm_zero[3] = {0.96f, 0.96f, 0.92f};
static const float k_clm_pos[3] = {0.86f, 0.08f, 0.52f};

static float clampf(float x, float lo, float hi) { return x < lo ? lo : x > hi ? hi : x; }

static void mix3(const float a[3], const float b[3], float u, float out[3]) {
  for (int i = 0; i < 3; i++) out[i] = a[i] + (b[i] - a[i]) * u;
}

/* the second flight of a comparison: green, yellow, red (apart from the first family's blue,
 * white, magenta, and from the ground's grey-green and orange at the same C_Lm) */
static const float k_clm2_neg[3] = {0.00f, 0.62f, 0.30f};
static const float k_clm2_zero[3] = {1.00f, 0.86f, 0.00f};
static const float k_clm2_pos[3] = {0.78f, 0.00f, 0.05f};

void mlv_clm_color_family(int family, double clm, double range, float rgb[3]) {
  const float *neg = family ? k_clm2_neg : k_clm_neg, *zero = family ? k_clm2_zero : k_clm_zero,
              *pos = family ? k_clm2_pos : k_clm_pos;
  float u = range > 0 ? clampf((float)(clm / range), -1.0f, 1.0f) : 0.0f;
  if (u >= 0)
    mix3(zero, pos, u, rgb);
  else
    mix3(zero, neg, -u, rgb);
}

void mlv_clm_color(double clm, double range, float rgb[3]) {
  mlv_clm_color_family(0, clm, range, rgb);
}

/* the body colour of the second glider: pale yellow, of its ribbon's family */
static const float k_glider2[3] = {1.00f, 0.90f, 0.45f};

void mlv_updraft_color(double updraft, double umax, float rgb[3]) {
  float u = umax > 0 ? clampf((float)(updraft / umax), -1.0f, 1.0f) : 0.0f;
  /* a slight power curve keeps weak lift visible */
  if (u >= 0)
    mix3(k_ground, k_up, powf(u, 0.7f), rgb);
  else
    mix3(k_ground, k_down, powf(-u, 0.7f), rgb);
}

/* ------------------------------------------------------------------ options, cameras */

mlv_options mlv_default_options(void) {
  mlv_options o;
  memset(&o, 0, sizeof o);
  o.width = 1280;
  o.height = 720;
  o.camera = MLV_CAMERA_CHASE;
  o.clm_range = 0;
  o.plane_h_m = NAN;
  o.glider_rgb[0] = 0.96f, o.glider_rgb[1] = 0.96f, o.glider_rgb[2] = 0.94f;
  o.overlay = 1;
  o.aa = 1;
  return o;
}

static const char *const k_camera_names[] = {"chase", "overview", "top", "cockpit"};

/* the pilot's eye in body axes (m from the c.g.): the ASH-26E's seat is about 1.9 m ahead of
 * the c.g., the eye under the canopy about 0.5 m above the fuselage axis */
static const double k_eye_body[3] = {1.9, 0.0, -0.5};

int mlv_camera_parse(const char *name) {
  for (int i = 0; i < 4; i++)
    if (strcmp(name, k_camera_names[i]) == 0) return i;
  return -1;
}

const char *mlv_camera_name(mlv_camera_kind k) {
  return (int)k >= 0 && (int)k < 4 ? k_camera_names[k] : "?";
}

/* ------------------------------------------------------------------ pose and track */

void mlv_pose_of(mlv_pose *p, const ml_state *s, const ml_derived *d) {
  p->t = s->t;
  memcpy(p->r, s->x.r, sizeof p->r);
  memcpy(p->L, d->L, sizeof p->L);
  p->psi = d->psi;
  p->V = d->V;
  p->h = d->h;
  p->ht = d->ht;
  p->CLm = d->CLm;
  memcpy(p->F_m, d->F_m, sizeof p->F_m);
  p->Fm_N = d->Fm_N;
  p->updraft = d->updraft;
  p->nz = d->nz;
  memcpy(p->v_r, d->v_r, sizeof p->v_r);
}

int mlv_track_add(mlv_track *tr, const mlv_pose *pose) {
  if (tr->n > 0 && pose->t - tr->p[tr->n - 1].t < tr->min_dt) return 0;
  if (tr->n == tr->cap) {
    int nc = tr->cap ? tr->cap * 2 : 512;
    mlv_track_point *q = realloc(tr->p, (size_t)nc * sizeof *q);
    if (!q) return -1;
    tr->p = q;
    tr->cap = nc;
  }
  mlv_track_point *p = &tr->p[tr->n++];
  p->t = pose->t;
  for (int i = 0; i < 3; i++) {
    p->r[i] = pose->r[i];
    p->wing[i] = pose->L[1][i]; /* body y axis in Earth axes: row 1 of L */
  }
  p->CLm = pose->CLm;
  return 0;
}

void mlv_track_free(mlv_track *tr) {
  free(tr->p);
  tr->p = NULL;
  tr->n = tr->cap = 0;
}

/* ------------------------------------------------------------------ matrices */

static void look_at(const double eye[3], const double target[3], const double up[3], double m[16]) {
  double f[3], s[3], u[3];
  for (int i = 0; i < 3; i++) f[i] = target[i] - eye[i];
  double lf = mlu_norm(f);
  for (int i = 0; i < 3; i++) f[i] /= lf;
  mlu_cross(f, up, s);
  double ls = mlu_norm(s);
  for (int i = 0; i < 3; i++) s[i] /= ls;
  mlu_cross(s, f, u);
  memset(m, 0, 16 * sizeof m[0]);
  for (int i = 0; i < 3; i++) {
    m[i * 4 + 0] = s[i];
    m[i * 4 + 1] = u[i];
    m[i * 4 + 2] = -f[i];
  }
  m[12] = -mlu_dot(s, eye);
  m[13] = -mlu_dot(u, eye);
  m[14] = mlu_dot(f, eye);
  m[15] = 1;
}

static void perspective(double fovy_rad, double aspect, double n, double f, double m[16]) {
  double c = 1.0 / tan(fovy_rad / 2);
  memset(m, 0, 16 * sizeof m[0]);
  m[0] = c / aspect;
  m[5] = c;
  m[10] = (f + n) / (n - f);
  m[11] = -1;
  m[14] = 2 * f * n / (n - f);
}

static void ortho(double l, double r, double b, double t, double n, double f, double m[16]) {
  memset(m, 0, 16 * sizeof m[0]);
  m[0] = 2 / (r - l);
  m[5] = 2 / (t - b);
  m[10] = -2 / (f - n);
  m[12] = -(r + l) / (r - l);
  m[13] = -(t + b) / (t - b);
  m[14] = -(f + n) / (f - n);
  m[15] = 1;
}

static void mat_vec4(const double m[16], const double v[4], double out[4]) {
  for (int i = 0; i < 4; i++)
    out[i] = m[i] * v[0] + m[4 + i] * v[1] + m[8 + i] * v[2] + m[12 + i] * v[3];
}

int mlv_project(const mlv_scene *sc, const double r[3], double px[2]) {
  double v[4] = {r[0], r[1], r[2], 1}, e[4], c[4];
  mat_vec4(sc->view, v, e);
  mat_vec4(sc->proj, e, c);
  if (c[3] <= 1e-9) return 0;
  px[0] = (c[0] / c[3] + 1) * 0.5 * sc->opt.width;
  px[1] = (1 - c[1] / c[3]) * 0.5 * sc->opt.height;
  return e[2] < 0;
}

/* ------------------------------------------------------------------ building geometry */

static mlv_vertex *push(mlv_scene *sc) {
  if (sc->n_vert == sc->cap_vert) {
    int nc = sc->cap_vert ? sc->cap_vert * 2 : 16384;
    mlv_vertex *q = realloc(sc->vert, (size_t)nc * sizeof *q);
    if (!q) {
      sc->build_failed = 1;
      return NULL;
    }
    sc->vert = q;
    sc->cap_vert = nc;
  }
  mlv_vertex *v = &sc->vert[sc->n_vert++];
  memset(v, 0, sizeof *v);
  return v;
}

/* A coordinate the renderer can draw: within +-MLV_MAX_COORD_M (single-precision GL keeps
 * 0.06 m there; OSMesa crashed on positions of 1e8 m), 0 for a non-finite one. Every vertex,
 * the camera and the framed box pass through it, so any input gives a frame. */
static double drawable(double x) {
  return isfinite(x) ? fmax(-MLV_MAX_COORD_M, fmin(MLV_MAX_COORD_M, x)) : 0.0;
}

static void drawable3(const double r[3], double out[3]) {
  for (int i = 0; i < 3; i++) out[i] = drawable(r[i]);
}

static void vert(mlv_scene *sc, double x, double y, double z, const float rgb[3], float a) {
  mlv_vertex *v = push(sc);
  if (!v) return;
  v->p[0] = (float)drawable(x), v->p[1] = (float)drawable(y), v->p[2] = (float)drawable(z);
  v->c[0] = rgb[0], v->c[1] = rgb[1], v->c[2] = rgb[2], v->c[3] = a;
}

static void vert_uv(mlv_scene *sc, double x, double y, double z, const float rgb[3], float a,
                    float u, float w) {
  vert(sc, x, y, z, rgb, a);
  if (!sc->build_failed) {
    sc->vert[sc->n_vert - 1].uv[0] = u;
    sc->vert[sc->n_vert - 1].uv[1] = w;
  }
}

static mlv_batch *begin(mlv_scene *sc, mlv_prim prim) {
  if (sc->n_batch == sc->cap_batch) {
    int nc = sc->cap_batch ? sc->cap_batch * 2 : 32;
    mlv_batch *q = realloc(sc->batch, (size_t)nc * sizeof *q);
    if (!q) {
      sc->build_failed = 1;
      return &sc->scratch_batch;
    }
    sc->batch = q;
    sc->cap_batch = nc;
  }
  mlv_batch *b = &sc->batch[sc->n_batch++];
  memset(b, 0, sizeof *b);
  b->prim = prim;
  b->first = sc->n_vert;
  b->depth_test = 1;
  b->fog = 1;
  b->line_width = 1;
  return b;
}

static void end(mlv_scene *sc, mlv_batch *b) { b->count = sc->n_vert - b->first; }

/* a quad as two triangles: corners in order around it */
static void quad(mlv_scene *sc, const double p[4][3], const float rgb[4][3], const float a[4]) {
  static const int k[6] = {0, 1, 2, 0, 2, 3};
  for (int i = 0; i < 6; i++) vert(sc, p[k[i]][0], p[k[i]][1], p[k[i]][2], rgb[k[i]], a[k[i]]);
}

static void line(mlv_scene *sc, const double a[3], const double b[3], const float rgb[3],
                 float alpha) {
  vert(sc, a[0], a[1], a[2], rgb, alpha);
  vert(sc, b[0], b[1], b[2], rgb, alpha);
}

/* ------------------------------------------------------------------ text (overlay pixels) */

static int text_width(const char *s, int scale) { return (int)strlen(s) * 6 * scale; }

static void text(mlv_scene *sc, double x, double y, int scale, const float rgb[3], float a,
                 const char *s) {
  const float aw = (float)sc->font.w, ah = (float)sc->font.h;
  x = floor(x), y = floor(y);
  for (; *s; s++, x += 6 * scale) {
    int g = (unsigned char)*s - 32;
    if (g < 0 || g >= 95) g = '?' - 32;
    if (g == 0) continue;
    float u0 = (float)((g % MLV_FONT_COLS) * MLV_FONT_W) / aw;
    float v0 = (float)((g / MLV_FONT_COLS) * MLV_FONT_H) / ah;
    float u1 = u0 + 5.0f / aw, v1 = v0 + 8.0f / ah;
    double x1 = x + 5 * scale, y1 = y + 8 * scale;
    vert_uv(sc, x, y, 0, rgb, a, u0, v0);
    vert_uv(sc, x1, y, 0, rgb, a, u1, v0);
    vert_uv(sc, x1, y1, 0, rgb, a, u1, v1);
    vert_uv(sc, x, y, 0, rgb, a, u0, v0);
    vert_uv(sc, x1, y1, 0, rgb, a, u1, v1);
    vert_uv(sc, x, y1, 0, rgb, a, u0, v1);
  }
}

/* white text with a dark drop shadow, readable on sky and ground alike */
static void text_shadowed(mlv_scene *sc, double x, double y, int scale, const char *s) {
  static const float black[3] = {0, 0, 0}, white[3] = {1, 1, 1};
  text(sc, x + scale, y + scale, scale, black, 0.75f, s);
  text(sc, x, y, scale, white, 1.0f, s);
}

static void rect(mlv_scene *sc, double x0, double y0, double x1, double y1, const float rgb[3],
                 float a) {
  double p[4][3] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
  const float c[4][3] = {{rgb[0], rgb[1], rgb[2]},
                         {rgb[0], rgb[1], rgb[2]},
                         {rgb[0], rgb[1], rgb[2]},
                         {rgb[0], rgb[1], rgb[2]}};
  const float al[4] = {a, a, a, a};
  quad(sc, p, c, al);
}

/* ------------------------------------------------------------------ the field */

static void wind_at(const ml_model *m, double x, double y, double h, double *U, double *dUdx,
                    double *dUdy) {
  double r[3] = {x, y, -h}, w[3] = {0, 0, 0}, g[3][3] = {{0}};
  ml_wind_at(m, r, w, g);
  *U = -w[2];
  *dUdx = -g[2][0];
  *dUdy = -g[2][1];
}

enum { FIELD_TEX = 512 };

static int field_build(mlv_scene *sc) {
  const ml_model *m = sc->model;
  const double *R = sc->region;
  double h = m->init.h_m;
  double umax = 0;
  double *u = malloc(sizeof(double) * FIELD_TEX * FIELD_TEX);
  unsigned char *px = malloc((size_t)FIELD_TEX * FIELD_TEX * 4);
  /* about 10 m cells (columns and arrows keep their spacing), at most 64 x 64 */
  double side = fmax(R[1] - R[0], R[3] - R[2]);
  sc->coarse_n = (int)fmin(64.0, fmax(8.0, round(side / 10.5)));
  const int nc = sc->coarse_n;
  sc->coarse = malloc(sizeof(float) * 3 * (size_t)(nc * nc));
  if (!u || !px || !sc->coarse) {
    free(u);
    free(px);
    return -1;
  }
  /* texel (i, j): row i along x (north), column j along y (east), at texel centres */
  for (int i = 0; i < FIELD_TEX; i++)
    for (int j = 0; j < FIELD_TEX; j++) {
      double x = R[0] + (R[1] - R[0]) * (i + 0.5) / FIELD_TEX;
      double y = R[2] + (R[3] - R[2]) * (j + 0.5) / FIELD_TEX;
      double dx, dy;
      wind_at(m, x, y, h, &u[i * FIELD_TEX + j], &dx, &dy);
      umax = fmax(umax, fabs(u[i * FIELD_TEX + j]));
    }
  sc->field_umax = umax > 0.05 ? umax : 1.0;
  for (int k = 0; k < FIELD_TEX * FIELD_TEX; k++) {
    float c[3];
    mlv_updraft_color(u[k], sc->field_umax, c);
    for (int j = 0; j < 3; j++) px[4 * k + j] = (unsigned char)lrintf(c[j] * 255.0f);
    px[4 * k + 3] = 255;
  }
  free(u);
  sc->field.w = FIELD_TEX;
  sc->field.h = FIELD_TEX;
  sc->field.channels = 4;
  sc->field.pixels = px;
  sc->field.generation = 1;
  /* coarse grid for the curtain and the gradient arrows: U, dU/dx, dU/dy at cell centres */
  double gmax = 0;
  for (int i = 0; i < nc; i++)
    for (int j = 0; j < nc; j++) {
      double x = R[0] + (R[1] - R[0]) * (i + 0.5) / nc;
      double y = R[2] + (R[3] - R[2]) * (j + 0.5) / nc;
      double U, dx, dy;
      wind_at(m, x, y, h, &U, &dx, &dy);
      float *c = &sc->coarse[3 * (i * nc + j)];
      c[0] = (float)U, c[1] = (float)dx, c[2] = (float)dy;
      gmax = fmax(gmax, hypot(dx, dy));
    }
  sc->coarse_gmax = gmax;
  return 0;
}

/* ------------------------------------------------------------------ scene lifetime */

mlv_scene *mlv_scene_new(const ml_model *m, const mlv_options *opt, ml_error *err) {
  mlv_scene *sc = ml_zalloc(sizeof *sc, err);
  if (!sc) return NULL;
  sc->opt = *opt;
  sc->model = m;
  if (!sc->opt.title[0]) snprintf(sc->opt.title, sizeof sc->opt.title, "%s", m->name);
  if (mlv_mesh_default(&sc->mesh, err) != ML_OK) {
    free(sc);
    return NULL;
  }
  const ml_initial *in = &m->init;
  double reach = in->V_mps * m->duration_s; /* how far the flight can go, m */
  if (isfinite(opt->plane_h_m)) {
    sc->plane_h = opt->plane_h_m;
  } else {
    double below = fmax(25.0, 0.8 * m->duration_s);
    sc->plane_h = fmax(0.0, 5.0 * floor((in->h_m - below) / 5.0));
  }
  if (opt->region[1] > opt->region[0] && opt->region[3] > opt->region[2]) {
    memcpy(sc->region, opt->region, sizeof sc->region);
  } else {
    double R = fmin(fmax(reach, 300.0), 2000.0);
    double psi = in->psi_deg * M_PI / 180;
    double cx = in->x_m + 0.35 * reach * cos(psi), cy = in->y_m + 0.35 * reach * sin(psi);
    sc->region[0] = cx - R, sc->region[1] = cx + R;
    sc->region[2] = cy - R, sc->region[3] = cy + R;
  }
  {
    /* what the fixed cameras frame (the track may widen it): around the expected flight */
    double Rv = fmin(fmax(0.45 * reach, 60.0), 2000.0);
    double psi = in->psi_deg * M_PI / 180;
    double cx = in->x_m + 0.35 * reach * cos(psi), cy = in->y_m + 0.35 * reach * sin(psi);
    sc->view_box[0] = cx - Rv, sc->view_box[1] = cx + Rv;
    sc->view_box[2] = cy - Rv, sc->view_box[3] = cy + Rv;
  }
  sc->clm_range = opt->clm_range > 0 ? opt->clm_range : 0.05;
  if (mlv_font_atlas(&sc->font) || field_build(sc)) {
    mlv_scene_free(sc);
    ml_fail(err, ML_ERUNTIME, "out of memory");
    return NULL;
  }
  return sc;
}

void mlv_scene_free(mlv_scene *sc) {
  if (!sc) return;
  mlv_mesh_free(&sc->mesh);
  free(sc->vert);
  free(sc->batch);
  free(sc->font.pixels);
  free(sc->field.pixels);
  free(sc->coarse);
  free(sc);
}

/* ------------------------------------------------------------------ camera */

/* the box the fixed cameras frame: the view box (with the track so far), or the track alone
 * (with the state) for the overview image */
static void frame_box(const mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr, double b[4],
                      double *h_top) {
  *h_top = -drawable(pose->r[2]);
  if (sc->opt.fit_track) {
    b[0] = b[1] = drawable(pose->r[0]);
    b[2] = b[3] = drawable(pose->r[1]);
  } else {
    const double *vb = sc->opt.view_box;
    memcpy(b, (vb[1] > vb[0] && vb[3] > vb[2]) ? vb : sc->view_box, 4 * sizeof b[0]);
  }
  for (int k = 0; k < 2; k++) {
    const mlv_track *t = k ? sc->cmp_tr : tr;
    for (int i = 0; t && i < t->n; i++) {
      double r[3];
      drawable3(t->p[i].r, r);
      b[0] = fmin(b[0], r[0]), b[1] = fmax(b[1], r[0]);
      b[2] = fmin(b[2], r[1]), b[3] = fmax(b[3], r[1]);
      *h_top = fmax(*h_top, -r[2]);
    }
  }
  if (sc->cmp) {
    double r[3];
    drawable3(sc->cmp->r, r);
    b[0] = fmin(b[0], r[0]), b[1] = fmax(b[1], r[0]);
    b[2] = fmin(b[2], r[1]), b[3] = fmax(b[3], r[1]);
    *h_top = fmax(*h_top, -r[2]);
  }
  if (sc->opt.fit_track) {
    double pad = fmax(25.0, 0.15 * fmax(b[1] - b[0], b[3] - b[2]));
    b[0] -= pad, b[1] += pad, b[2] -= pad, b[3] += pad;
  }
}

/* The cameras: each sets the view, the projection, the clip planes and the box of detail,
 * and gives the eye (NED, m) and the fog's start and end (m); r: the glider, drawable. */
static void camera_cockpit(mlv_scene *sc, const mlv_pose *pose, const double r[3], double aspect,
                           double eye[3], double fog[2]) {
  double target[3], up[3];
  /* the pilot's eye: along the body x axis, head up along -z_B, so the horizon tilts and
   * pitches as the glider does; a 60 deg vertical field (about 90 deg across at 16:9) */
  double pe[3];
  mlu_mat_t_vec(pose->L, k_eye_body, pe);
  for (int i = 0; i < 3; i++) {
    eye[i] = r[i] + pe[i];
    target[i] = eye[i] + 100 * pose->L[0][i];
    up[i] = -pose->L[2][i];
  }
  sc->znear = 0.1, sc->zfar = 6000;
  look_at(eye, target, up, sc->view);
  perspective(60 * M_PI / 180, aspect, sc->znear, sc->zfar, sc->proj);
  fog[0] = 200, fog[1] = 4000;
  sc->detail_box[0] = r[0] - 300, sc->detail_box[1] = r[0] + 300;
  sc->detail_box[2] = r[1] - 300, sc->detail_box[3] = r[1] + 300;
}

static void camera_chase(mlv_scene *sc, const mlv_pose *pose, const double r[3], double aspect,
                         double eye[3], double fog[2]) {
  double target[3], up[3] = {0, 0, -1};
  /* behind and above along the heading, looking a little ahead of the glider */
  double c = cos(pose->psi), sn = sin(pose->psi);
  double az = pose->psi + M_PI + 35 * M_PI / 180; /* behind and to the left, 35 deg off */
  double back = 24, up_m = 9, mid[3] = {r[0], r[1], r[2]};
  if (sc->cmp) {
    /* two gliders: look at the point between them from far enough back that both (and a
     * span around each) stay in the 50 deg frame */
    double r2[3];
    drawable3(sc->cmp->r, r2);
    double sep = 0;
    for (int i = 0; i < 3; i++) {
      mid[i] = 0.5 * (r[i] + r2[i]);
      sep += (r2[i] - r[i]) * (r2[i] - r[i]);
    }
    sep = sqrt(sep);
    double k = fmax(1.0, (0.5 * sep + 12) / (24 * tan(20 * M_PI / 180)));
    back *= k, up_m *= k;
  }
  eye[0] = mid[0] + back * cos(az), eye[1] = mid[1] + back * sin(az), eye[2] = mid[2] - up_m;
  target[0] = mid[0] + 3 * c, target[1] = mid[1] + 3 * sn, target[2] = mid[2] + 1.5;
  fog[0] = 200, fog[1] = 4000;
  sc->znear = 0.5, sc->zfar = 6000;
  look_at(eye, target, up, sc->view);
  perspective(50 * M_PI / 180, aspect, sc->znear, sc->zfar, sc->proj);
  /* columns and arrows within 250 m: beyond, they are clutter in the haze */
  sc->detail_box[0] = mid[0] - 250, sc->detail_box[1] = mid[0] + 250;
  sc->detail_box[2] = mid[1] - 250, sc->detail_box[3] = mid[1] + 250;
}

/* The fixed cameras (top, or the oblique one), framing the track; *view_w: the metres across
 * the frame at the target, where the glider may be drawn larger than true size. */
static void camera_framed(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr, double aspect,
                          double eye[3], double fog[2], double *view_w) {
  double target[3], up[3] = {0, 0, -1};
  double b[4], h_top;
  frame_box(sc, pose, tr, b, &h_top);
  double cx = 0.5 * (b[0] + b[1]), cy = 0.5 * (b[2] + b[3]);
  double hx = 0.5 * (b[1] - b[0]), hy = 0.5 * (b[3] - b[2]);
  double m = 0.6 * fmax(hx, hy); /* columns and arrows: what is framed, and a margin */
  sc->detail_box[0] = b[0] - m, sc->detail_box[1] = b[1] + m;
  sc->detail_box[2] = b[2] - m, sc->detail_box[3] = b[3] + m;
  if (sc->opt.camera == MLV_CAMERA_TOP) {
    /* straight down, north up, east right; orthographic so that the map is to scale */
    double half_h = fmax(hx, hy / aspect) * 1.04;
    eye[0] = cx, eye[1] = cy, eye[2] = -(h_top + 300);
    target[0] = cx, target[1] = cy, target[2] = -sc->plane_h;
    double north[3] = {1, 0, 0};
    sc->znear = 1, sc->zfar = h_top - sc->plane_h + 600;
    look_at(eye, target, north, sc->view);
    ortho(-half_h * aspect, half_h * aspect, -half_h, half_h, sc->znear, sc->zfar, sc->proj);
    fog[0] = 1e6, fog[1] = 2e6;
    *view_w = 2 * half_h * aspect;
  } else {
    /* from behind and left of the initial heading, 30 deg down, fitting the box */
    double az = (sc->model->init.psi_deg + 30) * M_PI / 180, el = 30 * M_PI / 180;
    double look[3] = {cos(az) * cos(el), sin(az) * cos(el), sin(el)};
    double rad = hypot(hx, hy), fovy = 40 * M_PI / 180;
    double dist = rad / sin(0.5 * fovy * fmin(1.0, aspect)) * 0.85;
    target[0] = cx, target[1] = cy, target[2] = -0.5 * (sc->plane_h + h_top);
    for (int i = 0; i < 3; i++) eye[i] = target[i] - dist * look[i];
    sc->znear = fmax(0.5, 0.02 * dist), sc->zfar = dist * 4 + 4000;
    look_at(eye, target, up, sc->view);
    perspective(fovy, aspect, sc->znear, sc->zfar, sc->proj);
    fog[0] = 1.2 * dist, fog[1] = 4 * dist + 2500;
    *view_w = 2 * dist * tan(0.5 * fovy) * aspect;
  }
}

static void camera(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr) {
  const double aspect = (double)sc->opt.width / sc->opt.height;
  double r[3];
  drawable3(pose->r, r);
  double eye[3], fog[2] = {80, 2500}, view_w = 0;
  if (sc->opt.camera == MLV_CAMERA_COCKPIT)
    camera_cockpit(sc, pose, r, aspect, eye, fog);
  else if (sc->opt.camera == MLV_CAMERA_CHASE)
    camera_chase(sc, pose, r, aspect, eye, fog);
  else
    camera_framed(sc, pose, tr, aspect, eye, fog, &view_w);
  memcpy(sc->eye, eye, sizeof sc->eye);
  /* on the fixed cameras a true-size glider can be a few pixels: draw it (and the ribbon) at
   * least 1/10 of the frame across, and say so in the overlay */
  double span = sc->mesh.bbox_max[1] - sc->mesh.bbox_min[1];
  sc->glider_scale = view_w > 0 ? fmax(1.0, ceil(view_w / 10 / span)) : 1.0;
  sc->fog_start = (float)fog[0];
  sc->fog_end = (float)fog[1];
  memcpy(sc->fog_rgb, k_horizon, sizeof sc->fog_rgb);
  memcpy(sc->clear_rgb, k_horizon, sizeof sc->clear_rgb);
  /* sun high in the south-west, so the chase view sees the lit upper wing */
  double sun[3] = {-0.45, -0.35, -0.82}, ls = mlu_norm(sun);
  for (int i = 0; i < 3; i++) sc->sun_dir[i] = (float)(sun[i] / ls);
  sc->ambient = 0.42f;
  sc->diffuse = 0.68f;
}

/* ------------------------------------------------------------------ the parts of a frame */

static void sky(mlv_scene *sc) {
  mlv_batch *b = begin(sc, MLV_TRIANGLES);
  b->depth_test = 0;
  b->fog = 0;
  /* below -6 deg the plane always covers the dome: not drawn (fill rate) */
  static const double el_deg[] = {-6, -2, 0, 4, 12, 25, 45, 70, 90};
  enum { NEL = (int)(sizeof el_deg / sizeof el_deg[0]), NAZ = 24 };
  float col[NEL][3];
  for (int k = 0; k < NEL; k++) {
    double e = el_deg[k];
    if (e < 0)
      mix3(k_horizon, k_haze, (float)fmin(1.0, -e / 8.0), col[k]);
    else
      mix3(k_horizon, k_zenith, powf((float)(e / 90.0), 0.55f), col[k]);
  }
  double R = 0.4 * sc->zfar;
  for (int k = 0; k + 1 < NEL; k++) {
    double e0 = el_deg[k] * M_PI / 180, e1 = el_deg[k + 1] * M_PI / 180;
    for (int a = 0; a < NAZ; a++) {
      double a0 = 2 * M_PI * a / NAZ, a1 = 2 * M_PI * (a + 1) / NAZ;
      double p[4][3] = {
          {cos(e0) * cos(a0), cos(e0) * sin(a0), -sin(e0)},
          {cos(e0) * cos(a1), cos(e0) * sin(a1), -sin(e0)},
          {cos(e1) * cos(a1), cos(e1) * sin(a1), -sin(e1)},
          {cos(e1) * cos(a0), cos(e1) * sin(a0), -sin(e1)},
      };
      for (int i = 0; i < 4; i++)
        for (int j = 0; j < 3; j++) p[i][j] = sc->eye[j] + R * p[i][j];
      const float c[4][3] = {{col[k][0], col[k][1], col[k][2]},
                             {col[k][0], col[k][1], col[k][2]},
                             {col[k + 1][0], col[k + 1][1], col[k + 1][2]},
                             {col[k + 1][0], col[k + 1][1], col[k + 1][2]}};
      const float al[4] = {1, 1, 1, 1};
      quad(sc, p, c, al);
    }
  }
  end(sc, b);
}

static void ground(mlv_scene *sc) {
  const double *R = sc->region;
  const double z = -sc->plane_h;
  /* the plane around the field, in tiles (so that per-vertex fog reads right) that leave out
   * the field itself: filling it twice would cost fill rate */
  mlv_batch *b = begin(sc, MLV_TRIANGLES);
  double cx = 0.5 * (R[0] + R[1]), cy = 0.5 * (R[2] + R[3]);
  double half = fmax(3000.0, 0.3 * sc->zfar);
  enum { NT = 6, NE = 2 * NT + 2 };
  double ex[NE], ey[NE]; /* tile edges: NT tiles out to each side, the field in the middle */
  for (int k = 0; k <= NT; k++) {
    double u = (double)k / NT;
    ex[k] = cx - half + (R[0] - (cx - half)) * u;
    ex[NE - 1 - k] = cx + half - (cx + half - R[1]) * u;
    ey[k] = cy - half + (R[2] - (cy - half)) * u;
    ey[NE - 1 - k] = cy + half - (cy + half - R[3]) * u;
  }
  const float al[4] = {1, 1, 1, 1};
  const float gc[4][3] = {{k_ground[0], k_ground[1], k_ground[2]},
                          {k_ground[0], k_ground[1], k_ground[2]},
                          {k_ground[0], k_ground[1], k_ground[2]},
                          {k_ground[0], k_ground[1], k_ground[2]}};
  for (int i = 0; i + 1 < NE; i++)
    for (int j = 0; j + 1 < NE; j++) {
      if (i == NT && j == NT) continue; /* the field */
      double p[4][3] = {{ex[i], ey[j], z},
                        {ex[i + 1], ey[j], z},
                        {ex[i + 1], ey[j + 1], z},
                        {ex[i], ey[j + 1], z}};
      quad(sc, p, gc, al);
    }
  end(sc, b);
  /* the field: updraft colour (texture), a little above the plane */
  b = begin(sc, MLV_TRIANGLES);
  b->texture = MLV_TEX_FIELD;
  enum { NF = 8 };
  static const float white[3] = {1, 1, 1};
  for (int i = 0; i < NF; i++)
    for (int j = 0; j < NF; j++) {
      float u0 = (float)i / NF, u1 = (float)(i + 1) / NF; /* texture rows run along x */
      float v0 = (float)j / NF, v1 = (float)(j + 1) / NF;
      double x0 = R[0] + (R[1] - R[0]) * u0, x1 = R[0] + (R[1] - R[0]) * u1;
      double y0 = R[2] + (R[3] - R[2]) * v0, y1 = R[2] + (R[3] - R[2]) * v1;
      double zz = z - 0.02;
      /* GL texture coordinates: s along a row (our y), t across rows (our x) */
      vert_uv(sc, x0, y0, zz, white, 1, v0, u0);
      vert_uv(sc, x1, y0, zz, white, 1, v0, u1);
      vert_uv(sc, x1, y1, zz, white, 1, v1, u1);
      vert_uv(sc, x0, y0, zz, white, 1, v0, u0);
      vert_uv(sc, x1, y1, zz, white, 1, v1, u1);
      vert_uv(sc, x0, y1, zz, white, 1, v1, u0);
    }
  end(sc, b);
}

enum { MAX_GRID_LINES = 1000 };

static void grid(mlv_scene *sc) {
  const double *R = sc->region;
  const double z = -sc->plane_h - 0.06;
  static const float dark[3] = {0.08f, 0.10f, 0.08f};
  for (int major = 0; major < 2; major++) {
    mlv_batch *b = begin(sc, MLV_LINES);
    b->blend = 1;
    b->line_width = major ? 1.6f : 1.0f;
    double step = major ? 50 : 10;
    float a = major ? 0.45f : 0.20f;
    /* lines counted, not stepped (x += 10 stands still at 1e18), over the drawable part of
     * the region, and at most MAX_GRID_LINES of them a direction (else none: a grid that
     * dense is a grey sheet) */
    double x0 = drawable(R[0]), x1 = drawable(R[1]), y0 = drawable(R[2]), y1 = drawable(R[3]);
    double kx0 = ceil(x0 / step), kx1 = floor(x1 / step);
    double ky0 = ceil(y0 / step), ky1 = floor(y1 / step);
    if (kx1 - kx0 > MAX_GRID_LINES || ky1 - ky0 > MAX_GRID_LINES) {
      end(sc, b);
      continue;
    }
    for (long k = (long)kx0; k <= (long)kx1; k++) {
      if (!major && k % 5 == 0) continue; /* under a major line */
      double p0[3] = {(double)k * step, y0, z}, p1[3] = {(double)k * step, y1, z};
      line(sc, p0, p1, dark, a);
    }
    for (long k = (long)ky0; k <= (long)ky1; k++) {
      if (!major && k % 5 == 0) continue;
      double p0[3] = {x0, (double)k * step, z}, p1[3] = {x1, (double)k * step, z};
      line(sc, p0, p1, dark, a);
    }
    end(sc, b);
  }
}

/* arrows along the updraft gradient (towards stronger lift), length by its strength */
static void gradient_arrows(mlv_scene *sc) {
  if (sc->coarse_gmax < 1e-4) return;
  const double *R = sc->region;
  const double z = -sc->plane_h - 0.1;
  const int nc = sc->coarse_n;
  const double cell = fmin(R[1] - R[0], R[3] - R[2]) / nc;
  static const float col[3] = {1.0f, 0.97f, 0.85f};
  mlv_batch *b = begin(sc, MLV_LINES);
  b->blend = 1;
  b->line_width = 1.4f;
  for (int i = 0; i < nc; i++)
    for (int j = 0; j < nc; j++) {
      const float *c = &sc->coarse[3 * (i * nc + j)];
      double g = hypot(c[1], c[2]);
      if (g < 0.08 * sc->coarse_gmax) continue;
      double x = R[0] + (R[1] - R[0]) * (i + 0.5) / nc;
      double y = R[2] + (R[3] - R[2]) * (j + 0.5) / nc;
      if (x < sc->detail_box[0] || x > sc->detail_box[1] || y < sc->detail_box[2] ||
          y > sc->detail_box[3])
        continue;
      double len = 0.85 * cell * g / sc->coarse_gmax;
      double ux = c[1] / g, uy = c[2] / g;
      double t0[3] = {x - 0.5 * len * ux, y - 0.5 * len * uy, z};
      double t1[3] = {x + 0.5 * len * ux, y + 0.5 * len * uy, z};
      line(sc, t0, t1, col, 0.8f);
      double hl = fmin(0.35 * len, 0.25 * cell);
      for (int side = -1; side <= 1; side += 2) {
        double hx = -ux * 0.8 - side * uy * 0.6, hy = -uy * 0.8 + side * ux * 0.6;
        double h1[3] = {t1[0] + hl * hx, t1[1] + hl * hy, z};
        line(sc, t1, h1, col, 0.8f);
      }
    }
  end(sc, b);
}

/* translucent columns standing in the lift, one every other coarse cell, as strong (opaque) as the
 * updraft and fading upwards; they face the camera. (Curtains across the whole field looked
 * alike but cost several times the fill, which is what llvmpipe spends its time on.) */
static void columns(mlv_scene *sc, double h_top) {
  const double *R = sc->region;
  const double umax = sc->field_umax;
  const double z0 = -sc->plane_h, z1 = -h_top;
  const int nc = sc->coarse_n;
  const double cell = fmin(R[1] - R[0], R[3] - R[2]) / nc;
  const double half_w = 0.16 * cell;
  mlv_batch *b = begin(sc, MLV_TRIANGLES);
  b->blend = 1;
  static const float base[3] = {1.0f, 0.62f, 0.22f}, top[3] = {1.0f, 0.90f, 0.70f};
  for (int i = 0; i < nc; i += 2)
    for (int j = 1; j < nc; j += 2) {
      float u = sc->coarse[3 * (i * nc + j)];
      if (u < 0.12 * umax) continue;
      double x = R[0] + (R[1] - R[0]) * (i + 0.5) / nc;
      double y = R[2] + (R[3] - R[2]) * (j + 0.5) / nc;
      if (x < sc->detail_box[0] || x > sc->detail_box[1] || y < sc->detail_box[2] ||
          y > sc->detail_box[3])
        continue;
      double vx = x - sc->eye[0], vy = y - sc->eye[1], dist = hypot(vx, vy);
      /* near the eye a column would fill the frame: fade out from 40 m, drop within 12 m */
      if (dist < 12) continue;
      float fade = clampf((float)((dist - 12) / 28), 0, 1);
      double ox = dist > 1e-6 ? -vy / dist * half_w : half_w,
             oy = dist > 1e-6 ? vx / dist * half_w : 0;
      float a = 0.45f * fade * clampf((float)(u / umax), 0, 1);
      double p[4][3] = {
          {x - ox, y - oy, z0}, {x + ox, y + oy, z0}, {x + ox, y + oy, z1}, {x - ox, y - oy, z1}};
      const float c[4][3] = {{base[0], base[1], base[2]},
                             {base[0], base[1], base[2]},
                             {top[0], top[1], top[2]},
                             {top[0], top[1], top[2]}};
      const float al[4] = {a, a, 0.05f * a, 0.05f * a};
      quad(sc, p, c, al);
    }
  end(sc, b);
}

/* The yaw string, from the cockpit: a red thread taped to the canopy 0.8 m ahead of the eye
 * and a little below it, 0.25 m long, streaming back with the relative air (-v_r in body
 * axes): air from the right (beta > 0) blows its tail to the left. Drawn last, over
 * everything, a few pixels wide so that a terminal's few pixels still show it. */
static void yaw_string(mlv_scene *sc, const mlv_pose *pose) {
  if (sc->opt.camera != MLV_CAMERA_COCKPIT || pose != sc->cur) return;
  const double head_b[3] = {k_eye_body[0] + 0.8, 0.0, k_eye_body[2] + 0.1};
  const double *v_r = pose->v_r;
  double V = sqrt(v_r[0] * v_r[0] + v_r[1] * v_r[1] + v_r[2] * v_r[2]);
  if (!(V > 0.1)) return;
  double tail_b[3], head[3], tail[3];
  for (int i = 0; i < 3; i++) tail_b[i] = head_b[i] - 0.25 * v_r[i] / V;
  tail_b[2] = head_b[2] + 0.02; /* it lies on the canopy, just behind and below the head */
  mlu_mat_t_vec(pose->L, head_b, head);
  mlu_mat_t_vec(pose->L, tail_b, tail);
  double r[3];
  drawable3(pose->r, r);
  for (int i = 0; i < 3; i++) {
    head[i] += r[i];
    tail[i] += r[i];
  }
  mlv_batch *b = begin(sc, MLV_LINES);
  b->line_width = (float)fmax(2.0, sc->opt.height / 90.0);
  b->depth_test = 0;
  static const float red[3] = {0.9f, 0.1f, 0.1f};
  line(sc, head, tail, red, 1.0f);
  end(sc, b);
}

/* the glider, its shadow, the line down to it */
static void glider(mlv_scene *sc, const mlv_pose *pose, const float body[3]) {
  const mlv_mesh *me = &sc->mesh;
  const double *r = pose->r, k = sc->glider_scale;
  mlv_batch *b = begin(sc, MLV_TRIANGLES);
  b->lit = 1;
  /* from the cockpit only the nose ahead of the eye is seen (the rest is behind it, or the
   * inside of the canopy) */
  const int cockpit = sc->opt.camera == MLV_CAMERA_COCKPIT && pose == sc->cur;
  for (int t = 0; t < me->n_tri; t++) {
    const double ahead = k_eye_body[0] + 0.3;
    if (cockpit &&
        (me->pos[t][0][0] < ahead || me->pos[t][1][0] < ahead || me->pos[t][2][0] < ahead))
      continue;
    double nb[3] = {me->normal[t][0], me->normal[t][1], me->normal[t][2]}, n[3];
    mlu_mat_t_vec(pose->L, nb, n); /* body to Earth: L^T */
    const float *rgb = me->is_body[t] ? body : me->rgb[t];
    for (int c = 0; c < 3; c++) {
      double pb[3] = {k * me->pos[t][c][0], k * me->pos[t][c][1], k * me->pos[t][c][2]}, pe[3];
      mlu_mat_t_vec(pose->L, pb, pe);
      mlv_vertex *v = push(sc);
      if (!v) return;
      for (int j = 0; j < 3; j++) {
        v->p[j] = (float)drawable(r[j] + pe[j]);
        v->n[j] = (float)n[j];
        v->c[j] = rgb[j];
      }
      v->c[3] = 1;
    }
  }
  end(sc, b);
  /* shadow: the upward-facing triangles flattened onto the plane */
  b = begin(sc, MLV_TRIANGLES);
  b->blend = 1;
  static const float black[3] = {0, 0, 0};
  const double zs = -sc->plane_h - 0.15;
  for (int t = 0; t < me->n_tri; t++) {
    double nb[3] = {me->normal[t][0], me->normal[t][1], me->normal[t][2]}, n[3];
    mlu_mat_t_vec(pose->L, nb, n);
    if (n[2] > -0.05) continue;
    for (int c = 0; c < 3; c++) {
      double pb[3] = {k * me->pos[t][c][0], k * me->pos[t][c][1], k * me->pos[t][c][2]}, pe[3];
      mlu_mat_t_vec(pose->L, pb, pe);
      vert(sc, r[0] + pe[0], r[1] + pe[1], zs, black, 0.42f);
    }
  }
  end(sc, b);
  b = begin(sc, MLV_LINES);
  b->blend = 1;
  b->line_width = 1.2f;
  double foot[3] = {r[0], r[1], zs};
  line(sc, r, foot, black, 0.45f);
  end(sc, b);
}

/* The microlift force at the glider: an arrow from the c.g. along F_m (body to Earth axes:
 * L^T), a span long at a quarter of the weight (at most 1.2 spans, so that its head stays in
 * the chase camera's frame), in the ribbon's colour for the sign of C_Lm at full strength,
 * so that what the ribbon records is seen as it acts. From the cockpit it would start
 * behind the eye: not drawn there. */
static void force_arrow(mlv_scene *sc, const mlv_pose *pose) {
  if (!sc->opt.force_arrow || sc->opt.camera == MLV_CAMERA_COCKPIT) return;
  const double span = sc->glider_scale * (sc->mesh.bbox_max[1] - sc->mesh.bbox_min[1]);
  const double weight = sc->model->ac.mass_kg * ML_G0;
  const double len = fmin(span * pose->Fm_N / (0.25 * weight), 1.2 * span);
  if (!(len > 0.05 * span)) return; /* too short to see */
  double fe[3], ye[3], yb[3] = {0, 1, 0};
  mlu_mat_t_vec(pose->L, pose->F_m, fe);
  mlu_mat_t_vec(pose->L, yb, ye);
  double n = mlu_norm(fe), u[3], side[3];
  for (int j = 0; j < 3; j++) u[j] = fe[j] / n;
  /* the head's barbs in the plane of the arrow and the wing */
  double yu = mlu_dot(ye, u);
  for (int j = 0; j < 3; j++) side[j] = ye[j] - yu * u[j];
  double ns = mlu_norm(side);
  if (ns < 1e-9) side[0] = 1, side[1] = side[2] = 0, ns = 1;
  const double *r = pose->r;
  double tip[3], barb[2][3];
  for (int j = 0; j < 3; j++) {
    tip[j] = r[j] + len * u[j];
    for (int k = 0; k < 2; k++)
      barb[k][j] = tip[j] - 0.3 * len * u[j] + (k ? 1 : -1) * 0.15 * len * side[j] / ns;
  }
  float rgb[3];
  mlv_clm_color(pose->CLm >= 0 ? sc->clm_range : -sc->clm_range, sc->clm_range, rgb);
  mlv_batch *b = begin(sc, MLV_LINES);
  b->line_width = 2.5f;
  line(sc, r, tip, rgb, 1.0f);
  for (int k = 0; k < 2; k++) line(sc, tip, barb[k], rgb, 1.0f);
  end(sc, b);
}

/* the track so far: ribbon along the wings coloured by C_Lm, shadow, drop lines each second */
static void track(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr, int family) {
  int n = tr ? tr->n : 0;
  if (n < 1) return;
  const double half = 0.9 * sc->glider_scale, zs = -sc->plane_h - 0.12;
  mlv_batch *b = begin(sc, MLV_TRIANGLES);
  for (int i = 0; i < n; i++) {
    const mlv_track_point *p = &tr->p[i];
    const double *r1 = (i + 1 < n) ? tr->p[i + 1].r : pose->r;
    const double *w1 = (i + 1 < n) ? tr->p[i + 1].wing : pose->L[1];
    double c1 = (i + 1 < n) ? tr->p[i + 1].CLm : pose->CLm;
    if (i + 1 == n && pose->t - p->t <= 0) break;
    float ca[3], cb[3];
    mlv_clm_color_family(family, p->CLm, sc->clm_range, ca);
    mlv_clm_color_family(family, c1, sc->clm_range, cb);
    double q[4][3];
    for (int j = 0; j < 3; j++) {
      q[0][j] = p->r[j] - half * p->wing[j];
      q[1][j] = p->r[j] + half * p->wing[j];
      q[2][j] = r1[j] + half * w1[j];
      q[3][j] = r1[j] - half * w1[j];
    }
    const float c[4][3] = {
        {ca[0], ca[1], ca[2]}, {ca[0], ca[1], ca[2]}, {cb[0], cb[1], cb[2]}, {cb[0], cb[1], cb[2]}};
    const float al[4] = {1, 1, 1, 1};
    quad(sc, q, c, al);
  }
  end(sc, b);
  /* shadow strip on the plane, across the horizontal track */
  b = begin(sc, MLV_TRIANGLES);
  b->blend = 1;
  static const float black[3] = {0, 0, 0};
  for (int i = 0; i + 1 <= n; i++) {
    const double *r0 = tr->p[i].r;
    const double *r1 = (i + 1 < n) ? tr->p[i + 1].r : pose->r;
    double dx = r1[0] - r0[0], dy = r1[1] - r0[1], l = hypot(dx, dy);
    if (l < 1e-6) continue;
    double nx = -dy / l * 0.7 * sc->glider_scale, ny = dx / l * 0.7 * sc->glider_scale;
    double q[4][3] = {{r0[0] - nx, r0[1] - ny, zs},
                      {r0[0] + nx, r0[1] + ny, zs},
                      {r1[0] + nx, r1[1] + ny, zs},
                      {r1[0] - nx, r1[1] - ny, zs}};
    const float c[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const float al[4] = {0.3f, 0.3f, 0.3f, 0.3f};
    quad(sc, q, c, al);
  }
  end(sc, b);
  b = begin(sc, MLV_LINES);
  b->blend = 1;
  double next = ceil(tr->p[0].t);
  for (int i = 0; i < n; i++) {
    if (tr->p[i].t + 1e-9 < next) continue;
    next = floor(tr->p[i].t + 1e-9) + 1;
    double foot[3] = {tr->p[i].r[0], tr->p[i].r[1], zs};
    line(sc, tr->p[i].r, foot, black, 0.25f);
  }
  end(sc, b);
}

/* metre marks: labels of the 50 m lines near the glider (or the frame centre) */
/* metre marks: labels of the 50 m lines through the 50 m crossing nearest the glider, each
 * kept clear of the one drawn before it */
static void grid_labels(mlv_scene *sc, const mlv_pose *pose, int scale) {
  double R[4], z = -sc->plane_h, r[3];
  for (int i = 0; i < 4; i++) R[i] = drawable(sc->region[i]);
  drawable3(pose->r, r);
  double gx = 50 * round(r[0] / 50), gy = 50 * round(r[1] / 50);
  double reach = sc->opt.camera == MLV_CAMERA_CHASE ? 150 : 1e9;
  char buf[32];
  for (int axis = 0; axis < 2; axis++) {
    double last[2] = {-1e9, -1e9};
    const double k0 = ceil(R[2 * axis] / 50), k1 = floor(R[2 * axis + 1] / 50);
    if (k1 - k0 > MAX_GRID_LINES) continue; /* no grid drawn (grid()): no labels */
    for (long k = (long)k0; k <= (long)k1; k++) {
      double v = 50.0 * (double)k;
      if (fabs(v - r[axis]) > reach) continue;
      if (axis == 1 && fabs(v - gy) < 1e-9) continue; /* the crossing has its x label */
      double p[3] = {axis ? fmin(fmax(gx, R[0]), R[1]) : v, axis ? v : fmin(fmax(gy, R[2]), R[3]),
                     z},
             px[2];
      if (!mlv_project(sc, p, px)) continue;
      snprintf(buf, sizeof buf, "%c %.0f m", axis ? 'y' : 'x', v);
      int w = text_width(buf, scale);
      if (px[0] < 0 || px[1] < 0 || px[0] > sc->opt.width - w || px[1] > sc->opt.height - 12)
        continue;
      if (fabs(px[0] - last[0]) < w + 8 * scale && fabs(px[1] - last[1]) < 12 * scale) continue;
      /* not under the readout (top left) or the legend (bottom right) */
      if (px[0] < 200 * scale && px[1] < 72 * scale) continue;
      int legend_h = sc->cmp ? 113 : 82; /* a comparison has a bar more */
      if (px[0] + w > sc->opt.width - 135 * scale &&
          px[1] + 12 * scale > sc->opt.height - legend_h * scale)
        continue;
      text_shadowed(sc, px[0] + 2, px[1] + 2, scale, buf);
      last[0] = px[0], last[1] = px[1];
    }
  }
}

/* is_clm: 0 updraft, 1 the first C_Lm family, 2 the second */
static void color_bar(mlv_scene *sc, double x, double y, double w, double h, int is_clm,
                      double range) {
  static const float black[3] = {0, 0, 0};
  rect(sc, x - 1, y - 1, x + w + 1, y + h + 1, black, 0.8f);
  enum { NSEG = 32 };
  for (int k = 0; k < NSEG; k++) {
    double v0 = -range + 2 * range * k / NSEG, v1 = -range + 2 * range * (k + 1) / NSEG;
    float c0[3], c1[3];
    if (is_clm) {
      mlv_clm_color_family(is_clm - 1, v0, range, c0);
      mlv_clm_color_family(is_clm - 1, v1, range, c1);
    } else {
      mlv_updraft_color(v0, range, c0);
      mlv_updraft_color(v1, range, c1);
    }
    double xa = x + w * k / NSEG, xb = x + w * (k + 1) / NSEG;
    double p[4][3] = {{xa, y, 0}, {xb, y, 0}, {xb, y + h, 0}, {xa, y + h, 0}};
    const float c[4][3] = {
        {c0[0], c0[1], c0[2]}, {c1[0], c1[1], c1[2]}, {c1[0], c1[1], c1[2]}, {c0[0], c0[1], c0[2]}};
    const float al[4] = {1, 1, 1, 1};
    quad(sc, p, c, al);
  }
}

/* The readout of the flight (and of the second flight of a comparison) at the top left,
 * text scale S, line height lh, into the font batch begun. */
static void readout(mlv_scene *sc, const mlv_pose *pose, int S, int lh) {
  const int two = sc->cmp != NULL;
  char line1[96];
  double x = 12 * S, y = 11 * S;
  if (two)
    snprintf(line1, sizeof line1, "%.12s: %.12s vs %.12s", sc->opt.title, sc->opt.labels[0],
             sc->opt.labels[1]);
  else
    snprintf(line1, sizeof line1, "%.40s", sc->opt.title);
  text_shadowed(sc, x, y, S, line1);
  snprintf(line1, sizeof line1, "t    %7.2f s   cam %s", pose->t, mlv_camera_name(sc->opt.camera));
  text_shadowed(sc, x, y + lh, S, line1);
  snprintf(line1, sizeof line1, "V    %7.2f m/s h %8.2f m", pose->V, pose->h);
  text_shadowed(sc, x, y + 2 * lh, S, line1);
  snprintf(line1, sizeof line1, "h_t  %7.2f m   U %+6.2f m/s", pose->ht, pose->updraft);
  text_shadowed(sc, x, y + 3 * lh, S, line1);
  snprintf(line1, sizeof line1, "C_Lm %+7.4f   n %6.2f g", pose->CLm, pose->nz);
  text_shadowed(sc, x, y + 4 * lh, S, line1);
  if (two) {
    /* the second flight, under its label: what differs at a glance */
    snprintf(line1, sizeof line1, "%.12s: h %.1f C_Lm %+.4f", sc->opt.labels[1], sc->cmp->h,
             sc->cmp->CLm);
    text_shadowed(sc, x, y + 5 * lh, S, line1);
  }
}

static void overlay(mlv_scene *sc, const mlv_pose *pose) {
  const int W = sc->opt.width, H = sc->opt.height;
  const int S = H >= 600 ? 2 : 1; /* text scale */
  const int lh = 11 * S;          /* line height */
  static const float panel[3] = {0.02f, 0.04f, 0.08f};
  mlv_batch *b = begin(sc, MLV_TRIANGLES);
  b->overlay = 1;
  b->blend = 1;
  b->depth_test = 0;
  b->fog = 0;
  /* panel behind the readout, legend bars */
  const int two = sc->cmp != NULL; /* a comparison: a readout line and a bar more */
  int pw = (29 + 6 * two) * 6 * S + 12 * S, ph = (5 + two) * lh + 8 * S;
  rect(sc, 6 * S, 6 * S, 6 * S + pw, 6 * S + ph, panel, 0.55f);
  double bw = 110 * S, bh = 7 * S;
  double bx = W - bw - 14 * S, by1 = H - 2 * (bh + 24 * S) - 4 * S, by2 = H - (bh + 24 * S) - 4 * S;
  double by0 = by1 - (bh + 24 * S); /* the second flight's bar, above the first */
  rect(sc, bx - 8 * S, (two ? by0 : by1) - 14 * S, W - 4 * S, H - 4 * S, panel, 0.55f);
  if (two) color_bar(sc, bx, by0, bw, bh, 2, sc->clm_range);
  color_bar(sc, bx, by1, bw, bh, 1, sc->clm_range);
  color_bar(sc, bx, by2, bw, bh, 0, sc->field_umax);
  end(sc, b);

  b = begin(sc, MLV_TRIANGLES);
  b->overlay = 1;
  b->blend = 1;
  b->depth_test = 0;
  b->fog = 0;
  b->texture = MLV_TEX_FONT;
  readout(sc, pose, S, lh);
  /* legends */
  char lo[16], hi[16], cap[48];
  snprintf(lo, sizeof lo, "%+.3g", -sc->clm_range);
  snprintf(hi, sizeof hi, "%+.3g", sc->clm_range);
  for (int k = 0; k <= two; k++) {
    double by = k ? by0 : by1;
    if (two)
      snprintf(cap, sizeof cap, "%.12s: C_Lm", sc->opt.labels[k]);
    else
      snprintf(cap, sizeof cap, "ribbon: C_Lm");
    text_shadowed(sc, bx, by - 11 * S, S, cap);
    text_shadowed(sc, bx, by + bh + 3 * S, S, lo);
    text_shadowed(sc, bx + bw / 2 - 3 * S, by + bh + 3 * S, S, "0");
    text_shadowed(sc, bx + bw - text_width(hi, S), by + bh + 3 * S, S, hi);
  }
  snprintf(lo, sizeof lo, "%+.2g", -sc->field_umax);
  snprintf(hi, sizeof hi, "%+.2g", sc->field_umax);
  text_shadowed(sc, bx, by2 + bh + 3 * S, S, lo);
  text_shadowed(sc, bx + bw / 2 - 16 * S, by2 + bh + 3 * S, S, "U m/s");
  text_shadowed(sc, bx + bw - text_width(hi, S), by2 + bh + 3 * S, S, hi);
  char note[96];
  if (sc->glider_scale > 1)
    snprintf(note, sizeof note, "grid 10 m on plane h %.0f m, glider drawn x%.0f", sc->plane_h,
             sc->glider_scale);
  else
    snprintf(note, sizeof note, "grid 10 m on plane h %.0f m", sc->plane_h);
  text_shadowed(sc, 8 * S, H - 12 * S, S, note);
  grid_labels(sc, pose, S);
  end(sc, b);
}

/* ------------------------------------------------------------------ build */

int mlv_scene_build(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr) {
  return mlv_scene_build_pair(sc, pose, tr, NULL, NULL);
}

int mlv_scene_build_pair(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr,
                         const mlv_pose *pose2, const mlv_track *tr2) {
  sc->cur = pose;
  sc->cmp = pose2;
  sc->cmp_tr = sc->cmp ? tr2 : NULL;
  sc->n_vert = 0;
  sc->n_batch = 0;
  sc->build_failed = 0;
  /* the C_Lm scale: given, or the next 'nice' value above what the flight reached */
  if (sc->opt.clm_range <= 0) {
    double m = fabs(pose->CLm);
    for (int i = 0; tr && i < tr->n; i++) m = fmax(m, fabs(tr->p[i].CLm));
    if (sc->cmp) m = fmax(m, fabs(sc->cmp->CLm));
    for (int i = 0; sc->cmp_tr && i < sc->cmp_tr->n; i++) m = fmax(m, fabs(sc->cmp_tr->p[i].CLm));
    static const double nice[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5};
    int k = 0;
    while (k < 8 && nice[k] < m) k++;
    if (nice[k] > sc->clm_range) sc->clm_range = nice[k];
  }
  camera(sc, pose, tr);
  double h_top = -pose->r[2];
  for (int i = 0; tr && i < tr->n; i++) h_top = fmax(h_top, -tr->p[i].r[2]);
  if (sc->cmp) h_top = fmax(h_top, -sc->cmp->r[2]);
  for (int i = 0; sc->cmp_tr && i < sc->cmp_tr->n; i++) h_top = fmax(h_top, -sc->cmp_tr->p[i].r[2]);
  h_top = fmax(h_top + 12, sc->model->init.h_m + 12);
  sky(sc);
  ground(sc);
  if (!sc->opt.coarse) {
    grid(sc);
    gradient_arrows(sc);
  }
  track(sc, pose, tr, 0);
  glider(sc, pose, sc->opt.glider_rgb);
  force_arrow(sc, pose);
  if (sc->cmp) {
    track(sc, sc->cmp, sc->cmp_tr, 1);
    glider(sc, sc->cmp, k_glider2);
  }
  columns(sc, h_top);
  yaw_string(sc, pose);
  if (sc->opt.overlay) overlay(sc, pose);
  return sc->build_failed ? -1 : 0;
}
