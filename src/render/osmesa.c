/* osmesa.c: the OSMesa context, loaded with dlopen so that the program runs without it. */
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include "render_gl.h"

#define MLR_OSMESA_DEFAULT "libOSMesa.so.8"

static void *sym(void *lib, const char *name) { return dlsym(lib, name); }

static ml_status load_gl(mlr_gl *gl, ml_error *err) {
  static const ml_library lib = {"ML_OSMESA_LIBRARY", MLR_OSMESA_DEFAULT,
                                 "off-screen rendering needs OSMesa", "libosmesa6",
                                 "a usable OSMesa library"};
  static const char *const syms[] = {"OSMesaCreateContextExt", "OSMesaMakeCurrent",
                                     "OSMesaDestroyContext",   "OSMesaPixelStore",
                                     "OSMesaGetProcAddress",   NULL};
  memset(gl, 0, sizeof *gl);
  void **const dst[] = {(void **)&gl->OSMesaCreateContextExt, (void **)&gl->OSMesaMakeCurrent,
                        (void **)&gl->OSMesaDestroyContext, (void **)&gl->OSMesaPixelStore,
                        (void **)&gl->OSMesaGetProcAddress};
  const char *name;
  if (!(gl->lib = ml_library_open(&lib, syms, dst, &name, err))) return ML_ERUNTIME;
    /* GL entry points through OSMesaGetProcAddress, as OSMesa documents; dlsym as fallback */
#define MLR_GL_LOAD(ret, fn, args)                                                                 \
  *(void **)&gl->fn = (void *)gl->OSMesaGetProcAddress(#fn);                                       \
  if (!gl->fn) *(void **)&gl->fn = sym(gl->lib, #fn);                                              \
  if (!gl->fn) {                                                                                   \
    dlclose(gl->lib);                                                                              \
    gl->lib = NULL;                                                                                \
    return ml_fail(err, ML_ERUNTIME, "%s: GL function %s missing", name, #fn);                     \
  }
  MLR_GL_FUNCTIONS(MLR_GL_LOAD)
#undef MLR_GL_LOAD
  return ML_OK;
}

mlr_context *mlr_context_new(int w, int h, ml_error *err) {
  if (w < 16 || h < 16 || w > 8192 || h > 8192) {
    ml_fail(err, ML_EINPUT, "frame size %dx%d: expected 16..8192 pixels each way", w, h);
    return NULL;
  }
  mlr_context *c = ml_zalloc(sizeof *c, err);
  if (!c) return NULL;
  if (load_gl(&c->gl, err) != ML_OK) {
    free(c);
    return NULL;
  }
  /* RGBA: an RGB OSMesa context renders black with the Mesa of Debian 12 */
  c->osmesa = c->gl.OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
  if (!c->osmesa) {
    ml_fail(err, ML_ERUNTIME, "OSMesaCreateContextExt failed (RGBA, 24-bit depth)");
    dlclose(c->gl.lib);
    free(c);
    return NULL;
  }
  c->w = w;
  c->h = h;
  return c;
}

const char *mlr_context_renderer(const mlr_context *c) { return c->renderer; }

void mlr_context_free(mlr_context *c) {
  if (!c) return;
  if (c->bound) {
    if (c->tex_font) c->gl.glDeleteTextures(1, &c->tex_font);
    if (c->tex_field) c->gl.glDeleteTextures(1, &c->tex_field);
  }
  c->gl.OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
  c->gl.OSMesaDestroyContext(c->osmesa);
  /* libOSMesa is left loaded: unloading Mesa's drivers is not safe while its threads live */
  free(c->ss);
  free(c->acc);
  free(c);
}
