/* The thermal model: eqs. (9), (10) and Appendix B (B1)-(B10) of the thesis.
 *   c_f m_f dT_film/dt = Q_sun + Q_albedo + Q_IRplanet + Q_IRfilm + Q_ext - Q_int - Q_IRout   (10)
 *   dT_gas/dt = Q_int/(c_p M) + ((gamma-1)/gamma) (T_gas/P) dP/dt, the P-form of (9) (flight.c).
 * Two models (enum bmc_thermal_model): the default corrects the printed equations where they
 * depart from their own sources (see balloonmc-mission(5), NOTES); "thesis" keeps them as printed. */
#ifndef BMC_THERMAL_H
#define BMC_THERMAL_H

struct bmc_mission;

/* Thermal constants, each with its source. */
#define BMC_THERMAL_SOLAR_HAZE 1.0     /* Farley's air-mass factor for haze: clear air */
#define BMC_THERMAL_AM_A 1229.0        /* air mass, Kreith & Kreider eq. 38 (PHYSICS-REFERENCE 1.2) */
#define BMC_THERMAL_AM_B 614.0
/* Down-welling sky IR, max(300 - 0.03 z, 50) W/m^2: the linear fit to Kreith & Kreider's Fig. 17
 * (latitude 30-40 deg) of tkschuler/EarthSHAB radiation.py (PHYSICS-REFERENCE 1.3 [V]). */
#define BMC_THERMAL_SKY_IR_0 300.0
#define BMC_THERMAL_SKY_IR_SLOPE 0.03
#define BMC_THERMAL_SKY_IR_MIN 50.0

/* Values of mission.thermal.model. */
enum bmc_thermal_model {
	BMC_THERMAL_CORRECTED = 0, /* the default: the printed model with its departures corrected */
	BMC_THERMAL_THESIS = 1     /* Appendix B exactly as printed */
};

/* Film properties and the reflection series of Appendix B. */
struct bmc_thermal_film {
	int model;               /* enum bmc_thermal_model */
	int gas;                 /* enum bmc_gas (the internal convection's viscosity) */
	double alpha, tau, alpha_ir, tau_ir, eps, c_f;
	double r, r_ir;          /* reflectivities 1 - alpha - tau and 1 - alpha_IR - tau_IR */
	double r_eff;            /* r + r^2 + ... = r/(1-r) */
	/* r_IR/(1 - r_IR); as printed (thesis model) r_eff + r_eff^2 + ... = r_eff/(1 - r_eff) */
	double r_eff_ir;
	double fac_vis;          /* 1 + tau (1 + r_eff), of (B1) and (B2) */
	double fac_ir;           /* 1 + tau_IR (1 + r_effIR), of (B3) */
};

/* The radiation environment at a point (independent of the film's temperature). */
struct bmc_thermal_rad {
	double sin_elv;          /* sine of the solar elevation (negative below the horizon) */
	double q_sun;            /* direct flux through the atmosphere (W/m^2; 0 when the Sun is set) */
	double q_albedo;         /* (B10) */
	double q_ir_planet;      /* (B10): eps_g sigma T_g^4 tau_atmIR */
	double q_ir_sky;         /* down-welling sky IR (corrected model only) */
	double q_diffuse;        /* diffuse sky light (corrected model only) */
	double view_factor;      /* (B8) */
};

/* The air and gas around the film. */
struct bmc_thermal_air {
	double t_air_k, p_pa, rho_air, mu_air, k_air, g;
	double speed_ms;         /* |V_rel| for the forced convection */
	double k_gas, pr_gas, rho_gas;
};

/* The bubble's areas. */
struct bmc_thermal_geom {
	double r_max, a_top, a_surf, a_eff;
};

/* The heat flows (W) of (B1)-(B7), and the two terms the thesis leaves out (0 in its model). */
struct bmc_thermal_q {
	double sun, albedo, ir_planet, ir_film, ext, in, ir_out;
	double ir_sky, diffuse;
	double hc_ext, hc_int;
	double film_net;         /* the numerator of (10) */
	double dnet_dtf;         /* d film_net / d T_film (W/K; negative: the balance is stable) */
};

/* Film properties from mission.film.* and mission.thermal.model (bmc_thermal_film_set). */
int bmc_thermal_film_init(const struct bmc_mission *m, struct bmc_thermal_film *f, char **cause);
/* Checks the optics together and fills f. Each value in [0, 1], both reflectivities in [0, 1);
 * the thesis model also needs its printed IR series to converge (r < 1/2) and the film not to
 * absorb more of its own inner-face emission than it emits (alpha_IR (1 + r_effIR) <= 1).
 * Returns BMC_EINPUT with a sentence naming the film keys otherwise. */
int bmc_thermal_film_set(struct bmc_thermal_film *f, int model, int gas, double alpha, double tau,
			 double alpha_ir, double tau_ir, double eps, double c_f, char **cause);
/* The film base with absorptivity alpha and emissivity eps: the reflectivities stay (they are the
 * surfaces' refractive property), the transmissivities give way, and alpha_IR follows eps in
 * proportion (Kirchhoff). alpha and eps are first clamped to bmc_thermal_film_limits. */
void bmc_thermal_film_vary(const struct bmc_thermal_film *base, double alpha, double eps,
			   struct bmc_thermal_film *out);
/* The largest alpha and eps bmc_thermal_film_vary accepts for base (1 - r, and the eps whose
 * alpha_IR reaches 1 - r_IR, at most 1); in the thesis model also the bounds of its checks. */
void bmc_thermal_film_limits(const struct bmc_thermal_film *base, double *alpha_max,
			     double *eps_max);
/* The least emissivity the thermal model is checked for (the optics sweep of its tests): the
 * thermal source raises a draw below it to it unless the mission's own film is lower. */
#define BMC_FILM_EPS_MIN 0.02
/* Direct solar, albedo, planetary and sky IR at pressure p_pa and height z_m with the Sun at
 * sin_elv and top-of-atmosphere flux i0 (W/m^2). t_ground_k and eps_ground from
 * mission.environment. */
void bmc_thermal_radiation(double sin_elv, double i0, double p_pa, double z_m, double albedo,
			   double eps_ground, double t_ground_k, struct bmc_thermal_rad *r);
/* Kreith's transmittance for air mass am: 0.5 (exp(-0.65 am) + exp(-0.095 am)). */
double bmc_thermal_transmittance(double am);
/* The heat flows of (B1)-(B9) for film temperature t_film and gas temperature t_gas. */
void bmc_thermal_fluxes(const struct bmc_thermal_film *f, const struct bmc_thermal_rad *r,
			const struct bmc_thermal_air *a, const struct bmc_thermal_geom *g,
			double t_film, double t_gas, struct bmc_thermal_q *q);
/* The quasi-steady film's balance (bmc_thermal_film_quasi_steady). */
struct bmc_thermal_qs {
	double t_balance;        /* T_b, K */
	double tau;              /* the film's time constant there, s */
	double dtb_dtgas;        /* dT_b / dT_gas (the internal convection's share of the slope) */
	double dtb_dtair;        /* dT_b / dT_air, the external convection's share (approximately) */
	double in;               /* (B6) at T_film: the heat the gas takes, W */
};
/* The film temperature that follows its balance when its thermal time constant
 * tau = c_film / -(d film_net / d T_film) is short against the flight's changes (singular
 * perturbation to first order): T_film = T_b - tau dT_b/dt, T_b the root of film_net = 0 for gas
 * temperature t_gas (Newton's method from guess, until its error, estimated from the flows'
 * curvature, is below BMC_THERMAL_BALANCE_TOL_K), rate the flight's dT_b/dt (K/s). Returns
 * T_film; q holds the heat flows at the balance (its last iterate) and qs the balance and Q_int
 * at T_film. */
double bmc_thermal_film_quasi_steady(const struct bmc_thermal_film *f, const struct bmc_thermal_rad *r,
				     const struct bmc_thermal_air *a, const struct bmc_thermal_geom *g,
				     double t_gas, double guess, double c_film, double rate,
				     struct bmc_thermal_q *q, struct bmc_thermal_qs *qs);
/* (B6): the heat the gas at t_gas takes from the film at t_film (W); mu_in the viscosity of the
 * internal group, or 0 for the model's own. */
double bmc_thermal_gas_intake(const struct bmc_thermal_film *f, const struct bmc_thermal_air *a,
			      const struct bmc_thermal_geom *g, double t_gas, double t_film,
			      double mu_in);
/* (B6) near a gas temperature t_s (the corrected model, whose internal group has the gas's own
 * viscosity): its group rho_gas^2 / (T mu^2) = p^2 / (R^2 T^3 mu(T)^2) as c0 p^2 (1 + c1 u + c2 u^2),
 * u = (T - t_s) / t_s, to the second order (the third is below 35 |u|^3 relative, 3.5e-5 for the
 * < 1% a step moves T, 1.2e-5 after the intake's cube root; tests/test_thermal). A step's stages
 * evaluate it without the viscosity's root and divisions. */
struct bmc_thermal_intake_model {
	double t_s, inv_t_s, c0, c1, c2, pr;
};
void bmc_thermal_intake_model_init(const struct bmc_thermal_film *f, double r_gas, double t_s,
				   double pr_gas, struct bmc_thermal_intake_model *m);
/* The intake from the model at gas temperature t_gas, pressure p_pa, gravity g and conductivity k_gas. */
double bmc_thermal_intake_model_eval(const struct bmc_thermal_intake_model *m, double k_gas,
				     double a_eff, double p_pa, double g, double t_gas, double t_film);
/* 1e-4 K: (B6) then moves the gas by under 1 mK a step, inside the integrator's 3 mK a step */
#define BMC_THERMAL_BALANCE_TOL_K 1e-4
#define BMC_THERMAL_BALANCE_ITER 20
#define BMC_THERMAL_BALANCE_MAX_STEP_K 50.0
/* The film's heat capacity c_f m_f (J/K) of (10): the whole envelope (m_envelope_kg) in the
 * thesis model; the film of the inflated bubble, m_envelope a_surf / s_full, in the corrected one. */
double bmc_thermal_heat_capacity(const struct bmc_thermal_film *f, double m_envelope_kg,
				 double a_surf_m2, double s_full_m2);
/* Conductivity (W/(m K)) and Prandtl number of the lifting gas (enum bmc_gas) at t_k. */
void bmc_thermal_gas_props(int gas, double t_k, double *k, double *pr);
/* Dynamic viscosity (Pa s) of the lifting gas at t_k (Sutherland's law). */
double bmc_thermal_gas_viscosity(int gas, double t_k);

#endif
