/* traj_csv.c: the trajectory CSV render draws (app_traj.h). A file asking for more than a
 * picture can take is refused at its line and column, so what a file can make render do
 * (frames, memory, coordinates the scene can draw) is bounded: 1e8 m crashed OSMesa, 1e18 m
 * never finished the ground grid, a time span of 1e7 s asked for unbounded frames. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "app_traj.h"

static const struct {
  const char *name;
  double max_abs; /* |value| at most */
  const char *unit;
} k_col[TRAJ_NCOL] = {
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
enum { N_REQUIRED = TRAJ_PSI + 1 };

double app_traj_max_abs(int col) { return col >= 0 && col < TRAJ_NCOL ? k_col[col].max_abs : 0; }

/* What reading a file keeps between its lines. */
typedef struct csv_reader {
  const char *path;
  double fps;
  int idx[TRAJ_NCOL], n_fields, line, header, cap;
  char **field;
  double *vals;
  ml_error *err;
} csv_reader;

/* The header row: which field holds which column. */
static ml_status read_header(csv_reader *c, char *line, app_traj *tr) {
  c->header = c->line;
  c->n_fields = 1;
  for (const char *p = line; *p; p++) c->n_fields += *p == ',';
  c->field = malloc(sizeof *c->field * (size_t)c->n_fields);
  c->vals = malloc(sizeof(double) * (size_t)c->n_fields);
  if (!c->field || !c->vals) return ml_fail(c->err, ML_ERUNTIME, "out of memory");
  ml_csv_split(line, c->field, c->n_fields);
  for (int k = 0; k < c->n_fields; k++)
    for (int col = 0; col < TRAJ_NCOL; col++)
      if (strcmp(c->field[k], k_col[col].name) == 0) c->idx[col] = k;
  for (int col = 0; col < N_REQUIRED; col++)
    if (c->idx[col] < 0)
      return ml_fail(c->err, ML_EINPUT,
                     "%s:%d: %s: column missing (expected a trajectory CSV as microlift sim "
                     "--csv writes)",
                     c->path, c->line, k_col[col].name);
  tr->has_vector = c->idx[TRAJ_FMX] >= 0 && c->idx[TRAJ_FMY] >= 0 && c->idx[TRAJ_FMZ] >= 0;
  tr->has_tone = c->idx[TRAJ_TE] >= 0 && c->idx[TRAJ_NETTO] >= 0 && c->idx[TRAJ_ML] >= 0;
  return ML_OK;
}

/* The values of a row's columns into out, each within its bound. */
static ml_status row_values(csv_reader *c, double out[TRAJ_NCOL]) {
  for (int k = 0; k < c->n_fields; k++)
    if (k == c->idx[TRAJ_NETTO] && strcasecmp(c->field[k], "nan") == 0)
      c->vals[k] = NAN; /* netto is not known off the still-air polar */
    else if (ml_parse_number(c->field[k], &c->vals[k]))
      return ml_fail(c->err, ML_EINPUT, "%s:%d:%d: expected a number, found '%.40s'", c->path,
                     c->line, k + 1, c->field[k]);
  for (int col = 0; col < TRAJ_NCOL; col++) {
    int k = c->idx[col];
    out[col] = k >= 0 ? c->vals[k] : col == TRAJ_V ? NAN : 0.0;
    if (k >= 0 && !(fabs(out[col]) <= k_col[col].max_abs) &&
        !(col == TRAJ_NETTO && isnan(out[col])))
      return ml_fail(c->err, ML_EINPUT, "%s:%d:%d: %s = %g: expected |%s| <= %g%s%s", c->path,
                     c->line, k + 1, k_col[col].name, out[col], k_col[col].name, k_col[col].max_abs,
                     k_col[col].unit[0] ? " " : "", k_col[col].unit);
  }
  return ML_OK;
}

/* A data row into out[TRAJ_NCOL], after the rows of tr so far. */
static ml_status read_row(csv_reader *c, char *line, const app_traj *tr, double out[TRAJ_NCOL]) {
  int nf = ml_csv_split(line, c->field, c->n_fields);
  if (nf != c->n_fields)
    return ml_fail(c->err, ML_EINPUT, "%s:%d: %d fields, expected %d as in the header", c->path,
                   c->line, nf, c->n_fields);
  ml_status st = row_values(c, out);
  if (st != ML_OK) return st;
  const int kt = c->idx[TRAJ_T] + 1;
  if (tr->n > 0 && !(out[TRAJ_T] > tr->row[tr->n - 1][TRAJ_T]))
    return ml_fail(c->err, ML_EINPUT, "%s:%d:%d: t_s %g: expected times increasing", c->path,
                   c->line, kt, out[TRAJ_T]);
  double frames = (out[TRAJ_T] - (tr->n ? tr->row[0][TRAJ_T] : out[TRAJ_T])) * c->fps;
  if (frames > TRAJ_MAX_FRAMES)
    return ml_fail(c->err, ML_EINPUT,
                   "%s:%d:%d: t_s %g: the flight's time span asks for %.0f frames at %g a "
                   "second (at most %d)",
                   c->path, c->line, kt, out[TRAJ_T], frames, c->fps, TRAJ_MAX_FRAMES);
  return ML_OK;
}

/* Room for one more row in tr. */
static ml_status grow(csv_reader *c, app_traj *tr) {
  if (tr->n < c->cap) return ML_OK;
  if (tr->n == TRAJ_MAX_ROWS)
    return ml_fail(c->err, ML_EINPUT, "%s:%d: more than %d rows", c->path, c->line, TRAJ_MAX_ROWS);
  int nc = c->cap ? 2 * c->cap : 1024;
  if (nc > TRAJ_MAX_ROWS) nc = TRAJ_MAX_ROWS;
  void *q = realloc(tr->row, sizeof *tr->row * (size_t)nc);
  if (!q) return ml_fail(c->err, ML_ERUNTIME, "out of memory");
  tr->row = q;
  c->cap = nc;
  return ML_OK;
}

static ml_status read_lines(csv_reader *c, FILE *f, app_traj *tr) {
  char *line = malloc(TRAJ_MAX_LINE + 2);
  if (!line) return ml_fail(c->err, ML_ERUNTIME, "out of memory");
  ml_status st = ML_OK;
  while (st == ML_OK && fgets(line, TRAJ_MAX_LINE + 2, f)) {
    c->line++;
    size_t len = strlen(line);
    if (len == TRAJ_MAX_LINE + 1 && line[len - 1] != '\n') { /* no end of line in the buffer */
      st = ml_fail(c->err, ML_EINPUT, "%s:%d: line longer than %d bytes", c->path, c->line,
                   TRAJ_MAX_LINE);
      break;
    }
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0] == '#') continue; /* comments: the writer's first line names the scenario */
    if (!c->header) {
      st = read_header(c, line, tr);
    } else if (line[0] != '\0' && (st = grow(c, tr)) == ML_OK &&
               (st = read_row(c, line, tr, tr->row[tr->n])) == ML_OK) {
      tr->n++;
    }
  }
  free(line);
  return st;
}

ml_status app_traj_read(app_traj *tr, FILE *f, const char *path, double fps, ml_error *err) {
  csv_reader c = {.path = path, .fps = fps, .err = err};
  for (int col = 0; col < TRAJ_NCOL; col++) c.idx[col] = -1;
  ml_status st = read_lines(&c, f, tr);
  if (st == ML_OK && ferror(f))
    st = ml_fail(err, ML_EINPUT, "%s: cannot read: %s", path, strerror(errno));
  if (st == ML_OK && !c.header)
    st = ml_fail(err, ML_EINPUT, "%s: empty (expected a header row)", path);
  else if (st == ML_OK && tr->n == 0)
    st = ml_fail(err, ML_EINPUT, "%s:%d: expected data rows after the header", path, c.header + 1);
  free(c.vals);
  free(c.field);
  return st;
}

ml_status app_traj_load(app_traj *tr, const char *path, double fps, ml_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) return ml_fail(err, ML_EINPUT, "%s: cannot open: %s", path, strerror(errno));
  ml_status st = app_traj_read(tr, f, path, fps, err);
  fclose(f);
  return st;
}

void app_traj_free(app_traj *tr) {
  free(tr->row);
  memset(tr, 0, sizeof *tr);
}

void app_traj_pose(const app_traj *tr, int k, double t, double V_start, mlv_pose *p) {
  const double *a = tr->row[k], *b = tr->row[k + 1 < tr->n ? k + 1 : k];
  double u = (b[TRAJ_T] > a[TRAJ_T]) ? (t - a[TRAJ_T]) / (b[TRAJ_T] - a[TRAJ_T]) : 0;
  u = fmin(fmax(u, 0), 1);
  double v[TRAJ_NCOL];
  for (int c = 0; c < TRAJ_NCOL; c++) {
    double bc = b[c];
    if (c == TRAJ_PHI || c == TRAJ_THETA || c == TRAJ_PSI)
      bc = a[c] + remainder(b[c] - a[c], 360.0);
    v[c] = a[c] + (bc - a[c]) * u;
  }
  const double d2r = M_PI / 180;
  memset(p, 0, sizeof *p);
  p->t = t;
  p->r[0] = v[TRAJ_X], p->r[1] = v[TRAJ_Y], p->r[2] = -v[TRAJ_H];
  p->psi = v[TRAJ_PSI] * d2r;
  mlu_euler_to_dcm(v[TRAJ_PHI] * d2r, v[TRAJ_THETA] * d2r, p->psi, p->L);
  p->h = v[TRAJ_H];
  p->V = isfinite(v[TRAJ_V]) ? v[TRAJ_V] : V_start;
  p->ht = v[TRAJ_HT];
  p->CLm = v[TRAJ_CLM];
  p->updraft = v[TRAJ_U];
  p->nz = v[TRAJ_NZ];
  for (int i = 0; i < 3; i++) p->F_m[i] = v[TRAJ_FMX + i];
  p->Fm_N = tr->has_vector ? mlu_norm(p->F_m) : v[TRAJ_FM];
  /* the air-relative velocity in body axes from the file's alpha and beta (docs/model.md
   * section 2: u = V cos a cos b, v = V sin b, w = V sin a cos b) */
  double al = v[TRAJ_ALPHA] * d2r, bt = v[TRAJ_BETA] * d2r;
  p->v_r[0] = p->V * cos(al) * cos(bt);
  p->v_r[1] = p->V * sin(bt);
  p->v_r[2] = p->V * sin(al) * cos(bt);
}
