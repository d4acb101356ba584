/* video.c: frames piped to ffmpeg as raw RGBA, encoded to H.264 (yuv420p) in an MP4.
 *
 * ffmpeg is a separate program found at run time (PATH, or the path in ML_FFMPEG), so the
 * build needs none of its libraries and a machine without it runs everything else. The video
 * is written under a temporary name (ml_outfile_open_named: in the same folder, or staged for
 * a device or FIFO) and put in place when ffmpeg has exited cleanly: the final name only ever
 * holds a whole file. The pipe is a socket pair so
 * that a write to an ffmpeg that died fails with EPIPE (MSG_NOSIGNAL) instead of raising
 * SIGPIPE in the whole process.
 *
 * A sound track (mlr_video_set_audio: a WAV file of the flight's tone) is muxed in a second
 * ffmpeg run once the frames are encoded: the video stream is copied, the WAV encoded as
 * AAC. Feeding both streams to one ffmpeg as they are made would need the two pipes kept in
 * step to avoid a deadlock between its demuxers; the second run costs a copy of the file. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render_internal.h"

extern char **environ;

struct mlr_video {
  pid_t pid;
  int fd;  /* our end of the pipe */
  int log; /* ffmpeg's standard error (an unlinked temporary file) */
  int w, h;
  long frames;
  char path[1024];
  ml_outfile out;   /* ffmpeg writes out.tmp */
  char audio[1100]; /* a WAV file to mux in at close, or "" */
};

/* the ffmpeg to run: ML_FFMPEG, else the first executable "ffmpeg" in PATH; 0 or -1 */
static int find_ffmpeg(char *out, size_t size) {
  const char *env = getenv("ML_FFMPEG");
  if (env && *env) {
    snprintf(out, size, "%s", env);
    return access(out, X_OK) == 0 ? 0 : -1;
  }
  const char *path = getenv("PATH");
  if (!path) return -1;
  while (*path) {
    size_t n = strcspn(path, ":");
    if (n > 0) {
      snprintf(out, size, "%.*s/ffmpeg", (int)n, path);
      struct stat st;
      if (stat(out, &st) == 0 && S_ISREG(st.st_mode) && access(out, X_OK) == 0) return 0;
    }
    path += n;
    if (*path == ':') path++;
  }
  return -1;
}

/* the last line ffmpeg wrote to its log, for a message */
static void log_tail(int fd, char *out, size_t size) {
  out[0] = '\0';
  char buf[2048];
  off_t end = lseek(fd, 0, SEEK_END);
  off_t from = end > (off_t)sizeof buf - 1 ? end - (off_t)sizeof buf + 1 : 0;
  ssize_t n = pread(fd, buf, sizeof buf - 1, from);
  if (n <= 0) return;
  buf[n] = '\0';
  while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r')) buf[--n] = '\0';
  char *last = strrchr(buf, '\n');
  snprintf(out, size, "%s", last ? last + 1 : buf);
}

static ml_status no_ffmpeg(ml_error *err) {
  return ml_fail(err, ML_ERUNTIME,
                 "--video needs ffmpeg, which is not in PATH%s; on Debian install the package "
                 "ffmpeg",
                 getenv("ML_FFMPEG") ? " (nor at ML_FFMPEG)" : "");
}

ml_status mlr_video_check(ml_error *err) {
  char exe[1024];
  return find_ffmpeg(exe, sizeof exe) == 0 ? ML_OK : no_ffmpeg(err);
}

mlr_video *mlr_video_open(const char *path, int w, int h, double fps, ml_error *err) {
  char exe[1024];
  if (find_ffmpeg(exe, sizeof exe) != 0) {
    no_ffmpeg(err);
    return NULL;
  }
  if (!(fps > 0 && fps <= 1000) || w < 16 || h < 16) {
    ml_fail(err, ML_EINPUT, "video %dx%d at %g fps: expected 16 pixels or more, 0 < fps <= 1000", w,
            h, fps);
    return NULL;
  }
  mlr_video *v = ml_zalloc(sizeof *v, err);
  if (!v) return NULL;
  v->w = w, v->h = h, v->fd = -1, v->log = -1, v->pid = -1;
  snprintf(v->path, sizeof v->path, "%s", path);
  /* can the folder take it? (ffmpeg's own message would come only after the first frames) */
  if (ml_outfile_open_named(&v->out, path, err) != ML_OK) {
    free(v);
    return NULL;
  }
  int sv[2];
  char logname[] = "/tmp/microlift-ffmpeg-XXXXXX";
  v->log = mkstemp(logname);
  if (v->log >= 0) unlink(logname);
  if (v->log < 0 || socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    ml_fail(err, ML_ERUNTIME, "cannot start ffmpeg: %s", strerror(errno));
    if (v->log >= 0) close(v->log);
    ml_outfile_abort(&v->out);
    free(v);
    return NULL;
  }
  char size[32], rate[32];
  snprintf(size, sizeof size, "%dx%d", w, h);
  snprintf(rate, sizeof rate, "%.9g", fps);
  /* rows arrive bottom first (as GL leaves them): vflip; yuv420p needs even sides: pad */
  char *argv[] = {exe,          "-hide_banner", "-loglevel",
                  "error",      "-nostdin",     "-y",
                  "-f",         "rawvideo",     "-pix_fmt",
                  "rgba",       "-s",           size,
                  "-framerate", rate,           "-i",
                  "pipe:0",     "-vf",          "vflip,pad=ceil(iw/2)*2:ceil(ih/2)*2",
                  "-c:v",       "libx264",      "-preset",
                  "veryfast",   "-crf",         "18",
                  "-pix_fmt",   "yuv420p",      "-r",
                  rate,         "-movflags",    "+faststart",
                  "-f",         "mp4",          v->out.tmp,
                  NULL};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, sv[1], 0);
  posix_spawn_file_actions_adddup2(&fa, v->log, 1);
  posix_spawn_file_actions_adddup2(&fa, v->log, 2);
  int rc = posix_spawn(&v->pid, exe, &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  close(sv[1]);
  if (rc != 0) {
    ml_fail(err, ML_ERUNTIME, "cannot start %s: %s", exe, strerror(rc));
    close(sv[0]);
    close(v->log);
    ml_outfile_abort(&v->out);
    free(v);
    return NULL;
  }
  v->fd = sv[0];
  return v;
}

ml_status mlr_video_frame(mlr_video *v, const unsigned char *rgba, ml_error *err) {
  size_t n = (size_t)v->w * (size_t)v->h * 4, done = 0;
  while (done < n) {
    ssize_t k = send(v->fd, rgba + done, n - done, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      char why[512];
      /* ffmpeg stopped reading: it has exited (or is about to) and said why in its log */
      int status;
      waitpid(v->pid, &status, 0);
      v->pid = -1;
      log_tail(v->log, why, sizeof why);
      return ml_fail(err, ML_ERUNTIME, "%s: ffmpeg stopped after %ld frames: %s", v->path,
                     v->frames, why[0] ? why : strerror(errno));
    }
    done += (size_t)k;
  }
  v->frames++;
  return ML_OK;
}

long mlr_video_frames(const mlr_video *v) { return v->frames; }

void mlr_video_set_audio(mlr_video *v, const char *wav_path) {
  snprintf(v->audio, sizeof v->audio, "%s", wav_path ? wav_path : "");
}

/* The encoded video v->out.tmp with the WAV v->audio as an AAC track, into out; ML_OK or a
 * message with ffmpeg's last line. */
static ml_status mux_audio(mlr_video *v, const char *out, ml_error *err) {
  char exe[1024];
  if (find_ffmpeg(exe, sizeof exe) != 0) return no_ffmpeg(err);
  char *argv[] = {
      exe,          "-hide_banner", "-loglevel", "error",     "-nostdin", "-y",   "-i",
      v->out.tmp,   "-i",           v->audio,    "-map",      "0:v",      "-map", "1:a",
      "-c:v",       "copy",         "-c:a",      "aac",       "-b:a",     "128k", "-movflags",
      "+faststart", "-f",           "mp4",       (char *)out, NULL};
  if (ftruncate(v->log, 0) != 0) { /* the log's tail is this run's */
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, v->log, 1);
  posix_spawn_file_actions_adddup2(&fa, v->log, 2);
  pid_t pid;
  int rc = posix_spawn(&pid, exe, &fa, NULL, argv, environ), status = 0;
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return ml_fail(err, ML_ERUNTIME, "cannot start %s: %s", exe, strerror(rc));
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return ML_OK;
  char why[512];
  log_tail(v->log, why, sizeof why);
  remove(out);
  return ml_fail(err, ML_ERUNTIME, "%s: adding the sound track failed: %s", v->path,
                 why[0] ? why : "ffmpeg failed");
}

static void release(mlr_video *v) {
  if (v->fd >= 0) close(v->fd);
  if (v->log >= 0) close(v->log);
  free(v);
}

ml_status mlr_video_close(mlr_video *v, ml_error *err) {
  ml_status st = ML_OK;
  close(v->fd); /* end of input: ffmpeg finishes the file */
  v->fd = -1;
  int status = 0;
  if (v->pid > 0) {
    while (waitpid(v->pid, &status, 0) < 0 && errno == EINTR) {
    }
  } else {
    status = 1 << 8; /* it stopped early (mlr_video_frame said so) */
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || v->frames == 0) {
    char why[512];
    log_tail(v->log, why, sizeof why);
    st = ml_fail(err, ML_ERUNTIME, "%s: %s", v->path,
                 v->frames == 0 ? "no frames to encode"
                 : why[0]       ? why
                                : "ffmpeg failed");
    ml_outfile_abort(&v->out);
  } else {
    /* with a sound track: muxed into a second temporary name that takes the first's place */
    char muxed[1200];
    snprintf(muxed, sizeof muxed, "%s.a.mp4", v->out.tmp);
    if (v->audio[0] && (st = mux_audio(v, muxed, err)) == ML_OK && rename(muxed, v->out.tmp) != 0)
      st = ml_fail(err, ML_ERUNTIME, "%s: cannot rename the muxed video: %s", v->path,
                   strerror(errno));
    if (st != ML_OK) {
      remove(muxed);
      ml_outfile_abort(&v->out);
    } else {
      st = ml_outfile_commit(&v->out, err);
    }
  }
  release(v);
  return st;
}

void mlr_video_abort(mlr_video *v) {
  if (!v) return;
  if (v->pid > 0) {
    kill(v->pid, SIGTERM);
    while (waitpid(v->pid, NULL, 0) < 0 && errno == EINTR) {
    }
  }
  ml_outfile_abort(&v->out);
  release(v);
}
