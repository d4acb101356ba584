/* tone.c: the audio vario's hook in the flight: an observer that turns the flight's vario
 * readings into the tone's samples (mlaudio's synthesizer) for a sink, and the keys a and A.
 * It reads the flight and never changes it. */
#include <math.h>
#include <string.h>

#include "tui.h"

void tui_tone_init(tui_tone *t, const mla_params *p,
                   int (*sink)(void *ctx, const tui_flight *f, const int16_t *x, size_t n),
                   void *ctx) {
  memset(t, 0, sizeof *t);
  mla_synth_init(&t->synth, p);
  t->sink = sink;
  t->ctx = ctx;
}

mla_reading tui_tone_reading(const tui_flight *f) {
  return (mla_reading){
      .te_mps = f->ss.d.te_vario, .netto_mps = f->ss.d.netto, .microlift_mps = f->ss.st.ml_vario};
}

void tui_tone_start(tui_tone *t, const tui_flight *f) {
  mla_params p = t->synth.p;
  int volume = t->synth.volume;
  mla_synth_init(&t->synth, &p);
  t->synth.volume = volume;
  /* a flight starts at t = 0: its first sample is sample 0 */
  t->synth.n = (int64_t)llround(f->ss.s.t * p.rate_hz);
  t->synth.source = f->audio_source;
  t->synth.on = !f->audio_muted && !t->quiet;
  mla_reading r = tui_tone_reading(f);
  mla_synth_set(&t->synth, f->ss.s.t, &r);
}

int tui_tone_step(tui_tone *t, const tui_flight *f, int out) {
  t->synth.source = f->audio_source;
  t->synth.on = !f->audio_muted && !t->quiet;
  mla_reading r = tui_tone_reading(f);
  mla_synth_set(&t->synth, f->ss.s.t, &r);
  if (!out || !t->sink) {
    mla_synth_skip(&t->synth, f->ss.s.t);
    return 0;
  }
  size_t n;
  while ((n = mla_synth_render(&t->synth, f->ss.s.t, t->buf, sizeof t->buf / sizeof t->buf[0])) >
         0) {
    int rc = t->sink(t->ctx, f, t->buf, n);
    if (rc) return rc;
  }
  return 0;
}

static int tone_start(void *ctx, const tui_flight *f) {
  tui_tone_start(ctx, f);
  return 0;
}

static int tone_step(void *ctx, const tui_flight *f) { return tui_tone_step(ctx, f, 1); }

tui_observer tui_tone_observer(tui_tone *t) {
  return (tui_observer){.ctx = t, .on_start = tone_start, .on_step = tone_step};
}

int tui_tone_act(tui_flight *f, tui_action a) {
  if (!f->audio) {
    tui_flight_say(f, "no audio vario here (fly --audio on, with a sound server)");
    return TUI_HANDLED | TUI_REDRAW;
  }
  if (a == TUI_ACT_AUDIO)
    f->audio_muted = !f->audio_muted;
  else
    f->audio_source = (mla_source)((f->audio_source + 1) % MLA_NSOURCES);
  static const char *const words[MLA_NSOURCES] = {"total energy", "netto", "microlift vario"};
  tui_flight_say(f, "audio %s: %s", f->audio_muted ? "off" : "on", words[f->audio_source]);
  return TUI_HANDLED | TUI_REDRAW;
}
