$schema: "https://json-schema.org/draft/2020-12/schema"
description: vtolstudy configuration (config/config.yaml). Every key is documented in config/README.md.
type: object

definitions:
  param:
    type: object
    description: a physical parameter tagged with where it comes from
    required: [value, source]
    properties:
      value: {type: number}
      unit: {type: string}
      source: {type: string, enum: [paper, assumed, identified, external]}
      ref: {type: string}
      note: {type: string}
      bounds:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
      converted_from: {type: string, description: "written by the config layer (vtolstudy.configcheck) when it converts a compatible unit to the key's own"}
      plausible_override: {type: string, minLength: 1, description: "why a value outside the plausible range of vtolstudy.configcheck.plausible.PLAUSIBLE is meant (issue 31)"}
    additionalProperties: false
  positive_param:
    allOf:
      - $ref: "#/definitions/param"
      - properties:
          value: {type: number, exclusiveMinimum: 0}
  lqr_block:
    type: object
    description: "LQR weights, checked in full (symmetry, definiteness, names) by vtolstudy.linear.lqr.weights_from_spec"
    properties:
      Q_diag:
        type: [object, array]
        items: {type: number, minimum: 0}
        additionalProperties: {type: number, minimum: 0}
      R_diag:
        type: [object, array]
        items: {type: number, exclusiveMinimum: 0}
        additionalProperties: {type: number, exclusiveMinimum: 0}
      Q: {$ref: "#/definitions/weight_matrix"}
      R: {$ref: "#/definitions/weight_matrix"}
      design_points: {type: array, items: {type: number}}
      source: {type: string, enum: [paper, assumed, identified, external]}
      ref: {type: string}
      note: {type: string}
    additionalProperties: false
  weight_matrix:
    type: object
    required: [order, matrix]
    properties:
      order: {type: array, items: {type: string}}
      matrix: {type: array, items: {type: array, items: {type: number}}}
    additionalProperties: false
  modes_block:
    type: object
    description: "settings of the generic modes rule (workflow/scripts/modes.py)"
    properties:
      state_scale:
        type: [object, array]
        items: {type: number, exclusiveMinimum: 0}
        additionalProperties: {type: number, exclusiveMinimum: 0}
      source: {type: string, enum: [paper, assumed, identified, external]}
      ref: {type: string}
      note: {type: string}
    additionalProperties: false

properties:
  vehicles:
    type: array
    description: "vertigo, ducted, or names of generic_vehicles (checked by vtolstudy.configcheck)"
    items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
    uniqueItems: true
    minItems: 1

  # ---- vertigo (paper 001) ----
  vertigo:
    type: object
    required: [params, aero, propulsion, trim, tunnel, dynamics, lqr, simulate]
    properties:
      params:
        type: object
        required: [mass, g, rho, prop_diameter, ref_length, wing_area, wingspan, x_cg, x_prop, elevon_limit]
        properties:
          mass: {$ref: "#/definitions/positive_param"}
          g: {$ref: "#/definitions/positive_param"}
          rho: {$ref: "#/definitions/positive_param"}
          prop_diameter: {$ref: "#/definitions/positive_param"}
          ref_length: {$ref: "#/definitions/positive_param"}
          wing_area: {$ref: "#/definitions/positive_param"}
          wingspan: {$ref: "#/definitions/positive_param"}
          x_cg: {$ref: "#/definitions/param"}
          x_prop: {$ref: "#/definitions/param"}
          elevon_limit: {$ref: "#/definitions/positive_param"}
        additionalProperties: false
      aero:
        type: object
        required: [coefficient_set, lift_law, paper, chord, external]
        properties:
          coefficient_set: {type: string, enum: [paper, external]}
          lift_law: {type: string, enum: [linear, polhamus]}
          elevon_lift: {type: boolean}
          paper:
            type: object
            required: [Kp, Kv, CD0, Ki, xp, xe, CL_dm, Cm_dm]
            properties:
              Kp: {$ref: "#/definitions/param"}
              Kv: {$ref: "#/definitions/param"}
              CD0: {$ref: "#/definitions/param"}
              Ki: {$ref: "#/definitions/param"}
              xp: {$ref: "#/definitions/param"}
              xe: {$ref: "#/definitions/param"}
              CL_dm: {$ref: "#/definitions/param"}
              Cm_dm: {$ref: "#/definitions/param"}
            additionalProperties: false
          chord: {$ref: "#/definitions/positive_param"}
          external:
            type: object
            required: [aspect_ratio, alpha_max_deg, alpha_min_deg]
            properties:
              aspect_ratio: {type: number, enum: [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]}
              alpha_max_deg: {type: number, exclusiveMinimum: 0, maximum: 30}
              alpha_min_deg: {type: number, minimum: -10, maximum: 10}
            additionalProperties: false
        additionalProperties: false
      propulsion:
        type: object
        required: [k_N, eta]
        properties:
          k_N: {$ref: "#/definitions/param"}
          eta: {$ref: "#/definitions/param"}
          normal_force_law: {type: string, enum: [kN_momentum, glauert, blade_element]}
          hub_pitch_rate: {type: boolean}
          propeller_model: {type: string, enum: [actuator_disk, blade_element]}
          propeller:
            type: object
            description: "fixed-pitch blade-element propeller (vtolstudy.vertigo.bladeelement), issue 19"
            required: [n_blades, chord_ratio, pitch_ratio, root_cutout, cl0, cl_alpha, cd0, cd2]
            propertyNames: {enum: [n_blades, chord_ratio, pitch_ratio, root_cutout, cl0, cl_alpha, cd0, cd2]}
            additionalProperties: {$ref: "#/definitions/param"}
          motor:
            type: object
            description: "DC motor at constant voltage (vtolstudy.vertigo.bladeelement.DCMotor), issue 19"
            required: [voltage, kv, resistance, no_load_current, n_motors]
            propertyNames: {enum: [voltage, kv, resistance, no_load_current, n_motors]}
            additionalProperties: {$ref: "#/definitions/param"}
        additionalProperties: false
      trim:
        type: object
        required: [V_start, V_stop, V_step, tol, max_iter]
        properties:
          V_start: {type: number, exclusiveMinimum: 0}
          V_stop: {type: number, exclusiveMinimum: 0}
          V_step: {type: number, exclusiveMinimum: 0}
          tol: {type: number, exclusiveMinimum: 0}
          max_iter: {type: integer, minimum: 1}
        additionalProperties: false
      tunnel:
        type: object
        required: [delta_m]
        properties:
          delta_m: {$ref: "#/definitions/param"}
        additionalProperties: false
      dynamics:
        type: object
        required: [Iy, Cm_q, fit_speed, starts, thrust_input]
        properties:
          Iy: {$ref: "#/definitions/positive_param"}
          Cm_q: {$ref: "#/definitions/param"}
          fit_speed: {type: number, exclusiveMinimum: 0}
          thrust_input: {type: string, enum: [thrust, power, throttle]}
          starts:
            type: array
            minItems: 1
            items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        additionalProperties: false
      lqr: {$ref: "#/definitions/lqr_block"}
      modes: {$ref: "#/definitions/modes_block"}
      simulate:
        type: object
        required: [V_start, V_switch, ramp_duration, duration, shape, max_power, thrust_min, actuator_tau,
                   noise_std, noise_seed, sample_time, method, rtol, atol, max_step]
        properties:
          V_start: {type: number, exclusiveMinimum: 0}
          V_switch: {type: number, exclusiveMinimum: 0}
          ramp_duration: {type: number, exclusiveMinimum: 0}
          duration: {type: number, exclusiveMinimum: 0}
          shape: {type: string, enum: [linear, cosine]}
          max_power: {$ref: "#/definitions/positive_param"}
          thrust_min: {$ref: "#/definitions/positive_param"}
          actuator_tau: {$ref: "#/definitions/param"}
          noise_std:
            type: object
            propertyNames: {enum: [u, w, q, theta, z]}
            additionalProperties: {type: number, minimum: 0}
          noise_seed: {type: integer, minimum: 0}
          sample_time: {type: number, exclusiveMinimum: 0}
          method: {type: string, enum: [RK45, RK23, DOP853, Radau, BDF, LSODA]}
          handover:
            type: object
            description: "hand-over to the hover controller at the switch (issue 10)"
            required: [mode]
            properties:
              mode: {type: string, enum: [abrupt, blend]}
              window: {$ref: "#/definitions/param"}
            additionalProperties: false
          rtol: {type: number, exclusiveMinimum: 0}
          atol: {type: number, exclusiveMinimum: 0}
          max_step: {type: number, exclusiveMinimum: 0}
        additionalProperties: false
      optimise:
        type: object
        description: "trajectory optimisation (issue 24, vtolstudy.vertigo.optimise)"
        required: [mesh_intervals, mesh_tol, max_rounds, max_iter, stall_angle, stall_margin, theta_min, theta_max,
                   q_max, tf_min, tf_max, tf_guess, scales, regularisation, pareto_weights, acceleration_tf]
        properties:
          mesh_intervals: {type: integer, minimum: 4}
          mesh_tol: {type: number, exclusiveMinimum: 0}
          max_rounds: {type: integer, minimum: 1}
          max_iter: {type: integer, minimum: 1}
          stall_angle: {$ref: "#/definitions/positive_param"}
          stall_margin: {$ref: "#/definitions/param"}
          theta_min: {$ref: "#/definitions/param"}
          theta_max: {$ref: "#/definitions/param"}
          q_max: {$ref: "#/definitions/positive_param"}
          tf_min: {type: number, exclusiveMinimum: 0}
          tf_max: {type: number, exclusiveMinimum: 0}
          tf_guess: {type: number, exclusiveMinimum: 0}
          scales:
            type: object
            required: [time, altitude, acceleration]
            properties:
              time: {type: number, exclusiveMinimum: 0}
              altitude: {type: number, exclusiveMinimum: 0}
              acceleration: {type: number, exclusiveMinimum: 0}
            additionalProperties: false
          regularisation: {$ref: "#/definitions/param"}
          pareto_weights:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          acceleration_tf: {$ref: "#/definitions/param"}
        additionalProperties: false
      robustness:
        type: object
        description: "robustness of the gain schedule (issue 24, vtolstudy.vertigo.robustness)"
        required: [every, omega, mu_points, max_samples, search_directions, seed, sigma_multiple, x_prop_range, airspeed_range]
        properties:
          every: {type: integer, minimum: 1}
          mu_points: {type: integer, minimum: 2}
          omega:
            type: object
            required: [min, max, points]
            properties:
              min: {type: number, exclusiveMinimum: 0}
              max: {type: number, exclusiveMinimum: 0}
              points: {type: integer, minimum: 2}
            additionalProperties: false
          max_samples: {type: integer, minimum: 1}
          search_directions: {type: integer, minimum: 0}
          seed: {type: integer, minimum: 0}
          sigma_multiple: {$ref: "#/definitions/positive_param"}
          x_prop_range: {$ref: "#/definitions/positive_param"}
          airspeed_range: {$ref: "#/definitions/positive_param"}
        additionalProperties: false
      variants:
        type: object
        description: "model variants: name -> overrides of the default vertigo config, merged key by key
          (a tagged parameter is replaced whole); the merged config is validated against this schema too"
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties:
          type: object
          properties:
            note: {type: string}
            params:
              type: object
              propertyNames: {enum: [mass, g, rho, prop_diameter, ref_length, wing_area, wingspan, x_cg, x_prop, elevon_limit]}
              additionalProperties: {$ref: "#/definitions/param"}
            aero:
              type: object
              properties:
                coefficient_set: {}
                lift_law: {}
                elevon_lift: {}
                paper:
                  type: object
                  propertyNames: {enum: [Kp, Kv, CD0, Ki, xp, xe, CL_dm, Cm_dm]}
                  additionalProperties: {$ref: "#/definitions/param"}
                chord: {$ref: "#/definitions/param"}
                external:
                  type: object
                  propertyNames: {enum: [aspect_ratio, alpha_max_deg, alpha_min_deg]}
                  additionalProperties: {type: number}
              additionalProperties: false
            propulsion:
              type: object
              properties: {k_N: {$ref: "#/definitions/param"}, eta: {$ref: "#/definitions/param"}, normal_force_law: {},
                           hub_pitch_rate: {}, propeller_model: {},
                           propeller: {type: object, propertyNames: {enum: [n_blades, chord_ratio, pitch_ratio, root_cutout, cl0, cl_alpha, cd0, cd2]},
                                       additionalProperties: {$ref: "#/definitions/param"}},
                           motor: {type: object, propertyNames: {enum: [voltage, kv, resistance, no_load_current, n_motors]},
                                   additionalProperties: {$ref: "#/definitions/param"}}}
              additionalProperties: false
            trim:
              type: object
              propertyNames: {enum: [V_start, V_stop, V_step, tol, max_iter]}
              additionalProperties: {type: number}
            dynamics:
              type: object
              propertyNames: {enum: [Iy, Cm_q, fit_speed, starts, thrust_input]}
              additionalProperties: true    # keys closed above; values checked on the merged config
            lqr:
              type: object
              propertyNames: {enum: [Q_diag, R_diag, Q, R, design_points, source, ref, note]}
              additionalProperties: true    # keys closed above; values checked on the merged config
            simulate:
              type: object
              propertyNames: {enum: [V_start, V_switch, ramp_duration, duration, shape, max_power, thrust_min, actuator_tau,
                                     noise_std, noise_seed, sample_time, method, rtol, atol, max_step, handover]}
              additionalProperties: true    # keys closed above; values checked on the merged config
          additionalProperties: false
      uncertainty:
        type: object
        description: "uncertainty propagation and Sobol indices (config/README.md, vtolstudy.vertigo.uncertainty)"
        required: [n_samples, seed, method, chunks, sobol, inputs]
        properties:
          n_samples: {type: integer, minimum: 2}
          seed: {type: integer, minimum: 0}
          method: {type: string, enum: [lhs, sobol]}
          chunks: {type: integer, minimum: 1}
          sobol:
            type: object
            required: [base_samples, bootstrap, conf_level]
            properties:
              base_samples: {type: integer, minimum: 2}
              bootstrap: {type: integer, minimum: 10}
              conf_level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
            additionalProperties: false
          inputs:
            type: object
            minProperties: 1
            propertyNames: {enum: [mass, g, rho, prop_diameter, ref_length, x_cg, x_prop, k_N, eta,
                                   Kp, Kv, CD0, Ki, xp, xe, chord, CL_dm, Cm_dm, Iy, Cm_q,
                                   kv, motor_resistance, motor_no_load_current,
                                   V001-CM-ZERO, V001-DM-MAX, V001-P-HOVER, V001-EIG13-1, V001-EIG13-2,
                                   V001-EIG13-3RE, V001-EIG13-3IM]}
            additionalProperties:
              type: object
              required: [law]
              properties:
                law: {type: string, enum: [fit, printed, range, target, model_form]}
                group: {type: string}
                dist: {type: string, enum: [uniform, normal]}
                low: {type: number}
                high: {type: number}
                source: {type: string, enum: [paper, assumed, identified, external]}
                ref: {type: string}
                note: {type: string}
              additionalProperties: false
        additionalProperties: false
    additionalProperties: false

  # ---- ducted (paper 000) ----
  ducted:
    type: object
    required: [data, params, bemt, hover, linear, lqr, audit, sim]
    properties:
      data:
        type: object
        required: [table1, table2, table3, table4]
        properties:
          table1: {type: string, pattern: "^data/.+\\.csv$"}
          table2: {type: string, pattern: "^data/.+\\.csv$"}
          table3: {type: string, pattern: "^data/.+\\.csv$"}
          table4: {type: string, pattern: "^data/.+\\.csv$"}
        additionalProperties: false
      params:
        type: object
        required: [rho, g, Iy, l_duct]
        properties:
          rho: {$ref: "#/definitions/positive_param"}
          g: {$ref: "#/definitions/positive_param"}
          Iy: {$ref: "#/definitions/positive_param"}
          l_duct: {$ref: "#/definitions/positive_param"}
        additionalProperties: false
      bemt:
        type: object
        required: [r_c, a, eta_fan, eta_duct, rpm_fan, rpm_duct, V_axial]
        properties:
          r_c:
            allOf:
              - $ref: "#/definitions/param"
              - properties: {value: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}}
          a:
            allOf:
              - $ref: "#/definitions/param"
              - properties: {value: {type: number, exclusiveMinimum: 0, maximum: 1}}
          eta_fan: {$ref: "#/properties/ducted/definitions/eta_points"}
          eta_duct: {$ref: "#/properties/ducted/definitions/eta_points"}
          rpm_fan: {$ref: "#/properties/ducted/definitions/rpm_grid"}
          rpm_duct: {$ref: "#/properties/ducted/definitions/rpm_grid"}
          V_axial:
            type: array
            items: {type: number, minimum: 0}
            minItems: 1
        additionalProperties: false
      hover:
        type: object
        required: [theta_start, theta_stop, theta_step, tol, theta_duct_min, theta_duct_max, calibration_theta, mass, arm_ratio]
        properties:
          theta_start: {type: number, exclusiveMinimum: -90, exclusiveMaximum: 90}
          theta_stop: {type: number, exclusiveMinimum: -90, exclusiveMaximum: 90}
          theta_step: {type: number, exclusiveMinimum: 0}
          tol: {type: number, exclusiveMinimum: 0}
          theta_duct_min: {$ref: "#/definitions/param"}
          theta_duct_max: {$ref: "#/definitions/param"}
          calibration_theta: {type: number, exclusiveMinimum: -90, exclusiveMaximum: 90}
          mass:
            allOf:
              - $ref: "#/definitions/positive_param"
              - required: [bounds]
          arm_ratio:
            allOf:
              - $ref: "#/definitions/positive_param"
              - required: [bounds]
        additionalProperties: false
      linear:
        type: object
        required: [inputs]
        properties:
          inputs:
            type: array
            items: {type: string, enum: [Omega_fan, Omega_duct, theta_duct]}
            uniqueItems: true
            minItems: 1
        additionalProperties: false
      lqr: {$ref: "#/definitions/lqr_block"}
      modes: {$ref: "#/definitions/modes_block"}
      audit:
        type: object
        required: [theta_transition, wing_area_min, wing_area_max, CL_max, CD_max, LD_min, u_star, w_star, theta_star]
        properties:
          theta_transition: {$ref: "#/definitions/param"}
          wing_area_min: {$ref: "#/definitions/positive_param"}
          wing_area_max: {$ref: "#/definitions/positive_param"}
          CL_max: {$ref: "#/definitions/positive_param"}
          CD_max: {$ref: "#/definitions/positive_param"}
          LD_min: {$ref: "#/definitions/positive_param"}
          u_star: {$ref: "#/definitions/param"}
          w_star: {$ref: "#/definitions/param"}
          theta_star: {$ref: "#/definitions/param"}
        additionalProperties: false
      sim:
        type: object
        required: [theta_trim, pulse_deg, duration, dt, method, rtol, atol]
        properties:
          theta_trim: {type: number}
          pulse_deg: {$ref: "#/definitions/param"}
          duration: {type: number, exclusiveMinimum: 0}
          dt: {type: number, exclusiveMinimum: 0}
          method: {type: string, enum: [RK45, RK23, DOP853, Radau, BDF, LSODA]}
          rtol: {type: number, exclusiveMinimum: 0}
          atol: {type: number, exclusiveMinimum: 0}
        additionalProperties: false
    definitions:
      eta_points:
        type: array
        description: "breakpoints of eta(V) beyond hover (V = 0 comes from Table 1), V strictly increasing"
        items:
          type: object
          required: [V, value, source]
          properties:
            V: {type: number, exclusiveMinimum: 0}
            value: {type: number, exclusiveMinimum: 0}
            unit: {type: string}
            source: {type: string, enum: [paper, assumed, identified, external]}
            ref: {type: string}
            note: {type: string}
          additionalProperties: false
      rpm_grid:
        type: object
        required: [start, stop, step]
        properties:
          start: {type: number, exclusiveMinimum: 0}
          stop: {type: number, exclusiveMinimum: 0}
          step: {type: number, exclusiveMinimum: 0}
        additionalProperties: false
    additionalProperties: false

  generic_vehicles:
    type: object
    description: "generic linear vehicles (docs/generic_vehicles.md)"
    propertyNames: {pattern: "^[A-Za-z0-9_]+$", not: {enum: [vertigo, ducted]}}
    additionalProperties:
      type: object
      required: [kind, file, theta_trim]
      properties:
        kind: {type: string, enum: [derivatives, matrices]}
        file: {type: string, pattern: "^data/.+\\.csv$"}
        mass: {$ref: "#/definitions/positive_param"}
        Iy: {$ref: "#/definitions/positive_param"}
        u_trim: {$ref: "#/definitions/param"}
        w_trim: {$ref: "#/definitions/param"}
        theta_trim: {$ref: "#/definitions/param"}
        g: {$ref: "#/definitions/positive_param"}
        modes: {$ref: "#/definitions/modes_block"}
        lqr: {$ref: "#/definitions/lqr_block"}
      if: {properties: {kind: {const: derivatives}}}
      then: {required: [mass, Iy, u_trim, w_trim, g]}
      additionalProperties: false

  # ---- report ----
  report:
    type: object
    properties:
      title: {type: string, minLength: 1, description: "title of report/report.html and report.pdf"}
      optional_artifacts:
        type: array
        description: "artifacts ('vehicle/name') the report may do without (it says they are missing)"
        items:
          type: string
          enum: [vertigo/aero, vertigo/propulsion, vertigo/trim, vertigo/identified, vertigo/linear,
                 vertigo/modes, vertigo/lqr, vertigo/sim_transition, vertigo/trim_alt, vertigo/schedule_check, ducted/bemt, ducted/trim_hover,
                 ducted/linear, ducted/modes, ducted/lqr, ducted/audit, ducted/sim_pitch_pulse]
        uniqueItems: true
        default: []
    additionalProperties: false

required: [vehicles]
additionalProperties: false
