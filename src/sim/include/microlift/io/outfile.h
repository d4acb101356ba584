/* microlift/io/outfile.h: output files written atomically (ml_outfile) (part of microlift.h). */
#ifndef MICROLIFT_IO_OUTFILE_H
#define MICROLIFT_IO_OUTFILE_H

#include "microlift/core/status.h"
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Every file the program writes goes through one writer: a regular file (or a new one) is
 * written under PATH.tmp.PID beside it and renamed over it when whole, so a failed or
 * interrupted run never leaves a half-written file; a symbolic link is followed and its
 * target replaced that way in its own folder; a device, FIFO or socket is written through; a
 * folder is bad input. "-" is standard output. SIGINT, SIGTERM and SIGHUP remove the
 * temporary files of the open outputs when they end the process; a later run removes the
 * ones of processes that died, in the folders it writes to. See outfile.c. */
typedef enum ml_out_kind {
  ML_OUT_REPLACE, /* temporary file, renamed into place */
  ML_OUT_THROUGH, /* a device or FIFO, written directly */
  ML_OUT_SOCKET,  /* a Unix socket, connected to and written directly */
  ML_OUT_STDOUT,
} ml_out_kind;
typedef struct ml_outfile {
  FILE *f; /* write here (NULL for ml_outfile_open_named) */
  ml_out_kind kind;
  char path[1024];       /* as given, for messages */
  char target[1024];     /* path with its symbolic links followed */
  char tmp[1100];        /* the temporary file, or "" when written through */
  int is_open, fd, slot; /* the library's own (a zeroed ml_outfile is not open) */
} ml_outfile;
/* Open path for writing into o->f. ML_OK; ML_EINPUT (a folder, a folder that does not exist
 * or cannot be written) or ML_ERUNTIME with the message. */
ml_status ml_outfile_open(ml_outfile *o, const char *path, ml_error *err);
/* For another program that writes by name (PLplot, ffmpeg): o->tmp names the file it is to
 * write (for a device or FIFO a staging file that commit copies through); o->f is NULL. */
ml_status ml_outfile_open_named(ml_outfile *o, const char *path, ml_error *err);
/* Close and put the file in place (rename, or copy through). ML_OK or ML_ERUNTIME (write or
 * rename failed; the temporary file is removed). */
ml_status ml_outfile_commit(ml_outfile *o, ml_error *err);
/* Close and remove the temporary file (what went through to a device stays sent). Nothing
 * for an ml_outfile not open (zeroed, failed to open, or committed). */
void ml_outfile_abort(ml_outfile *o);
/* Before a long run: could path be written? Refuses a folder or an unwritable folder (ML_EINPUT)
 * without touching a FIFO or device. "-" and NULL pass. */
ml_status ml_outfile_check(const char *path, ml_error *err);

#ifdef __cplusplus
}
#endif

#endif
