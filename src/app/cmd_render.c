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
#include "app_traj.h"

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
  return app_opt_file_ending(cmd, o, text, ".mp4");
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

/* the frame times in time order with the rows of A (rows first on a tie); B is taken at the
 * same times (held at its last row once it ends, as A is) */
static int feed(const char *cmd, const ml_model *m, const app_traj *ta, const app_traj *tb,
                mlr_recorder *rec, double fps) {
  ml_error err;
  mlv_pose p, p2;
  double t0 = ta->row[0][TRAJ_T], t_end = ta->row[ta->n - 1][TRAJ_T];
  if (tb) {
    t0 = fmin(t0, tb->row[0][TRAJ_T]);
    t_end = fmax(t_end, tb->row[tb->n - 1][TRAJ_T]);
  }
  long frame = 0;
  int k = 0, kb = 0;
  for (;;) {
    double tf = t0 + (double)frame / fps, t;
    int row_next = k < ta->n && (tf > t_end + 1e-9 || ta->row[k][TRAJ_T] <= tf + 1e-9);
    if (!row_next && tf > t_end + 1e-9) break;
    if (row_next) {
      t = ta->row[k][TRAJ_T];
      app_traj_pose(ta, k, t, m->init.V_mps, &p);
      k++;
    } else {
      t = tf;
      int j = k > 0 ? k - 1 : 0;
      app_traj_pose(ta, j, tf, m->init.V_mps, &p);
      frame++;
    }
    ml_status st;
    if (tb) {
      while (kb + 1 < tb->n && tb->row[kb + 1][TRAJ_T] <= t) kb++;
      app_traj_pose(tb, kb, t, m->init.V_mps, &p2);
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
static int traj_sound(const char *cmd, const app_traj *tr, mla_source src, int volume,
                      const char *wav) {
  mla_params p = mla_default_params();
  mla_synth s;
  mla_synth_init(&s, &p);
  s.source = src;
  s.volume = volume;
  s.n = (int64_t)llround(tr->row[0][TRAJ_T] * p.rate_hz); /* the video starts at the first row */
  mla_wav w;
  ml_error err;
  int rc = app_report(cmd, mla_wav_open(&w, wav, p.rate_hz, &err), &err);
  int16_t buf[4096];
  for (int k = 0; !rc && k < tr->n; k++) {
    const double *r = tr->row[k];
    mla_synth_set(&s, r[TRAJ_T], &(mla_reading){r[TRAJ_TE], r[TRAJ_NETTO], r[TRAJ_ML]});
    size_t n;
    while (!rc && (n = mla_synth_render(&s, r[TRAJ_T], buf, 4096)) > 0)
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
static int video_sound(const char *cmd, const app_traj *tr, const char *csv, mlr_recorder *rec,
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

static void bounds(const app_traj *tr, double b[4], double *h_min, double *clm) {
  for (int k = 0; tr && k < tr->n; k++) {
    b[0] = fmin(b[0], tr->row[k][TRAJ_X]), b[1] = fmax(b[1], tr->row[k][TRAJ_X]);
    b[2] = fmin(b[2], tr->row[k][TRAJ_Y]), b[3] = fmax(b[3], tr->row[k][TRAJ_Y]);
    *h_min = fmin(*h_min, tr->row[k][TRAJ_H]);
    *clm = fmax(*clm, fabs(tr->row[k][TRAJ_CLM]));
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
  app_traj tr = {0}, tr2 = {0};
  mlr_recorder *rec = NULL;
  int rc;
  ml_error err;
  if ((rc = app_report(cmd, app_traj_load(&tr, csv, ro.fps, &err), &err))) goto done;
  if (csv2 && (rc = app_report(cmd, app_traj_load(&tr2, csv2, ro.fps, &err), &err))) goto done;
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
  app_traj_free(&tr);
  app_traj_free(&tr2);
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
      .example = "flight.csv",
      .epilog = "Exit status: 0, 2 bad usage or input (the file and line at fault), 1 runtime "
                "failure\n"
                "(no OSMesa or ffmpeg, a write failing mid-run: whole frames written so far "
                "stay).\n",
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  const char *csv = args.positional;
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
