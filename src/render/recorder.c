/* recorder.c: frames on simulated time for the front ends (replay, the TUI, render): PNGs in
 * a folder, an MP4 through ffmpeg, or both. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "render_internal.h"

struct mlr_recorder {
  mlr_recorder_opts opt;
  char dir[1024];
  const ml_model *model;
  mlr_context *ctx;
  mlv_scene *scene;
  mlr_writer *writer;     /* PNG frames (opt.dir), or NULL */
  mlr_video *video;       /* the MP4 (opt.video), or NULL */
  unsigned char *own_buf; /* the frame buffer when there is no writer */
  char video_path[1024];
  mlv_track track;
  mlv_track track2; /* the second flight of a comparison */
  int pair;         /* a second flight is drawn (step_pair) */
  long n_frames;
  double t0, t_next;
  int started, have_last;
  int gap; /* frames were skipped: restart the frame clock at the next step */
  mlv_pose last, last2;
};

mlr_recorder_opts mlr_recorder_default_opts(void) {
  mlr_recorder_opts o;
  memset(&o, 0, sizeof o);
  o.fps = 30;
  o.view = mlv_default_options();
  o.overview = 1;
  return o;
}

/* a name this recorder writes: frame_NNNNNN.png, overview.png, or their temporary names */
static int ours(const char *n) {
  const char *p = n;
  if (p[0] == '.') p++;
  size_t len = strlen(p);
  int tmp = n[0] == '.' && len > 4 && strcmp(p + len - 4, ".tmp") == 0;
  if (n[0] == '.' && !tmp) return 0;
  if (tmp) len -= 4;
  if (len == 12 && strncmp(p, "overview.png", 12) == 0) return 1;
  if (len < 6 + 4 + 1 || strncmp(p, "frame_", 6) != 0 || strncmp(p + len - 4, ".png", 4) != 0)
    return 0;
  for (size_t i = 6; i < len - 4; i++)
    if (p[i] < '0' || p[i] > '9') return 0;
  return 1;
}

/* Make DIR (the parent must exist), check that files can be made in it, and remove what an
 * earlier sequence left there. */
static ml_status prepare_dir(const char *dir, ml_error *err) {
  struct stat st;
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return ml_fail(err, ML_EINPUT, "%s: cannot make the frames folder: %s", dir, strerror(errno));
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
    return ml_fail(err, ML_EINPUT, "%s: expected a folder for the frames", dir);
  char probe[1200];
  snprintf(probe, sizeof probe, "%s/.microlift-probe.tmp", dir);
  int fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (fd < 0 && errno == EEXIST) {
    remove(probe);
    fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0666);
  }
  if (fd < 0)
    return ml_fail(err, ML_EINPUT, "%s: cannot write frames there: %s", dir, strerror(errno));
  close(fd);
  remove(probe);
  DIR *d = opendir(dir);
  if (!d) return ml_fail(err, ML_EINPUT, "%s: cannot list: %s", dir, strerror(errno));
  struct dirent *e;
  while ((e = readdir(d))) {
    if (!ours(e->d_name)) continue;
    char path[1400];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    remove(path);
  }
  closedir(d);
  return ML_OK;
}

mlr_recorder *mlr_recorder_open(const ml_model *m, const mlr_recorder_opts *opt, ml_error *err) {
  int want_dir = opt->dir && *opt->dir, want_video = opt->video && *opt->video;
  if (!want_dir && !want_video) {
    ml_fail(err, ML_EINPUT, "no folder for the frames");
    return NULL;
  }
  if (!(opt->fps > 0 && opt->fps <= 1000)) {
    ml_fail(err, ML_EINPUT, "fps %g: expected 0 < fps <= 1000", opt->fps);
    return NULL;
  }
  mlr_recorder *rec = ml_zalloc(sizeof *rec, err);
  if (!rec) return NULL;
  rec->opt = *opt;
  snprintf(rec->dir, sizeof rec->dir, "%s", want_dir ? opt->dir : "");
  rec->opt.dir = want_dir ? rec->dir : NULL;
  snprintf(rec->video_path, sizeof rec->video_path, "%s", want_video ? opt->video : "");
  rec->opt.video = want_video ? rec->video_path : NULL;
  rec->model = m;
  rec->track.min_dt = 0.049;
  rec->track2.min_dt = 0.049;
  /* OSMesa first: without it nothing is made on disk */
  if (!(rec->ctx = mlr_context_new(opt->view.width, opt->view.height, err))) goto fail;
  if (want_dir && prepare_dir(rec->dir, err) != ML_OK) goto fail;
  if (!(rec->scene = mlv_scene_new(m, &opt->view, err))) goto fail;
  if (want_dir &&
      !(rec->writer = mlr_writer_new(rec->dir, opt->view.width, opt->view.height, 4, err)))
    goto fail;
  if (!want_dir &&
      !(rec->own_buf = malloc((size_t)opt->view.width * (size_t)opt->view.height * 4))) {
    ml_fail(err, ML_ERUNTIME, "out of memory");
    goto fail;
  }
  if (want_video && !(rec->video = mlr_video_open(rec->video_path, opt->view.width,
                                                  opt->view.height, opt->fps, err)))
    goto fail;
  return rec;
fail:
  if (rec->writer) mlr_writer_abort(rec->writer);
  free(rec->own_buf);
  mlv_scene_free(rec->scene);
  mlr_context_free(rec->ctx);
  free(rec);
  return NULL;
}

long mlr_recorder_frames(const mlr_recorder *rec) { return rec->n_frames; }

ml_status mlr_recorder_skip(mlr_recorder *rec, const mlv_pose *pose, ml_error *err) {
  if (mlv_track_add(&rec->track, pose) != 0) return ml_fail(err, ML_ERUNTIME, "out of memory");
  rec->last = *pose;
  rec->have_last = 1;
  rec->gap = 1;
  return ML_OK;
}

/* Draw a frame and hand it to the PNG writer (as DIR/name) and, if to_video, to the video. */
static ml_status draw_frame(mlr_recorder *rec, const mlv_pose *pose, const char *name, int to_video,
                            ml_error *err) {
  unsigned char *buf = rec->writer ? mlr_writer_acquire(rec->writer) : rec->own_buf;
  if (!buf) return mlr_writer_error(rec->writer, err);
  ml_status st = ML_OK;
  if (mlv_scene_build_pair(rec->scene, pose, &rec->track, rec->pair ? &rec->last2 : NULL,
                           &rec->track2) != 0)
    st = ml_fail(err, ML_ERUNTIME, "out of memory building the scene");
  else
    st = mlr_render(rec->ctx, rec->scene, buf, err);
  if (st == ML_OK && to_video && rec->video) st = mlr_video_frame(rec->video, buf, err);
  if (rec->writer) mlr_writer_submit(rec->writer, buf, st == ML_OK ? name : "");
  return st;
}

ml_status mlr_recorder_step(mlr_recorder *rec, const mlv_pose *pose, ml_error *err) {
  return mlr_recorder_step_pair(rec, pose, NULL, err);
}

ml_status mlr_recorder_step_pair(mlr_recorder *rec, const mlv_pose *pose, const mlv_pose *pose2,
                                 ml_error *err) {
  if (pose2) {
    if (mlv_track_add(&rec->track2, pose2) != 0) return ml_fail(err, ML_ERUNTIME, "out of memory");
    rec->last2 = *pose2;
    rec->pair = 1;
  }
  if (!rec->started) {
    rec->started = 1;
    rec->t0 = rec->t_next = pose->t;
  }
  if (mlv_track_add(&rec->track, pose) != 0) return ml_fail(err, ML_ERUNTIME, "out of memory");
  rec->last = *pose;
  rec->have_last = 1;
  /* after a pause in recording (mlr_recorder_skip), frames go on from now, numbered on */
  if (rec->gap) {
    rec->gap = 0;
    rec->t0 = pose->t - (double)rec->n_frames / rec->opt.fps;
    rec->t_next = pose->t;
  }
  /* one frame for each frame time reached (a coarse caller repeats the frame) */
  while (pose->t + 1e-9 >= rec->t_next) {
    char name[32];
    snprintf(name, sizeof name, "frame_%06ld.png", rec->n_frames);
    ml_status st = draw_frame(rec, pose, name, 1, err);
    if (st != ML_OK) return st;
    rec->n_frames++;
    rec->t_next = rec->t0 + (double)rec->n_frames / rec->opt.fps;
  }
  return rec->writer ? mlr_writer_error(rec->writer, err) : ML_OK;
}

static void release(mlr_recorder *rec) {
  free(rec->own_buf);
  mlv_track_free(&rec->track);
  mlv_track_free(&rec->track2);
  mlv_scene_free(rec->scene);
  mlr_context_free(rec->ctx);
  free(rec);
}

void mlr_recorder_set_audio(mlr_recorder *rec, const char *wav_path) {
  if (rec->video) mlr_video_set_audio(rec->video, wav_path);
}

ml_status mlr_recorder_close(mlr_recorder *rec, ml_error *err) {
  ml_status st = ML_OK;
  if (rec->writer && rec->opt.overview && rec->have_last) {
    /* the whole flight over the field: fixed camera framing the track */
    rec->scene->opt.camera = MLV_CAMERA_OVERVIEW;
    rec->scene->opt.fit_track = 1;
    st = draw_frame(rec, &rec->last, "overview.png", 0, err);
  }
  ml_error werr;
  if (rec->writer) {
    ml_status wst = mlr_writer_finish(rec->writer, &werr);
    if (st == ML_OK && wst != ML_OK) {
      st = wst;
      if (err) *err = werr;
    }
  }
  if (rec->video) {
    if (st == ML_OK) {
      st = mlr_video_close(rec->video, err);
    } else {
      mlr_video_abort(rec->video); /* the frames failed: no video either */
    }
  }
  release(rec);
  return st;
}

void mlr_recorder_abort(mlr_recorder *rec) {
  if (!rec) return;
  if (rec->writer) mlr_writer_abort(rec->writer);
  mlr_video_abort(rec->video);
  release(rec);
}
