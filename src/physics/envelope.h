/* The natural-shape (Yajima Sigma-shape) zero-pressure envelope: design and partly inflated geometry. */
#ifndef BMC_ENVELOPE_H
#define BMC_ENVELOPE_H

#define BMC_ENVELOPE_PROFILE_N 121
#define BMC_ENVELOPE_SHAPES_N 30   /* ascent shapes tabulated, x = (V/V_max)^(1/3) from 1 to 0.15 */
#define BMC_ENVELOPE_SHAPE_N 81    /* profile points of one ascent shape */

struct bmc_envelope_spec {
	double payload_mass_kg;   /* suspended mass (parachute and payload) */
	double film_thickness_m;
	double film_density_kgm3;
	double target_altitude_m; /* float altitude, geometric */
	double free_lift;         /* fraction of the gross weight */
	double gas_constant;      /* R of the lifting gas, J/(kg K) */
};

struct bmc_envelope {
	double volume_m3;         /* maximum (design) volume */
	double surface_area_m2;
	double envelope_mass_kg;
	double gas_mass_kg;       /* at launch, for the free lift */
	double total_mass_kg;     /* payload + envelope + gas */
	double gross_mass_kg;     /* payload + envelope */
	double max_radius_m;
	double height_m;
	double gore_length_m;
	double sigma;             /* Sigma_e of eq. (1) */
	double theta0_deg;        /* angle of the film from the axis at the base */
	double lambda_m;          /* (F / b)^(1/3) of eq. (A7) */
	int profile_n;
	double profile_r_m[BMC_ENVELOPE_PROFILE_N]; /* shape r(z) from base to apex */
	double profile_z_m[BMC_ENVELOPE_PROFILE_N];
	/* The ascent shapes (envelope_shape.c), solved once per design: at x_i = (V/V_max)^(1/3),
	 * equally spaced and decreasing from 1, r_max / (x r_design), the bubble's surface and the
	 * film around the gas / (x^2 A_design); the solution's ln(base angle) and zero-pressure level
	 * (scaled by lambda). shapes_n is 0 when they could not be solved. */
	int shapes_n;
	double shape_x[BMC_ENVELOPE_SHAPES_N], shape_r[BMC_ENVELOPE_SHAPES_N];
	double shape_s[BMC_ENVELOPE_SHAPES_N], shape_f[BMC_ENVELOPE_SHAPES_N];
	double shape_u[BMC_ENVELOPE_SHAPES_N], shape_z0[BMC_ENVELOPE_SHAPES_N];
};

struct bmc_mission;

/* The spec of the mission's balloon ([balloon] payload, film, float altitude, free lift, gas). */
void bmc_envelope_spec_from_mission(const struct bmc_mission *m, struct bmc_envelope_spec *spec);
/* Solves eqs. (1)-(2) by shooting on (l_s, theta0) and fills env. */
int bmc_envelope_design(const struct bmc_envelope_spec *spec, struct bmc_envelope *env, char **cause);
/* Helium mass whose net lift is (1 + free_lift) times the gross weight: rho_air/rho_gas = R_gas/R_air. */
double bmc_envelope_gas_mass(double gross_mass_kg, double free_lift, double gas_constant);

/* The partly inflated bubble that holds a gas volume, for drag, radiation and convection. */
struct bmc_envelope_geometry {
	double volume_m3;
	double max_radius_m;
	double top_area_m2;       /* pi r_max^2, the drag reference area */
	double surface_area_m2;   /* bubble surface */
	double effective_area_m2; /* convective area of the bubble and the folded film */
	double top_area_dlnv;     /* d ln(top_area) / d ln(volume) */
};

/* Geometry at gas volume v_m3, for an envelope whose maximum volume is env->volume_m3 * volume_factor.
 * Below full inflation Farley's bubble relations (D = 1.383 v^(1/3), A_s = 4.94 v^(2/3), bubble gore
 * 1.37 D, A_eff = 0.65 A_s + 0.35 A_s1 with A_s1 = A_full (1 - cos(pi L_b / L_gore)) / 2 the
 * deployed film); each relation is scaled up where it falls short of the design at full inflation
 * and capped by it otherwise, so every quantity is continuous and equals the design's (max radius
 * times volume_factor^(1/3), areas times volume_factor^(2/3)) at v = V_max. */
void bmc_envelope_geometry(const struct bmc_envelope *env, double volume_factor, double v_m3,
			   struct bmc_envelope_geometry *g);

/* The same, prepared once per envelope and volume factor (plain data, no allocation) so that each
 * evaluation costs one cbrt and one cos: for the flight's inner loop. */
struct bmc_envelope_bubble {
	double vmax_m3;
	double r_full_m, s_full_m2;
	double r_ratio, s_ratio, l_ratio; /* min(1, design / bubble relation at full inflation) */
	double inv_vmax, inv_r_ratio, inv_s_ratio, inv_l_ratio; /* their reciprocals, for the flight */
	const struct bmc_envelope *shapes; /* the solved ascent shapes, or NULL for the relations */
};

void bmc_envelope_bubble_init(const struct bmc_envelope *env, double volume_factor,
			      struct bmc_envelope_bubble *b);
void bmc_envelope_bubble_geometry(const struct bmc_envelope_bubble *b, double v_m3,
				  struct bmc_envelope_geometry *g);

/* The partly inflated natural shape around a gas volume below the maximum (envelope_shape.c): the
 * same gores carrying the same payload, floating in equilibrium (b V = payload + film weight), the
 * film gathered where the bubble is narrower than the design, the zero-pressure level inside the
 * bubble and the unfilled film hanging collapsed below it. */
struct bmc_envelope_shape {
	double volume_fraction;   /* V / V_max */
	double volume_m3;         /* integrated along the solved meridian */
	double max_radius_m;
	double top_area_m2;       /* pi r_max^2, the drag reference area of eq. (4) */
	double surface_area_m2;   /* the bubble's surface */
	double film_area_m2;      /* the film around the gas (gathered: above the surface when partial) */
	double height_m;          /* apex above the base fitting */
	double bubble_height_m;   /* apex above the bubble's bottom (r = 1% of r_max) */
	double tail_m;            /* film hanging below the bubble's bottom (arc length) */
	double zero_pressure_m;   /* zero-pressure level above the base fitting */
	double base_angle_deg;    /* film angle from the axis at the base fitting */
	double lift_ratio;        /* b / b_design at which this volume floats: 1 / volume fraction */
	double max_hoop_ratio;    /* largest r / r_design in the bubble (<= 1: no film stretched) */
	double closure_error;     /* the solved conditions' residual (scaled) */
	int profile_n;
	double profile_r_m[BMC_ENVELOPE_SHAPE_N]; /* base to apex along the gore, equal arc lengths */
	double profile_z_m[BMC_ENVELOPE_SHAPE_N];
};

/* Solves the shape at volume_fraction (0, 1] of the design's maximum volume, starting from the
 * design's nearest tabulated shape. For a volume factor k scale the lengths by k^(1/3). */
int bmc_envelope_shape_at(const struct bmc_envelope *env, double volume_fraction,
			  struct bmc_envelope_shape *sh, char **cause);
/* Solves the table of ascent shapes into env (bmc_envelope_design calls it); BMC_EFAIL with
 * env->shapes_n = 0 when no shape below full inflation could be solved. */
int bmc_envelope_shapes_build(struct bmc_envelope *env, char **cause);
/* The prepared geometry from the ascent shapes (falls back to the bubble relations when env has
 * no table: b->shapes is NULL then). */
void bmc_envelope_shapes_init(const struct bmc_envelope *env, double volume_factor,
			      struct bmc_envelope_bubble *b);
/* Geometry at gas volume v_m3 from the tabulated shapes: one cbrt, no allocation. */
void bmc_envelope_shapes_geometry(const struct bmc_envelope_bubble *b, double v_m3,
				  struct bmc_envelope_geometry *g);

#endif
