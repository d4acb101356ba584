/* test_uvlm.c: the unsteady vortex-lattice solver (src/sim/include/microlift/core/uvlm.h) against
 * closed forms, symmetry, indicial functions and its own convergence, and the Fig. 2 experiment. */
#include <gsl/gsl_linalg.h>

#include "microlift.h"
#include "test.h"

static ml_uvlm_def wing(double AR, double taper, int nc, int ns) {
  ml_uvlm_def d;
  ml_uvlm_def_defaults(&d);
  d.span_m = AR; /* mean chord 1 m */
  d.root_chord_m = 2.0 / (1.0 + taper);
  d.tip_chord_m = taper * d.root_chord_m;
  d.nc = nc;
  d.ns = ns;
  return d;
}

static void uniform_wash(const void *ud, double t, int n, const double (*x)[3], double *w) {
  (void)t;
  (void)x;
  for (int k = 0; k < n; k++) w[k] = *(const double *)ud;
}

static double helmbold(double AR) { return 2.0 * M_PI * AR / (2.0 + sqrt(AR * AR + 4.0)); }

/* Prandtl's lifting-line equation for a trapezoidal wing (section slope 2 pi), solved by
 * collocation on N Fourier terms with GSL: an independent computation of the lift slope that
 * becomes exact as the aspect ratio grows. */
static double lifting_line_slope(double AR, double taper, int N) {
  gsl_matrix *A = gsl_matrix_alloc((size_t)N, (size_t)N);
  gsl_vector *b = gsl_vector_alloc((size_t)N), *x = gsl_vector_alloc((size_t)N);
  gsl_permutation *p = gsl_permutation_alloc((size_t)N);
  double cm = 2.0 / AR, cr = 2.0 * cm / (1.0 + taper); /* span 2 */
  for (int i = 0; i < N; i++) {
    double th = M_PI * (i + 1) / (N + 1), y = -cos(th);
    double c = cr - (cr - taper * cr) * fabs(y), mu = 2.0 * M_PI * c / 8.0;
    for (int k = 0; k < N; k++)
      gsl_matrix_set(A, (size_t)i, (size_t)k, sin((k + 1) * th) * (mu * (k + 1) + sin(th)));
    gsl_vector_set(b, (size_t)i, mu * sin(th));
  }
  int sg;
  gsl_linalg_LU_decomp(A, p, &sg);
  gsl_linalg_LU_solve(A, p, b, x);
  double cla = M_PI * AR * gsl_vector_get(x, 0);
  gsl_matrix_free(A);
  gsl_vector_free(b);
  gsl_vector_free(x);
  gsl_permutation_free(p);
  return cla;
}

/* A lattice of d at alpha_deg with room for max_steps steps of wake (both set in d), and
 * (if still is not NULL) its steady loads in still air; NULL after a message if d is
 * refused. */
static ml_uvlm *lattice(ml_uvlm_def *d, double alpha_deg, int max_steps, ml_uvlm_loads *still) {
  d->alpha_rad = alpha_deg * M_PI / 180.0;
  d->max_steps = max_steps;
  ml_uvlm *u = NULL;
  ml_error err;
  if (ml_uvlm_create(d, &u, &err) != ML_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return NULL;
  }
  if (still) ml_uvlm_steady(u, 0.0, NULL, NULL, still);
  return u;
}

/* Start u impulsively (not from the steady solution) in wash and advance it `steps` steps,
 * leaving the last loads in *l; cl_hist (if not NULL) gets C_L after the start and after each
 * step (steps + 1 values). 0, or -1 after a message. */
static int fly(ml_uvlm *u, ml_uvlm_wash_fn wash, const void *ud, int steps, ml_uvlm_loads *l,
               double *cl_hist) {
  ml_error err;
  if (ml_uvlm_start(u, 0, wash, ud, l, &err) != ML_OK) {
    fprintf(stderr, "start: %s\n", err.msg);
    return -1;
  }
  for (int k = 0; k <= steps; k++) {
    if (k > 0 && ml_uvlm_advance(u, wash, ud, l, &err) != ML_OK) {
      fprintf(stderr, "step %d: %s\n", k, err.msg);
      return -1;
    }
    if (cl_hist) cl_hist[k] = l->CL;
  }
  return 0;
}

/* The Fig. 2 experiment's defaults over `chords` chords flown on an nc x ns lattice. */
static ml_uvlm_fig2_spec fig2_spec(double chords, int nc, int ns) {
  ml_uvlm_fig2_spec s;
  ml_uvlm_fig2_defaults(&s);
  s.chords = chords;
  s.nc = nc;
  s.ns = ns;
  return s;
}

/* ml_uvlm_fig2_run; 0, or -1 after a message. */
static int fig2_run(const ml_uvlm_fig2_spec *s, ml_uvlm_fig2 *r) {
  ml_error err;
  if (ml_uvlm_fig2_run(s, r, &err) != ML_OK) {
    fprintf(stderr, "fig2: %s\n", err.msg);
    return -1;
  }
  return 0;
}

static double slope(ml_uvlm_def d) {
  double cla = NAN;
  ml_error err;
  if (ml_uvlm_lift_slope(&d, &cla, &err) != ML_OK) fprintf(stderr, "%s\n", err.msg);
  return cla;
}

/* Helmbold's formula is the lifting-surface lift slope of an elliptic wing: for the paper's
 * near-elliptically loaded tapered wing it holds within 2 %. A miss means a wrong influence
 * coefficient, a wrong sign of the wake or a wrong lift integral. The rectangular wings of the
 * issue do not meet Helmbold within 2 % and should not: a rectangular planform loads its tips
 * more than an elliptic one. The converged solver gives 4.2125 at AR 6 (-7.0 %) and 5.6263 at
 * AR 27.6 (-3.7 %); Prandtl's lifting line, exact as AR grows, gives 5.708 at AR 27.6, itself
 * 2.3 % below Helmbold. So the rectangular wings are checked against the lifting line at high
 * aspect ratio (within 2 %), and the solver's slopes must sit in the order the planforms
 * dictate (rectangular below tapered below Helmbold). */
TEST(lift_slope_helmbold) {
  double tapered = slope(wing(27.59, 0.54, 12, 24));
  fprintf(stderr, "AR 27.59 taper 0.54: C_L_alpha %.4f, Helmbold %.4f (%+.2f %%)\n", tapered,
          helmbold(27.59), 100.0 * (tapered / helmbold(27.59) - 1.0));
  ENSURE(fabs(tapered / helmbold(27.59) - 1.0) < 0.02);
  double t6 = slope(wing(6.0, 0.4, 12, 24));
  for (int k = 0; k < 2; k++) {
    double AR = k ? 27.6 : 6.0;
    double rect = slope(wing(AR, 1.0, 8, 24)), ll = lifting_line_slope(AR, 1.0, 200);
    fprintf(stderr,
            "rectangular AR %g: C_L_alpha %.4f, Helmbold %.4f (%+.2f %%), lifting line "
            "%.4f (%+.2f %%)\n",
            AR, rect, helmbold(AR), 100.0 * (rect / helmbold(AR) - 1.0), ll,
            100.0 * (rect / ll - 1.0));
    ENSURE(rect < helmbold(AR));
    if (k)
      ENSURE(fabs(rect / ll - 1.0) < 0.02);
    else
      ENSURE(rect < t6 && t6 < helmbold(6.0));
  }
}

/* The tapered wing's lift slope against the lifting line at the same aspect ratio: within 2 %
 * (the lifting-surface correction at AR 27.6). */
TEST(lift_slope_lifting_line_tapered) {
  double cla = slope(wing(27.59, 0.54, 12, 24)), ll = lifting_line_slope(27.59, 0.54, 200);
  ENSURE(fabs(cla / ll - 1.0) < 0.02);
}

/* Cosine-spaced strips with interleaved control points converge fast: 24 strips agree with
 * 96 to 0.05 % (uniform strips would be 1 % off at 32). A failure means the spanwise stations
 * lost their pairing (control points no longer between the trailing legs' cosine stations). */
TEST(lift_slope_mesh_converged) {
  for (int k = 0; k < 2; k++) {
    double AR = k ? 27.6 : 6.0;
    double c24 = slope(wing(AR, 1.0, 6, 24)), c96 = slope(wing(AR, 1.0, 6, 96));
    ENSURE(fabs(c24 / c96 - 1.0) < 5e-4);
    /* and the chordwise mesh: 6 against 12 rows */
    double r12 = slope(wing(AR, 1.0, 12, 24));
    ENSURE(fabs(c24 / r12 - 1.0) < 2e-3);
  }
}

/* A wing in the 2-D limit (AR 1000) has the thin-airfoil slope 2 pi less the lifting line's
 * small induced correction: the lattice reproduces thin-airfoil theory. */
TEST(lift_slope_two_dimensional_limit) {
  double cla = slope(wing(1000.0, 1.0, 4, 48)), ll = lifting_line_slope(1000.0, 1.0, 200);
  ENSURE(fabs(cla / ll - 1.0) < 5e-3);
  ENSURE(cla < 2.0 * M_PI && cla > 0.98 * 2.0 * M_PI);
}

/* A symmetric wing at an angle of attack carries a mirror-symmetric load, steady and through
 * an impulsive start: an asymmetry would be an indexing error between the two halves (the
 * wake kernels of the left half are the right half's, mirrored). */
TEST(symmetric_loading) {
  ml_uvlm_def d = wing(8.0, 0.5, 6, 20);
  ml_uvlm_loads l;
  ml_uvlm *u = lattice(&d, 4.0, 40, &l);
  ENSURE(u);
  ENSURE(l.CL > 0.3);
  int n = ml_uvlm_n_panels(u), ns = d.ns;
  const double *g = ml_uvlm_gamma(u, 1);
  double gmax = 0.0;
  for (int p = 0; p < n; p++) gmax = fmax(gmax, fabs(g[p]));
  for (int p = 0; p < n; p++) {
    int r = p / ns, j = p % ns;
    ENSURE_NEAR(g[p], g[r * ns + ns - 1 - j], 1e-12 * gmax);
  }
  ENSURE(fly(u, NULL, NULL, 40, &l, NULL) == 0);
  g = ml_uvlm_gamma(u, 0);
  for (int p = 0; p < n; p++) {
    int r = p / ns, j = p % ns;
    ENSURE_NEAR(g[p], g[r * ns + ns - 1 - j], 1e-12 * gmax);
  }
  double cl[20];
  ml_uvlm_section_cl(u, cl);
  for (int j = 0; j < ns; j++) ENSURE_NEAR(cl[j], cl[ns - 1 - j], 1e-12);
  ml_uvlm_free(u);
}

/* antisymmetric upwash w = k y: a rolling wing */
static void roll_wash(const void *ud, double t, int n, const double (*x)[3], double *w) {
  (void)t;
  for (int k = 0; k < n; k++) w[k] = *(const double *)ud * x[k][1];
}

/* No lift at zero angle: still air gives exactly nothing; an antisymmetric (rolling) wash
 * lifts one half as much as it pushes the other down (no net lift, steady or unsteady); and
 * the lift is odd in the angle of attack. */
TEST(zero_lift_at_zero_angle) {
  ml_uvlm_def d = wing(10.0, 0.6, 6, 20);
  ml_uvlm_loads l;
  ml_uvlm *u = lattice(&d, 0.0, 30, &l);
  ENSURE(u);
  ENSURE(l.CL == 0.0);
  ENSURE(fly(u, NULL, NULL, 30, &l, NULL) == 0);
  ENSURE(l.CL == 0.0);
  double rate = 0.02; /* (m/s) per m of span */
  ml_uvlm_steady(u, 0.0, roll_wash, &rate, &l);
  double cl[20];
  ENSURE_SMALL(l.CL, 1e-14);
  ENSURE(fly(u, roll_wash, &rate, 30, &l, NULL) == 0);
  ENSURE_SMALL(l.CL, 1e-14);
  ml_uvlm_section_cl(u, cl);
  ENSURE(cl[19] > 1e-3); /* the right wing, going up into the wash, lifts */
  for (int j = 0; j < 20; j++) ENSURE_NEAR(cl[j], -cl[19 - j], 1e-13);
  ml_uvlm_free(u);
  double CLp, CLm;
  for (int s = 0; s < 2; s++) {
    u = lattice(&d, s ? -5.0 : 5.0, 0, &l);
    ENSURE(u);
    *(s ? &CLm : &CLp) = l.CL;
    ml_uvlm_free(u);
  }
  ENSURE(CLp > 0.3);
  ENSURE_NEAR(CLp, -CLm, 1e-12);
}

/* A wing that has flown forever in a uniform upwash and keeps flying in it stays at the steady
 * solution, step after step: the steady start's far wake and the rows shed since add up to
 * the steady wake exactly. This is "no microlift without a gradient": with the same wind
 * everywhere case (a) of Fig. 2 is case (b). */
TEST(uniform_wind_no_microlift) {
  ml_uvlm_def d = wing(27.59, 0.54, 8, 16);
  ml_uvlm *u = lattice(&d, 2.0, 120, NULL);
  ENSURE(u);
  ml_error err;
  double w = 0.4; /* m/s of updraft at 10 m/s */
  ml_uvlm_loads ls, l;
  ml_uvlm_steady(u, 0.0, uniform_wash, &w, &ls);
  ENSURE(ml_uvlm_start(u, 1, uniform_wash, &w, &l, &err) == ML_OK);
  ENSURE_NEAR(l.CL, ls.CL, 1e-12);
  for (int k = 0; k < 120; k++) {
    ENSURE(ml_uvlm_advance(u, uniform_wash, &w, &l, &err) == ML_OK);
    ENSURE_NEAR(l.CL, ls.CL, 1e-10 * fabs(ls.CL));
    ENSURE_SMALL(l.CL_added, 1e-12);
  }
  ml_uvlm_free(u);
  /* and the Fig. 2 experiment without a gradient has no microlift at all */
  ml_uvlm_fig2_spec s = fig2_spec(3.0, 4, 8);
  s.gradient = 0.0;
  s.alpha_rad = 0.05;
  ml_uvlm_fig2 r;
  ENSURE(fig2_run(&s, &r) == 0);
  for (int k = 0; k < r.n; k++) {
    ENSURE_SMALL(r.CLm_uvlm[k], 1e-12);
    ENSURE(r.CL_a[k] > 0.25);
  }
  ml_uvlm_fig2_free(&r);
}

/* R. T. Jones's exponential fit of Wagner's function (s in chords flown; the fit is in
 * half-chords) */
static double wagner(double s) {
  return 1.0 - 0.165 * exp(-0.0455 * 2.0 * s) - 0.335 * exp(-0.3 * 2.0 * s);
}
/* an exponential fit of Kussner's function (Bisplinghoff, Ashley and Halfman's), same units */
static double kussner(double s) {
  s *= 2.0;
  return 1.0 - 0.236 * exp(-0.058 * s) - 0.513 * exp(-0.364 * s) - 0.171 * exp(-2.42 * s);
}

typedef struct gust_front {
  double U, V; /* updraft, speed; the front passes the leading edge (x = 0) at t = 0 */
} gust_front;

static void sharp_gust(const void *ud, double t, int n, const double (*x)[3], double *w) {
  const gust_front *g = ud;
  for (int k = 0; k < n; k++) w[k] = x[k][0] <= g->V * t ? g->U : 0.0;
}

/* Indicial responses at mid-span of a wing long enough to be two-dimensional there for the
 * first 15 chords (AR 100: the tip vortices are 50 chords away): the section lift over its
 * 2-D steady value 2 pi w/V follows Wagner's function after a sudden start (half at once,
 * 90 % after about 6 chords) and Kussner's after a sharp-edged gust, within 5 %. Wagner from
 * one chord on (before, the impulsive start's one-step added-mass spike and the first wake
 * rows dominate), Kussner once the front has crossed the chord (from 1.25 chords). A miss means
 * the wake is shed with the wrong strength, at the wrong place or a step late, or the
 * unsteady Bernoulli term is wrong. */
TEST(wagner_kussner) {
  /* 24 rows: the gust front's arrival at each control point is a step in time, whose error
   * right after the penetration falls like 1 / nc (4.3 % at 12 rows, 3.2 % at 24); wide
   * strips are enough at mid-span */
  ml_uvlm_def d = wing(100.0, 1.0, 24, 8);
  const double sc = 1.0 / 24.0; /* a step flies one panel */
  d.step_s = sc / d.V_mps;
  ml_uvlm *u = lattice(&d, 0.0, 360, NULL);
  ENSURE(u);
  ml_error err;
  double w = 0.01 * d.V_mps, cl2d = 2.0 * M_PI * 0.01, cl[8];
  gust_front g = {w, d.V_mps};
  ml_uvlm_loads l;
  for (int c = 0; c < 2; c++) {
    ENSURE(ml_uvlm_start(u, 0, c ? NULL : uniform_wash, &w, &l, &err) == ML_OK);
    double worst = 0.0;
    for (int k = 1; k <= d.max_steps; k++) {
      ENSURE(ml_uvlm_advance(u, c ? sharp_gust : uniform_wash, c ? (const void *)&g : &w, &l,
                             &err) == ML_OK);
      double s = k * sc;
      ml_uvlm_section_cl(u, cl);
      double ratio = 0.5 * (cl[3] + cl[4]) / cl2d, ref = c ? kussner(s) : wagner(s);
      if (s >= (c ? 1.25 : 1.0) - 1e-9) worst = fmax(worst, fabs(ratio / ref - 1.0));
      if (!c && k == 1) ENSURE(fabs(ratio - 0.5) < 0.1); /* about half at once */
    }
    fprintf(stderr, "%s: worst relative deviation %.2f %%\n", c ? "Kussner" : "Wagner",
            100.0 * worst);
    ENSURE(worst < 0.05);
  }
  ml_uvlm_free(u);
}

/* Impulsively started, the whole finite wing's lift settles to the steady solution: a wake
 * that never reaches the steady state would mean lost or doubled shed vorticity. */
TEST(sudden_start_settles) {
  ml_uvlm_def d = wing(6.0, 1.0, 6, 16);
  ml_uvlm_loads ls, l;
  ml_uvlm *u = lattice(&d, 3.0, 6 * 60, &ls); /* 60 chords */
  ENSURE(u);
  double cl[6 * 60 + 1];
  ENSURE(fly(u, NULL, NULL, d.max_steps, &l, cl) == 0);
  for (int k = 4; k <= d.max_steps; k++)
    ENSURE(cl[k] >= cl[k - 1] - 1e-12); /* monotone build-up after the start */
  ENSURE(fabs(l.CL / ls.CL - 1.0) < 0.01);
  ml_error err;
  ENSURE(ml_uvlm_advance(u, NULL, NULL, &l, &err) == ML_EINPUT); /* past the wake's size */
  ml_uvlm_free(u);
}

/* The added-mass part of the Fig. 2 split is the flat plate's apparent mass: per span
 * rho (pi/4) c^2 times the acceleration V dU/dx, i.e. C_Lm = (pi/2) (dU/dx)(c/V), the model's
 * value, carried by the quasi-steady circulation and so reduced with it by the wing's own
 * downwash, the factor C_L_alpha / 2 pi (3.6 % at AR 100). Within 1 % of that. A miss means
 * the split of the unsteady Bernoulli term (Theodorsen's) is wrong. */
TEST(added_mass_two_dimensional) {
  ml_uvlm_fig2_spec s = fig2_spec(4.0, 8, 24);
  s.AR = 100.0;
  s.taper = 1.0;
  ml_uvlm_fig2 r;
  ENSURE(fig2_run(&s, &r) == 0);
  double am = r.added[r.n - 1], ref = 0.5 * M_PI * s.gradient * r.CL_alpha / (2.0 * M_PI);
  fprintf(stderr, "added mass %.6f, flat plate %.6f (%+.2f %%)\n", am, ref,
          100.0 * (am / ref - 1.0));
  ENSURE(fabs(am / ref - 1.0) < 0.01);
  /* the chordwise part is the 2-D three-quarter-chord rule: the c.g. at the quarter chord
   * sees the wind of the three-quarter chord, half a chord behind, so
   * C_L = C_L_alpha (-(dU/dx) c/2 / V) */
  ENSURE(fabs(r.chordwise[r.n - 1] / (-r.CL_alpha * 0.5 * s.gradient) - 1.0) < 0.02);
  ml_uvlm_fig2_free(&r);
}

/* C_Lm history of Fig. 2 (10 chords) on the default mesh and step against a mesh twice as
 * fine in every direction (chordwise, spanwise, time): they differ by less than 1 % of the
 * largest |C_Lm|. A larger change means the default mesh does not resolve the result it
 * reports. (Long: a 1024-panel run; the fast variant below checks the same convergence on
 * small meshes.) */
static double fig2_change(int nc, int ns, double chords, double *scale) {
  ml_uvlm_fig2_spec s = fig2_spec(chords, nc, ns);
  ml_uvlm_fig2 a, b;
  s.step_chords = 1.0 / nc;
  if (fig2_run(&s, &a) != 0) return NAN;
  s.nc = 2 * nc;
  s.ns = 2 * ns;
  s.step_chords = 0.5 / nc;
  if (fig2_run(&s, &b) != 0) {
    ml_uvlm_fig2_free(&a);
    return NAN;
  }
  double dmax = 0.0, cmax = 0.0;
  for (int k = 0; k < a.n; k++) {
    dmax = fmax(dmax, fabs(a.CLm_uvlm[k] - b.CLm_uvlm[2 * k]));
    cmax = fmax(cmax, fabs(a.CLm_uvlm[k]));
  }
  *scale = cmax;
  ml_uvlm_fig2_free(&a);
  ml_uvlm_fig2_free(&b);
  return dmax / cmax;
}

TEST(fig2_mesh_convergence) {
  double scale, ch = fig2_change(ML_UVLM_NC, ML_UVLM_NS, 10.0, &scale);
  fprintf(stderr, "C_Lm history (10 chords): default vs twice as fine: %.2f %% of %.5f\n",
          100.0 * ch, scale);
  ENSURE(ch < 0.01);
}

/* fast variant: on coarse meshes the change from one refinement to the next halves (first
 * order) and is already below 5 % at 4 rows */
TEST(fig2_mesh_convergence_fast) {
  double s1, s2, c1 = fig2_change(2, 8, 4.0, &s1), c2 = fig2_change(4, 8, 4.0, &s2);
  fprintf(stderr, "coarse refinements: %.2f %%, %.2f %%\n", 100.0 * c1, 100.0 * c2);
  ENSURE(c2 < 0.05);
  ENSURE(c2 < 0.7 * c1);
}

/* The Fig. 2 figures themselves: the wing's lift slope is Helmbold's for its aspect ratio
 * (2 pi A / (2 + sqrt(A^2 + 4)), within 5 %: the lattice's own figure, not the formula the
 * code uses for chi), the model's steady C_Lm is (pi/2) gradient, each part of the split is
 * linear in the gradient (twice the gradient, twice each part: the solver is linear in the
 * wind, and a part that is not, is not a part of it), and the solver's microlift has the
 * signs its parts must have: added mass up (the model's sign), the chordwise gradient down
 * (the wing's three-quarter chord sits behind the c.g., in weaker updraft), the wake lag down
 * (the circulation trails a growing wind). */
TEST(fig2_breakdown) {
  ml_uvlm_fig2_spec s = fig2_spec(8.0, 6, 16);
  ml_uvlm_fig2 r;
  ENSURE(fig2_run(&s, &r) == 0);
  double helmbold = 2 * M_PI * s.AR / (2 + sqrt(s.AR * s.AR + 4));
  fprintf(stderr, "C_L_alpha %.4f per rad, Helmbold %.4f\n", r.CL_alpha, helmbold);
  ENSURE(fabs(r.CL_alpha / helmbold - 1) < 0.05);
  ENSURE_NEAR(r.CLm_model_steady, 0.5 * M_PI * 0.005, 1e-15);
  ml_uvlm_fig2_spec s2 = s;
  s2.gradient = 2 * s.gradient;
  ml_uvlm_fig2 rg;
  ENSURE(fig2_run(&s2, &rg) == 0);
  for (int k = 1; k < r.n; k++) {
    const double *p1[3] = {r.added, r.chordwise, r.lag}, *p2[3] = {rg.added, rg.chordwise, rg.lag};
    for (int j = 0; j < 3; j++)
      ENSURE_NEAR(p2[j][k], 2 * p1[j][k], 1e-9 * fabs(r.CLm_model_steady) + 1e-6 * fabs(p1[j][k]));
  }
  ml_uvlm_fig2_free(&rg);
  int e = r.n - 1;
  ENSURE(r.added[e] > 0.0 && r.chordwise[e] < 0.0 && r.lag[e] < 0.0);
  /* the model's G has settled by 8 chords */
  ENSURE_NEAR(r.CLm_model[e], r.CLm_model_steady, 1e-9);
  /* the part of the paper's claim that holds: the model's C_Lm is the added-mass part of the
   * solver's within 6 % (the circulation's downwash lowers it, the taper raises it) */
  ENSURE(fabs(r.added[e] / r.CLm_model[e] - 1.0) < 0.06);
  /* moving the c.g. to the three-quarter chord of the MAC cancels most of the chordwise part */
  s.xcg = 0.75;
  ml_uvlm_fig2 r2;
  ENSURE(fig2_run(&s, &r2) == 0);
  ENSURE(fabs(r2.chordwise[e]) < 0.1 * fabs(r.chordwise[e]));
  ml_uvlm_fig2_free(&r);
  ml_uvlm_fig2_free(&r2);
}

/* Determinism: the same inputs give the same bits. */
TEST(fig2_deterministic) {
  ml_uvlm_fig2_spec s = fig2_spec(3.0, 4, 8);
  ml_uvlm_fig2 a, b;
  ENSURE(fig2_run(&s, &a) == 0);
  ENSURE(fig2_run(&s, &b) == 0);
  ENSURE(memcmp(a.CLm_uvlm, b.CLm_uvlm, (size_t)a.n * sizeof *a.CLm_uvlm) == 0);
  ENSURE(memcmp(a.CL_a, b.CL_a, (size_t)a.n * sizeof *a.CL_a) == 0);
  ml_uvlm_fig2_free(&a);
  ml_uvlm_fig2_free(&b);
}

/* Bad definitions are refused with a message naming the field. */
TEST(bad_definitions) {
  ml_uvlm_def d = wing(10.0, 0.5, 4, 8);
  ml_uvlm *u = NULL;
  ml_error err;
  d.ns = 7;
  ENSURE(ml_uvlm_create(&d, &u, &err) == ML_EINPUT && strstr(err.msg, "ns") && !u);
  d.ns = 8;
  d.tip_chord_m = 0.0;
  ENSURE(ml_uvlm_create(&d, &u, &err) == ML_EINPUT && strstr(err.msg, "chords"));
  d.tip_chord_m = 0.5;
  d.V_mps = -1.0;
  ENSURE(ml_uvlm_create(&d, &u, &err) == ML_EINPUT && strstr(err.msg, "V"));
  ml_uvlm_fig2_spec s;
  ml_uvlm_fig2_defaults(&s);
  s.taper = 0.0;
  ml_uvlm_fig2 r;
  ENSURE(ml_uvlm_fig2_run(&s, &r, &err) == ML_EINPUT && strstr(err.msg, "taper"));
}

/* The lattice is linear and time-invariant: the response to a uniform wash that grows as a ramp
 * from rest is the sum of its increments' sudden-start responses (Duhamel), to rounding. This
 * is what makes the wake lag of Fig. 2 the integral of the indicial response's deficit; a miss
 * means the wake bookkeeping depends on absolute time (a kernel applied to the wrong age). */
static void ramp_wash(const void *ud, double t, int n, const double (*x)[3], double *w) {
  (void)x;
  for (int k = 0; k < n; k++) w[k] = *(const double *)ud * t;
}

TEST(ramp_is_sum_of_steps) {
  ml_uvlm_def d = wing(12.0, 0.5, 4, 12);
  ml_uvlm *u = lattice(&d, 0.0, 60, NULL);
  ENSURE(u);
  const double dt = ml_uvlm_step(u), rate = 0.3; /* (m/s)/s */
  double step[61], ramp[61], unit = 1.0;
  ml_uvlm_loads l;
  ENSURE(fly(u, uniform_wash, &unit, 60, &l, step) == 0);
  ENSURE(fly(u, ramp_wash, &rate, 60, &l, ramp) == 0);
  ENSURE(ramp[0] == 0.0);
  for (int n = 1; n <= 60; n++) {
    double sum = 0.0;
    for (int k = 1; k <= n; k++) sum += rate * dt * step[n - k];
    ENSURE_NEAR(ramp[n], sum, 1e-12 * fabs(ramp[60]));
  }
  ml_uvlm_free(u);
}
