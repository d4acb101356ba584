/* cmd_derivatives.c: microlift derivatives: the rotary derivatives of the aircraft's geometry
 * against alpha, with the wing's and the tail's parts and the constants beside them
 * (docs/model.md section 4.4). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

static const char k_aircraft_alone[] = "[scenario]\n"
                                       "name = ash26e\n"
                                       "description = The aircraft alone.\n"
                                       "[aircraft]\n"
                                       "model = ash26e\n"
                                       "[initial]\n"
                                       "h_m = 1000\n"
                                       "V_mps = 10\n";

static void print_row(FILE *o, const char *lead, double alpha, double CL, const double *d) {
  if (isfinite(alpha))
    fprintf(o, "%-9s %7.2f %7.3f", lead, alpha, CL);
  else
    fprintf(o, "%-9s %7s %7s", lead, "any", ""); /* the tail's: the same at every alpha */
  for (int k = 0; k < ML_NRD; k++) fprintf(o, " %8.4f", d[k]);
  fprintf(o, "\n");
}

static void print_header(FILE *o) {
  fprintf(o, "%-9s %7s %7s", "", "alpha", "C_L");
  for (int k = 0; k < ML_NRD; k++) fprintf(o, " %8s", ml_rotary_names[k]);
  fprintf(o, "\n");
}

/* The three tables: the totals, the wing's part, the tail's part (and the constants). */
static void print_tables(FILE *o, const ml_aircraft *ac) {
  const ml_rotary *rt = &ac->rotary;
  fprintf(o,
          "rotary derivatives of %s from its geometry (per p^ = p b/2V, q^ = q c/2V, r^ = r "
          "b/2V; body axes)\n",
          ac->name);
  fprintf(o,
          "lift slopes from the vortex lattice: wing %.3f, tailplane %.3f, fin (with its image) "
          "%.3f per rad\n",
          rt->wing_CL_alpha, rt->ht_CL_alpha, rt->fin_CL_alpha);
  fprintf(o, "flown: %s%s\n\n",
          ac->damping_source == ML_DAMPING_GEOMETRY ? "these (source = geometry)"
                                                    : "the constants (source = constants)",
          ac->damping ? "" : ", but damping is off");
  print_header(o);
  double d[ML_NRD];
  for (int i = 0; i < ML_RD_NA; i++) {
    for (int k = 0; k < ML_NRD; k++) d[k] = rt->total[k][i];
    print_row(o, i == 0 ? "total" : "", rt->alpha_deg[i], rt->CL[i], d);
  }
  fprintf(o, "\n");
  for (int i = 0; i < ML_RD_NA; i++) {
    for (int k = 0; k < ML_NRD; k++) d[k] = rt->wing[k][i];
    print_row(o, i == 0 ? "wing" : "", rt->alpha_deg[i], rt->CL[i], d);
  }
  for (int k = 0; k < ML_NRD; k++) d[k] = rt->tail[k][0];
  fprintf(o, "\n");
  print_row(o, "tail", NAN, NAN, d);
  fprintf(o, "%-9s %7s %7s", "constants", "", "");
  const double c[ML_NRD] = {ac->Clp, ac->Clr, ac->Cnp, ac->Cnr, ac->Cmq, 0.0, 0.0};
  for (int k = 0; k < ML_NRD; k++) fprintf(o, " %8.4f", c[k]);
  fprintf(o, "\n%-9s %7s %7s", "C_L = 0", "", "0");
  for (int k = 0; k < ML_NRD; k++) fprintf(o, " %8.4f", rt->zero_lift[k]);
  fprintf(o, "  (beyond the data they fade to these)\n");
}

static int write_csv(const char *cmd, const ml_aircraft *ac, const char *path) {
  const ml_rotary *rt = &ac->rotary;
  app_outfile out = {0};
  ml_error err;
  int rc = app_report(cmd, app_outfile_open(&out, path, &err), &err);
  if (rc) return rc;
  fprintf(out.f, "alpha_deg,CL");
  static const char *const part[3] = {"", "wing_", "tail_"};
  for (int p = 0; p < 3; p++)
    for (int k = 0; k < ML_NRD; k++) fprintf(out.f, ",%s%s", part[p], ml_rotary_names[k]);
  fprintf(out.f, "\n");
  for (int i = 0; i < ML_RD_NA; i++) {
    fprintf(out.f, "%.10g,%.10g", rt->alpha_deg[i], rt->CL[i]);
    const double(*src[3])[ML_RD_NA] = {rt->total, rt->wing, rt->tail};
    for (int p = 0; p < 3; p++)
      for (int k = 0; k < ML_NRD; k++) fprintf(out.f, ",%.10g", src[p][k][i]);
    fprintf(out.f, "\n");
  }
  return app_report(cmd, app_outfile_commit(&out, &err), &err);
}

#if ML_WITH_PLOT
/* One panel per derivative: total, wing and tail against alpha, the constant dashed. */
static int write_plot(const char *cmd, const ml_aircraft *ac, const char *path) {
  const ml_rotary *rt = &ac->rotary;
  static double constant[ML_NRD][ML_RD_NA];
  const double c[ML_NRD] = {ac->Clp, ac->Clr, ac->Cnp, ac->Cnr, ac->Cmq, 0.0, 0.0};
  mlp_curve cv[ML_NRD][4];
  mlp_panel panels[ML_NRD];
  memset(panels, 0, sizeof panels);
  for (int k = 0; k < ML_NRD; k++) {
    for (int i = 0; i < ML_RD_NA; i++) constant[k][i] = c[k];
    cv[k][0] = (mlp_curve){
        "total", rt->alpha_deg, rt->total[k], ML_RD_NA, mlp_color(0), MLP_LINE_POINTS, 0};
    cv[k][1] =
        (mlp_curve){"wing", rt->alpha_deg, rt->wing[k], ML_RD_NA, mlp_color(1), MLP_SOLID, 0};
    cv[k][2] =
        (mlp_curve){"tail", rt->alpha_deg, rt->tail[k], ML_RD_NA, mlp_color(2), MLP_SOLID, 0};
    cv[k][3] =
        (mlp_curve){"constant", rt->alpha_deg, constant[k], ML_RD_NA, mlp_color(3), MLP_DASHED, 0};
    panels[k].title = ml_rotary_names[k];
    panels[k].xlabel = "angle of attack #ga [deg]";
    panels[k].ylabel = "per unit rate";
    panels[k].curves = cv[k];
    panels[k].n_curves = 4;
    panels[k].legend = k == 0 ? MLP_LEGEND_BOTTOM_RIGHT : MLP_LEGEND_NONE;
  }
  char title[160];
  snprintf(title, sizeof title, "Rotary derivatives of %s from its geometry", ac->name);
  mlp_figure fig = {title, 2, 4, panels, ML_NRD, 2000, 900};
  return app_write_plot(cmd, &fig, path);
}
#endif

int cmd_derivatives(int argc, char **argv) {
  const char *cmd = "derivatives";
  const char *csv = NULL, *plot = NULL;
  // clang-format off
  const app_opt opts[] = {
      APP_OPT_SET,
      APP_OPT_CSV(&csv, "alpha_deg,CL, the seven derivatives (Clp,Clr,Cnp,Cnr,Cmq,Cyp,Cyr), "
                  "then the wing's (wing_Clp, ...) and the tail's (tail_Clp, ...) parts "
                  "('-': standard output)"),
      APP_OPT_PLOT(&plot, "each derivative against alpha: total, wing, tail and the constant")
      APP_OPT_END,
  };
  // clang-format on
  const app_cmd_spec spec = {
      .name = cmd,
      .usage = "[SCENARIO] [options]",
      .about = "The rotary derivatives of the scenario's aircraft from its geometry, against\n"
               "alpha (docs/model.md section 4.4): the wing's from the vortex lattice with the\n"
               "table's C_L, the tail's from its surfaces' lift slopes and arms, and the\n"
               "aircraft file's constants beside them. Without SCENARIO: the aircraft ash26e.\n",
      .opts = opts,
      .positional = "SCENARIO",
      .epilog = "Examples:\n"
                "  microlift derivatives\n"
                "  microlift derivatives calm-glide --csv derivatives.csv --plot derivatives.png\n",
  };
  app_args args;
  int rc = app_parse(&spec, argc, argv, &args);
  if (rc) return app_args_end(&args, rc);
  ml_model *m = malloc(sizeof *m);
  if (!m) return app_args_end(&args, 1);
  ml_error err;
  if (args.positional) {
    rc = app_load_model(cmd, m, args.positional, args.sets, args.n_sets);
  } else {
    ml_status st =
        ml_model_parse(m, k_aircraft_alone, "builtin:ash26e", args.sets, args.n_sets, &err);
    rc = app_report(cmd, st, &err);
  }
  if (rc) goto done;
  if (!m->ac.rotary.built) {
    rc = app_usage_error(cmd,
                         "%s: the aircraft file gives no [tail], so no derivatives of the "
                         "geometry",
                         m->ac.name);
    goto done;
  }
  print_tables(app_summary_stream(csv), &m->ac);
  if (csv && (rc = write_csv(cmd, &m->ac, csv))) goto done;
#if ML_WITH_PLOT
  if (plot && (rc = write_plot(cmd, &m->ac, plot))) goto done;
#else
  (void)plot; /* no --plot without PLplot */
#endif
done:
  free(m);
  return app_args_end(&args, rc);
}
