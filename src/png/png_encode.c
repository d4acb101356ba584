/* png_encode.c: RGBA buffers to PNG (png_encode.h). */
#include "png_encode.h"

#include <png.h>
#include <stdlib.h>

typedef struct png_failure {
  char *msg;
  size_t len;
} png_failure;

static void on_png_error(png_structp png, png_const_charp msg) {
  png_failure *f = png_get_error_ptr(png);
  snprintf(f->msg, f->len, "%s", msg);
  png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg) {
  (void)png;
  (void)msg;
}

int mlpng_encode(FILE *fp, const unsigned char *rgba, int w, int h, int bottom_up, char *msg,
                 size_t msg_len) {
  png_failure f = {msg, msg_len};
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &f, on_png_error, on_png_warning);
  if (!png) {
    snprintf(msg, msg_len, "out of memory");
    return -1;
  }
  png_infop info = png_create_info_struct(png);
  png_bytep *rows = malloc(sizeof(png_bytep) * (size_t)h);
  if (!info || !rows) {
    png_destroy_write_struct(&png, info ? &info : NULL);
    free(rows);
    snprintf(msg, msg_len, "out of memory");
    return -1;
  }
  for (int y = 0; y < h; y++)
    rows[y] = (png_bytep)(rgba + (size_t)(bottom_up ? h - 1 - y : y) * (size_t)w * 4);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    free(rows);
    return -1;
  }
  png_init_io(png, fp);
  /* level 1 and the cheapest filter: the library default (level 6, adaptive filters) costs
   * three to four times as long for frames that are a little smaller. Of the cheap filters,
   * NONE beats SUB on our frames in time (13 vs 16 ms at 1280x720) and in size (337 vs
   * 356 KB): their large flat areas give deflate long matches either way */
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER); /* the buffer is RGBA; the file is RGB */
  png_write_image(png, rows);
  png_write_end(png, NULL);
  png_destroy_write_struct(&png, &info);
  free(rows);
  return 0;
}
