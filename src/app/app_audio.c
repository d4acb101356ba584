/* app_audio.c: the audio vario of fly and replay: the tone of the flight (tui_tone, an
 * observer of its vario readings) into a WAV file per flight (replay --audio OUT.wav) or to
 * the live player (fly --audio on|auto). */
#include <string.h>
#include <strings.h>

#include "app_tui.h"

int app_opt_audio_live(const char *cmd, const app_opt *o, const char *text) {
  static const char *const words[] = {"off", "on", "auto"};
  return app_opt_word(cmd, o, text, words, 3, o->dst);
}

int app_opt_audio_source(const char *cmd, const app_opt *o, const char *text) {
  int k = mla_source_parse(text);
  if (k < 0) return app_usage_error(cmd, "%s %s: expected te, netto or ml", o->name, text);
  *(mla_source *)o->dst = (mla_source)k;
  return 0;
}

int app_opt_wav(const char *cmd, const app_opt *o, const char *text) {
  return app_opt_file_ending(cmd, o, text, ".wav");
}

static int wav_commit(app_audio *au) {
  if (!au->open) return au->failed;
  au->open = 0;
  if (mla_wav_close(&au->w, &au->err) != ML_OK) {
    au->failed = 1;
    return 1;
  }
  au->files++;
  snprintf(au->last, sizeof au->last, "%s", au->w.path);
  return 0;
}

static int sink(void *ctx, const tui_flight *f, const int16_t *x, size_t n) {
  (void)f;
  app_audio *au = ctx;
  if (au->player) mla_player_push(au->player, x, n);
  if (au->open && mla_wav_write(&au->w, x, n, &au->err) != ML_OK) {
    au->failed = 1;
    return 1;
  }
  return 0;
}

static int audio_start(void *ctx, const tui_flight *f) {
  app_audio *au = ctx;
  tui_tone_start(&au->tone, f);
  if (!au->wav || au->failed) return au->failed;
  wav_commit(au);
  char name[1100];
  tui_flight_output(f, au->wav, 0, NULL, NULL, name, sizeof name); /* OUT.wav, OUT-2.wav, ... */
  if (mla_wav_open(&au->w, name, au->tone.synth.p.rate_hz, &au->err) != ML_OK) {
    au->failed = 1;
    return 2;
  }
  au->open = 1;
  return 0;
}

static int audio_step(void *ctx, const tui_flight *f) {
  app_audio *au = ctx;
  if (au->player && mla_player_failed(au->player, &au->err)) { /* the server went away */
    mla_player_close(au->player);
    au->player = NULL;
    tui_flight_say((tui_flight *)f, "%.90s", au->err.msg);
  }
  /* live, the samples of a simulated second last a second: at another time scale they
   * would queue up or run dry, so the live tone ramps to silence there (a WAV keeps it) */
  au->tone.quiet = au->player && tui_flight_time_scale(f) != 1.0;
  return tui_tone_step(&au->tone, f, 1);
}

static void audio_end(void *ctx, const tui_flight *f) {
  (void)f;
  wav_commit(ctx);
}

static const char *audio_target(void *ctx, const tui_flight *f) {
  (void)f;
  app_audio *au = ctx;
  return au->open ? au->w.path : "";
}

void app_audio_init(app_audio *au, const char *cmd) {
  memset(au, 0, sizeof *au);
  au->cmd = cmd;
  au->source = MLA_SRC_TE;
}

int app_audio_setup(app_audio *au, tui_flight *f) {
  if (au->wav && app_check_output(au->cmd, "--audio", au->wav)) return 2;
  mla_params p = mla_default_params();
  tui_tone_init(&au->tone, &p, sink, au);
  au->tone.synth.volume = au->volume;
  if (au->live && !(au->player = mla_player_open(p.rate_hz, &au->note))) {
    /* no sound server: the flight flies without its tone, says so in the status line and,
     * once the terminal is back, on standard error */
    au->noted = 1;
    tui_flight_say(f, "%.60s: no tone", au->note.msg);
  }
  f->audio_source = au->source;
  if (!au->wav && !au->player) return 0;
  f->audio = 1;
  tui_flight_observe(f, (tui_observer){.ctx = au,
                                       .on_start = audio_start,
                                       .on_step = audio_step,
                                       .on_end = audio_end,
                                       .target = audio_target});
  return 0;
}

int app_audio_close(app_audio *au) {
  if (!au->cmd) return 0; /* closed already */
  int rc = wav_commit(au);
  if (au->open) mla_wav_abort(&au->w);
  au->open = 0;
  mla_player_close(au->player);
  au->player = NULL;
  const char *cmd = au->cmd;
  au->cmd = NULL;
  if (au->noted && au->live == 1) /* asked for: say why there was no tone */
    fprintf(stderr, "microlift %s: %s; flew without the tone\n", cmd, au->note.msg);
  if (au->failed) {
    fprintf(stderr, "microlift %s: audio: %s\n", cmd, au->err.msg);
    return au->err.code == ML_EINPUT ? 2 : 1;
  }
  if (au->files)
    fprintf(stderr, "recorded %ld WAV file%s, the last %s\n", au->files, au->files == 1 ? "" : "s",
            au->last);
  return rc;
}
