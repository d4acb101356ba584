/* test_audio.c: the variometer tone, measured from its samples. The frequency comes from an
 * FFT (GSL) or from the zero crossings of the samples, the beep cadence from the gaps of
 * silence between beeps: measurements that know nothing of the synthesizer's oscillators,
 * compared with the mapping as the parameter table states it (linear between zero and full
 * scale). */
#include <gsl/gsl_fft_real.h>
#include <stdint.h>

#include "mlaudio.h"
#include "test.h"

enum { RATE = 48000, MAXN = 48000 * 12 };
static const double k_step = 0.005; /* the flight's fixed step: readings come this often */

static int16_t g_buf[MAXN];

/* A synth following source src at the default parameters. */
static mla_synth synth_of(mla_source src) {
  mla_params p = mla_default_params();
  mla_synth s;
  mla_synth_init(&s, &p);
  s.source = src;
  return s;
}

static mla_reading te(double v) { return (mla_reading){v, v, 0}; }

/* Feed reading r every step from the synth's present time for dur seconds; the samples go
 * to out from index at; returns the index after them. */
static size_t feed(mla_synth *s, mla_reading r, double dur, int16_t *out, size_t at) {
  int64_t k0 = llround((double)s->n / RATE / k_step), k1 = k0 + llround(dur / k_step);
  for (int64_t k = k0 + 1; k <= k1; k++) {
    double t = (double)k * k_step;
    mla_synth_set(s, t, &r);
    at += mla_synth_render(s, t, out + at, MAXN - at);
  }
  return at;
}

/* The strongest frequency of x[0..n) (n a power of two): a Hann window, GSL's real FFT, and
 * a parabola through the log magnitudes of the peak bin and its neighbours. */
static double fft_peak_hz(const int16_t *x, size_t n) {
  double *a = malloc(n * sizeof *a);
  for (size_t i = 0; i < n; i++) a[i] = x[i] * (0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)n));
  gsl_fft_real_radix2_transform(a, 1, n);
  /* halfcomplex: a[k] real, a[n-k] imaginary, 0 < k < n/2 */
  size_t best = 1;
  double mag[3], bm = 0;
  for (size_t k = 1; k < n / 2; k++) {
    double m = hypot(a[k], a[n - k]);
    if (m > bm) bm = m, best = k;
  }
  for (int j = -1; j <= 1; j++)
    mag[j + 1] = log(hypot(a[best + (size_t)j], a[n - best - (size_t)j]) + 1e-300);
  double d = 0.5 * (mag[0] - mag[2]) / (mag[0] - 2 * mag[1] + mag[2]);
  free(a);
  return ((double)best + d) * RATE / (double)n;
}

/* The frequency from the zero crossings (upward, interpolated) inside [i0, i1). */
static double crossing_hz(const int16_t *x, size_t i0, size_t i1, int *count) {
  double first = -1, last = -1;
  int n = 0;
  for (size_t i = i0; i + 1 < i1; i++)
    if (x[i] < 0 && x[i + 1] >= 0) {
      double t = (double)i + (double)-x[i] / (double)(x[i + 1] - x[i]);
      if (first < 0) first = t;
      last = t;
      n++;
    }
  *count = n;
  return n > 1 ? (n - 1) * (double)RATE / (last - first) : NAN;
}

/* The linear mapping of the table: pitch at v (from the table's ends, not the synth's code). */
static double table_pitch(const mla_params *p, double v, double full) {
  double x = fmax(-1, fmin(1, v / full));
  return x >= 0 ? p->f_zero_hz + x * (p->f_top_hz - p->f_zero_hz)
                : p->f_zero_hz + x * (p->f_zero_hz - p->f_bottom_hz);
}

/* Sink past the threshold is a continuous tone whose pitch falls with the sink: the FFT of a
 * second of it finds the table's pitch within 0.5 Hz. A failure: a wrong mapping, or an
 * oscillator whose phase increment is not f / rate. */
TEST(sink_tone_pitch_by_fft) {
  const double vs[] = {-2.5, -3.5, -5.0, -8.0};
  mla_params p = mla_default_params();
  for (int i = 0; i < 4; i++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    size_t n = feed(&s, te(vs[i]), 1.0, g_buf, 0);
    ENSURE(n == RATE);
    double f = fft_peak_hz(g_buf + 4800, 32768), want = table_pitch(&p, vs[i], 5.0);
    fprintf(stderr, "sink %.1f m/s: %.2f Hz (table %.2f)\n", vs[i], f, want);
    ENSURE_NEAR(f, want, 0.5);
  }
}

/* In climb the pitch rises with the climb: the zero crossings inside the second beep give
 * the table's pitch within 0.2 %. */
TEST(climb_tone_pitch_by_zero_crossings) {
  const double vs[] = {0.5, 1.0, 2.5, 4.0, 6.0};
  mla_params p = mla_default_params();
  for (int i = 0; i < 5; i++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    size_t n = feed(&s, te(vs[i]), 3.0, g_buf, 0);
    /* the first beep sounds from 0 for duty / rate s: measure inside it, off its ramps */
    double rate = p.beep_zero_hz + (p.beep_top_hz - p.beep_zero_hz) * fmin(vs[i] / 5.0, 1.0);
    size_t on = (size_t)(p.beep_duty / rate * RATE), pad = (size_t)(0.01 * RATE);
    ENSURE(on > 3 * pad && on < n);
    int crossings;
    double f = crossing_hz(g_buf, pad, on - pad, &crossings), want = table_pitch(&p, vs[i], 5.0);
    fprintf(stderr, "climb %.1f m/s: %.2f Hz from %d crossings (table %.2f)\n", vs[i], f, crossings,
            want);
    ENSURE(crossings > 20);
    ENSURE_NEAR(f, want, 0.002 * want);
  }
}

/* Beep onsets: the first sound after at least 1 ms of exact silence. */
static int onsets(const int16_t *x, size_t n, size_t *first, size_t *last, double *on_frac) {
  int count = 0;
  size_t zeros = 48, sounding = 0;
  for (size_t i = 0; i < n; i++) {
    if (x[i] == 0) {
      zeros++;
      continue;
    }
    if (zeros >= 48) {
      if (!count) *first = i;
      *last = i;
      count++;
    }
    zeros = 0;
    sounding++;
  }
  *on_frac = (double)sounding / (double)n;
  return count;
}

/* The beeps come at the table's rate, rising with the climb: the onsets over 10 s give it
 * within 0.1 %; each sounds for about beep_duty of the period. A failure: a wrong cadence,
 * or a beep accumulator that restarts (a rate that would depend on the step). */
TEST(beep_cadence_rises_with_climb) {
  const double vs[] = {0.2, 1.0, 2.0, 3.5, 5.0, 7.0};
  mla_params p = mla_default_params();
  double prev = 0;
  for (int i = 0; i < 6; i++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    size_t n = feed(&s, te(vs[i]), 10.0, g_buf, 0), first = 0, last = 0;
    double frac;
    int k = onsets(g_buf, n, &first, &last, &frac);
    double rate = (k - 1) * (double)RATE / (double)(last - first);
    double want = p.beep_zero_hz + (p.beep_top_hz - p.beep_zero_hz) * fmin(vs[i] / 5.0, 1.0);
    fprintf(stderr, "climb %.1f m/s: %d beeps, %.4f /s (table %.4f), sounding %.3f\n", vs[i], k,
            rate, want, frac);
    ENSURE(k >= 10);
    ENSURE_NEAR(rate, want, 1e-3 * want);
    ENSURE_NEAR(frac, p.beep_duty, 0.02);
    if (vs[i] <= 5.0) ENSURE(rate > prev); /* and no faster beyond full scale */
    if (vs[i] > 5.0) ENSURE_NEAR(rate, prev, 1e-3 * want);
    prev = rate;
  }
}

/* Between the sink threshold and the climb threshold nothing sounds: every sample is zero,
 * for each source's band, and for a netto that is not known (NaN off the polar). */
TEST(dead_band_is_silent) {
  mla_params p = mla_default_params();
  for (int src = 0; src < MLA_NSOURCES; src++) {
    double full = p.full_scale_mps[src];
    const double xs[] = {-0.399, -0.2, -0.05, 0.0, 0.01, 0.0199};
    for (int i = 0; i < 6; i++) {
      mla_synth s = synth_of((mla_source)src);
      double v = xs[i] * full;
      /* the microlift vario pips on its peaks, not in a constant reading: it stays silent */
      mla_reading r = {v, v, v};
      size_t n = feed(&s, r, 1.0, g_buf, 0);
      for (size_t k = 0; k < n; k++) ENSURE(g_buf[k] == 0);
    }
  }
  mla_synth s = synth_of(MLA_SRC_NETTO);
  size_t n = feed(&s, (mla_reading){3.0, NAN, 0}, 1.0, g_buf, 0);
  for (size_t k = 0; k < n; k++) ENSURE(g_buf[k] == 0);
  /* just outside the band it sounds */
  s = synth_of(MLA_SRC_TE);
  n = feed(&s, te(-0.41 * 5.0), 0.2, g_buf, 0);
  int loud = 0;
  for (size_t k = 0; k < n; k++) loud |= abs(g_buf[k]) > 8000;
  ENSURE(loud);
}

/* The largest sample-to-sample change a ramped sine can make: the sine's slope at the higher
 * pitch plus the ramp's, at the full amplitude, and one count of rounding. */
static double max_jump(const mla_params *p, double f_hz) {
  return p->amplitude * 32767.0 * (2 * M_PI * f_hz / RATE + 1.0 / (p->ramp_s * RATE)) + 1.0;
}

static double largest_jump(const int16_t *x, size_t n) {
  double m = 0;
  for (size_t i = 0; i + 1 < n; i++) m = fmax(m, fabs((double)x[i + 1] - x[i]));
  return m;
}

/* A step change of the reading (sink -3 to -6 m/s, climb 3 to 0.5, sink to climb, a mute,
 * a volume step) never makes the samples jump more than a sine at the higher pitch can move
 * in one sample: the phase runs on across the change. A phase reset, or a gain switched
 * without its ramp, jumps by up to the amplitude (16000 counts) and fails here; the pitch
 * after the change is the new one. */
TEST(phase_continuous_at_a_step_change) {
  mla_params p = mla_default_params();
  const double from[] = {-3.0, 3.0, -4.0, 2.0}, to[] = {-6.0, 0.5, 4.0, -1.0};
  for (int i = 0; i < 4; i++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    size_t n = feed(&s, te(from[i]), 0.5037, g_buf, 0);
    n = feed(&s, te(to[i]), 0.8, g_buf, n);
    double bound = max_jump(&p, fmax(table_pitch(&p, from[i], 5), table_pitch(&p, to[i], 5)));
    double j = largest_jump(g_buf, n);
    fprintf(stderr, "%+.1f -> %+.1f m/s: largest jump %.0f counts (bound %.0f)\n", from[i], to[i],
            j, bound);
    ENSURE(j <= bound);
  }
  mla_synth s = synth_of(MLA_SRC_TE);
  size_t n = feed(&s, te(-3.0), 0.5037, g_buf, 0);
  n = feed(&s, te(-6.0), 1.0, g_buf, n);
  ENSURE_NEAR(fft_peak_hz(g_buf + n - 32768, 32768), table_pitch(&p, -6.0, 5), 0.5);
  /* mute and volume steps ramp too */
  s = synth_of(MLA_SRC_TE);
  n = feed(&s, te(-4.0), 0.3, g_buf, 0);
  s.on = 0;
  n = feed(&s, te(-4.0), 0.1, g_buf, n);
  ENSURE(g_buf[n - 1] == 0);
  s.on = 1;
  s.volume = 2;
  n = feed(&s, te(-4.0), 0.1, g_buf, n);
  s.volume = 5;
  n = feed(&s, te(-4.0), 0.1, g_buf, n);
  ENSURE(largest_jump(g_buf, n) <= max_jump(&p, table_pitch(&p, -4.0, 5)));
}

/* The samples depend on the readings and their times only, not on how the calls are cut: a
 * live player that asks in small pieces plays what a WAV file of the flight holds. */
TEST(samples_do_not_depend_on_the_calls) {
  static int16_t a[RATE * 3], b[RATE * 3];
  const size_t caps[] = {1, 7, 333, RATE * 3};
  for (int c = 0; c < 4; c++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    size_t n = 0;
    for (int k = 1; k <= 600; k++) {
      double t = k * k_step, v = 4.0 * sin(t * 3.0);
      mla_reading r = {v, v, 0.3 * sin(t * 7.0)};
      mla_synth_set(&s, t, &r);
      size_t got;
      while ((got = mla_synth_render(&s, t, (c == 0 ? a : b) + n, caps[c])) > 0) n += got;
    }
    ENSURE(n == (size_t)(600 * k_step * RATE));
    if (c > 0) ENSURE(memcmp(a, b, n * sizeof a[0]) == 0);
  }
}

/* A microlift peak (a sin^2 pulse of 0.2 m/s over 0.6 s, silent TE) pips once, at the peak,
 * for pip_s, at pip_hz (zero crossings); a pulse under peak_min_mps does not pip. */
TEST(microlift_peak_pips_once) {
  mla_params p = mla_default_params();
  const double amp[] = {0.2, 0.03};
  for (int i = 0; i < 2; i++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    size_t n = 0;
    for (int k = 1; k <= 400; k++) {
      double t = k * k_step, u = (t - 0.5) / 0.6;
      double ml = u > 0 && u < 1 ? amp[i] * pow(sin(M_PI * u), 2) : 0;
      mla_synth_set(&s, t, &(mla_reading){0, 0, ml});
      n += mla_synth_render(&s, t, g_buf + n, MAXN - n);
    }
    size_t first = 0, last = 0;
    double frac;
    int k = onsets(g_buf, n, &first, &last, &frac);
    if (amp[i] < p.peak_min_mps) {
      ENSURE(k == 0);
      continue;
    }
    ENSURE(k == 1);
    size_t end = n;
    while (end > first && g_buf[end - 1] == 0) end--;
    double t0 = (double)first / RATE, len = (double)(end - first) / RATE;
    int crossings;
    double f = crossing_hz(g_buf, first, first + (size_t)(len * RATE), &crossings);
    fprintf(stderr, "pip at %.4f s (peak 0.8 s), %.4f s long, %.1f Hz\n", t0, len, f);
    ENSURE(t0 >= 0.8 && t0 <= 0.8 + 2 * k_step);
    ENSURE_NEAR(len, p.pip_s, 0.0005);
    ENSURE_NEAR(f, p.pip_hz, 0.01 * p.pip_hz);
  }
}

static double rms(const int16_t *x, size_t n) {
  double s = 0;
  for (size_t i = 0; i < n; i++) s += (double)x[i] * x[i];
  return sqrt(s / (double)n);
}

/* Each volume step is volume_db quieter (rms of a steady sink tone); level 0 is silent; the
 * top level's rms is the amplitude's / sqrt 2 of full scale. */
TEST(volume_steps_are_equal_in_db) {
  mla_params p = mla_default_params();
  double prev = 0;
  for (int v = 0; v <= p.volume_steps; v++) {
    mla_synth s = synth_of(MLA_SRC_TE);
    s.volume = v;
    size_t n = feed(&s, te(-4.0), 1.0, g_buf, 0);
    double r = rms(g_buf + 4800, n - 4800);
    if (v == 0) ENSURE(r == 0);
    if (v >= 2) ENSURE_NEAR(20 * log10(r / prev), p.volume_db, 0.05);
    if (v == p.volume_steps) ENSURE_NEAR(r, p.amplitude * 32767 / sqrt(2), 20);
    prev = r;
  }
}

/* The WAV writer's file reads back sample for sample, and a failed write leaves nothing. */
TEST(wav_round_trip) {
  mla_synth s = synth_of(MLA_SRC_TE);
  size_t n = feed(&s, te(3.0), 1.0, g_buf, 0);
  mla_wav w;
  ml_error err;
  const char *path = "build-test-audio.wav";
  ENSURE(mla_wav_open(&w, "/nonexistent/x.wav", RATE, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "/nonexistent/x.wav"));
  ENSURE(mla_wav_open(&w, path, RATE, &err) == ML_OK);
  ENSURE(mla_wav_write(&w, g_buf, n, &err) == ML_OK);
  ENSURE(mla_wav_close(&w, &err) == ML_OK);
  int16_t *x;
  size_t m;
  int rate;
  ENSURE(mla_wav_read(path, &x, &m, &rate, &err) == ML_OK);
  remove(path);
  ENSURE(m == n && rate == RATE && memcmp(x, g_buf, n * 2) == 0);
  free(x);
}

/* The README shows the tone's parameters as mla_params_table prints them. */
TEST(readme_shows_the_tone_table) {
  char *table = NULL;
  size_t len = 0;
  FILE *mem = open_memstream(&table, &len);
  mla_params p = mla_default_params();
  mla_params_table(mem, &p);
  fclose(mem);
  static char *text; /* the whole README, kept to the end (no leak if a check fails) */
  ml_error err;
  free(text);
  ENSURE((text = ml_read_file("README.md", &err)));
  if (!strstr(text, table)) fprintf(stderr, "README.md lacks the table:\n%s", table);
  ENSURE(strstr(text, table));
  free(table);
}
