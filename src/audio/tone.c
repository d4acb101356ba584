/* tone.c: the variometer tone, a pure function of the readings over simulated time.
 *
 * The main voice is a sine whose phase is accumulated sample by sample (a pitch change moves
 * the rate of the phase, never the phase itself: no click), with a gain that slews at most
 * 1 / (ramp_s rate_hz) a sample towards its target, so that beeps, mutes and volume steps
 * start and end in ramp_s without a click. Beeps come from a second accumulator, the position
 * in the beep period: the tone sounds in its first beep_duty. A microlift peak adds a pip of a
 * second voice at pip_hz under a raised-cosine envelope.
 *
 * The pitch and the beep rate are linear in the reading between zero and +-full scale (the
 * mapping XCSoar's and most competition varios' defaults follow), clamped beyond it. */
#include <math.h>
#include <string.h>

#include "mlaudio.h"

static const char *const k_source_names[MLA_NSOURCES] = {"te", "netto", "ml"};

const char *mla_source_name(mla_source s) {
  return s >= 0 && s < MLA_NSOURCES ? k_source_names[s] : NULL;
}

int mla_source_parse(const char *name) {
  for (int i = 0; i < MLA_NSOURCES; i++)
    if (strcmp(name, k_source_names[i]) == 0) return i;
  return -1;
}

mla_params mla_default_params(void) {
  return (mla_params){
      .rate_hz = 48000,
      .full_scale_mps = {[MLA_SRC_TE] = 5.0, [MLA_SRC_NETTO] = 5.0, [MLA_SRC_MICROLIFT] = 0.5},
      .f_zero_hz = 500.0,
      .f_top_hz = 1500.0,
      .f_bottom_hz = 200.0,
      .climb_on = 0.02,
      .sink_on = 0.4,
      .beep_zero_hz = 1.5,
      .beep_top_hz = 7.0,
      .beep_duty = 0.5,
      .ramp_s = 0.004,
      .amplitude = 0.5,
      .volume_steps = 5,
      .volume_db = 6.0,
      .peak_min_mps = 0.05,
      .peak_gap_s = 0.25,
      .pip_hz = 2400.0,
      .pip_s = 0.03,
      .pip_amplitude = 0.6,
  };
}

void mla_params_table(FILE *out, const mla_params *p) {
  fputs("| parameter | value | unit | meaning |\n|---|---|---|---|\n", out);
  fprintf(out, "| rate | %d | Hz | samples per second, mono, 16 bits |\n", p->rate_hz);
  fprintf(out, "| full scale | %g / %g / %g | m/s | te / netto / ml: the pitch's ends |\n",
          p->full_scale_mps[MLA_SRC_TE], p->full_scale_mps[MLA_SRC_NETTO],
          p->full_scale_mps[MLA_SRC_MICROLIFT]);
  fprintf(out, "| pitch at zero | %g | Hz | linear to the ends |\n", p->f_zero_hz);
  fprintf(out, "| pitch at +full | %g | Hz | and above |\n", p->f_top_hz);
  fprintf(out, "| pitch at -full | %g | Hz | and below |\n", p->f_bottom_hz);
  fprintf(out, "| beeps above | %g | of full scale | the dead band's top |\n", p->climb_on);
  fprintf(out, "| continuous below | -%g | of full scale | the dead band's bottom |\n", p->sink_on);
  fprintf(out, "| beep rate at zero | %g | 1/s | linear in the climb |\n", p->beep_zero_hz);
  fprintf(out, "| beep rate at +full | %g | 1/s | and above |\n", p->beep_top_hz);
  fprintf(out, "| beep duty | %g | of the period | the part that sounds |\n", p->beep_duty);
  fprintf(out, "| ramp | %g | s | every gain change, silence to full |\n", p->ramp_s);
  fprintf(out, "| amplitude | %g | of full scale | peak at the top volume |\n", p->amplitude);
  fprintf(out, "| volume | 0..%d | steps of %g dB | 0 silent, %d (the top) by default |\n",
          p->volume_steps, p->volume_db, p->volume_steps);
  fprintf(out, "| microlift peak | %g | m/s | the smallest peak that pips |\n", p->peak_min_mps);
  fprintf(out, "| pip gap | %g | s | the shortest time between pips |\n", p->peak_gap_s);
  fprintf(out, "| pip pitch | %g | Hz | the second voice, on each microlift peak |\n", p->pip_hz);
  fprintf(out, "| pip length | %g | s | under a raised-cosine envelope |\n", p->pip_s);
  fprintf(out, "| pip amplitude | %g | of the main voice | |\n", p->pip_amplitude);
}

static double clamp(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

/* the reading as a fraction of full scale, NaN (no netto off the polar) as zero */
static double scaled(const mla_params *p, mla_source src, double v) {
  return isfinite(v) ? v / p->full_scale_mps[src] : 0.0;
}

mla_mode mla_mode_of(const mla_params *p, mla_source src, double v_mps) {
  double x = scaled(p, src, v_mps);
  return x > p->climb_on ? MLA_BEEP : x < -p->sink_on ? MLA_CONTINUOUS : MLA_SILENT;
}

double mla_pitch_hz(const mla_params *p, mla_source src, double v_mps) {
  double x = clamp(scaled(p, src, v_mps), -1, 1);
  return x >= 0 ? p->f_zero_hz + (p->f_top_hz - p->f_zero_hz) * x
                : p->f_zero_hz + (p->f_zero_hz - p->f_bottom_hz) * x;
}

double mla_beep_hz(const mla_params *p, mla_source src, double v_mps) {
  if (mla_mode_of(p, src, v_mps) != MLA_BEEP) return 0;
  double x = clamp(scaled(p, src, v_mps), 0, 1);
  return p->beep_zero_hz + (p->beep_top_hz - p->beep_zero_hz) * x;
}

void mla_synth_init(mla_synth *s, const mla_params *p) {
  memset(s, 0, sizeof *s);
  s->p = *p;
  s->source = MLA_SRC_TE;
  s->on = 1;
  s->volume = p->volume_steps;
  s->last_pip_t = -INFINITY;
}

void mla_synth_set(mla_synth *s, double t_s, const mla_reading *r) {
  double ml = r->microlift_mps;
  if (s->have_prev && isfinite(ml)) {
    /* a peak: the microlift vario turns down from a high enough maximum */
    if (ml < s->ml_prev && s->ml_rising && s->ml_prev >= s->p.peak_min_mps &&
        s->ml_prev_t - s->last_pip_t >= s->p.peak_gap_s) {
      s->pip_len = s->pip_left = (int64_t)llround(s->p.pip_s * s->p.rate_hz);
      s->pip_phase = 0;
      s->last_pip_t = s->ml_prev_t;
      s->pips++;
    }
    if (ml != s->ml_prev) s->ml_rising = ml > s->ml_prev;
  }
  if (isfinite(ml)) {
    s->ml_prev = ml;
    s->ml_prev_t = t_s;
    s->have_prev = 1;
  }
  s->r = *r;
}

size_t mla_synth_due(const mla_synth *s, double t_end_s) {
  int64_t end = (int64_t)llround(t_end_s * s->p.rate_hz);
  return end > s->n ? (size_t)(end - s->n) : 0;
}

static double volume_gain(const mla_synth *s) {
  if (s->volume <= 0) return 0;
  return pow(10.0, -(double)(s->p.volume_steps - s->volume) * s->p.volume_db / 20.0);
}

/* the reading of the source followed */
static double source_value(const mla_synth *s) {
  switch (s->source) {
  case MLA_SRC_NETTO:
    return s->r.netto_mps;
  case MLA_SRC_MICROLIFT:
    return s->r.microlift_mps;
  default:
    return s->r.te_mps;
  }
}

size_t mla_synth_render(mla_synth *s, double t_end_s, int16_t *out, size_t cap) {
  size_t n = mla_synth_due(s, t_end_s);
  if (n > cap) n = cap;
  const mla_params *p = &s->p;
  double v = source_value(s), rate = p->rate_hz;
  mla_mode mode = mla_mode_of(p, s->source, v);
  double dphase = mla_pitch_hz(p, s->source, v) / rate;
  double dbeep = mla_beep_hz(p, s->source, v) / rate;
  double level = s->on ? volume_gain(s) : 0.0;
  double slew = 1.0 / (p->ramp_s * rate), dpip = p->pip_hz / rate;
  for (size_t i = 0; i < n; i++) {
    double sounding = mode == MLA_CONTINUOUS || (mode == MLA_BEEP && s->beep_phase < p->beep_duty);
    double target = sounding ? level : 0.0;
    s->gain += clamp(target - s->gain, -slew, slew);
    double y = p->amplitude * s->gain * sin(2 * M_PI * s->phase);
    s->phase += dphase;
    s->phase -= floor(s->phase);
    if (mode == MLA_BEEP) {
      s->beep_phase += dbeep;
      s->beep_phase -= floor(s->beep_phase);
    } else {
      s->beep_phase = 0; /* a climb starts with a beep at once */
    }
    if (s->pip_left > 0) {
      double k = (double)(s->pip_len - s->pip_left), e = sin(M_PI * k / (double)s->pip_len);
      y += p->amplitude * p->pip_amplitude * level * e * e * sin(2 * M_PI * s->pip_phase);
      s->pip_phase += dpip;
      s->pip_phase -= floor(s->pip_phase);
      s->pip_left--;
    }
    out[i] = (int16_t)lrint(clamp(y, -1, 1) * 32767.0);
  }
  s->n += (int64_t)n;
  return n;
}

void mla_synth_skip(mla_synth *s, double t_end_s) {
  int16_t buf[1024];
  while (mla_synth_render(s, t_end_s, buf, sizeof buf / sizeof buf[0]) > 0) {
  }
}
