/* cmd_render.c: microlift render TRAJ.csv --scenario S --frames DIR | --video OUT.mp4: frames
 * from a recorded flight (a trajectory CSV as `microlift sim --csv` writes it; columns found
 * by name), alone or with a second flight (--compare). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "app.h"
#include "app_render.h"

int app_opt_frame_size(const char *cmd, const app_opt *o, const char *text) {
  mlv_options *view = o->dst;
  if (app_parse_size(text, 16, 8192, 16, 8192, &view->width, &view->height))
    return app_usage_error(cmd, "%s %s: expected WxH, 16..8192 pixels each, e.g. 1280x720", o->name,
                           text);
  return 0;
}

int app_opt_camera(const char *cmd, const app_opt *o, const char *text) {
  int k = mlv_camera_parse(text);
  if (k < 0)
    return app_usage_error(cmd, "%s %s: expected chase, cockpit, overview or top", o->name, text);
  *(mlv_camera_kind *)o->dst = (mlv_camera_kind)k;
  return 0;
}

int app_opt_video(const char *cmd, const app_opt *o, const char *text) {
  size_t n = strlen(text);
  if (n < 5 || strcasecmp(text + n - 4, ".mp4") != 0)
    return app_usage_error(cmd, "%s %s: expected a file name ending in .mp4", o->name, text);
  *(const char **)o->dst = text;
  return 0;
}

int app_frames_check(const char *cmd, const mlr_recorder_opts *ro) {
  ml_error err = {"", ML_ERUNTIME};
  if (!ro->video) return 0;
  return app_report(cmd, mlr_video_check(&err), &err) ? 1 : 0;
}

mlr_recorder *app_recorder_open(const char *cmd, const ml_model *m, const mlr_recorder_opts *o,
                                int *rc) {
  ml_error err = {"", ML_ERUNTIME};
  mlr_recorder *rec = mlr_recorder_open(m, o, &err);
  /* ML_EINPUT: the folder or the video's name; ML_ERUNTIME: no OSMesa or no ffmpeg */
  if (!rec) *rc = app_report(cmd, err.code, &err);
  return rec;
}

/* --audio-source te|netto|ml into an int */
static int app_opt_source(const char *cmd, const app_opt *o, const char *text) {
  int k = mla_source_parse(text);
  if (k < 0) return app_usage_error(cmd, "%s %s: expected te, netto or ml", o->name, text);
  *(int *)o->dst = k;
  return 0;
}

/* ------------------------------------------------------------------ the CSV */

/* The columns a picture needs (by header name; the first seven required) and how large a
 * value of each may be: a file asking for more is refused at its line and column, so what a
 * file can make render do (frames, memory, coordinates the scene can draw) is bounded. The
 * positions reach twice a scenario's start range (1000 km): drawn there as near the origin
 * (checked at 1900 km); 1e8 m crashed OSMesa and 1e18 m never finished the ground grid. */
enum {
  C_T,
  C_X,
  C_Y,
  C_H,
  C_PHI,
  C_THETA,
  C_PSI,
  C_V,
  C_HT,
  C_CLM,
  C_U,
  C_NZ,
  C_FM,
  C_FMX,
  C_FMY,
  C_FMZ,
  C_TE,
  C_NETTO,
  C_ML, /* what the audio vario follows */
  C_ALPHA,
  C_BETA, /* the air's direction: where the yaw string streams */
  NCOL
};
static const struct {
  const char *name;
  double max_abs; /* |value| at most */
  const char *unit;
} k_col[NCOL] = {
    {"t_s", 1e6, "s"},
    {"x_m", 2e6, "m"},
    {"y_m", 2e6, "m"},
    {"h_m", 1e5, "m"},
    {"phi_deg", 1e7, "deg"},
    {"theta_deg", 1e7, "deg"},
    {"psi_deg", 1e7, "deg"},
    {"V_mps", 1e3, "m/s"},
    {"ht_m", 1e6, "m"},
    {"CLm", 1e3, ""},
    {"updraft_mps", 1e3, "m/s"},
    {"nz", 1e3, "g"},
    {"Fm_N", 1e8, "N"},
    {"Fm_x_N", 1e8, "N"},
    {"Fm_y_N", 1e8, "N"},
    {"Fm_z_N", 1e8, "N"},
    {"te_vario_mps", 1e3, "m/s"},
    {"netto_mps", 1e3, "m/s"},
    {"ml_vario_mps", 1e3, "m/s"},
    {"alpha_deg", 1e3, "deg"},
    {"beta_deg", 1e3, "deg"},
};
enum {
  N_REQUIRED = C_PSI + 1,
  MAX_ROWS = 1000000,  /* 128 MB of rows: a 5000 s flight at every 5 ms step */
  MAX_LINE = 65536,    /* bytes a line */
  MAX_FRAMES = 360000, /* 3 h 20 min at 30 frames a second */
};

typedef struct traj {
  int n, has_vector; /* rows; the F_m vector's columns are there */
  double (*row)[NCOL];
  int has_tone; /* the audio vario's columns are there */
} traj;

/* What reading a file keeps between its lines. */
typedef struct csv_reader {
  const char *cmd, *path;
  double fps;
  int idx[NCOL], n_fields, line, header;
  char **field;
  double *vals;
} csv_reader;

/* The header row: which field holds which column; 0, or 2 after the message. */
static int read_header(csv_reader *c, char *line, traj *tr) {
  c->header = c->line;
  c->n_fields = 1;
  for (const char *p = line; *p; p++) c->n_fields += *p == ',';
  c->field = malloc(sizeof *c->field * (size_t)c->n_fields);
  c->vals = malloc(sizeof(double) * (size_t)c->n_fields);
  if (!c->field || !c->vals) {
    fprintf(stderr, "microlift %s: out of memory\n", c->cmd);
    return 1;
  }
  ml_csv_split(line, c->field, c->n_fields);
  for (int k = 0; k < c->n_fields; k++)
    for (int col = 0; col < NCOL; col++)
      if (strcmp(c->field[k], k_col[col].name) == 0) c->idx[col] = k;
  for (int col = 0; col < N_REQUIRED; col++)
    if (c->idx[col] < 0)
      return app_usage_error(c->cmd,
                             "%s:%d: %s: column missing (expected a trajectory CSV as microlift "
                             "sim --csv writes)",
                             c->path, c->line, k_col[col].name);
  tr->has_vector = c->idx[C_FMX] >= 0 && c->idx[C_FMY] >= 0 && c->idx[C_FMZ] >= 0;
  tr->has_tone = c->idx[C_TE] >= 0 && c->idx[C_NETTO] >= 0 && c->idx[C_ML] >= 0;
  return 0;
}

/* A data row into out[NCOL] (absent optional columns: 0, V: NAN); 0, or 2 after a message
 * naming file:line:column. */
static int read_row(csv_reader *c, char *line, const traj *tr, double out[NCOL]) {
  int nf = ml_csv_split(line, c->field, c->n_fields);
  if (nf != c->n_fields)
    return app_usage_error(c->cmd, "%s:%d: %d fields, expected %d as in the header", c->path,
                           c->line, nf, c->n_fields);
  for (int k = 0; k < c->n_fields; k++)
    if (k == c->idx[C_NETTO] && strcasecmp(c->field[k], "nan") == 0)
      c->vals[k] = NAN; /* netto is not known off the still-air polar */
    else if (ml_parse_number(c->field[k], &c->vals[k]))
      return app_usage_error(c->cmd, "%s:%d:%d: expected a number, found '%.40s'", c->path, c->line,
                             k + 1, c->field[k]);
  for (int col = 0; col < NCOL; col++) {
    int k = c->idx[col];
    out[col] = k >= 0 ? c->vals[k] : col == C_V ? NAN : 0.0;
    if (k >= 0 && !(fabs(out[col]) <= k_col[col].max_abs) && !(col == C_NETTO && isnan(out[col])))
      return app_usage_error(c->cmd, "%s:%d:%d: %s = %g: expected |%s| <= %g%s%s", c->path, c->line,
                             k + 1, k_col[col].name, out[col], k_col[col].name, k_col[col].max_abs,
                             k_col[col].unit[0] ? " " : "", k_col[col].unit);
  }
  if (tr->n > 0 && !(out[C_T] > tr->row[tr->n - 1][C_T]))
    return app_usage_error(c->cmd, "%s:%d:%d: t_s %g: expected times increasing", c->path, c->line,
                           c->idx[C_T] + 1, out[C_T]);
  double frames = (out[C_T] - (tr->n ? tr->row[0][C_T] : out[C_T])) * c->fps;
  if (frames > MAX_FRAMES)
    return app_usage_error(c->cmd,
                           "%s:%d:%d: t_s %g: the flight's time span asks for %.0f frames at %g "
                           "a second (at most %d)",
                           c->path, c->line, c->idx[C_T] + 1, out[C_T], frames, c->fps, MAX_FRAMES);
  return 0;
}

/* One more row in tr; 0, or 1 (memory) or 2 (too many rows) after a message. */
static int grow(csv_reader *c, traj *tr, int *cap) {
  if (tr->n < *cap) return 0;
  if (tr->n == MAX_ROWS)
    return app_usage_error(c->cmd, "%s:%d: more than %d rows", c->path, c->line, MAX_ROWS);
  int nc = *cap ? 2 * *cap : 1024;
  if (nc > MAX_ROWS) nc = MAX_ROWS;
  void *q = realloc(tr->row, sizeof *tr->row * (size_t)nc);
  if (!q) {
    fprintf(stderr, "microlift %s: out of memory\n", c->cmd);
    return 1;
  }
  tr->row = q;
  *cap = nc;
  return 0;
}

static int read_lines(csv_reader *c, FILE *f, traj *tr) {
  static char line[MAX_LINE + 2];
  int rc = 0, cap = 0;
  while (!rc && fgets(line, sizeof line, f)) {
    c->line++;
    size_t len = strlen(line);
    if (len == MAX_LINE + 1 && line[len - 1] != '\n') /* no end of line in the buffer */
      return app_usage_error(c->cmd, "%s:%d: line longer than %d bytes", c->path, c->line,
                             MAX_LINE);
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0] == '#') continue; /* comments: the writer's first line names the scenario */
    if (!c->header) {
      rc = read_header(c, line, tr);
    } else if (line[0] != '\0' && !(rc = grow(c, tr, &cap)) &&
               !(rc = read_row(c, line, tr, tr->row[tr->n]))) {
      tr->n++;
    }
  }
  return rc;
}

static int read_csv(const char *cmd, const char *path, double fps, traj *tr) {
  FILE *f = fopen(path, "r");
  if (!f) return app_usage_error(cmd, "%s: cannot open: %s", path, strerror(errno));
  csv_reader c = {.cmd = cmd, .path = path, .fps = fps};
  for (int col = 0; col < NCOL; col++) c.idx[col] = -1;
  int rc = read_lines(&c, f, tr);
  if (!rc && ferror(f)) rc = app_usage_error(cmd, "%s: cannot read: %s", path, strerror(errno));
  if (!rc && !c.header)
    rc = app_usage_error(cmd, "%s: empty (expected a header row)", path);
  else if (!rc && tr->n == 0)
    rc = app_usage_error(cmd, "%s:%d: expected data rows after the header", path, c.header + 1);
  free(c.vals);
  free(c.field);
  fclose(f);
  return rc;
}

/* The pose of row k, or between rows k and k+1 at time t (angles along the short way): what
 * the file says, with the attitude's rotation from its Euler angles. */
static void pose_at(const ml_model *m, const traj *tr, int k, double t, mlv_pose *p) {
  const double *a = tr->row[k], *b = tr->row[k + 1 < tr->n ? k + 1 : k];
  double u = (b[C_T] > a[C_T]) ? (t - a[C_T]) / (b[C_T] - a[C_T]) : 0;
  u = fmin(fmax(u, 0), 1);
  double v[NCOL];
  for (int c = 0; c < NCOL; c++) {
    double bc = b[c];
    if (c == C_PHI || c == C_THETA || c == C_PSI) bc = a[c] + remainder(b[c] - a[c], 360.0);
    v[c] = a[c] + (bc - a[c]) * u;
  }
  const double d2r = M_PI / 180;
  memset(p, 0, sizeof *p);
  p->t = t;
  p->r[0] = v[C_X], p->r[1] = v[C_Y], p->r[2] = -v[C_H];
  p->psi = v[C_PSI] * d2r;
  mlu_euler_to_dcm(v[C_PHI] * d2r, v[C_THETA] * d2r, p->psi, p->L);
  p->h = v[C_H];
  p->V = isfinite(v[C_V]) ? v[C_V] : m->init.V_mps; /* no V column: the scenario's start */
  p->ht = v[C_HT];
  p->CLm = v[C_CLM];
  p->updraft = v[C_U];
  p->nz = v[C_NZ];
  for (int i = 0; i < 3; i++) p->F_m[i] = v[C_FMX + i];
  p->Fm_N = tr->has_vector ? mlu_norm(p->F_m) : v[C_FM];
  /* the air-relative velocity in body axes from the file's alpha and beta (docs/model.md
   * section 2: u = V cos a cos b, v = V sin b, w = V sin a cos b) */
  double al = v[C_ALPHA] * d2r, bt = v[C_BETA] * d2r;
  p->v_r[0] = p->V * cos(al) * cos(bt);
  p->v_r[1] = p->V * sin(bt);
  p->v_r[2] = p->V * sin(al) * cos(bt);
}

/* the frame times in time order with the rows of A (rows first on a tie); B is taken at the
 * same times (held at its last row once it ends, as A is) */
static int feed(const char *cmd, const ml_model *m, const traj *ta, const traj *tb,
                mlr_recorder *rec, double fps) {
  ml_error err;
  mlv_pose p, p2;
  double t0 = ta->row[0][C_T], t_end = ta->row[ta->n - 1][C_T];
  if (tb) {
    t0 = fmin(t0, tb->row[0][C_T]);
    t_end = fmax(t_end, tb->row[tb->n - 1][C_T]);
  }
  long frame = 0;
  int k = 0, kb = 0;
  for (;;) {
    double tf = t0 + (double)frame / fps, t;
    int row_next = k < ta->n && (tf > t_end + 1e-9 || ta->row[k][C_T] <= tf + 1e-9);
    if (!row_next && tf > t_end + 1e-9) break;
    if (row_next) {
      t = ta->row[k][C_T];
      pose_at(m, ta, k, t, &p);
      k++;
    } else {
      t = tf;
      int j = k > 0 ? k - 1 : 0;
      pose_at(m, ta, j, tf, &p);
      frame++;
    }
    ml_status st;
    if (tb) {
      while (kb + 1 < tb->n && tb->row[kb + 1][C_T] <= t) kb++;
      pose_at(m, tb, kb, t, &p2);
      p2.t = p.t = t;
      st = mlr_recorder_step_pair(rec, &p, &p2, &err);
    } else {
      st = mlr_recorder_step(rec, &p, &err);
    }
    int rc = app_report(cmd, st, &err);
    if (rc) return rc;
  }
  return 0;
}

/* The audio vario's tone of the rows (the readings held from one row to the next) into the
 * WAV file wav; 0, or the exit status after a message. */
static int traj_sound(const char *cmd, const traj *tr, mla_source src, int volume,
                      const char *wav) {
  mla_params p = mla_default_params();
  mla_synth s;
  mla_synth_init(&s, &p);
  s.source = src;
  s.volume = volume;
  s.n = (int64_t)llround(tr->row[0][C_T] * p.rate_hz); /* the video starts at the first row */
  mla_wav w;
  ml_error err;
  int rc = app_report(cmd, mla_wav_open(&w, wav, p.rate_hz, &err), &err);
  int16_t buf[4096];
  for (int k = 0; !rc && k < tr->n; k++) {
    const double *r = tr->row[k];
    mla_synth_set(&s, r[C_T], &(mla_reading){r[C_TE], r[C_NETTO], r[C_ML]});
    size_t n;
    while (!rc && (n = mla_synth_render(&s, r[C_T], buf, 4096)) > 0)
      rc = app_report(cmd, mla_wav_write(&w, buf, n, &err), &err);
  }
  if (rc) {
    mla_wav_abort(&w);
    return rc;
  }
  return app_report(cmd, mla_wav_close(&w, &err), &err);
}

/* Before the video closes: its sound track from the rows, as .VIDEO.wav beside it (*wav,
 * removed by the caller after the close); 0 or the exit status. */
static int video_sound(const char *cmd, const traj *tr, const char *csv, mlr_recorder *rec,
                       const mlr_recorder_opts *ro, char *wav, size_t size) {
  wav[0] = '\0';
  if (!ro->video || ro->no_audio) return 0;
  if (!tr->has_tone) {
    fprintf(stderr,
            "microlift %s: note: %s has no te_vario_mps, netto_mps, ml_vario_mps columns (an "
            "older file): the video has no sound track\n",
            cmd, csv);
    return 0;
  }
  const char *slash = strrchr(ro->video, '/');
  if (slash)
    snprintf(wav, size, "%.*s/.%s.wav", (int)(slash - ro->video), ro->video, slash + 1);
  else
    snprintf(wav, size, ".%s.wav", ro->video);
  int rc = traj_sound(cmd, tr, ro->audio_source, ro->audio_volume, wav);
  if (rc)
    wav[0] = '\0';
  else
    mlr_recorder_set_audio(rec, wav);
  return rc;
}

static void bounds(const traj *tr, double b[4], double *h_min, double *clm) {
  for (int k = 0; tr && k < tr->n; k++) {
    b[0] = fmin(b[0], tr->row[k][C_X]), b[1] = fmax(b[1], tr->row[k][C_X]);
    b[2] = fmin(b[2], tr->row[k][C_Y]), b[3] = fmax(b[3], tr->row[k][C_Y]);
    *h_min = fmin(*h_min, tr->row[k][C_H]);
    *clm = fmax(*clm, fabs(tr->row[k][C_CLM]));
  }
}

/* a file's name without its folder and .csv, as a default label */
static void default_label(const char *path, char *out, size_t size) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  size_t n = strlen(b);
  if (n > 4 && strcmp(b + n - 4, ".csv") == 0) n -= 4;
  snprintf(out, size, "%.*s", (int)n, b);
}

/* labels "A,B" into the two legend names; 0, or 2 after a message */
static int parse_labels(const char *cmd, const char *labels, mlv_options *view) {
  const char *comma = strchr(labels, ',');
  size_t n0 = comma ? (size_t)(comma - labels) : 0;
  if (!comma || n0 == 0 || !comma[1] || strchr(comma + 1, ',') || n0 >= sizeof view->labels[0] ||
      strlen(comma + 1) >= sizeof view->labels[1])
    return app_usage_error(cmd, "--labels %s: expected two names, \"A,B\", of 1..31 characters",
                           labels);
  snprintf(view->labels[0], sizeof view->labels[0], "%.*s", (int)n0, labels);
  snprintf(view->labels[1], sizeof view->labels[1], "%s", comma + 1);
  return 0;
}

int app_render_flights(const char *cmd, const ml_model *m, const char *csv, const char *csv2,
                       const char *labels, mlr_recorder_opts ro) {
  traj tr = {0}, tr2 = {0};
  mlr_recorder *rec = NULL;
  int rc;
  if ((rc = read_csv(cmd, csv, ro.fps, &tr))) goto done;
  if (csv2 && (rc = read_csv(cmd, csv2, ro.fps, &tr2))) goto done;
  if (ro.view.force_arrow && (!tr.has_vector || (csv2 && !tr2.has_vector))) {
    rc = app_usage_error(cmd,
                         "--force-arrow: %s has no Fm_x_N, Fm_y_N, Fm_z_N columns (the microlift "
                         "force in body axes, which sim --csv writes)",
                         tr.has_vector ? csv2 : csv);
    goto done;
  }
  if (csv2) {
    default_label(csv, ro.view.labels[0], sizeof ro.view.labels[0]);
    default_label(csv2, ro.view.labels[1], sizeof ro.view.labels[1]);
    if (labels && (rc = parse_labels(cmd, labels, &ro.view))) goto done;
  }

  /* frame what was flown: the field around the tracks, the plane below their lowest point,
   * the C_Lm scale from the largest value */
  double b[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY}, h_min = INFINITY, clm = 0;
  bounds(&tr, b, &h_min, &clm);
  if (csv2) bounds(&tr2, b, &h_min, &clm);
  double span = fmax(b[1] - b[0], b[3] - b[2]), half = 0.5 * span + fmax(300.0, 0.5 * span);
  double cx = 0.5 * (b[0] + b[1]), cy = 0.5 * (b[2] + b[3]);
  ro.view.region[0] = cx - half, ro.view.region[1] = cx + half;
  ro.view.region[2] = cy - half, ro.view.region[3] = cy + half;
  double pad = fmax(30.0, 0.2 * fmax(b[1] - b[0], b[3] - b[2]));
  ro.view.view_box[0] = b[0] - pad, ro.view.view_box[1] = b[1] + pad;
  ro.view.view_box[2] = b[2] - pad, ro.view.view_box[3] = b[3] + pad;
  ro.view.plane_h_m = fmax(0.0, 5 * floor((h_min - 20) / 5));
  static const double nice[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5};
  int kn = 0;
  while (kn < 8 && nice[kn] < clm) kn++;
  ro.view.clm_range = nice[kn];
  if (!(rec = app_recorder_open(cmd, m, &ro, &rc))) goto done;
  if ((rc = feed(cmd, m, &tr, csv2 ? &tr2 : NULL, rec, ro.fps))) goto done;
  char wav[1200];
  if ((rc = video_sound(cmd, &tr, csv, rec, &ro, wav, sizeof wav))) goto done;
  ml_error err;
  long n = mlr_recorder_frames(rec);
  ml_status st = mlr_recorder_close(rec, &err);
  rec = NULL;
  if (wav[0]) remove(wav);
  if ((rc = app_report(cmd, st, &err))) goto done;
  char what[160] = "";
  if (csv2)
    snprintf(what, sizeof what, " with %s (%s vs %s)", csv2, ro.view.labels[0], ro.view.labels[1]);
  if (ro.dir)
    printf("%s%s: %ld frames (%dx%d, %g fps, camera %s) and overview.png in %s\n", csv, what, n,
           ro.view.width, ro.view.height, ro.fps, mlv_camera_name(ro.view.camera), ro.dir);
  if (ro.video)
    printf("%s%s: %ld frames (%dx%d, %g fps, camera %s) in the video %s\n", csv, what, n,
           ro.view.width, ro.view.height, ro.fps, mlv_camera_name(ro.view.camera), ro.video);
done:
  if (rec) mlr_recorder_abort(rec);
  free(tr.row);
  free(tr2.row);
  return rc;
}

int cmd_render(int argc, char **argv) {
  const char *cmd = "render";
  const char *scenario = NULL, *csv2 = NULL, *labels = NULL;
  mlr_recorder_opts ro = mlr_recorder_default_opts();
  // clang-format off
  const app_opt opts[] = {
      {.name = "--scenario", .kind = APP_STR, .dst = &scenario, .meta = "S",
       .help = "the scenario flown (wind fields drawn on the ground), a built-in name or an "
               ".ini path",
       .def = ML_DEFAULT_SCENARIO},
      APP_OPT_SET,
      {.name = "--compare", .kind = APP_STR, .dst = &csv2, .meta = "B.csv",
       .help = "draw a second flight alongside (its ribbon green-yellow-red, its glider pale "
               "yellow, both in the legend; the camera frames both)"},
      {.name = "--labels", .kind = APP_STR, .dst = &labels, .meta = "A,B",
       .help = "their names in the legend (with --compare)", .note = "the file names"},
      APP_FRAMES_OPTS(&ro),
      {.name = "--audio-source", .kind = APP_FN, .dst = &ro.audio_source, .meta = "S",
       .def = "te", .fn = app_opt_source,
       .help = "what the video's sound track follows: te, netto or ml (the CSV's te_vario_mps, "
               "netto_mps, ml_vario_mps)"},
      {.name = "--volume", .kind = APP_INT, .dst = &ro.audio_volume, .meta = "N", .lo = 0,
       .hi = 5, .def = "5", .help = "its volume, 0 (silent) to 5, 6 dB a step"},
      APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "TRAJ.csv --frames DIR | --video OUT.mp4 [options]",
      .about = "Draw a recorded flight (trajectory CSV, columns by header name: t_s x_m y_m h_m\n"
               "phi_deg theta_deg psi_deg needed; V_mps ht_m CLm updraft_mps nz Fm_N and the\n"
               "force's body-axes Fm_x_N Fm_y_N Fm_z_N used when present)\n"
               "off-screen as a PNG sequence and/or a video, interpolating the rows at the "
               "frame times.\n",
      .opts = opts,
      .positional = "TRAJ.csv",
      .epilog = "Exit status: 0, 2 bad usage or input (the file and line at fault), 1 runtime "
                "failure\n"
                "(no OSMesa or ffmpeg, a write failing mid-run: whole frames written so far "
                "stay).\n",
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  const char *csv = args.positional;
  if (!rc && !csv) rc = app_usage_error(cmd, "expected TRAJ.csv (see microlift render --help)");
  if (!rc && !ro.dir && !ro.video)
    rc = app_usage_error(cmd, "expected --frames DIR or --video OUT.mp4");
  if (!rc && labels && !csv2) rc = app_usage_error(cmd, "--labels: only with --compare B.csv");
  if (!rc) rc = app_frames_check(cmd, &ro);
  if (rc) return app_args_end(&args, rc);
  ml_model *m = malloc(sizeof *m);
  if (!m) return app_args_end(&args, 1);
  if (!(rc = app_load_model(cmd, m, scenario, args.sets, args.n_sets)))
    rc = app_render_flights(cmd, m, csv, csv2, labels, ro);
  free(m);
  return app_args_end(&args, rc);
}
