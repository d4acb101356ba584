/* mlaudio.h: the audio variometer of microlift (library mlaudio, a front end beside the
 * simulation: no curses, no GL, and the simulation library knows nothing of it).
 *
 * Pieces:
 *   tone    mla_synth: a tone synthesizer, a pure function of the vario readings over
 *           simulated time. The caller sets the reading at a time and asks for the samples up
 *           to that time; sample n is the sound at n / rate_hz seconds, so the same readings at
 *           the same times give the same samples to the bit, however the calls are cut. The
 *           mapping is the one pilots know from competition varios: a pitch rising with the
 *           climb over +-full scale, beeps in climb whose rate rises with the climb, a
 *           continuous low tone in sink past a threshold, silence in the dead band between,
 *           and a short pip of a second voice on each peak of the microlift vario.
 *   wav     a mono 16-bit WAV writer, written under a temporary name and renamed when whole.
 *   player  the live tone: PulseAudio's simple API, loaded at run time (dlopen of
 *           libpulse-simple.so.0) so that a machine without it, or without a sound server,
 *           runs everything else; a writer thread plays what the flight loop pushes.
 *
 * Every parameter of the mapping is in mla_params (mla_default_params), printed as the
 * README's table by mla_params_table. */
#ifndef MICROLIFT_AUDIO_H
#define MICROLIFT_AUDIO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "microlift.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ the tone */

/* What the tone follows. */
typedef enum mla_source {
  MLA_SRC_TE = 0,    /* the total-energy vario d h_t / dt */
  MLA_SRC_NETTO,     /* netto: the air mass's vertical speed (TE + still-air sink) */
  MLA_SRC_MICROLIFT, /* the microlift vario P_microlift / (m g) alone */
  MLA_NSOURCES
} mla_source;

/* "te", "netto", "ml"; NULL out of range. */
const char *mla_source_name(mla_source s);
/* The source a name gives, or -1. */
int mla_source_parse(const char *name);

/* The readings of a moment, m/s, positive up. */
typedef struct mla_reading {
  double te_mps, netto_mps, microlift_mps;
} mla_reading;

typedef struct mla_params {
  int rate_hz;                         /* samples per second */
  double full_scale_mps[MLA_NSOURCES]; /* the reading at which the pitch reaches its end */
  double f_zero_hz;                    /* pitch at a reading of zero */
  double f_top_hz;                     /* at +full scale and above */
  double f_bottom_hz;                  /* at -full scale and below */
  double climb_on;      /* beeps above this fraction of full scale (the dead band's top) */
  double sink_on;       /* a continuous tone below minus this fraction (the band's bottom) */
  double beep_zero_hz;  /* beeps per second at a climb of zero (extrapolated: the onset) */
  double beep_top_hz;   /* beeps per second at full scale and above */
  double beep_duty;     /* the part of each beep period that sounds */
  double ramp_s;        /* gain changes take this long from silence to full: no clicks */
  double amplitude;     /* peak of the main voice at the top volume, of full scale (1) */
  int volume_steps;     /* volume levels 1..volume_steps, 0 silent */
  double volume_db;     /* each level below the top is this much quieter, dB */
  double peak_min_mps;  /* a microlift peak pips when at least this high */
  double peak_gap_s;    /* and at least this long after the last pip */
  double pip_hz;        /* the second voice's pitch */
  double pip_s;         /* its length (a raised-cosine envelope) */
  double pip_amplitude; /* its peak, of the main voice's */
} mla_params;

mla_params mla_default_params(void);
/* The parameters as the README's Markdown table (name, value, unit, meaning). */
void mla_params_table(FILE *out, const mla_params *p);

/* The mapping itself, for a reading of v m/s from source src (what the samples carry):
 * the pitch in Hz, the beeps per second (0 where the tone does not beep) and the mode. */
typedef enum mla_mode { MLA_SILENT = 0, MLA_BEEP, MLA_CONTINUOUS } mla_mode;
mla_mode mla_mode_of(const mla_params *p, mla_source src, double v_mps);
double mla_pitch_hz(const mla_params *p, mla_source src, double v_mps);
double mla_beep_hz(const mla_params *p, mla_source src, double v_mps);

typedef struct mla_synth {
  mla_params p;
  mla_source source;
  int on;     /* 0: muted (the gain goes to zero over ramp_s; samples still come) */
  int volume; /* 0..p.volume_steps */
  int64_t n;  /* samples made so far: the next sample is at n / rate_hz s */
  mla_reading r;
  double phase;      /* main voice, cycles in [0, 1) */
  double beep_phase; /* position in the beep period, [0, 1) */
  double gain;       /* the main voice's present gain, 0..1 */
  /* the second voice: a pip on each microlift peak */
  double pip_phase;
  int64_t pip_left, pip_len; /* samples of the pip still to play, and its length */
  double ml_prev, ml_prev_t, last_pip_t;
  int ml_rising, have_prev;
  long pips;
} mla_synth;

/* A synth at time 0, silent, on, at the top volume, following the total-energy vario. */
void mla_synth_init(mla_synth *s, const mla_params *p);
/* The reading from time t_s on (t_s >= the time of the samples made so far). A microlift
 * peak (the microlift vario turning down from at least peak_min_mps) starts a pip here. */
void mla_synth_set(mla_synth *s, double t_s, const mla_reading *r);
/* Samples still due up to time t_end_s: round(t_end_s * rate_hz) - n (0 if none). */
size_t mla_synth_due(const mla_synth *s, double t_end_s);
/* Make at most cap of the samples due up to t_end_s into out; returns how many. */
size_t mla_synth_render(mla_synth *s, double t_end_s, int16_t *out, size_t cap);
/* Advance to t_end_s as mla_synth_render would, dropping the samples. */
void mla_synth_skip(mla_synth *s, double t_end_s);

/* ------------------------------------------------------------------ WAV files */

typedef struct mla_wav {
  FILE *f;
  int rate_hz;
  int64_t samples;
  int failed;
  char path[1024];
  ml_outfile out; /* the samples go to out.tmp */
} mla_wav;

/* Start path (written as path.tmp.PID until mla_wav_close); ML_EINPUT if it cannot be made. */
ml_status mla_wav_open(mla_wav *w, const char *path, int rate_hz, ml_error *err);
ml_status mla_wav_write(mla_wav *w, const int16_t *x, size_t n, ml_error *err);
/* Finish the header and rename into place; on failure nothing is left under path. */
ml_status mla_wav_close(mla_wav *w, ml_error *err);
/* Remove the temporary file (an interrupted run). */
void mla_wav_abort(mla_wav *w);
/* Read a file as mla_wav writes it (mono, 16-bit PCM): samples malloc'd into *x. */
ml_status mla_wav_read(const char *path, int16_t **x, size_t *n, int *rate_hz, ml_error *err);

/* ------------------------------------------------------------------ the live tone */

typedef struct mla_player mla_player;

/* Connect to the sound server (PulseAudio's simple API, or PipeWire's pulse server) at
 * rate_hz, mono. NULL with a message that says why (no libpulse, no server). The library
 * loaded is ML_PULSE_LIBRARY if set (a test points it at a missing one), else
 * libpulse-simple.so.0. */
mla_player *mla_player_open(int rate_hz, ml_error *err);
/* Queue samples for the writer thread (never blocks). When more than the queue's limit
 * (max_queue_s) is waiting, the oldest are dropped: the tone keeps to the present. */
void mla_player_push(mla_player *p, const int16_t *x, size_t n);
/* Latency figures: the samples queued, and the server's own latency (us, -1 unknown). */
void mla_player_latency(mla_player *p, size_t *queued, long long *server_us);
/* 0 while playing; -1 once the server went away (message in err). */
int mla_player_failed(mla_player *p, ml_error *err);
/* Play what is queued (at most max_wait_s of it), stop the thread, disconnect. */
void mla_player_close(mla_player *p);

#ifdef __cplusplus
}
#endif

#endif
