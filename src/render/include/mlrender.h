/* mlrender.h: the off-screen renderer of microlift (README, "Recording videos").
 *
 * Three layers, after MuJoCo's mjv_/mjr_ split:
 *   mlv_  the abstract scene: built from the model, a flight state and the track so far by
 *         plain C that knows no GL (vertex batches, a camera, texture images). Testable
 *         without a context: mlv_project() tells where a world point lands on the frame.
 *   mlr_  the GL side: an OSMesa context that draws a scene into an RGBA buffer, a PNG writer
 *         thread, and the recorder the front ends use (sample frames on simulated time,
 *         write DIR/frame_000000.png ... and DIR/overview.png).
 * The renderer reads the flight state and never changes it.
 *
 * OSMesa is loaded at run time (dlopen), so the program runs without it; asking for frames
 * then fails with a message that says what to install.
 */
#ifndef MLRENDER_H
#define MLRENDER_H

#include "microlift.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ glider mesh */

/* A triangle mesh in body axes (x forward, y right wing, z down, metres, origin at the c.g.),
 * one flat normal and one colour per triangle. */
typedef struct mlv_mesh {
  int n_tri;
  float (*pos)[3][3];     /* (n_tri x 3 vertices x 3) */
  float (*normal)[3];     /* (n_tri x 3), unit, outward */
  float (*rgb)[3];        /* (n_tri x 3), from the material (usemtl) of the face */
  unsigned char *is_body; /* (n_tri): material body (drawn in mlv_options.glider_rgb) */
  float bbox_min[3], bbox_max[3];
} mlv_mesh;

/* Parse a Wavefront OBJ (v, f with any number of corners, usemtl body|trim|canopy|dark);
 * source names the text in messages ("file:line: ..."). */
ml_status mlv_mesh_parse(mlv_mesh *mesh, const char *text, const char *source, ml_error *err);
/* The built-in sailplane (assets/mesh/ash26e.obj, compiled in). */
ml_status mlv_mesh_default(mlv_mesh *mesh, ml_error *err);
void mlv_mesh_free(mlv_mesh *mesh);

/* ------------------------------------------------------------------ track so far */

/* What a picture of a flight needs at one time: the renderer's whole input. The live flight
 * fills it from its state and derived values (mlv_pose_of); `render` from a trajectory CSV's
 * columns. Nothing in the renderer reads a state or redoes the model's physics. */
typedef struct mlv_pose {
  double t;       /* simulated time, s */
  double r[3];    /* position, NED, m */
  double L[3][3]; /* attitude: Earth-to-body rotation */
  double psi;     /* heading, rad (continuous) */
  double V;       /* airspeed, m/s */
  double h;       /* altitude, m */
  double ht;      /* energy height, m */
  double CLm;     /* signed microlift coefficient */
  double F_m[3];  /* microlift force, body axes, N */
  double Fm_N;    /* |F_m|, N */
  double updraft; /* updraft at the c.g., m/s, positive up */
  double nz;      /* load factor, g */
  double v_r[3];  /* air-relative velocity, body axes, m/s (the yaw string streams along it) */
} mlv_pose;

/* The pose of a flight's state s with its derived values d. */
void mlv_pose_of(mlv_pose *p, const ml_state *s, const ml_derived *d);

typedef struct mlv_track_point {
  double t;       /* s */
  double r[3];    /* c.g., NED, m */
  double wing[3]; /* body y axis (right wing) in Earth axes */
  double CLm;     /* signed microlift coefficient */
} mlv_track_point;

typedef struct mlv_track {
  int n, cap;
  mlv_track_point *p;
  double min_dt; /* a point is kept when at least this much time passed (s) */
} mlv_track;

/* Append the pose (if min_dt has passed since the last point); returns 0 or -1 (memory). */
int mlv_track_add(mlv_track *tr, const mlv_pose *pose);
void mlv_track_free(mlv_track *tr);

/* ------------------------------------------------------------------ the abstract scene */

typedef enum mlv_camera_kind {
  MLV_CAMERA_CHASE,
  MLV_CAMERA_OVERVIEW,
  MLV_CAMERA_TOP,
  MLV_CAMERA_COCKPIT /* the pilot's eye, looking along the fuselage; the glider's nose only */
} mlv_camera_kind;
/* "chase", "overview", "top" or "cockpit"; returns -1 for anything else. */
int mlv_camera_parse(const char *name);
const char *mlv_camera_name(mlv_camera_kind k);

typedef struct mlv_options {
  int width, height; /* frame size, pixels */
  mlv_camera_kind camera;
  double clm_range;    /* C_Lm colour scale +-range; 0: grows with the flight */
  double plane_h_m;    /* altitude of the reference plane (grid, gust colour, shadow);
                          NAN: below the expected flight */
  double region[4];    /* x_min, x_max, y_min, y_max of the coloured field, m (NED);
                          all 0: around the expected flight */
  double view_box[4];  /* x_min, x_max, y_min, y_max the overview and top cameras frame
                          (the track so far widens it); all 0: around the expected flight */
  float glider_rgb[3]; /* body colour of the glider */
  int overlay;         /* draw the text overlay and the legend */
  int coarse;          /* a frame of very few pixels (the terminal's view): no grid lines
                          or gradient arrows, which would only be noise there */
  int fit_track;       /* overview and top cameras frame the track, not the field */
  char title[64];      /* scenario name in the overlay ("" = the model's name) */
  char labels[2][32];  /* names of the two flights of a comparison (legend, readout) */
  int aa;              /* anti-aliasing: drawn at aa x aa samples a pixel and averaged
                          (1 = off, up to 4) */
  int force_arrow;     /* an arrow of the microlift force F_m at the glider (not from the
                          cockpit): a span long at a quarter of the weight */
} mlv_options;

mlv_options mlv_default_options(void);

typedef enum mlv_prim { MLV_TRIANGLES, MLV_LINES } mlv_prim;
typedef enum mlv_texture { MLV_TEX_NONE, MLV_TEX_FONT, MLV_TEX_FIELD } mlv_texture;

/* How a run of vertices is drawn. overlay: positions are pixels (x right, y down, origin at
 * the top left); otherwise NED metres seen through the camera. */
typedef struct mlv_batch {
  mlv_prim prim;
  int first, count; /* vertices */
  int lit;          /* shaded by the sun (uses the normals) */
  int blend;        /* translucent: alpha blending, no depth writes */
  int depth_test;
  int fog;
  int overlay;
  mlv_texture texture;
  float line_width; /* pixels */
} mlv_batch;

/* The largest coordinate the scene draws, m: a vertex, the camera and the framed box are
 * clamped to +-this (non-finite ones to 0), so a frame of any input is drawn. */
#define MLV_MAX_COORD_M 1e6

typedef struct mlv_vertex {
  float p[3];
  float n[3];
  float c[4]; /* RGBA 0..1 */
  float uv[2];
} mlv_vertex;

typedef struct mlv_image {
  int w, h;
  int channels;          /* 1 (alpha) or 4 (RGBA) */
  unsigned char *pixels; /* row 0 first */
  unsigned generation;   /* changes when the pixels change (the GL side re-uploads) */
} mlv_image;

typedef struct mlv_scene {
  mlv_options opt;
  /* camera: column-major 4x4 (OpenGL convention) */
  double view[16], proj[16];
  double eye[3]; /* NED */
  double znear, zfar;
  /* lighting and fog */
  float sun_dir[3]; /* towards the sun, NED */
  float ambient, diffuse;
  float fog_rgb[3];
  float fog_start, fog_end; /* m from the eye */
  float clear_rgb[3];
  /* geometry */
  int n_vert, cap_vert;
  mlv_vertex *vert;
  int n_batch, cap_batch;
  mlv_batch *batch;
  /* textures */
  mlv_image font;    /* glyph atlas, alpha */
  mlv_image field;   /* updraft colour over region[], RGBA; row 0 at x_min */
  double field_umax; /* |updraft| for full colour, m/s */
  /* what the builder knows of the flight */
  double plane_h;       /* reference plane altitude, m */
  double clm_range;     /* colour scale in use */
  double glider_scale;  /* the glider and ribbon drawn this many times true size */
  double view_box[4];   /* what the fixed cameras frame when opt.view_box is unset */
  double detail_box[4]; /* where columns and arrows are drawn (set by the camera) */
  double region[4];     /* field extent in use (x_min, x_max, y_min, y_max), m */
  int coarse_n;         /* cells of the coarse grid each way (about 10 m) */
  float *coarse;        /* (coarse_n x coarse_n x 3): U, dU/dx, dU/dy at cell centres */
  double coarse_gmax;   /* largest |grad U| there, 1/s */
  mlv_mesh mesh;
  const ml_model *model;
  /* the second flight of a comparison (mlv_scene_build_pair), NULL when there is none */
  const mlv_pose *cur; /* the first flight's pose of the build */
  const mlv_pose *cmp;
  const mlv_track *cmp_tr;
  int build_failed; /* the last build ran out of memory */
  mlv_batch scratch_batch;
} mlv_scene;

/* A scene for a model: loads the mesh, evaluates the wind fields once into the field image.
 * The model must outlive the scene. */
mlv_scene *mlv_scene_new(const ml_model *m, const mlv_options *opt, ml_error *err);
void mlv_scene_free(mlv_scene *sc);
/* Rebuild the geometry for the pose and the track so far. Allocates only when the track
 * outgrows what earlier frames needed; returns 0 or -1 (memory). */
int mlv_scene_build(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr);
/* The same with a second flight drawn alongside (pose2 NULL: none): its ribbon in the second
 * colour family, its glider pale yellow, both in the legend (opt.labels); the cameras frame
 * both. The poses and tracks must live until the scene is rendered. */
int mlv_scene_build_pair(mlv_scene *sc, const mlv_pose *pose, const mlv_track *tr,
                         const mlv_pose *pose2, const mlv_track *tr2);
/* Where a NED point lands on the frame (pixels, x right, y down from the top left); returns 1
 * if it is in front of the camera, else 0. Uses the camera of the last build. */
int mlv_project(const mlv_scene *sc, const double r_ned[3], double px[2]);
/* Colour of the ribbon for a C_Lm value on a +-range scale, and of the ground for an
 * updraft (m/s) on a +-umax scale (RGB 0..1). */
void mlv_clm_color(double clm, double range, float rgb[3]);
/* family 0: the one flight's (blue, white, magenta); 1: a second flight's (green, yellow, red) */
void mlv_clm_color_family(int family, double clm, double range, float rgb[3]);
void mlv_updraft_color(double updraft, double umax, float rgb[3]);

/* ------------------------------------------------------------------ GL (OSMesa) */

typedef struct mlr_context mlr_context;

/* Load OSMesa (libOSMesa.so.8, or the name in the environment variable ML_OSMESA_LIBRARY)
 * and create an RGBA context with a depth buffer for frames of w x h. NULL and a message
 * naming what is missing if OSMesa cannot be loaded. */
mlr_context *mlr_context_new(int w, int h, ml_error *err);
void mlr_context_free(mlr_context *ctx);
/* Draw the scene into rgba (w x h x 4 bytes, bottom row first, as OpenGL leaves it). After
 * the call the buffer is the image. Returns ML_OK or fills err. */
ml_status mlr_render(mlr_context *ctx, const mlv_scene *sc, unsigned char *rgba, ml_error *err);
/* The GL renderer's name (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"). */
const char *mlr_context_renderer(const mlr_context *ctx);

/* ------------------------------------------------------------------ PNG */

/* Write an RGBA image (bottom row first if bottom_up) as an RGB PNG, zlib level 1, no
 * filter, to path (through a temporary name in the same folder and a rename). */
ml_status mlr_png_write(const char *path, const unsigned char *rgba, int w, int h, int bottom_up,
                        ml_error *err);

/* Writer threads (two encoders) with a small pool of frame buffers: the caller takes a buffer,
 * renders into it, submits it with a file name; a thread encodes and writes it while the next
 * frame is drawn. Frames may complete out of order; each is whole when it appears. */
typedef struct mlr_writer mlr_writer;
mlr_writer *mlr_writer_new(const char *dir, int w, int h, int n_buffers, ml_error *err);
/* A free buffer (waits for the thread); NULL once writing has failed (see finish). */
unsigned char *mlr_writer_acquire(mlr_writer *wr);
/* Queue buf (from acquire) to be written as DIR/name; name "" gives the buffer back unwritten. */
void mlr_writer_submit(mlr_writer *wr, unsigned char *buf, const char *name);
/* ML_OK, or ML_ERUNTIME and the first write error (the thread keeps running). */
ml_status mlr_writer_error(mlr_writer *wr, ml_error *err);
/* Write what is queued, stop the thread; ML_OK or the first write error. Frees wr. */
ml_status mlr_writer_finish(mlr_writer *wr, ml_error *err);
/* Stop without writing what is queued; no temporary file is left. Frees wr. */
void mlr_writer_abort(mlr_writer *wr);

/* ------------------------------------------------------------------ video (ffmpeg) */

/* An MP4 (H.264, yuv420p) made by piping raw frames to ffmpeg, found at run time (PATH, or
 * the path in the environment variable ML_FFMPEG). Written to a temporary name in the
 * same folder (NAME.tmp.PID, as ml_outfile names it) and renamed when ffmpeg has finished. */
typedef struct mlr_video mlr_video;
/* NULL and a message if ffmpeg is missing (ML_ERUNTIME: "--video needs ffmpeg ...") or the
 * folder cannot take the file (ML_EINPUT). */
mlr_video *mlr_video_open(const char *path, int w, int h, double fps, ml_error *err);
/* ML_OK if ffmpeg can be found, else the message mlr_video_open would give. */
ml_status mlr_video_check(ml_error *err);
/* Append a frame: rgba is w x h x 4, bottom row first (as mlr_render leaves it). */
ml_status mlr_video_frame(mlr_video *v, const unsigned char *rgba, ml_error *err);
long mlr_video_frames(const mlr_video *v);
/* A WAV file to carry as the video's sound track (AAC), muxed in when it is closed; NULL or ""
 * for none. The file must be whole by then; it is read, not removed. */
void mlr_video_set_audio(mlr_video *v, const char *wav_path);
/* Let ffmpeg finish, then rename the file to its name; ML_OK or why not (then no file). */
ml_status mlr_video_close(mlr_video *v, ml_error *err);
/* Stop ffmpeg; no file is left. */
void mlr_video_abort(mlr_video *v);

/* ------------------------------------------------------------------ the recorder */

typedef struct mlr_recorder_opts {
  const char *dir;   /* output folder (created if missing; parent must exist), or NULL */
  const char *video; /* an MP4 of the same frames (ffmpeg), or NULL; dir, video or both */
  double fps;        /* frames per simulated second (default 30) */
  mlv_options view;  /* size, camera, ... (mlv_default_options) */
  int overview;      /* write DIR/overview.png at close (default 1) */
  int no_audio;      /* --no-audio: a video without the audio vario's sound track */
  int audio_source;  /* render: the tone's source (an mla_source) */
  int audio_volume;  /* render: its volume */
} mlr_recorder_opts;

mlr_recorder_opts mlr_recorder_default_opts(void);

typedef struct mlr_recorder mlr_recorder;

/* Open DIR for a new sequence: removes frame_*.png and overview.png left by an earlier
 * sequence there; and/or start the video. ML_EINPUT if DIR cannot be made or written,
 * ML_ERUNTIME without OSMesa (or without ffmpeg for a video). */
mlr_recorder *mlr_recorder_open(const ml_model *m, const mlr_recorder_opts *opt, ml_error *err);
/* Call after every simulation step (and once with the initial pose): keeps the track and
 * renders a frame whenever simulated time reaches the next frame time. */
ml_status mlr_recorder_step(mlr_recorder *rec, const mlv_pose *pose, ml_error *err);
/* The same for a comparison: the second flight's pose drawn alongside. */
ml_status mlr_recorder_step_pair(mlr_recorder *rec, const mlv_pose *pose, const mlv_pose *pose2,
                                 ml_error *err);
/* Follow a step without recording it (recording paused): the track goes on, no frame is
 * drawn; the next mlr_recorder_step draws a frame at once and numbering goes on. */
ml_status mlr_recorder_skip(mlr_recorder *rec, const mlv_pose *pose, ml_error *err);
/* Frames written so far (queued frames included). */
long mlr_recorder_frames(const mlr_recorder *rec);
/* The video's sound track (a whole WAV file, see mlr_video_set_audio); before closing. */
void mlr_recorder_set_audio(mlr_recorder *rec, const char *wav_path);
/* Write the queued frames and DIR/overview.png (the whole flight over the field), finish the
 * video; frees. */
ml_status mlr_recorder_close(mlr_recorder *rec, ml_error *err);
/* Stop now: whole frames written so far stay, nothing partial is left; frees. */
void mlr_recorder_abort(mlr_recorder *rec);

#ifdef __cplusplus
}
#endif
#endif
