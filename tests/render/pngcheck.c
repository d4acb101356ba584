/* pngcheck.c: decode PNG files fully with libpng (for the shell tests): prints
 * "WIDTHxHEIGHT HASH FILE" for each, exit 1 if any does not decode. */
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  int bad = 0;
  for (int i = 1; i < argc; i++) {
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    unsigned char *buf = NULL;
    int ok = png_image_begin_read_from_file(&img, argv[i]);
    if (ok) {
      img.format = PNG_FORMAT_RGB;
      buf = malloc(PNG_IMAGE_SIZE(img));
      ok = buf && png_image_finish_read(&img, NULL, buf, 0, NULL);
    }
    if (!ok) {
      fprintf(stderr, "pngcheck: %s: does not decode: %s\n", argv[i], img.message);
      bad = 1;
    } else {
      uint64_t h = 1469598103934665603ull;
      for (size_t k = 0; k < PNG_IMAGE_SIZE(img); k++) h = (h ^ buf[k]) * 1099511628211ull;
      printf("%ux%u %016llx %s\n", img.width, img.height, (unsigned long long)h, argv[i]);
    }
    free(buf);
    png_image_free(&img);
  }
  return bad;
}
