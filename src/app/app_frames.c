/* app_frames.c: PNG frames and videos of a terminal flight (microlift fly, replay): an
 * observer of the flight that feeds the renderer's recorder. The renderer only reads the
 * flight. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app_render.h"
#include "app_tui.h"

void app_frames_init(app_frames *fr, const char *cmd) {
  memset(fr, 0, sizeof *fr);
  fr->cmd = cmd;
  fr->opt = mlr_recorder_default_opts();
  fr->volume = mla_default_params().volume_steps;
}

static int wav_sink(void *ctx, const tui_flight *f, const int16_t *x, size_t n) {
  (void)f;
  app_frames *fr = ctx;
  return mla_wav_write(&fr->wav, x, n, &fr->err) == ML_OK ? 0 : 1;
}

/* A video begins: its sound track from the flight's present time, as .VIDEO.wav beside it. */
static ml_status sound_open(app_frames *fr, tui_flight *f) {
  if (!fr->opt.video || fr->opt.no_audio) return ML_OK;
  if (!fr->tone && !(fr->tone = malloc(sizeof *fr->tone)))
    return ml_fail(&fr->err, ML_ERUNTIME, "out of memory");
  mla_params p = mla_default_params();
  tui_tone_init(fr->tone, &p, wav_sink, fr);
  fr->tone->synth.volume = fr->volume;
  tui_tone_start(fr->tone, f);
  char name[1200];
  const char *slash = strrchr(fr->video, '/');
  if (slash)
    snprintf(name, sizeof name, "%.*s/.%s.wav", (int)(slash - fr->video), fr->video, slash + 1);
  else
    snprintf(name, sizeof name, ".%s.wav", fr->video);
  if (mla_wav_open(&fr->wav, name, p.rate_hz, &fr->err) != ML_OK) return ML_EINPUT;
  fr->wav_open = 1;
  f->audio = 1; /* keys a and A act on the video's tone */
  return ML_OK;
}

/* The sound track is whole: hand it to the video (which removes nothing) */
static ml_status sound_close(app_frames *fr) {
  if (!fr->wav_open) return ML_OK;
  fr->wav_open = 0;
  if (mla_wav_close(&fr->wav, &fr->err) != ML_OK) return ML_ERUNTIME;
  mlr_recorder_set_audio(fr->rec, fr->wav.path);
  return ML_OK;
}

/* the video of flight n: OUT.mp4, then OUT-2.mp4, ... */
static void target_video(const app_frames *fr, const tui_flight *f, char *out, size_t size) {
  tui_flight_output(f, fr->opt.video, 0, NULL, NULL, out, size);
}

/* the folder of flight n: DIR, DIR-2, ...; or the first free microlift-SCENARIO-K-frames */
static void target_dir(const app_frames *fr, const tui_flight *f, char *out, size_t size) {
  tui_flight_output(f, fr->opt.dir, 1, NULL, "-frames", out, size);
}

/* The end of a flight, and of the run (app_frames_close): the present sequence closed, its
 * video given its sound track. */
static void frames_end(void *ctx, const tui_flight *f) {
  (void)f;
  app_frames *fr = ctx;
  if (!fr->rec) return;
  fr->frames += mlr_recorder_frames(fr->rec);
  int sound = fr->wav_open;
  ml_status st = sound_close(fr);
  if (st == ML_OK)
    st = mlr_recorder_close(fr->rec, &fr->err);
  else
    mlr_recorder_abort(fr->rec);
  if (sound) remove(fr->wav.path);
  fr->rec = NULL;
  if (st != ML_OK) {
    fr->failed = 1;
    return;
  }
  if (fr->opt.dir) snprintf(fr->last_dir, sizeof fr->last_dir, "%s", fr->dir);
  if (fr->opt.video) {
    fr->videos++;
    snprintf(fr->last_video, sizeof fr->last_video, "%s", fr->video);
  }
}

static int frames_step(void *ctx, const tui_flight *f) {
  app_frames *fr = ctx;
  if (fr->failed) return fr->always ? 1 : 0;
  int on = fr->always || f->recording;
  if (!fr->rec) {
    if (!on) return 0;
    mlr_recorder_opts o = fr->opt;
    if (fr->opt.dir) {
      target_dir(fr, f, fr->dir, sizeof fr->dir);
      o.dir = fr->dir;
    }
    if (fr->opt.video) {
      target_video(fr, f, fr->video, sizeof fr->video);
      o.video = fr->video;
    }
    if (!(fr->rec = mlr_recorder_open(f->ss.model, &o, &fr->err)) ||
        sound_open(fr, (tui_flight *)f) != ML_OK) {
      if (fr->rec) mlr_recorder_abort(fr->rec);
      fr->rec = NULL;
      fr->failed = 1;
      /* replay stops (2: the folder, 1: no OSMesa or ffmpeg); the terminal flight flies on
       * and reports the failure at the end */
      return fr->always ? (fr->err.code == ML_EINPUT ? 2 : 1) : 0;
    }
  }
  mlv_pose p;
  mlv_pose_of(&p, &f->ss.s, &f->ss.d);
  ml_status st =
      on ? mlr_recorder_step(fr->rec, &p, &fr->err) : mlr_recorder_skip(fr->rec, &p, &fr->err);
  if (st == ML_OK && fr->wav_open && tui_tone_step(fr->tone, f, on)) st = ML_ERUNTIME;
  if (st != ML_OK) {
    if (fr->wav_open) mla_wav_abort(&fr->wav);
    fr->wav_open = 0;
    mlr_recorder_abort(fr->rec);
    fr->rec = NULL;
    fr->failed = 1;
    return fr->always ? 1 : 0;
  }
  return 0;
}

/* what R names: the frames' folder and/or the video this flight is (or will be) recorded to */
static const char *frames_target(void *ctx, const tui_flight *f) {
  app_frames *fr = ctx;
  if (!fr->rec) {
    if (fr->opt.dir) target_dir(fr, f, fr->dir, sizeof fr->dir);
    if (fr->opt.video) target_video(fr, f, fr->video, sizeof fr->video);
  }
  snprintf(fr->target, sizeof fr->target, "%s%s%s", fr->opt.dir ? fr->dir : "",
           fr->opt.dir && fr->opt.video ? ", " : "", fr->opt.video ? fr->video : "");
  return fr->target;
}

tui_observer app_frames_observer(app_frames *fr) {
  /* the first state of each flight is its first frame: on_start feeds it like a step */
  tui_observer o = {fr, frames_step, frames_step, frames_end, frames_target};
  return o;
}

int app_frames_close(app_frames *fr) {
  frames_end(fr, NULL);
  free(fr->tone);
  fr->tone = NULL;
  if (fr->failed) {
    fprintf(stderr, "microlift %s: frames: %s\n", fr->cmd, fr->err.msg);
    return 1;
  }
  if (fr->last_dir[0])
    fprintf(stderr, "recorded %ld PNG frames, last sequence in %s\n", fr->frames, fr->last_dir);
  if (fr->last_video[0])
    fprintf(stderr, "recorded %ld video%s (%ld frames), the last %s\n", fr->videos,
            fr->videos == 1 ? "" : "s", fr->frames, fr->last_video);
  return 0;
}
