/* microlift/core/derived.h: what a state implies (ml_derive) (part of microlift.h). */
#ifndef MICROLIFT_CORE_DERIVED_H
#define MICROLIFT_CORE_DERIVED_H

#include "microlift/core/aircraft.h"
#include "microlift/core/model.h"
#include "microlift/core/state.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ml_derived {
  double V;               /* airspeed |v_r|, m/s */
  double alpha, beta;     /* rad */
  double phi, theta, psi; /* rad; psi continuous (unwrapped) */
  double h;               /* altitude, m */
  double L[3][3];         /* Earth-to-body rotation */
  double v_r[3];          /* air-relative velocity, body axes */
  double v_earth[3];      /* inertial velocity, Earth axes */
  double updraft;         /* U = -w_z, m/s, positive up */
  double dUdx, dUdy;      /* updraft gradient, 1/s */
  double rho, qbar;
  int out_of_table;
  double F_aero[3];   /* F_A, body, N */
  double Q_aero[3];   /* aerodynamic moment, body, N m */
  double Q_munk[3];   /* Munk moment (0 when off) */
  double F_m_hat[3];  /* M L G L^T v */
  double F_m[3];      /* microlift, body, N */
  double Fm_N;        /* |F_m| */
  double CL, CD, CLm; /* circulation lift, drag, signed microlift coefficients */
  double LD;          /* CL / CD */
  double nz;          /* load factor along -z_B (accelerometer), g */
  double ht;          /* energy height h + |v|^2/2g + omega.J omega / 2mg, m */
  double sink;        /* -dh/dt, m/s */
  double vario;       /* dh/dt, m/s */
  double te_vario;    /* d h_t / dt, m/s */
  double netto;       /* air mass vertical speed estimate: te_vario + still-air sink */
  double beta_star;   /* Eq. 22 sideslip for maximum microlift, rad */
  double vdot[3], omegadot[3];
  double P_aero, P_microlift, P_apparent, P_moment; /* W */
  double P_artefact;        /* part of P_apparent from the PAPER model's omega x (M v_r), W */
  double P_air, P_drag;     /* P_aero = P_air + P_drag: F_A . L w_g and F_A . v_r, W */
  double E_flow;            /* 1/2 v_r . M v_r, J */
  double E_total;           /* m g h + 1/2 m |v|^2 + 1/2 omega.J omega, J */
  double E_conserved;       /* m g h + 1/2 v.M_T v + 1/2 omega.J omega, J */
  double ht_gain[ML_NWORK]; /* work[] / (m g): metres of h_t (index ML_WORK_*) */
  ml_controls ctl;
} ml_derived;

/* Derivatives of the integrated vector at state s with controls ctl; fills d (if not NULL). */
void ml_derivatives(const ml_model *m, const ml_state *s, ml_controls ctl, ml_xvec *dx,
                    ml_derived *d);
/* Derived quantities of s with its held controls. */
void ml_derive(const ml_model *m, const ml_state *s, ml_derived *d);
/* Still-air sink rate (m/s) of the trimmed calm glide at true airspeed V and altitude h, from
 * the polar that ml_model_finish() builds (for the netto variometer). The trim depends on
 * qbar only, so the polar is kept against equivalent airspeed and holds at any altitude.
 * NAN outside the trimmable range. */
double ml_still_air_sink(const ml_model *m, double V_mps, double h_m);
/* The 1 g stall speed (true airspeed, m/s) at altitude h: the speed at which the weight needs
 * the largest lift coefficient of the aerodynamic data (beta = 0, no controls). */
double ml_stall_speed(const ml_model *m, double h_m);
/* The same polar's minimum sink rate (m/s) at altitude h, and the true airspeed it is flown
 * at (V_mps may be NULL). NAN when the model has no polar. */
double ml_min_sink(const ml_model *m, double h_m, double *V_mps);

/* The flight score (docs/model.md section 12): the energy height gained against the best
 * still-air glide over the same time (the polar's minimum sink), counting physical sources only.
 * The h_t that the PAPER model's unbalanced apparent-mass term supplied is reported beside it,
 * never in it; the h_t gained while outside the aerodynamic data is reported so a reader can flag
 * it. Every figure in metres of h_t. */
typedef struct ml_score {
  double ht_gained; /* h_t(t) - h_t(0) */
  double reference; /* what the minimum-sink glide loses in t, at the lower of the start's
                     * and the present altitude (> 0) */
  double score;     /* ht_gained + reference - artefact (NAN when no reference glide) */
  double artefact;  /* from the PAPER model's omega x (M v_r): not physics, not scored */
  double microlift; /* from the microlift force */
  double air;       /* the moving air's work on the aerodynamic force (updrafts, gusts) */
  double drag;      /* the aerodynamic force's work in the air's frame (never positive in
                       still air), with the moments' work */
  double flow;      /* the apparent mass's exchange with the flow, artefact excluded */
  double outside;   /* net gain while outside the aerodynamic data (flag it when > 0.05) */
} ml_score;

#ifdef __cplusplus
}
#endif

#endif
