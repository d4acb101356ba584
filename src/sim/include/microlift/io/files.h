/* microlift/io/files.h: files named by a built-in name or a path (part of microlift.h). */
#ifndef MICROLIFT_IO_FILES_H
#define MICROLIFT_IO_FILES_H

#include "microlift/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The files a user names by a built-in name or by a path. A kind's built-ins are compiled in
 * from its folder of the tree with its ending: "calm-glide" is scenarios/calm-glide.ini. */
typedef enum ml_file_kind {
  ML_FILE_SCENARIO,   /* scenarios/NAME.ini */
  ML_FILE_AIRCRAFT,   /* assets/aircraft/NAME.ini */
  ML_FILE_AERO_TABLE, /* assets/aero/NAME.csv */
  ML_FILE_CONTROLS,   /* assets/ghosts/NAME.csv: control laws, flown or as ghosts */
  ML_FILE_STUDY,      /* studies/NAME.ini */
} ml_file_kind;
#define ML_FILE_PATH 512
/* A file's text: the program's copy or read from disk. */
typedef struct ml_file_text {
  const char *text;          /* NUL-terminated */
  char *owned;               /* what ml_file_text_free frees; NULL for a built-in */
  int builtin;               /* 1: the program's copy */
  char path[ML_FILE_PATH];   /* its place: on disk, or in the tree for a built-in */
  char source[ML_FILE_PATH]; /* for messages: "builtin:NAME" or the path given */
} ml_file_text;
/* 1 if name_or_path is a built-in's name (no '/', not the kind's ending), not a path. */
int ml_file_is_name(ml_file_kind kind, const char *name_or_path);
/* The text of name_or_path: a name is the built-in file of that name; a path is the file,
 * or where no file is there and the path is a built-in's place in the tree
 * ("assets/ghosts/x.csv", relative), the built-in copy. A relative path named by another
 * file (beside, NULL: none) is taken from that file's folder, and a built-in file names
 * built-in files only. ML_EINPUT with a message naming the file (and the kind's built-in
 * names where nothing is there); ML_ERUNTIME when memory ran out. f is always safe to free. */
ml_status ml_file_read(ml_file_text *f, ml_file_kind kind, const char *name_or_path,
                       const ml_file_text *beside, ml_error *err);
void ml_file_text_free(ml_file_text *f);

/* A shared library opened at run time (dlopen), so that the program runs without it: the one
 * the environment variable env names (where set and not empty; a test names a missing one),
 * else dflt. */
typedef struct ml_library {
  const char *env, *dflt;
  const char *needs;   /* "the audio vario needs PulseAudio's client library" */
  const char *package; /* the Debian package that has it: "libpulse0" */
  const char *api; /* what a library without the entry points is not: "PulseAudio's simple API" */
} ml_library;
/* Open lib and look up each entry point of syms (names, NULL-terminated) into *dst[i]; *name:
 * the file tried. The handle (dlclose it), or NULL after "NEEDS, which could not be loaded
 * (WHY); on Debian install the package PACKAGE" or "NAME: not API (entry points missing)", both
 * ML_ERUNTIME. */
void *ml_library_open(const ml_library *lib, const char *const *syms, void **const *dst,
                      const char **name, ml_error *err);

#ifdef __cplusplus
}
#endif

#endif
