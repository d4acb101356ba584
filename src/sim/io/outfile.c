/* outfile.c: every file the program writes (see microlift.h, ml_outfile). What is at the
 * path decides how it is written:
 *   nothing, or a regular file   written as PATH.tmp.PID beside it and renamed over it when
 *                                whole, so the path only ever holds a whole file (a replaced
 *                                file keeps its permissions);
 *   a symbolic link              followed: its final target is replaced that way, in the
 *                                target's own folder, and the link stays a link;
 *   a device, FIFO or socket     written through (a reader of a FIFO gets the data, /dev/full
 *                                says it is full): there is nothing to rename over;
 *   a folder                     refused as bad input.
 * The temporary files of the open outputs are removed when SIGINT or SIGTERM would end the
 * process (not when a handler of the program's own takes the signal: it ends the run itself
 * and aborts or commits); one left by a process that died anyway (SIGKILL, a crash) is
 * removed by the next run that writes into its folder. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "inifile.h" /* mli_dirname */
#include "microlift/core/status.h"
#include "microlift/io/outfile.h"

/* ------------------------------------------------------------------ temporary files on signals */

enum { N_SLOTS = 64 };

static struct {
  volatile sig_atomic_t used;
  char name[sizeof((ml_outfile *)0)->tmp];
} g_slots[N_SLOTS];
static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static int g_handlers_installed;

/* Only async-signal-safe calls: unlink, signal, raise. Installed only where the signal would
 * otherwise end the process (SIG_DFL). */
static void on_signal(int sig) {
  for (int i = 0; i < N_SLOTS; i++)
    if (g_slots[i].used) unlink(g_slots[i].name);
  signal(sig, SIG_DFL);
  raise(sig);
}

static void install_handlers(void) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  for (int i = 0; i < 3; i++) {
    struct sigaction old;
    if (sigaction(sigs[i], NULL, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_signal;
    sigaction(sigs[i], &sa, NULL);
  }
}

/* The slot remembering name for the signal handler, or -1 if all are taken (the file is then
 * left to the next run's clean-up). */
static int remember(const char *name) {
  pthread_mutex_lock(&g_lock);
  if (!g_handlers_installed) {
    install_handlers();
    g_handlers_installed = 1;
  }
  int slot = -1;
  for (int i = 0; i < N_SLOTS && slot < 0; i++)
    if (!g_slots[i].used) {
      snprintf(g_slots[i].name, sizeof g_slots[i].name, "%s", name);
      g_slots[i].used = 1;
      slot = i;
    }
  pthread_mutex_unlock(&g_lock);
  return slot;
}

static void forget(int slot) {
  if (slot < 0) return;
  pthread_mutex_lock(&g_lock);
  g_slots[slot].used = 0;
  pthread_mutex_unlock(&g_lock);
}

/* ------------------------------------------------------------------ stale temporary files */

/* 1 if name is STEM.tmp.PID of a process that is gone (not this one) */
static int stale_name(const char *name) {
  const char *dot = strstr(name, ".tmp.");
  if (!dot || dot == name) return 0;
  while (strstr(dot + 1, ".tmp.")) dot = strstr(dot + 1, ".tmp.");
  const char *digits = dot + 5;
  if (!*digits || strspn(digits, "0123456789") != strlen(digits) || strlen(digits) > 9) return 0;
  long pid = strtol(digits, NULL, 10);
  if (pid <= 0 || pid == (long)getpid()) return 0;
  return kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

/* Remove the stale temporary files in folder dir: regular files of ours named STEM.tmp.PID
 * whose process is gone. Each folder once a run (a run writing 10000 frames scans once). */
static void remove_stale(const char *dir) {
  static char done[8][1024];
  static int n_done, next;
  pthread_mutex_lock(&g_lock);
  int seen = 0;
  for (int i = 0; i < n_done && !seen; i++) seen = strcmp(done[i], dir) == 0;
  if (!seen) {
    snprintf(done[next], sizeof done[0], "%s", dir);
    next = (next + 1) % 8;
    n_done += n_done < 8;
  }
  pthread_mutex_unlock(&g_lock);
  if (seen) return;
  DIR *d = opendir(dir);
  if (!d) return;
  for (struct dirent *e; (e = readdir(d));) {
    if (!stale_name(e->d_name)) continue;
    struct stat st;
    if (fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) &&
        st.st_uid == geteuid())
      unlinkat(dirfd(d), e->d_name, 0);
  }
  closedir(d);
}

/* ------------------------------------------------------------------ the path */

/* Follow path's symbolic links to the file they end at (which may not exist: *exists = 0).
 * 0, or -1 with errno. */
static int resolve(const char *path, char *out, size_t n, struct stat *st, int *exists) {
  if ((size_t)snprintf(out, n, "%s", path) >= n) return errno = ENAMETOOLONG, -1;
  for (int hops = 0; hops < 40; hops++) {
    if (lstat(out, st) != 0) {
      *exists = 0;
      return errno == ENOENT ? 0 : -1;
    }
    if (!S_ISLNK(st->st_mode)) {
      *exists = 1;
      return 0;
    }
    char link[1024], dir[1024], next[2100];
    ssize_t k = readlink(out, link, sizeof link - 1);
    if (k < 0) return -1;
    link[k] = '\0';
    mli_dirname(out, dir, sizeof dir);
    if (link[0] == '/')
      snprintf(next, sizeof next, "%s", link);
    else
      snprintf(next, sizeof next, "%s/%s", dir, link);
    if ((size_t)snprintf(out, n, "%s", next) >= n) return errno = ENAMETOOLONG, -1;
  }
  return errno = ELOOP, -1;
}

/* A Unix socket's listener, as a descriptor (open() cannot open a socket); -1 with errno */
static int connect_socket(const char *path) {
  struct sockaddr_un a;
  memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  if (strlen(path) >= sizeof a.sun_path) return errno = ENAMETOOLONG, -1;
  memcpy(a.sun_path, path, strlen(path) + 1);
  int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd >= 0 && connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
    int e = errno;
    close(fd);
    return errno = e, -1;
  }
  return fd;
}

/* Where o is to be written: o->target and o->kind; the existing file's permissions in *mode
 * (or -1). ML_OK, or ML_EINPUT with the message. */
static ml_status classify(ml_outfile *o, int *mode, ml_error *err) {
  struct stat st;
  int exists;
  if (resolve(o->path, o->target, sizeof o->target, &st, &exists) != 0)
    return ml_fail(err, ML_EINPUT, "%s: cannot write: %s", o->path, strerror(errno));
  *mode = -1;
  if (!exists || S_ISREG(st.st_mode)) {
    o->kind = ML_OUT_REPLACE;
    if (exists) *mode = (int)(st.st_mode & 07777);
    return ML_OK;
  }
  if (S_ISDIR(st.st_mode))
    return ml_fail(err, ML_EINPUT, "%s: is a folder (expected a file name)", o->path);
  o->kind = S_ISSOCK(st.st_mode) ? ML_OUT_SOCKET : ML_OUT_THROUGH;
  return ML_OK;
}

/* ------------------------------------------------------------------ open, commit, abort */

static void start(ml_outfile *o, const char *path) {
  memset(o, 0, sizeof *o);
  o->fd = -1;
  o->slot = -1;
  snprintf(o->path, sizeof o->path, "%s", path);
}

/* The temporary file beside the target (kind REPLACE), opened for writing: o->fd. */
static ml_status open_temporary(ml_outfile *o, int mode, ml_error *err) {
  char dir[1024];
  mli_dirname(o->target, dir, sizeof dir);
  remove_stale(dir);
  if ((size_t)snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld", o->target, (long)getpid()) >=
      sizeof o->tmp)
    return ml_fail(err, ML_EINPUT, "%s: cannot write: the name is too long", o->path);
  o->fd = open(o->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (o->fd < 0) {
    o->tmp[0] = '\0';
    return ml_fail(err, ML_EINPUT, "%s: cannot write: %s", o->path, strerror(errno));
  }
  o->slot = remember(o->tmp);
  if (mode >= 0) (void)fchmod(o->fd, (mode_t)mode); /* the replaced file's permissions */
  return ML_OK;
}

/* For a program that writes a file by name (kind THROUGH or SOCKET): a temporary file in
 * TMPDIR, copied through to the target by commit. */
static ml_status open_staging(ml_outfile *o, ml_error *err) {
  const char *dir = getenv("TMPDIR");
  snprintf(o->tmp, sizeof o->tmp, "%s/microlift-out-XXXXXX", dir && dir[0] ? dir : "/tmp");
  o->fd = mkstemp(o->tmp);
  if (o->fd < 0) {
    int e = errno;
    o->tmp[0] = '\0';
    return ml_fail(err, ML_ERUNTIME, "%s: no temporary file to stage it: %s", o->path, strerror(e));
  }
  o->slot = remember(o->tmp);
  return ML_OK;
}

static ml_status open_through(ml_outfile *o, ml_error *err) {
  o->fd = o->kind == ML_OUT_SOCKET ? connect_socket(o->target)
                                   : open(o->target, O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (o->fd < 0) return ml_fail(err, ML_EINPUT, "%s: cannot write: %s", o->path, strerror(errno));
  return ML_OK;
}

static ml_status open_kind(ml_outfile *o, const char *path, int named, ml_error *err) {
  start(o, path);
  if (strcmp(path, "-") == 0 && !named) {
    o->kind = ML_OUT_STDOUT;
    o->f = stdout;
    o->is_open = 1;
    return ML_OK;
  }
  int mode;
  ml_status st = classify(o, &mode, err);
  if (st == ML_OK)
    st = o->kind == ML_OUT_REPLACE ? open_temporary(o, mode, err)
         : named                   ? open_staging(o, err)
                                   : open_through(o, err);
  o->is_open = st == ML_OK;
  if (st == ML_OK && !named && !(o->f = fdopen(o->fd, "w"))) {
    st = ml_fail(err, ML_ERUNTIME, "%s: out of memory", o->path);
    ml_outfile_abort(o);
  } else if (st == ML_OK && !named) {
    o->fd = -1; /* the stream owns it */
  }
  return st;
}

ml_status ml_outfile_open(ml_outfile *o, const char *path, ml_error *err) {
  return open_kind(o, path, 0, err);
}

ml_status ml_outfile_open_named(ml_outfile *o, const char *path, ml_error *err) {
  ml_status st = open_kind(o, path, 1, err);
  if (st == ML_OK && o->fd >= 0) {
    close(o->fd); /* the other program opens o->tmp itself */
    o->fd = -1;
  }
  return st;
}

/* Copy the staged file o->tmp to the device, FIFO or socket; 0 or -1 with errno. */
static int copy_through(ml_outfile *o) {
  int in = open(o->tmp, O_RDONLY | O_CLOEXEC);
  if (in < 0) return -1;
  ml_error ignored;
  if (open_through(o, &ignored) != ML_OK) {
    int e = errno;
    close(in);
    return errno = e, -1;
  }
  char buf[65536];
  ssize_t n;
  int bad = 0;
  while (!bad && (n = read(in, buf, sizeof buf)) != 0) {
    if (n < 0) {
      bad = errno != EINTR;
      continue;
    }
    for (ssize_t done = 0, w; !bad && done<n; done += w> 0 ? w : 0)
      if ((w = write(o->fd, buf + done, (size_t)(n - done))) < 0 && errno != EINTR) bad = 1;
  }
  int e = errno;
  close(in);
  if (close(o->fd) != 0 && !bad) bad = 1, e = errno;
  o->fd = -1;
  return bad ? (errno = e, -1) : 0;
}

static void drop_temporary(ml_outfile *o) {
  if (o->tmp[0]) unlink(o->tmp);
  forget(o->slot);
  o->slot = -1;
  o->tmp[0] = '\0';
}

ml_status ml_outfile_commit(ml_outfile *o, ml_error *err) {
  if (!o->is_open) return ml_fail(err, ML_ERUNTIME, "%s: not open", o->path);
  o->is_open = 0;
  if (o->kind == ML_OUT_STDOUT)
    return fflush(stdout) == 0 ? ML_OK : ml_fail(err, ML_ERUNTIME, "standard output: write failed");
  int bad = 0, e = 0;
  if (o->f) {
    bad = ferror(o->f) != 0;
    e = errno;
    if (fclose(o->f) != 0 && !bad) bad = 1, e = errno;
    o->f = NULL;
  }
  if (o->fd >= 0) close(o->fd);
  o->fd = -1;
  if (bad) {
    drop_temporary(o);
    return ml_fail(err, ML_ERUNTIME, "%s: write failed: %s", o->path,
                   e ? strerror(e) : "disk full?");
  }
  if (o->kind == ML_OUT_REPLACE && rename(o->tmp, o->target) != 0) {
    e = errno;
    drop_temporary(o);
    return ml_fail(err, ML_ERUNTIME, "%s: cannot rename into place: %s", o->path, strerror(e));
  }
  if (o->kind == ML_OUT_REPLACE) {
    forget(o->slot);
    o->slot = -1;
    o->tmp[0] = '\0';
    return ML_OK;
  }
  int failed = o->tmp[0] && copy_through(o) != 0; /* a staged file for a device */
  e = errno;
  drop_temporary(o);
  return failed ? ml_fail(err, ML_ERUNTIME, "%s: write failed: %s", o->path, strerror(e)) : ML_OK;
}

void ml_outfile_abort(ml_outfile *o) {
  if (!o->is_open) return;
  o->is_open = 0;
  if (o->kind == ML_OUT_STDOUT) return;
  if (o->f) fclose(o->f);
  o->f = NULL;
  if (o->fd >= 0) close(o->fd);
  o->fd = -1;
  drop_temporary(o);
}

ml_status ml_outfile_check(const char *path, ml_error *err) {
  if (!path || strcmp(path, "-") == 0) return ML_OK;
  ml_outfile o;
  start(&o, path);
  int mode;
  ml_status st = classify(&o, &mode, err);
  if (st != ML_OK || o.kind != ML_OUT_REPLACE) return st; /* a FIFO is not opened: it waits */
  st = open_temporary(&o, mode, err);
  if (st == ML_OK) {
    o.is_open = 1;
    ml_outfile_abort(&o);
  }
  return st;
}
