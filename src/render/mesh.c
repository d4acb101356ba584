/* mesh.c: a small Wavefront OBJ reader for the glider mesh (v, f, usemtl; the rest is
 * ignored). Faces with more than three corners are split as fans; normals are per face. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

/* The material names the mesh may use; the colours are the renderer's (body is replaced by
 * mlv_options.glider_rgb when drawn). */
static const struct {
  const char *name;
  float rgb[3];
} k_materials[] = {
    {"body", {0.95f, 0.95f, 0.93f}},
    {"trim", {0.85f, 0.12f, 0.10f}},
    {"canopy", {0.12f, 0.16f, 0.24f}},
    {"dark", {0.20f, 0.20f, 0.20f}},
};
enum { N_MATERIALS = (int)(sizeof k_materials / sizeof k_materials[0]) };

static int material_index(const char *name) {
  for (int i = 0; i < N_MATERIALS; i++)
    if (strcmp(k_materials[i].name, name) == 0) return i;
  return -1;
}

void mlv_mesh_free(mlv_mesh *mesh) {
  free(mesh->pos);
  free(mesh->normal);
  free(mesh->rgb);
  free(mesh->is_body);
  memset(mesh, 0, sizeof *mesh);
}

static int grow(void **p, int *cap, int need, size_t elem) {
  if (need <= *cap) return 0;
  int nc = *cap ? *cap * 2 : 256;
  while (nc < need) nc *= 2;
  void *q = realloc(*p, (size_t)nc * elem);
  if (!q) return -1;
  *p = q;
  *cap = nc;
  return 0;
}

/* The face idx[0 .. n-1] (vertex numbers into v) as a fan of triangles of material mat,
 * with their normals; a degenerate triangle is dropped. 0, or -1 out of memory. */
static int add_fan(mlv_mesh *mesh, int *cap_t, float (*v)[3], const int *idx, int n, int mat) {
  for (int k = 1; k + 1 < n; k++) {
    int t = mesh->n_tri;
    int c = *cap_t;
    if (grow((void **)&mesh->pos, &c, t + 1, sizeof *mesh->pos)) return -1;
    c = *cap_t;
    if (grow((void **)&mesh->normal, &c, t + 1, sizeof *mesh->normal)) return -1;
    c = *cap_t;
    if (grow((void **)&mesh->rgb, &c, t + 1, sizeof *mesh->rgb)) return -1;
    c = *cap_t;
    if (grow((void **)&mesh->is_body, &c, t + 1, 1)) return -1;
    *cap_t = c;
    const int corner[3] = {idx[0], idx[k], idx[k + 1]};
    for (int j = 0; j < 3; j++) memcpy(mesh->pos[t][j], v[corner[j]], sizeof v[0]);
    float a[3], b[3], nrm[3];
    for (int j = 0; j < 3; j++) {
      a[j] = mesh->pos[t][1][j] - mesh->pos[t][0][j];
      b[j] = mesh->pos[t][2][j] - mesh->pos[t][0][j];
    }
    nrm[0] = a[1] * b[2] - a[2] * b[1];
    nrm[1] = a[2] * b[0] - a[0] * b[2];
    nrm[2] = a[0] * b[1] - a[1] * b[0];
    float l = sqrtf(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (l <= 0) continue; /* degenerate: drop */
    for (int j = 0; j < 3; j++) {
      mesh->normal[t][j] = nrm[j] / l;
      mesh->rgb[t][j] = k_materials[mat].rgb[j];
    }
    mesh->is_body[t] = mat == 0;
    mesh->n_tri = t + 1;
  }
  return 0;
}

/* The box around every triangle. */
static void mesh_bbox(mlv_mesh *mesh) {
  for (int j = 0; j < 3; j++) {
    mesh->bbox_min[j] = INFINITY;
    mesh->bbox_max[j] = -INFINITY;
  }
  for (int t = 0; t < mesh->n_tri; t++)
    for (int c = 0; c < 3; c++)
      for (int j = 0; j < 3; j++) {
        mesh->bbox_min[j] = fminf(mesh->bbox_min[j], mesh->pos[t][c][j]);
        mesh->bbox_max[j] = fmaxf(mesh->bbox_max[j], mesh->pos[t][c][j]);
      }
}

ml_status mlv_mesh_parse(mlv_mesh *mesh, const char *text, const char *source, ml_error *err) {
  memset(mesh, 0, sizeof *mesh);
  float(*v)[3] = NULL;
  int nv = 0, cap_v = 0, cap_t = 0, line = 0, mat = 0;
  ml_status st = ML_OK;
  const char *p = text;
  while (*p && st == ML_OK) {
    line++;
    char buf[512];
    if (ml_text_line(&p, buf, sizeof buf) >= sizeof buf) {
      st = ml_fail(err, ML_EINPUT, "%s:%d: line longer than %zu characters", source, line,
                   sizeof buf - 1);
      break;
    }
    char *s = buf;
    while (isspace((unsigned char)*s)) s++;
    if (s[0] == 'v' && s[1] == ' ') {
      float x, y, z;
      if (sscanf(s + 2, "%f %f %f", &x, &y, &z) != 3 || !isfinite(x) || !isfinite(y) ||
          !isfinite(z)) {
        st = ml_fail(err, ML_EINPUT, "%s:%d: v: expected three numbers", source, line);
        break;
      }
      if (grow((void **)&v, &cap_v, nv + 1, sizeof *v)) goto oom;
      v[nv][0] = x, v[nv][1] = y, v[nv][2] = z;
      nv++;
    } else if (s[0] == 'f' && s[1] == ' ') {
      int idx[64], n = 0;
      char *q = s + 2;
      while (*q) {
        while (isspace((unsigned char)*q)) q++;
        if (!*q) break;
        errno = 0;
        char *e;
        long k = strtol(q, &e, 10);
        if (e == q || errno) {
          st = ml_fail(err, ML_EINPUT, "%s:%d: f: expected vertex numbers", source, line);
          break;
        }
        if (k < 0) k = nv + 1 + k; /* relative index */
        if (k < 1 || k > nv || n >= 64) {
          st = ml_fail(err, ML_EINPUT, "%s:%d: f: vertex %ld: expected 1..%d (at most 64 a face)",
                       source, line, k, nv);
          break;
        }
        idx[n++] = (int)k - 1;
        while (*e && !isspace((unsigned char)*e)) e++; /* skip /vt/vn */
        q = e;
      }
      if (st != ML_OK) break;
      if (n < 3) {
        st = ml_fail(err, ML_EINPUT, "%s:%d: f: expected at least 3 vertices", source, line);
        break;
      }
      if (add_fan(mesh, &cap_t, v, idx, n, mat)) goto oom;
    } else if (strncmp(s, "usemtl", 6) == 0 && isspace((unsigned char)s[6])) {
      char name[64] = "";
      sscanf(s + 6, "%63s", name);
      mat = material_index(name);
      if (mat < 0) {
        st = ml_fail(err, ML_EINPUT, "%s:%d: usemtl %s: expected body, trim, canopy or dark",
                     source, line, name);
        break;
      }
    }
    /* comments, groups, normals, texture coordinates: ignored */
  }
  if (st == ML_OK && mesh->n_tri == 0) st = ml_fail(err, ML_EINPUT, "%s: no faces", source);
  free(v);
  if (st != ML_OK) {
    mlv_mesh_free(mesh);
    return st;
  }
  mesh_bbox(mesh);
  return ML_OK;
oom:
  free(v);
  mlv_mesh_free(mesh);
  return ml_fail(err, ML_ERUNTIME, "%s: out of memory", source);
}

ml_status mlv_mesh_default(mlv_mesh *mesh, ml_error *err) {
  return mlv_mesh_parse(mesh, mlv_builtin_mesh_obj, "builtin:assets/mesh/ash26e.obj", err);
}
