# The claims R1-R11 of Haas & Chopra (docs/PAPER_RESULTS.md) as data, read by
# scripts/make_report.py. Each claim is a set of checks; each check is a metric computed from
# the HDF5 result files (the metric kinds are documented in make_report.py, METRICS), a
# comparison with a threshold, and the threshold's source: the paper's words, quoted from
# the paper (Haas & Chopra, docs/PAPER_RESULTS.md), and what is assumed in reading them ("about
# 500 ft/s" as a band).
#
# Verdicts (the same rule for every claim, make_report.verdict):
#   no data         a core check cannot be computed (a result file or case missing or failed);
#   reproduced      every check passes;
#   not reproduced  every core check fails;
#   partly          otherwise (some core checks pass, or all pass but another fails or has no data).
# Every claim has at least two checks, so that each verdict is reachable from its metrics alone
# (tests/scripts/test_make_report.py forces each one from synthetic result files).
#
# `calibrated`: an assumed input (docs/MODEL.md §6) was chosen so that the claim holds; the
# report shows such claims apart from the predicted ones and counts them separately.
#
# Expectations: {between: [lo, hi]}, {below: x}, {at_most: x}, {above: x}, {at_least: x},
# {equals: v}. Velocities in ft/s (cases in SI are converted), damping ratios as fractions.

claims:
  - id: R1
    figure: Fig. 5
    title: cantilevered wing, no blowing
    paper: >-
      the first torsion mode has nearly zero damping at low velocity and then becomes stable as
      velocity increases [...] The first torsion and bending modes are well separated such that
      coupling between these modes is weak, and the wing remains stable for all velocities shown.
    calibrated: >-
      GJ was chosen for a first torsion frequency of 10 x the first bending frequency (the
      paper's ratio), so that 1B and 1T are well separated by construction (configs/baseline.yaml)
    studies: [fig05_cantilever_no_blowing]
    checks:
      - name: every mode stable at every airspeed
        core: true
        metric: {kind: least_damping, study: fig05_cantilever_no_blowing}
        expect: {at_least: 0.0}
        source: {quote: "the wing remains stable for all velocities shown"}
      - name: 1T damping rises with airspeed
        core: true
        metric: {kind: damping_change, study: fig05_cantilever_no_blowing, mode: 1T}
        expect: {above: 0.0}
        source: {quote: "then becomes stable as velocity increases"}
      - name: 1T damping nearly zero at the first airspeed
        metric: {kind: damping_at, study: fig05_cantilever_no_blowing, mode: 1T, at: first, absolute: true}
        expect: {at_most: 0.005}
        source: {quote: "nearly zero damping at low velocity", assumed: "nearly zero: abs(zeta) <= 0.005"}
      - name: 1B and 1T well separated
        metric: {kind: frequency_ratio, study: fig05_cantilever_no_blowing, mode: 1T, over: 1B}
        expect: {at_least: 5.0}
        source: {quote: "well separated such that coupling between these modes is weak",
                 assumed: "well separated: the 1T frequency at least 5 x the 1B frequency at every airspeed"}

  - id: R2
    figure: Fig. 6
    title: cantilevered wing, high blowing
    paper: >-
      with a high blowing condition, the first bending mode is initially unstable and then, at
      about 500 ft/s, restabilizes. [...] The torsion mode is not affected. The variation of modal
      frequencies with airspeed is not significantly changed when blowing is added
    calibrated: >-
      the representative CC table (configs/airfoils/cc17_representative.yaml, docs/MODEL.md §6) was
      shaped to the paper's statements on its Fig. 3 (lift slope negative below M = 0.5 under high
      blowing, positive above), which places the 1B recovery near 500 ft/s; and the unblown slope
      in the pitch-rate couple (aero.pitch_rate_moment: unblown, docs/MODEL.md §3) was chosen
      because the paper reports the torsion mode unaffected
    studies: [fig06_cantilever_high_blowing, fig05_cantilever_no_blowing]
    diagnostics: [r2_frequency_change, r2_pitch_rate_reading]
    checks:
      - name: 1B unstable from the first airspeed
        core: true
        metric: {kind: crossing_at_start, study: fig06_cantilever_high_blowing, case: unblown_pitch_rate,
                 mode: 1B, crossing: flutter_onset}
        expect: {equals: true}
        source: {quote: "the first bending mode is initially unstable"}
      - name: 1B restabilises at about 500 ft/s
        core: true
        metric: {kind: first_crossing, study: fig06_cantilever_high_blowing, case: unblown_pitch_rate,
                 mode: 1B, crossing: flutter_recovery}
        expect: {between: [450.0, 550.0]}
        source: {quote: "at about 500 ft/s, restabilizes", assumed: "about 500 ft/s: 450-550 ft/s"}
      - name: 1T unaffected by blowing
        metric: {kind: max_damping_difference, study: fig06_cantilever_high_blowing, case: unblown_pitch_rate,
                 mode: 1T, reference: {study: fig05_cantilever_no_blowing}}
        expect: {below: 0.01}
        source: {quote: "The torsion mode is not affected",
                 assumed: "not affected: 1T damping within 0.01 of the unblown wing's at every airspeed"}
      - name: 1B and 1T frequencies not significantly changed
        metric: {kind: max_frequency_change, study: fig06_cantilever_high_blowing, case: unblown_pitch_rate,
                 modes: [1B, 1T], reference: {study: fig05_cantilever_no_blowing}}
        expect: {below: 0.05}
        source: {quote: "The variation of modal frequencies with airspeed is not significantly changed",
                 assumed: "not significantly: less than 5 % at every common airspeed"}

  - id: R3
    figure: Fig. 7
    title: baseline free-free aircraft, no blowing
    paper: >-
      The first bending and torsion modes follow the same trends as the cantilevered wing. The
      baseline aircraft configuration has a stable short-period mode (labeled SP in the diagrams)
      up to about 800 ft/s. At this velocity, the aircraft experiences a body-freedom-flutter
      (BFF) instability. [...] The coupling arises because of the increasing frequency of the
      short-period mode with airspeed.
    calibrated: null
    studies: [fig07_aircraft_no_blowing, r03_bff_sensitivity]
    diagnostics: [r3_sensitivity]
    checks:
      - name: SP stable up to about 800 ft/s, then body-freedom flutter
        core: true
        metric: {kind: bff_onset, study: fig07_aircraft_no_blowing, frequency_limit: 1.5}
        expect: {between: [700.0, 900.0]}
        source: {quote: "a stable short-period mode [...] up to about 800 ft/s. At this velocity, the aircraft experiences a body-freedom-flutter (BFF) instability",
                 assumed: "about 800 ft/s: 700-900 ft/s; BFF: the first flutter onset of SP or 1B after the first airspeed at a frequency at most frequency_limit x the 1B natural frequency (a coupling of SP with 1B)"}
      - name: SP stable up to about 800 ft/s
        metric: {kind: first_instability, study: fig07_aircraft_no_blowing, mode: SP}
        expect: {at_least: 700.0}
        source: {quote: "a stable short-period mode (labeled SP in the diagrams) up to about 800 ft/s",
                 assumed: "up to about 800 ft/s: no SP onset (flutter or divergence) below 700 ft/s"}
      - name: SP frequency rises with airspeed
        metric: {kind: frequency_change, study: fig07_aircraft_no_blowing, mode: SP}
        expect: {above: 0.0}
        source: {quote: "the increasing frequency of the short-period mode with airspeed"}
      - name: 1B and 1T as on the cantilevered wing (no crossing but BFF)
        metric: {kind: other_crossings, study: fig07_aircraft_no_blowing, modes: [1B, 1T], frequency_limit: 1.5}
        expect: {equals: 0}
        source: {quote: "The first bending and torsion modes follow the same trends as the cantilevered wing",
                 assumed: "same trends: stable, as in R1 (a 1B onset that is BFF does not count)"}

  - id: R4
    figure: Fig. 8
    title: baseline free-free aircraft, high blowing
    paper: >-
      the first bending mode is unstable at low speed and then restabilizes at about 500 ft/s.
      [...] the CC flutter instability is slightly weaker when rigid-body freedoms are included.
      Also, with high blowing, the short-period mode of the aircraft becomes statically unstable.
      [...] The shortperiod mode restabilizes at about 400 ft/s
    calibrated: >-
      the representative CC table was shaped to the paper's Fig. 3 statements, which places the
      1B recovery near 500 ft/s (as in R2)
    studies: [fig08_aircraft_high_blowing, fig06_cantilever_high_blowing]
    checks:
      - name: 1B unstable from the first airspeed
        core: true
        metric: {kind: crossing_at_start, study: fig08_aircraft_high_blowing, mode: 1B, crossing: flutter_onset}
        expect: {equals: true}
        source: {quote: "the first bending mode is unstable at low speed"}
      - name: 1B restabilises at about 500 ft/s
        core: true
        metric: {kind: first_crossing, study: fig08_aircraft_high_blowing, mode: 1B, crossing: flutter_recovery}
        expect: {between: [450.0, 550.0]}
        source: {quote: "restabilizes at about 500 ft/s", assumed: "about 500 ft/s: 450-550 ft/s"}
      - name: SP statically unstable (a real positive root) from the first airspeed
        core: true
        metric: {kind: crossing_at_start, study: fig08_aircraft_high_blowing, mode: SP, crossing: divergence_onset}
        expect: {equals: true}
        source: {quote: "the short-period mode of the aircraft becomes statically unstable"}
      - name: SP restabilises at about 400 ft/s
        metric: {kind: first_crossing, study: fig08_aircraft_high_blowing, mode: SP, crossing: divergence_recovery}
        expect: {between: [350.0, 450.0]}
        source: {quote: "The shortperiod mode restabilizes at about 400 ft/s", assumed: "about 400 ft/s: 350-450 ft/s"}
      - name: CC flutter slightly weaker than cantilevered
        metric: {kind: required_ratio, study: fig08_aircraft_high_blowing, mode: 1B,
                 reference: {study: fig06_cantilever_high_blowing, case: unblown_pitch_rate}}
        expect: {between: [0.7, 1.0]}
        source: {quote: "the CC flutter instability is slightly weaker when rigid-body freedoms are included",
                 assumed: "slightly weaker: required 1B structural damping 0.7-1.0 x the cantilevered wing's"}

  - id: R5
    figure: Fig. 9
    title: cantilevered wing, high blowing, sweep -45, 0, +45 deg
    paper: >-
      The results indicate that the aft-swept wing has the weakest instability
    calibrated: null
    studies: [fig09_cantilever_sweep, r05_sweep_sensitivity]
    diagnostics: [r5_blowing_schedule]
    checks:
      - name: aft-swept weaker than the straight wing
        core: true
        metric: {kind: required_ratio, study: fig09_cantilever_sweep, case: sweep=45, mode: 1B,
                 reference: {study: fig09_cantilever_sweep, case: sweep=0}}
        expect: {below: 1.0}
        source: {quote: "the aft-swept wing has the weakest instability",
                 assumed: "weaker: less required 1B structural damping"}
      - name: aft-swept weaker than the forward-swept wing
        core: true
        metric: {kind: required_ratio, study: fig09_cantilever_sweep, case: sweep=45, mode: 1B,
                 reference: {study: fig09_cantilever_sweep, case: sweep=-45}}
        expect: {below: 1.0}
        source: {quote: "the aft-swept wing has the weakest instability",
                 assumed: "weaker: less required 1B structural damping"}

  - id: R6
    figure: Fig. 10
    title: free-free aircraft, wing root at the CG, no tail, high blowing, sweep -45, 0, +45 deg
    paper: >-
      Again, the aft-swept wing encounters the weakest instability. More significantly, if Fig. 10
      is compared to Fig. 9, it can be seen that including rigid-body motions weakens the CC
      flutter instability. For the aircraft with aft-swept wings, 50% less structural damping is
      required to stabilize the wing when rigid-body motions are included. The effect of
      rigidbody freedom is less significant for the straight wing
    calibrated: null
    studies: [fig10_aircraft_sweep_at_cg, fig09_cantilever_sweep]
    checks:
      - name: aft-swept weakest
        core: true
        metric: {kind: weakest, study: fig10_aircraft_sweep_at_cg, mode: 1B,
                 cases: {"-45 deg": sweep=-45, "0 deg": sweep=0, "+45 deg": sweep=45}}
        expect: {equals: "+45 deg"}
        source: {quote: "Again, the aft-swept wing encounters the weakest instability"}
      - name: rigid-body freedom weakens CC flutter at every sweep
        core: true
        metric: {kind: largest_required_ratio, mode: 1B,
                 pairs: [[{study: fig10_aircraft_sweep_at_cg, case: sweep=-45}, {study: fig09_cantilever_sweep, case: sweep=-45}],
                         [{study: fig10_aircraft_sweep_at_cg, case: sweep=0}, {study: fig09_cantilever_sweep, case: sweep=0}],
                         [{study: fig10_aircraft_sweep_at_cg, case: sweep=45}, {study: fig09_cantilever_sweep, case: sweep=45}]]}
        expect: {below: 1.0}
        source: {quote: "including rigid-body motions weakens the CC flutter instability",
                 assumed: "weakens: less required 1B structural damping than cantilevered, at every sweep"}
      - name: aft-swept needs about 50 % less structural damping
        metric: {kind: required_reduction, study: fig10_aircraft_sweep_at_cg, case: sweep=45, mode: 1B,
                 reference: {study: fig09_cantilever_sweep, case: sweep=45}}
        expect: {between: [0.3, 0.7]}
        source: {quote: "50% less structural damping is required to stabilize the wing when rigid-body motions are included",
                 assumed: "about 50 %: a reduction of 30-70 %"}
      - name: the effect is smallest for the straight wing
        metric: {kind: smallest_reduction, mode: 1B,
                 pairs: {"-45 deg": [{study: fig10_aircraft_sweep_at_cg, case: sweep=-45}, {study: fig09_cantilever_sweep, case: sweep=-45}],
                         "0 deg": [{study: fig10_aircraft_sweep_at_cg, case: sweep=0}, {study: fig09_cantilever_sweep, case: sweep=0}],
                         "+45 deg": [{study: fig10_aircraft_sweep_at_cg, case: sweep=45}, {study: fig09_cantilever_sweep, case: sweep=45}]}}
        expect: {equals: "0 deg"}
        source: {quote: "The effect of rigidbody freedom is less significant for the straight wing where inertia coupling of the rigid-body modes with the wing elastic modes is minimum",
                 assumed: "less significant: the smallest change of required damping of the three sweeps"}

  - id: R7
    figure: Fig. 11
    title: free-free aircraft at the CG, no tail, high blowing; fuselage pitch inertia x 1, 0.5, 0.25
    paper: >-
      reducing aircraft pitch inertia considerably weakens the CC flutter instability. In fact,
      with the baseline inertia reduced by 50% the aft-swept wing aircraft can be stabilized with
      only 4% structural damping. Results for the forward-swept wing case were also calculated and
      showed identical trends. Reducing the mass of the fuse-lage has a similar but less
      pronounced effect.
    calibrated: null
    studies: [fig11_pitch_inertia]
    checks:
      - name: lower pitch inertia weakens CC flutter (+45 deg)
        core: true
        metric: {kind: decreasing, study: fig11_pitch_inertia, mode: 1B,
                 cases: [inertia_1_sweep=45, inertia_0.5_sweep=45, inertia_0.25_sweep=45]}
        expect: {equals: true}
        source: {quote: "reducing aircraft pitch inertia considerably weakens the CC flutter instability",
                 assumed: "weakens: the required 1B damping falls with each reduction"}
      - name: considerably (+45 deg, inertia x 0.25)
        metric: {kind: required_ratio, study: fig11_pitch_inertia, case: inertia_0.25_sweep=45, mode: 1B,
                 reference: {study: fig11_pitch_inertia, case: inertia_1_sweep=45}}
        expect: {at_most: 0.8}
        source: {quote: "considerably weakens", assumed: "considerably: at least 20 % less required damping at a quarter of the inertia"}
      - name: about 4 % structural damping at half inertia (+45 deg)
        metric: {kind: required, study: fig11_pitch_inertia, case: inertia_0.5_sweep=45, mode: 1B}
        expect: {between: [0.03, 0.05]}
        source: {quote: "with the baseline inertia reduced by 50% the aft-swept wing aircraft can be stabilized with only 4% structural damping",
                 assumed: "about 4 %: 3-5 %"}
      - name: the same trend for the forward-swept wing
        metric: {kind: decreasing, study: fig11_pitch_inertia, mode: 1B,
                 cases: [inertia_1_sweep=-45, inertia_0.5_sweep=-45, inertia_0.25_sweep=-45]}
        expect: {equals: true}
        source: {quote: "Results for the forward-swept wing case were also calculated and showed identical trends"}
      - name: lower fuselage mass similar but less pronounced
        metric: {kind: outside_count, study: fig11_pitch_inertia, mode: 1B,
                 triples: [[mass_0.5_sweep=45, inertia_0.5_sweep=45, inertia_1_sweep=45],
                           [mass_0.25_sweep=45, inertia_0.25_sweep=45, inertia_1_sweep=45],
                           [mass_0.5_sweep=-45, inertia_0.5_sweep=-45, inertia_1_sweep=-45],
                           [mass_0.25_sweep=-45, inertia_0.25_sweep=-45, inertia_1_sweep=-45]]}
        expect: {equals: 0}
        source: {quote: "Reducing the mass of the fuse-lage has a similar but less pronounced effect",
                 assumed: "similar but less pronounced: the required damping with the mass reduced lies between that with the inertia reduced by the same factor and the baseline's"}

  - id: R8
    figure: text
    title: straight wing, high blowing, no tail; fuselage mass and inertia, wing position
    paper: >-
      Changing the fuselage mass and pitch inertia has a negligible effect when the wing is
      straight and attached to the aircraft at the CG. [...] Several cases with the wing mounted
      away from the aircraft CG were examined and, regardless of the direction the wing was moved,
      an improvement in stability resulted.
    calibrated: null
    studies: [r08_mass_and_wing_position]
    checks:
      - name: fuselage pitch inertia negligible (straight wing at the CG)
        core: true
        metric: {kind: max_relative_change, study: r08_mass_and_wing_position, mode: 1B, reference: cg,
                 cases: [cg_inertia_0.5, cg_inertia_0.25]}
        expect: {below: 0.05}
        source: {quote: "Changing the fuselage mass and pitch inertia has a negligible effect when the wing is straight and attached to the aircraft at the CG",
                 assumed: "negligible: required 1B damping within 5 % of the baseline's (pitch inertia x 0.5 and x 0.25)"}
      - name: fuselage mass negligible (straight wing at the CG)
        core: true
        metric: {kind: max_relative_change, study: r08_mass_and_wing_position, mode: 1B, reference: cg,
                 cases: [cg_mass_0.5, cg_mass_0.25]}
        expect: {below: 0.05}
        source: {quote: "Changing the fuselage mass and pitch inertia has a negligible effect when the wing is straight and attached to the aircraft at the CG",
                 assumed: "negligible: required 1B damping within 5 % of the baseline's (fuselage mass x 0.5 and x 0.25)"}
      - name: moving the wing root forward of the CG improves stability
        core: true
        metric: {kind: not_weaker_count, study: r08_mass_and_wing_position, mode: 1B, reference: cg,
                 cases: [fwd_3, fwd_1.5]}
        expect: {equals: 0}
        source: {quote: "regardless of the direction the wing was moved, an improvement in stability resulted",
                 assumed: "improvement: less required 1B damping than at the CG (root 1.5 and 3 ft forward)"}
      - name: moving the wing root aft of the CG improves stability
        core: true
        metric: {kind: not_weaker_count, study: r08_mass_and_wing_position, mode: 1B, reference: cg,
                 cases: [aft_1.5, aft_3, aft_6]}
        expect: {equals: 0}
        source: {quote: "regardless of the direction the wing was moved, an improvement in stability resulted",
                 assumed: "improvement: less required 1B damping than at the CG (root 1.5, 3 and 6 ft aft)"}

  - id: R9
    figure: text
    title: wing at the CG, no tail, sweep -45 and +45 deg, without and with high blowing
    paper: >-
      if the wing aerodynamic center is in front of the aircraft CG (forward-swept wing), the
      aircraft is statically unstable. If the wing aerodynamic center is aft of the CG (aft-swept
      wing), the aircraft is statically stable. The addition of a high level of blowing changes the
      statically stable configuration to a statically unstable one and the statically unstable
      configuration to a dynamically unstable one.
    calibrated: null
    studies: [r09_static_stability]
    checks:
      - name: forward sweep, unblown, statically unstable
        core: true
        metric: {kind: short_period, study: r09_static_stability, case: unblown_sweep=-45}
        expect: {equals: statically unstable}
        source: {quote: "(forward-swept wing), the aircraft is statically unstable",
                 assumed: "statically unstable: SP a real positive root from the first airspeed; dynamically: an SP flutter onset"}
      - name: aft sweep, unblown, statically stable
        core: true
        metric: {kind: short_period, study: r09_static_stability, case: unblown_sweep=45}
        expect: {equals: stable}
        source: {quote: "(aft-swept wing), the aircraft is statically stable"}
      - name: aft sweep, blown, statically unstable
        core: true
        metric: {kind: short_period, study: r09_static_stability, case: blown_sweep=45}
        expect: {equals: statically unstable}
        source: {quote: "changes the statically stable configuration to a statically unstable one"}
      - name: forward sweep, blown, dynamically unstable
        core: true
        metric: {kind: short_period, study: r09_static_stability, case: blown_sweep=-45}
        expect: {equals: dynamically unstable}
        source: {quote: "and the statically unstable configuration to a dynamically unstable one"}

  - id: R10
    figure: Fig. 12
    title: complete aircraft (tail, wing 3 ft aft of the CG), high blowing, sweep +-45 deg
    paper: >-
      The addition of the horizontal tail and the aft movement of the wing help to weaken the CC
      flutter instability of the aircraft with aft-swept wings but have only a negligible
      influence on the aircraft with forward-swept wings.
    calibrated: null
    studies: [fig12_tail]
    diagnostics: [r10_each_change]
    checks:
      - name: tail and aft wing weaken CC flutter of the aft-swept aircraft
        core: true
        metric: {kind: required_change, study: fig12_tail, case: tail_aft_sweep=45, mode: 1B,
                 reference: {study: fig12_tail, case: no_tail_cg_sweep=45}}
        expect: {below: -0.1}
        source: {quote: "help to weaken the CC flutter instability of the aircraft with aft-swept wings",
                 assumed: "weaken: at least 10 % less required 1B damping than at the CG without tail"}
      - name: negligible influence on the forward-swept aircraft
        metric: {kind: required_change, study: fig12_tail, case: tail_aft_sweep=-45, mode: 1B,
                 reference: {study: fig12_tail, case: no_tail_cg_sweep=-45}, absolute: true}
        expect: {below: 0.1}
        source: {quote: "have only a negligible influence on the aircraft with forward-swept wings",
                 assumed: "negligible: required 1B damping changes by less than 10 %"}

  - id: R11
    figure: conclusions
    title: rigid-body pitch and plunge against the cantilevered wing
    paper: >-
      All of these results indicate that CC flutter will be less severe on a wing if rigid-body
      pitch and plunge motions are included.
    calibrated: null
    studies: [fig08_aircraft_high_blowing, fig06_cantilever_high_blowing, fig10_aircraft_sweep_at_cg, fig09_cantilever_sweep]
    checks:
      - name: baseline aircraft (wing 3 ft aft, tail) against its cantilevered wing
        core: true
        metric: {kind: required_ratio, study: fig08_aircraft_high_blowing, mode: 1B,
                 reference: {study: fig06_cantilever_high_blowing, case: unblown_pitch_rate}}
        expect: {below: 1.0}
        source: {quote: "CC flutter will be less severe on a wing if rigid-body pitch and plunge motions are included",
                 assumed: "less severe: less required 1B structural damping"}
      - name: -45 deg at the CG against cantilevered
        core: true
        metric: {kind: required_ratio, study: fig10_aircraft_sweep_at_cg, case: sweep=-45, mode: 1B,
                 reference: {study: fig09_cantilever_sweep, case: sweep=-45}}
        expect: {below: 1.0}
        source: {quote: "CC flutter will be less severe on a wing if rigid-body pitch and plunge motions are included"}
      - name: 0 deg at the CG against cantilevered
        core: true
        metric: {kind: required_ratio, study: fig10_aircraft_sweep_at_cg, case: sweep=0, mode: 1B,
                 reference: {study: fig09_cantilever_sweep, case: sweep=0}}
        expect: {below: 1.0}
        source: {quote: "CC flutter will be less severe on a wing if rigid-body pitch and plunge motions are included"}
      - name: +45 deg at the CG against cantilevered
        core: true
        metric: {kind: required_ratio, study: fig10_aircraft_sweep_at_cg, case: sweep=45, mode: 1B,
                 reference: {study: fig09_cantilever_sweep, case: sweep=45}}
        expect: {below: 1.0}
        source: {quote: "CC flutter will be less severe on a wing if rigid-body pitch and plunge motions are included"}
