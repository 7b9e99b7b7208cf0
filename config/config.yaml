# vtolstudy configuration. Every key is documented in config/README.md and
# validated against workflow/schemas/config.schema.yaml before any job runs.
# A physical parameter is a mapping {value, unit, source, ref|note}; source is
# one of paper | assumed | identified | external. For `identified` entries,
# `value` is only the initial guess of the fit; the fitted value is written to
# results/ and reported.

vehicles: [vertigo, ducted]

vertigo:
  params:
    mass:          {value: 1.6,   unit: kg,     source: paper,   ref: "001 sec. 1.0"}
    g:             {value: 9.81,  unit: m s-2,  source: assumed, note: "standard gravity"}
    rho:           {value: 1.225, unit: kg m-3, source: assumed, note: "ISA sea level; the paper does not state the density"}
    prop_diameter: {value: 0.5,   unit: m,      source: paper,   ref: "001 sec. 1.0 (500 mm propellers)"}
    ref_length:    {value: 0.5,   unit: m,      source: paper,   ref: "001 sec. 2.0 (l = 0.5 m)"}
    wing_area:     {value: 0.24,  unit: m2,     source: paper,   ref: "001 sec. 2.0"}
    wingspan:      {value: 0.65,  unit: m,      source: paper,   ref: "001 sec. 1.0"}
    x_cg:          {value: 0.145, unit: m,      source: paper,   ref: "001 sec. 1.0 / 2.1.3 (CG 145 mm behind the leading edge)"}
    x_prop:        {value: 0.20,  unit: m,      source: assumed, note: "distance of the propeller disk ahead of the CG, arm of N_p (X_Np in Fig. 19); Fig. 2 is not in the text"}
    elevon_limit:  {value: 30.0,  unit: degree, source: paper,   ref: "001 sec. 2.1.4 / 5.0"}

  aero:
    # which coefficient set feeds trim and everything after it: paper | external
    coefficient_set: paper
    # lift law of the equilibrium: linear (Fig. 19, C_L = C_La*alpha_w + C_Ldm*dm, C_La = K_p)
    # or polhamus (eq. 1 plus C_Ldm*dm)
    lift_law: linear
    # elevon lift C_Ldm*dm in the lift law (Fig. 19, 4th equation): true; false is a diagnostic only
    elevon_lift: true
    paper:
      Kp:    {value: 2.6,   unit: rad-1, source: paper, ref: "001 eq. 1, sec. 2.1.1"}
      Kv:    {value: 1.25,  unit: rad-1, source: paper, ref: "001 eq. 1, sec. 2.1.1"}
      CD0:   {value: 0.054, unit: "1",   source: paper, ref: "001 eq. 2, sec. 2.1.2"}
      Ki:    {value: 0.29,  unit: "1",   source: paper, ref: "001 eq. 2, sec. 2.1.2"}
      xp:    {value: 0.25,  unit: "1",   source: paper, ref: "001 eq. 3, sec. 2.1.3"}
      xe:    {value: 0.40,  unit: "1",   source: paper, ref: "001 eq. 3, sec. 2.1.3"}
      CL_dm: {value: 1.1,   unit: rad-1, source: paper, ref: "001 sec. 2.1.4"}
      Cm_dm: {value: -0.32, unit: rad-1, source: paper, ref: "001 sec. 2.1.4"}
    # chord normalising Lamar's arms x_p, x_e: identified in calibrate from the
    # stated fact that C_m(CG) vanishes near 15 deg (claim V001-CM-ZERO)
    chord:   {value: 0.40, unit: m, source: identified, bounds: [0.15, 0.58], note: "initial guess; fitted to claim V001-CM-ZERO"}
    external:
      aspect_ratio: 1.75      # which digitized curve of data/external/low_ar_wings to fit
      alpha_max_deg: 15.0     # fit range upper bound (pre-separation, as the paper fits)
      alpha_min_deg: 0.0

  propulsion:
    # normal-force law: kN_momentum (below) | glauert (the paper's sec. 4.2 law reduced with the
    # paper's data: N_p = k_N T (V sin a / w0) ((V cos a + w)/w0) B(V/w0); k_N is then Glauert's
    # coefficient 0.365 (2/pi) C_T^2/eta_p, fitted to the same claim)
    normal_force_law: kN_momentum
    # N_p at the propeller hub: the in-plane velocity there is w - x_prop*q, so N_p damps pitch
    # (changes A only; no equilibrium has q != 0). Default true since issue 10: the paper's force acts
    # "at the centre of the propellers" (sec. 3.4) and "is opposed to the tangential speed component"
    # (sec. 4.2); the tangential speed at the hub includes x_prop*q
    hub_pitch_rate: true
    # N_p = k_N * (T / 2w) * V sin(alpha): the in-plane momentum of the flow through
    # the disk that the propeller removes (mass flow rho*A*V' = T/2w), k_N fitted
    k_N:  {value: 0.5, unit: "1", source: identified, bounds: [0.0, 3.0], note: "initial guess; fitted to the maximum elevon deflection (claim V001-DM-MAX)"}
    # electrical power P = T (V cos(alpha) + w) / eta
    eta:  {value: 0.5, unit: "1", source: identified, bounds: [0.05, 1.0], note: "initial guess; fitted to the hover input power (claim V001-P-HOVER)"}
    # power model (issue 19): actuator_disk (P = T (V cos a + w) / eta, eta fitted) | blade_element (the
    # fixed-pitch propeller below at the trim's thrust and inflow, the DC motor at 11.1 V: rpm, torque,
    # throttle, the physical power limit). Default and argument: config/README.md ("The propeller model")
    propeller_model: blade_element
    propeller:
      n_blades:    {value: 4,    unit: "1",   source: paper,    ref: "001 sec. 1.0: two-bladed contra-rotating propellers (2 x 2 blades on one 500 mm disk)"}
      chord_ratio: {value: 0.08, unit: "1",   source: external, note: "constant chord c/R; the mean c/R of small fixed-pitch propellers is 0.07-0.10 (UIUC propeller data, Brandt & Selig 2011, AIAA 2011-1255): solidity 4 x 0.08 / pi = 0.10"}
      pitch_ratio: {value: 0.5,  unit: "1",   source: external, note: "helical geometric pitch P/D; 'the propeller small fixed pitch that was set to improve hover flight performance' (001 sec. 3.1): the low end of the P/D 0.4-0.8 of the small propellers of Brandt & Selig 2011 (a 20x10 in), theta_75 = 12.0 deg"}
      root_cutout: {value: 0.15, unit: "1",   source: assumed,  note: "hub radius over tip radius"}
      cl0:         {value: 0.3,  unit: "1",   source: external, note: "section lift at zero angle of a cambered thin low-Reynolds propeller section (zero-lift angle about -3 deg; Brandt & Selig 2011)"}
      cl_alpha:    {value: 5.5,  unit: rad-1, source: external, note: "section lift slope at Re 5e4-1e5: about 0.88 of the thin-airfoil 2 pi"}
      cd0:         {value: 0.02, unit: "1",   source: external, note: "minimum section drag at low Reynolds number (0.015-0.03)"}
      cd2:         {value: 0.02, unit: "1",   source: assumed,  note: "drag rise c_d = cd0 + cd2 c_l^2"}
    motor:
      voltage:         {value: 11.1, unit: V,   source: paper,    ref: "001 sec. 3.2: Voltage was held constant at 11.1 V for both motors"}
      n_motors:        {value: 2,    unit: "1", source: paper,    ref: "001 sec. 1.0: each propeller is powered by its own electric motor; the same throttle to both"}
      kv:              {value: 40.0, unit: rad s-1 V-1, source: identified, bounds: [10.0, 200.0], note: "speed constant (40 rad s-1 V-1 = 382 rpm V-1), initial guess; fitted to the hover input power (claim V001-P-HOVER)"}
      resistance:      {value: 0.12, unit: ohm, source: external, note: "winding plus ESC resistance of a 150-300 W outrunner (manufacturers' data sheets: 0.05-0.2 ohm)"}
      no_load_current: {value: 0.6,  unit: A,   source: external, note: "no-load current of such a motor at 10 V (data sheets: 0.4-1.2 A)"}

  trim:
    V_start: 0.1     # m s-1
    V_stop: 13.0     # m s-1
    V_step: 0.2      # m s-1
    tol: 1.0e-10     # residual 2-norm required for a point to count as converged
    max_iter: 200

  tunnel:
    # the sec. 3 wind-tunnel condition (rule tunnel -> results/vertigo/tunnel.nc): lift = weight and
    # drag = 0 balanced on the speed grid of vertigo.trim, flaps fixed, pitching moment left unbalanced
    delta_m: {value: 0.0, unit: degree, source: paper, ref: "001 sec. 3.0: flaps set at 0 deg for the whole test"}

  dynamics:
    # parameters of the nonlinear model that the equilibrium does not need;
    # identified in `identify` from the 13 m/s eigenvalues (claims V001-EIG13-*)
    Iy:   {value: 0.03, unit: kg m2, source: identified, bounds: [0.005, 0.5], note: "pitch inertia; initial guess m L^2/12 with L = 0.5 m"}
    Cm_q: {value: -1.0, unit: rad-1, source: identified, bounds: [-50.0, 0.0], note: "pitch damping, M_q = rho A l^2 V_R Cm_q q / 4"}
    fit_speed: 13.0          # m s-1, the trim point whose eigenvalues are fitted
    # what the command delta_x is: thrust (N, the thrust itself, as Fig. 19 writes it) or
    # power (W: the thrust then falls with the axial inflow, as a fixed-throttle propeller's does).
    # Default power since issue 10: "Voltage was held constant at 11.1 V for both motors" (sec. 3.2),
    # "the same throttle to both motors" (sec. 1.0): delta_x is a throttle at constant voltage
    # The stronger argument (issue 18): the printed hover set (sec. 7.0, lambda_0.1) has a single zero
    # root; a thrust command adds a second near-zero root at hover (the speed mode is neutral when the
    # thrust does not fall with the axial inflow), the power command does not
    thrust_input: throttle
    starts: [[0.01, -0.1], [0.03, -1.0], [0.1, -5.0], [0.3, -20.0]]   # (Iy, Cm_q) multi-start, deterministic

  # uncertainty propagation and global sensitivity (rules uq_chunk, uq_gather, uq_sobol;
  # results/vertigo/uq/). Laws: fit (normal with the covariance of the calibration artifact,
  # correlated fit parameters jointly), printed (the printed precision, half a unit of the last
  # digit: uniform, or normal with the same variance), range (uniform on [low, high], assumed).
  uncertainty:
    n_samples: 1000        # propagation samples
    seed: 20111            # of the sampling (LHS / Sobol scrambling) and of the Sobol design
    method: lhs            # lhs | sobol (scipy.stats.qmc)
    chunks: 1              # propagation jobs (scatter; 1: none, computed in uq_gather/uq_sobol, issue 27); the result does not depend on it
    sobol:
      base_samples: 256    # Saltelli base samples N (power of 2): N (k + 2) runs for k factors
      bootstrap: 200       # bootstrap resamples of the confidence intervals
      conf_level: 0.95
    inputs:
      Kp:     {law: printed, dist: uniform}
      Kv:     {law: printed, dist: uniform}
      CD0:    {law: printed, dist: uniform}
      Ki:     {law: printed, dist: uniform}
      xp:     {law: printed, dist: uniform}
      xe:     {law: printed, dist: uniform}
      CL_dm:  {law: printed, dist: uniform}
      Cm_dm:  {law: printed, dist: uniform}
      # calibration targets (issue 18): each drawn uniformly within its own tolerance; the calibrated
      # parameters (chord, k_N, eta, Iy, Cm_q) are then re-solved in every sample from the drawn targets
      # and the other inputs (vtolstudy.vertigo.recalibrate), never drawn on their own
      V001-CM-ZERO:   {law: target}
      V001-DM-MAX:    {law: target}
      V001-P-HOVER:   {law: target}
      # Iy, Cm_q (issue 28): the 13 m/s fit is rejected (chi2_red ~2500, Cm_q on its bound), so they are
      # drawn uniformly over the identification's model-form range (refits to every subset of the
      # V001-EIG13-* targets that determines them: identified.nc Iy_range, Cm_q_range), not re-solved
      # from targets drawn within their tolerances (that spread measured the tolerances only)
      Iy:     {law: model_form}
      Cm_q:   {law: model_form}
      mass:   {law: printed, dist: uniform}
      x_cg:   {law: printed, dist: uniform}
      x_prop: {law: range, low: 0.15, high: 0.25, source: assumed, note: "the arm of N_p is not printed (Fig. 2 is not in the text); +-5 cm around the assumed 0.20 m"}


  lqr:
    # one Q and one R for every design point (paper sec. 8); the paper does not print them.
    # Bryson's rule: 1/(acceptable excursion)^2 with du = dw = 1 m/s, dq = 0.5 rad/s,
    # dtheta = 0.1 rad, dT = 5 N, d(dm) = 0.5 rad; z gets a weak weight (time constant
    # of tens of seconds) so every closed loop is strictly stable without holding altitude.
    # delta_x is the electrical power (thrust_input: power): dT = 5 N at hover is dP = 1.5 (P/T) dT
    # = 1.5 (170 W / 15.7 N) 5 N = 80 W, so R = 1/80^2 = 1.5e-4 W-2 (0.04 N-2 for the thrust command)
    Q_diag: {u: 1.0, w: 1.0, q: 4.0, theta: 100.0, z: 1.0e-4}
    R_diag: {delta_x: 80.0, delta_m: 4.0}
    source: assumed
    note: "Bryson's rule weights; the paper gives no Q, R"

  simulate:
    V_start: 13.0          # m s-1, the initial equilibrium
    V_switch: 3.0          # m s-1, switch to the hover controller (paper sec. 9)
    ramp_duration: 13.0    # s, ramp 13 -> 3 m/s (paper Fig. 32 text: 'from 0 to 13 s')
    duration: 25.0         # s
    shape: linear          # linear | cosine ('a linear non optimised open loop trajectory order')
    max_power: {value: 300.0, unit: W, source: assumed, note: "electrical power limit of both motors; gives the thrust bound through eta"}
    thrust_min: {value: 0.5, unit: N, source: assumed, note: "lowest thrust the motors hold (keeps the actuator-disk model defined)"}
    actuator_tau: {value: 0.05, unit: s, source: assumed, note: "first-order lag of thrust and elevon (0 = none)"}
    noise_std: {}          # per-state sensor noise, e.g. {q: 0.01, theta: 0.005} (rad s-1, rad); empty = none
    noise_seed: 20081     # fixed seed of the sensor noise
    sample_time: 0.02      # s, output step and noise hold
    # hand-over to the hover controller at the switch: abrupt (gain and reference step to hover) |
    # blend (bumpless: reference continues along the trim table from V_switch to hover and the gain
    # blends to the hover gain over `window`, cosine weight). Default blend since issue 10 (sec. 9.0:
    # "At 3 m s-1 a commutation method is applied", "one short oscillation phase")
    handover:
      mode: blend
      # sec. 9.0: the switch at 13 s and "hover flight in second 15" put the hand-over at about 2 s; the
      # window is set from that sentence, so V001-SIM-T-HOVER is an input of the model (role setting, not
      # counted); the ramp's rate continued from 3 m/s to hover (3.8 s, the default before
      # this wave) is run as variant handover_4s, and 1 s as handover_1s
      window: {value: 2.0, unit: s, source: paper, ref: "001 sec. 9.0: commutation at 13 s ('from 0 to 13 s'), 'hover flight in second 15': 15 - 13 = 2 s; V001-SIM-T-HOVER becomes a setting"}
    method: RK45
    rtol: 1.0e-8
    atol: 1.0e-10
    max_step: 0.02         # s

  # trajectory optimisation (issue 24; rule optimise_transition -> results/vertigo/optimal.nc, tracked by
  # rule track_optimum -> results/vertigo/sim_optimal.nc): trapezoidal collocation (CasADi + IPOPT) from the
  # vertigo.simulate.V_start trim to the hover trim; thrust_min and max_power are vertigo.simulate's
  optimise:
    mesh_intervals: 20         # intervals of the first, coarse uniform mesh (refined where the error needs it)
    mesh_tol: 1.0e-2           # relative mesh error wanted; above it a round refines the mesh (max_rounds)
    max_rounds: 5              # solves per case at most: adaptive refinement (issue 29) while the mesh error exceeds mesh_tol
    max_iter: 200              # IPOPT iterations per solve
    stall_angle:  {value: 23.0, unit: degree, source: paper, ref: "001 sec. 2.1.1 (sharp stall at 23 deg)"}
    stall_margin: {value: 3.0, unit: degree, source: assumed, note: "alpha_w <= 20 deg: the closed-loop simulation's own bound in sec. 9 ('always inferior to 20 deg')"}
    theta_min:    {value: -10.0, unit: degree, source: assumed, note: "no nose-down dive below level flight"}
    theta_max:    {value: 100.0, unit: degree, source: assumed, note: "at most 10 deg past the vertical"}
    q_max:        {value: 60.0, unit: degree s-1, source: assumed, note: "pitch-rate bound of a small airframe (the paper's Fig. 32 stays within tens of deg/s)"}
    tf_min: 2.0                # s, bounds of the free final time
    tf_max: 30.0
    tf_guess: 13.0             # s, the warm start's ramp (the paper's 13 s ramp)
    scales: {time: 10.0, altitude: 1.0, acceleration: 1.0}   # s, m, m s-2: objective normalisation
    regularisation: {value: 1.0e-3, unit: "1", source: assumed, note: "weight of the integral of the squared control rate (scaled by 5 N and 0.5 rad): makes the weighted sums well posed"}
    pareto_weights: [0.05, 0.3, 0.7, 0.95]   # weight w of time in w t_f/10 s + (1 - w) dh/1 m
    acceleration_tf: {value: 15.0, unit: s, source: assumed, note: "fixed time of the minimum-acceleration solution, the paper's hover time (so its time to hover is not a finding)"}

  # robustness of the gain schedule (issue 24; rule robustness -> results/vertigo/robustness.nc)
  robustness:
    every: 10                  # evaluate every 10th design point (and the last) and the midpoint after each
    omega: {min: 1.0e-3, max: 1.0e+3, points: 300}   # rad s-1 grid of the disk margins
    mu_points: 40              # points of the mu upper bound's grid over the same range (plus w = 0; AB13MD is costly)
    max_samples: 200           # uncertainty samples (of results/vertigo/uq/propagation.nc) in the stability fraction
    search_directions: 40      # random directions of the destabilising search (plus box vertices and axes)
    seed: 2024                 # of those directions
    sigma_multiple: {value: 2.0, unit: "1", source: assumed, note: "half-range of I_y, C_mq, k_N in the LFT: this many fit standard errors (identified.nc, propulsion.nc)"}
    x_prop_range:   {value: 0.05, unit: m, source: assumed, note: "as vertigo.uncertainty.inputs.x_prop: +-5 cm"}
    airspeed_range: {value: 1.0, unit: m s-1, source: assumed, note: "speed error of the schedule's input: half of a 2 m/s band"}

  # Model variants (issue 10): name -> overrides of the blocks above, merged key by key (a tagged
  # parameter is replaced whole). Each runs the chain under results/vertigo/variants/<name>/ and gets
  # its own validation table; only `default` (the config itself, no override) feeds the headline.
  # The report's ablation table shows every variant. Defaults and their argument: config/README.md.
  variants:
    default: {}
    lift_polhamus:
      note: "the other lift law in the equilibrium: eq. 1 (Polhamus) plus C_Ldm dm (was rule trim_alt)"
      aero: {lift_law: polhamus}
    np_glauert:
      note: "the paper's own N_p law (Glauert, sec. 4.2), reduced with the paper's data; coefficient fitted to V001-DM-MAX"
      propulsion: {normal_force_law: glauert}
    np_cg:
      note: "N_p without the hub pitch-rate term (the in-plane velocity of the CG): the behaviour before issue 10"
      propulsion: {hub_pitch_rate: false}
    thrust_command:
      note: "delta_x is the thrust itself (Fig. 19's T), no inflow dependence: the behaviour before issue 10"
      dynamics: {thrust_input: thrust}
      lqr: {R_diag: {delta_x: 0.04}}
    no_elevon_lift:
      note: "diagnostic only: the lift law without C_Ldm dm (the paper's Fig. 19 has it)"
      aero: {elevon_lift: false}
    external_coefficients:
      note: "the coefficient set fitted to the external inverse-Zimmerman wind-tunnel data"
      aero: {coefficient_set: external}
    actuator_disk:
      note: "the actuator-disk power model P = T (V cos a + w) / eta with eta fitted to V001-P-HOVER and delta_x the electrical power (the default before issue 29)"
      propulsion: {propeller_model: actuator_disk}
      # delta_x is the electrical power: dT = 5 N at hover is dP = 1.5 (P/T) dT = 80 W, R = 1/80^2
      dynamics: {thrust_input: power}
      lqr: {R_diag: {delta_x: 1.5e-4}}
    np_blade_element:
      note: "N_p = k_N H, H the in-plane force of the fixed-pitch blade elements (of the default propeller); k_N fitted to V001-DM-MAX like the other laws"
      propulsion:
        normal_force_law: blade_element
        k_N: {value: 10.0, unit: "1", source: identified, bounds: [0.0, 60.0], note: "initial guess; the scale of the blade-element H-force fitted to the maximum elevon deflection (claim V001-DM-MAX)"}
    abrupt_handover:
      note: "the hover controller takes over in one step at the switch (gain and reference): the behaviour before issue 10"
      simulate: {handover: {mode: abrupt}}
    # issue 18: the hand-over window is set from sec. 9.0 (switch at 13 s, hover "in second 15": 2 s, the
    # default); the paper calls a smooth commutation future work, so the window is also run at 1 s and at
    # 4 s (the ramp's rate continued to hover, the default before) side by side; the hover time
    # V001-SIM-T-HOVER follows the window
    handover_1s:
      note: "hand-over window 1 s (the default is 2 s, sec. 9.0)"
      simulate: {handover: {window: {value: 1.0, unit: s, source: assumed, note: "variant of the window"}}}
    handover_4s:
      note: "hand-over window 4 s: the ramp's rate (10 m/s in 13 s) continued from 3 m/s to hover takes 3.8 s (the default before issue 18)"
      simulate: {handover: {window: {value: 4.0, unit: s, source: assumed, note: "the ramp's rate continued from 3 m/s to hover takes 3.8 s"}}}

# ---- report ----
report:
  title: "vtolstudy: reproduction of two VTOL flight-dynamics studies"
  # artifacts ("vehicle/name") the report may do without: if one is absent the report
  # says it is missing instead of failing (all others are required)
  optional_artifacts: [vertigo/sim_transition, ducted/audit, ducted/sim_pitch_pulse]

# ---- ducted-fan VTOL (paper 000) ----
ducted:
  # the paper's tables as data (data/ducted/, provenance in data/sources.yaml)
  data:
    table1: data/ducted/table1_parameters.csv       # rotor geometry, Cla, hover eta
    table2: data/ducted/table2_derivatives.csv      # hover stability derivatives (derivatives form)
    table3: data/ducted/table3_transition_trim.csv  # audit only
    table4: data/ducted/table4_transition_eigenvalues.csv  # audit only

  params:
    rho:    {value: 1.225, unit: kg m-3, source: assumed, note: "ISA sea level; the paper does not state the density"}
    g:      {value: 9.81,  unit: m s-2,  source: assumed, note: "standard gravity (2 decimals, as the Vertigo block)"}
    Iy:     {value: 0.85,  unit: kg m2,  source: paper,   ref: "000 Full-Vehicle Flight Dynamics Model: hover (theta_duct = 90 deg) Iy; held at every pitch of the sweep although the paper says Iy depends on theta_duct"}
    l_duct: {value: 0.60,  unit: m,      source: assumed, note: "arm of the thrust duct behind the CG; only l_fan/l_duct is identified (trim_hover), l_fan = ratio * l_duct. Enters only the control matrix B"}

  bemt:
    r_c: {value: 0.6, unit: "1", source: paper, ref: "000 Introduction / BEMT: characteristic station r/R = 0.6"}
    a:   {value: 1.0, unit: "1", source: paper, ref: "000 lower rotor: the duct prevents wake contraction, neck coefficient a = 1"}
    # eta(V) piecewise linear in the axial freestream speed; the V = 0 point is Table 1's hover
    # value, the points below are the breakpoints beyond hover (the paper gives none)
    eta_fan:
      - {V: 10.0, value: 1.0, unit: "1", source: assumed, note: "lip suction thrust assumed to vanish linearly by 10 m/s"}
      - {V: 20.0, value: 1.0, unit: "1", source: assumed, note: "no lip effect at cruise speeds"}
    eta_duct:
      - {V: 10.0, value: 1.0, unit: "1", source: assumed, note: "lip suction thrust assumed to vanish linearly by 10 m/s"}
      - {V: 20.0, value: 1.0, unit: "1", source: assumed, note: "no lip effect at cruise speeds"}
    # rotor-speed grids of the thrust curves (rpm); their ends bound the hover rotor-speed solve
    rpm_fan:  {start: 500.0,  stop: 6000.0,  step: 100.0}
    rpm_duct: {start: 5000.0, stop: 100000.0, step: 1000.0}
    V_axial: [0.0, 2.0, 5.0, 10.0]   # m s-1, axial freestream speeds of the thrust curves

  hover:
    theta_start: -5.0    # degree, pitch sweep of the paper's hover root locus (-5 to +10 deg)
    theta_stop: 10.0     # degree
    theta_step: 0.5      # degree
    tol: 1.0e-10         # N, residual 2-norm for a converged hover point
    theta_duct_min: {value: 0.0,   unit: degree, source: assumed, note: "duct thrust straight ahead"}
    theta_duct_max: {value: 120.0, unit: degree, source: assumed, note: "the paper gives no deflection range; its own sweep to theta = -5 deg needs theta_duct = 113 deg (a nose-down hover needs the duct to push aft), so 90 deg would exclude every negative pitch"}
    calibration_theta: 0.0   # degree, pitch of the published nominal hover (claims D000-HOV-*)
    mass:      {value: 9.0, unit: kg,  source: identified, bounds: [0.5, 100.0], note: "initial guess; fitted to the nominal hover thrusts (claims D000-HOV-TFAN, -TDUCT, -THDUCT)"}
    arm_ratio: {value: 0.3, unit: "1", source: identified, bounds: [0.01, 10.0], note: "l_fan/l_duct; initial guess; fitted with the mass"}

  linear:
    # control inputs of B: rotor speeds (rad s-1) and duct deflection (rad); control derivatives
    # from the BEMT thrust slopes dT/dOmega at the hover rotor speeds and the hover balance
    # (assumed: no CG shift with the deflection, fan thrust along -z, duct thrust along its axis)
    inputs: [Omega_fan, Omega_duct, theta_duct]

  lqr:
    # Bryson's rule 1/(acceptable excursion)^2: du 1 m/s, dw 0.5 m/s, dq 0.35 rad/s (20 deg/s),
    # dtheta 0.087 rad (5 deg); dOmega_fan 35 rad/s and dOmega_duct 700 rad/s (10 % of hover),
    # dtheta_duct 0.175 rad (10 deg)
    Q_diag: {u: 1.0, w: 4.0, q: 8.2, theta: 131.0}
    R_diag: {Omega_fan: 8.2e-4, Omega_duct: 2.0e-6, theta_duct: 32.8}
    source: assumed
    note: "Bryson's rule weights; the paper gives no controller"

  audit:
    theta_transition: {value: 5.0,  unit: degree, source: paper,   ref: "000 Transition Equilibrium: pitch fixed at 5 deg"}
    wing_area_min:    {value: 0.3,  unit: m2,     source: assumed, note: "plausible wing area of a 9.3 kg VTOL fixed-wing (wing loading 8-30 kg/m2)"}
    wing_area_max:    {value: 1.2,  unit: m2,     source: assumed, note: "plausible wing area, generous upper end"}
    CL_max:           {value: 1.5,  unit: "1",    source: assumed, note: "generous maximum lift coefficient of a small-UAV wing"}
    CD_max:           {value: 0.15, unit: "1",    source: assumed, note: "generous wing-fuselage drag coefficient at 5 deg"}
    LD_min:           {value: 3.0,  unit: "1",    source: assumed, note: "lowest credible lift-to-drag ratio of a wing at 5 deg"}
    u_star:           {value: 10.0, unit: m s-1,  source: assumed, note: "trim state of the B-matrix check (any non-zero u*, w*, theta*)"}
    w_star:           {value: 1.0,  unit: m s-1,  source: assumed, note: "trim state of the B-matrix check"}
    theta_star:       {value: 5.0,  unit: degree, source: assumed, note: "trim state of the B-matrix check"}

  sim:
    theta_trim: 0.0      # degree, hover point of the pulse (a point of the hover sweep)
    pulse_deg: {value: 2.0, unit: degree, source: paper, ref: "000 Hover Stability: 2 deg initial pitch perturbation of the tethered test"}
    duration: 30.0       # s
    dt: 0.02             # s, output step
    method: DOP853       # scipy.integrate.solve_ivp method
    rtol: 1.0e-9
    atol: 1.0e-12
