/* wav.c: mono 16-bit PCM WAV files. The samples go to the temporary file of ml_outfile (named:
 * PATH.tmp.PID beside it, or a staging file for a FIFO or device, since the header is written
 * last, at the start of the file); the header's sizes are filled in at the end and the file
 * put in place, so PATH only ever holds a whole file. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mlaudio.h"

static void put_u32(unsigned char *b, uint32_t v) {
  for (int i = 0; i < 4; i++) b[i] = (unsigned char)(v >> (8 * i));
}

static void put_u16(unsigned char *b, uint16_t v) {
  b[0] = (unsigned char)v;
  b[1] = (unsigned char)(v >> 8);
}

static uint32_t get_u32(const unsigned char *b) {
  return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static uint16_t get_u16(const unsigned char *b) { return (uint16_t)(b[0] | b[1] << 8); }

/* the 44-byte header of n samples at rate */
static void header(unsigned char h[44], int rate, int64_t n) {
  uint32_t data = (uint32_t)(n * 2);
  memcpy(h, "RIFF", 4);
  put_u32(h + 4, 36 + data);
  memcpy(h + 8, "WAVEfmt ", 8);
  put_u32(h + 16, 16);
  put_u16(h + 20, 1); /* PCM */
  put_u16(h + 22, 1); /* mono */
  put_u32(h + 24, (uint32_t)rate);
  put_u32(h + 28, (uint32_t)rate * 2);
  put_u16(h + 32, 2);
  put_u16(h + 34, 16);
  memcpy(h + 36, "data", 4);
  put_u32(h + 40, data);
}

ml_status mla_wav_open(mla_wav *w, const char *path, int rate_hz, ml_error *err) {
  memset(w, 0, sizeof *w);
  w->rate_hz = rate_hz;
  snprintf(w->path, sizeof w->path, "%s", path);
  ml_status st = ml_outfile_open_named(&w->out, path, err);
  if (st != ML_OK) return st;
  w->f = fopen(w->out.tmp, "wb");
  if (!w->f) {
    st = ml_fail(err, ML_EINPUT, "%s: cannot write: %s", path, strerror(errno));
    ml_outfile_abort(&w->out);
    return st;
  }
  unsigned char h[44];
  header(h, rate_hz, 0);
  if (fwrite(h, 1, sizeof h, w->f) != sizeof h) {
    mla_wav_abort(w);
    return ml_fail(err, ML_ERUNTIME, "%s: write failed (disk full?)", path);
  }
  return ML_OK;
}

ml_status mla_wav_write(mla_wav *w, const int16_t *x, size_t n, ml_error *err) {
  if (w->failed) return ML_ERUNTIME;
  /* little-endian on disk whatever the machine */
  unsigned char buf[4096];
  size_t done = 0;
  while (done < n) {
    size_t k = n - done < sizeof buf / 2 ? n - done : sizeof buf / 2;
    for (size_t i = 0; i < k; i++) put_u16(buf + 2 * i, (uint16_t)x[done + i]);
    if (fwrite(buf, 2, k, w->f) != k) {
      w->failed = 1;
      return ml_fail(err, ML_ERUNTIME, "%s: write failed (disk full?)", w->path);
    }
    done += k;
  }
  w->samples += (int64_t)n;
  if (w->samples > (INT64_C(1) << 30)) { /* the header's 32-bit sizes: about 6 h at 48 kHz */
    w->failed = 1;
    return ml_fail(err, ML_ERUNTIME, "%s: longer than a WAV file holds", w->path);
  }
  return ML_OK;
}

ml_status mla_wav_close(mla_wav *w, ml_error *err) {
  if (!w->f) return ML_ERUNTIME;
  unsigned char h[44];
  header(h, w->rate_hz, w->samples);
  int bad = w->failed || fseek(w->f, 0, SEEK_SET) != 0 || fwrite(h, 1, sizeof h, w->f) != sizeof h;
  bad |= ferror(w->f) != 0;
  bad |= fclose(w->f) != 0;
  w->f = NULL;
  if (bad) {
    ml_status st = ml_fail(err, ML_ERUNTIME, "%s: cannot write: %s", w->path,
                           errno ? strerror(errno) : "write failed");
    ml_outfile_abort(&w->out);
    return st;
  }
  return ml_outfile_commit(&w->out, err);
}

void mla_wav_abort(mla_wav *w) {
  if (w->f) fclose(w->f);
  w->f = NULL;
  ml_outfile_abort(&w->out);
}

ml_status mla_wav_read(const char *path, int16_t **x, size_t *n, int *rate_hz, ml_error *err) {
  *x = NULL;
  *n = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return ml_fail(err, ML_EINPUT, "%s: cannot open: %s", path, strerror(errno));
  unsigned char h[44];
  int ok = fread(h, 1, sizeof h, f) == sizeof h && memcmp(h, "RIFF", 4) == 0 &&
           memcmp(h + 8, "WAVEfmt ", 8) == 0 && get_u16(h + 20) == 1 && get_u16(h + 22) == 1 &&
           get_u16(h + 34) == 16 && memcmp(h + 36, "data", 4) == 0;
  size_t bytes = ok ? get_u32(h + 40) : 0;
  unsigned char *raw = ok ? malloc(bytes + 2) : NULL;
  int16_t *s = ok ? malloc(bytes / 2 * sizeof *s + 2) : NULL;
  if (!ok || !raw || !s || fread(raw, 1, bytes, f) != bytes) {
    fclose(f);
    free(raw);
    free(s);
    return ml_fail(err, ML_EINPUT, "%s: not a mono 16-bit PCM WAV file as microlift writes it",
                   path);
  }
  fclose(f);
  for (size_t i = 0; i < bytes / 2; i++) s[i] = (int16_t)get_u16(raw + 2 * i);
  free(raw);
  *x = s;
  *n = bytes / 2;
  *rate_hz = (int)get_u32(h + 24);
  return ML_OK;
}
