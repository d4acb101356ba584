/* png_encode.h: an RGBA buffer to a PNG file (libpng), for the renderer's frames and the plots'
 * figures: zlib level 1 and no row filter, the cheapest encoding that still compresses our
 * pictures well (large flat areas). */
#ifndef MICROLIFT_PNG_ENCODE_H
#define MICROLIFT_PNG_ENCODE_H

#include <stdio.h>

/* Encode w x h pixels of 4 bytes (R, G, B, A; the file keeps R, G, B), rows top first or
 * (bottom_up) bottom first, to the open file fp. Returns 0, or -1 with why in msg (msg_len
 * bytes). */
int mlpng_encode(FILE *fp, const unsigned char *rgba, int w, int h, int bottom_up, char *msg,
                 size_t msg_len);

#endif
