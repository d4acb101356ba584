/* csv.c: the trajectory CSV that sim, replay and optimize write (SI units, angles in
 * degrees; a comment line naming the scenario and the apparent-mass model, then the header
 * row and the rows). */
#include <math.h>
#include <stdio.h>

#include "microlift/core/aircraft.h"
#include "microlift/core/derived.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"
#include "microlift/core/status.h"
#include "microlift/io/csv.h"

void ml_csv_header(FILE *f, const ml_model *m) {
  fprintf(f,
          "# microlift trajectory: scenario %s, apparent_mass_model = %s, M33 = %.6g kg, "
          "step %.6g s\n",
          m->name, ml_apparent_mass_model_name(m->ac.apparent_mass_model),
          m->ac.apparent_mass[2][2], m->step_s);
  fputs("t_s,x_m,y_m,h_m,V_mps,alpha_deg,beta_deg,phi_deg,theta_deg,psi_deg,p_dps,q_dps,"
        "r_dps,de_deg,da_deg,dr_deg,updraft_mps,dUdx_1ps,dUdy_1ps,CL,CD,CLm,Fm_N,nz,ht_m,"
        "sink_mps,out_of_table,P_aero_W,P_microlift_W,P_apparent_W,P_moment_W,E_flow_J,"
        "ht_aero_m,ht_microlift_m,ht_apparent_m,ht_moment_m,G31_1ps,G32_1ps,P_air_W,"
        "P_artefact_W,ht_air_m,ht_artefact_m,ht_outside_m,te_vario_mps,netto_mps,ml_vario_mps,"
        "Fm_x_N,Fm_y_N,Fm_z_N\n",
        f);
}

void ml_csv_row(FILE *f, const ml_model *m, const ml_state *s, const ml_derived *d) {
  const double r2d = 180.0 / M_PI;
  /* ten significant digits: readable, and far below any physical resolution */
  fprintf(f,
          "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
          "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,"
          "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
          "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
          s->t, s->x.r[0], s->x.r[1], d->h, d->V, d->alpha * r2d, d->beta * r2d, d->phi * r2d,
          d->theta * r2d, d->psi * r2d, s->x.omega[0] * r2d, s->x.omega[1] * r2d,
          s->x.omega[2] * r2d, d->ctl.de, d->ctl.da, d->ctl.dr, d->updraft, d->dUdx, d->dUdy, d->CL,
          d->CD, d->CLm, d->Fm_N, d->nz, d->ht, d->sink, d->out_of_table | s->out_of_table,
          d->P_aero, d->P_microlift, d->P_apparent, d->P_moment, d->E_flow, d->ht_gain[0],
          d->ht_gain[1], d->ht_gain[2], d->ht_gain[3], s->x.G[2][0], s->x.G[2][1], d->P_air,
          d->P_artefact, d->ht_gain[ML_WORK_AIR], d->ht_gain[ML_WORK_ARTEFACT],
          d->ht_gain[ML_WORK_OUTSIDE], d->te_vario, d->netto,
          /* the microlift vario: microlift's share of the climb, as the TUI shows it */
          d->P_microlift / (m->ac.mass_kg * ML_G0), d->F_m[0], d->F_m[1], d->F_m[2]);
}
