/* app_render.h: the frame-recording options the commands share (--frames, --fps, --size,
 * --camera, --video, --force-arrow, --aa), parsed into a recorder's options. */
#ifndef MICROLIFT_APP_RENDER_H
#define MICROLIFT_APP_RENDER_H

#include "mlaudio.h"
#include "mlrender.h"

#include "options.h"

/* The rows of those options, writing into the recorder options *ro. The defaults are those
 * of mlr_recorder_default_opts. After parsing, app_frames_check says whether --video can be
 * made (ffmpeg found). */
// clang-format off
#define APP_FRAMES_OPTS(ro)                                                                        \
  {.name = "--frames", .kind = APP_STR, .dst = &(ro)->dir, .meta = "DIR",                          \
   .help = "record PNG frames DIR/frame_000000.png ... and DIR/overview.png (DIR is made if "      \
           "missing; frames of an earlier sequence are removed)"},                                 \
  {.name = "--fps", .kind = APP_NUM, .dst = &(ro)->fps, .meta = "N", .lo = 0.1, .hi = 1000,        \
   .help = "frames per simulated second", .def = "30"},                                            \
  {.name = "--size", .kind = APP_FN, .dst = &(ro)->view, .meta = "WxH", .unit = "pixels",          \
   .help = "frame size, 16 to 8192 each", .def = "1280x720", .fn = app_opt_frame_size},            \
  {.name = "--camera", .kind = APP_FN, .dst = &(ro)->view.camera, .meta = "C",                     \
   .help = "chase (behind and above), cockpit (the pilot's eye), overview (fixed) or top (map)",   \
   .def = "chase", .fn = app_opt_camera},                                                          \
  {.name = "--video", .kind = APP_FN, .dst = &(ro)->video, .meta = "OUT.mp4",                      \
   .help = "also (or only) an H.264 video of the frames at --fps, made by ffmpeg (written as "     \
           ".OUT.mp4.tmp and renamed when finished)",                                              \
   .fn = app_opt_video},                                                                           \
  {.name = "--no-audio", .kind = APP_FLAG, .dst = &(ro)->no_audio, .flag = 1,                    \
   .help = "a --video without the audio vario's tone as its sound track"},                        \
  {.name = "--force-arrow", .kind = APP_FLAG, .dst = &(ro)->view.force_arrow, .flag = 1,          \
   .help = "draw the microlift force F_m as an arrow at the glider (not from the cockpit), a "     \
           "span long at a quarter of the weight"},                                                \
  {.name = "--aa", .kind = APP_INT, .dst = &(ro)->view.aa, .meta = "N", .lo = 1, .hi = 4,          \
   .help = "anti-aliasing: N x N samples a pixel, 1 (off) .. 4; the drawing costs about N^2 "      \
           "times as much",                                                                        \
   .def = "1"}
// clang-format on

/* APP_FN parsers of those rows (cmd_render.c, built with the renderer, not only with the
 * TUI): --size into an mlv_options, --camera into an mlv_camera_kind, --video (a name ending
 * in .mp4) into a const char *. */
int app_opt_frame_size(const char *cmd, const app_opt *o, const char *text);
int app_opt_camera(const char *cmd, const app_opt *o, const char *text);
int app_opt_video(const char *cmd, const app_opt *o, const char *text);
/* After parsing the rows into ro: 0, or 1 after "microlift CMD: ..." when ro->video is set
 * and ffmpeg cannot be run. */
int app_frames_check(const char *cmd, const mlr_recorder_opts *ro);

/* Open a recorder for o (o->dir set); prints "microlift CMD: ..." and returns NULL on failure
 * with *rc set to the exit status (2 bad folder, 1 no OSMesa). */
mlr_recorder *app_recorder_open(const char *cmd, const ml_model *m, const mlr_recorder_opts *o,
                                int *rc);

/* Frames of a terminal flight (fly, replay), as an observer of tui_flight: */
typedef struct app_frames {
  const char *cmd;
  mlr_recorder_opts opt; /* opt.dir: --frames DIR, or NULL */
  int always;            /* record every step (replay --frames), else while f->recording (R) */
  mlr_recorder *rec;     /* open while a flight is being recorded */
  char dir[1100];        /* the folder of the flight being recorded */
  char video[1100];      /* its video */
  char target[2210];     /* what R names: the folder and/or the video */
  long videos;           /* videos finished */
  char last_video[1100]; /* the last of them */
  int failed;            /* a recorder failed: message in err, no more frames */
  ml_error err;
  long frames;         /* frames written, all flights */
  char last_dir[1100]; /* the folder of the last sequence closed */
  /* the video's sound track: the flight's tone while it is recorded, into a hidden WAV
   * next to the video, muxed in and removed when the video closes */
  struct tui_tone *tone;
  mla_wav wav;
  int wav_open;
  int volume; /* the tone's volume (--volume) */
} app_frames;

/* Prepare fr for command cmd: fr->opt the recorder's defaults, to be filled by the rows
 * APP_FRAMES_OPTS(&fr->opt). */
void app_frames_init(app_frames *fr, const char *cmd);
struct tui_observer;
/* The observer that records fr's flights: the first to opt.dir, later ones (restart, new
 * scenario) to opt.dir-2, -3, ...; without --frames (fly), to microlift-SCENARIO-N-frames
 * (the first N not in use) when recording is switched on. */
struct tui_observer app_frames_observer(app_frames *fr);
/* Close the open sequence (writes overview.png); 0, or 1 after printing a failure. */
int app_frames_close(app_frames *fr);

/* Draw the trajectory CSV csv (and csv2 alongside when not NULL, labels "A,B" or NULL) of
 * model m as ro asks (frames, video); the field, plane and colour scale fitted to what was
 * flown. Returns the exit status (after a message). */
int app_render_flights(const char *cmd, const ml_model *m, const char *csv, const char *csv2,
                       const char *labels, mlr_recorder_opts ro);

#endif
