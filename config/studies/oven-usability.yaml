# The usability test of dissertation 5.3: the microwave + electric oven, three groups of
# ten (real product, virtual reality, mixed reality), four tasks of increasing difficulty
# presented one at a time (5.3.3) - tasks 1 and 3 with the buttons only, 2 and 4 with the
# timer knob too - a user-profile questionnaire before and a satisfaction one after.
# The format: runtime/study/study_file.hpp; the conditions: runtime/study/condition.hpp.
study: oven-usability
prototype: ../prototypes/oven.yaml
groups:
  - {id: A, name: real product}
  - {id: B, name: virtual reality}
  - {id: C, name: mixed reality}
state_labels:                    # the oven FMU's integer states (its README)
  mode: {0: idle, 1: setting, 2: cooking, 3: paused, 4: done}
  function: {0: none, 1: microwave, 2: grill, 3: convection, 4: combi_grill, 5: combi_convection, 6: defrost}
tasks:
  # The timer counts down while the oven cooks, so a condition asks for a little less
  # than the time set: it holds from the moment the participant presses start.
  - id: t1
    title: Warm a cup of milk
    instruction: "Warm the milk for one minute at full power, using the quick start."
    reset: [stop, stop]          # cooking -> paused -> idle; from idle the second one is harmless
    success: 'mode == "cooking" and function == "microwave" and power_w == 1000 and timer >= 45'
    time_limit_s: 120
    errors: {any_except: [start]}
    script:                      # express start: 30 s at 1000 W, each further start +30 s
      - {press: start}
      - {press: start}
    slips: [light, clock]
  - id: t2
    title: Grill a toast
    instruction: "Grill the toast for 5 minutes 30 seconds."
    reset: [stop, stop]
    success: 'mode == "cooking" and function == "grill" and timer >= 320'
    time_limit_s: 180
    errors: {any_except: [grill, timer_knob, start]}
    script:                      # 33 detents of 10 s
      - {press: grill}
      - {turn: timer_knob, detents: 33}
      - {press: start}
    slips: [light, power_up, temp_up]   # neither means anything to the grill
  - id: t3
    title: Heat a plate of soup
    instruction: "Heat the soup in the microwave at 360 W for one minute, without the knob."
    reset: [stop, stop]
    success: 'mode == "cooking" and function == "microwave" and power_w == 360 and timer >= 45'
    time_limit_s: 180
    errors: {any_except: [microwave, power_down, start]}
    script:                      # 800 W -> 600 -> 360; start: 30 s, start again: +30 s
      - {press: microwave}
      - {press: power_down}
      - {press: power_down}
      - {press: start}
      - {press: start}
    slips: [light, temp_up, temp_down]  # the microwave alone has no temperature
  - id: t4
    title: Bake a cake
    instruction: "Bake the cake with hot air at 200 degrees for 25 minutes."
    reset: [stop, stop]
    success: 'mode == "cooking" and function == "convection" and setpoint == 200 and timer >= 1480'
    time_limit_s: 240
    errors: {any_except: [convection, temp_up, timer_knob, start]}
    script:                      # 180 -> 200 degC; 60 detents of 10 s to 10 min, 30 of 30 s to 25 min
      - {press: convection}
      - {press: temp_up}
      - {press: temp_up}
      - {turn: timer_knob, detents: 90}
      - {press: start}
    slips: [light, power_up, power_down]  # hot air alone has no microwave power
markers:                         # what observers mark (5.3.3: mistakes, comments, calls for help, expressions)
  - {id: slip, label: "Slip", colour: "#e0a030", severity: 2}
  - {id: help, label: "Calls for help", colour: "#d04040", severity: 3}
  - {id: comment, label: "Comment", colour: "#4070c0", severity: 1}
  - {id: expression, label: "Expression", colour: "#8050a0", severity: 1}
questionnaires:
  - id: profile                  # 5.3.3: knowledge of technology and of the product
    when: before
    scale: {min: 0, max: 5}
    items:
      - {id: computer_use, text: "Familiarity with computer tools"}
      - {id: microwave_use, text: "Experience in using microwave ovens"}
      - {id: oven_use, text: "Experience in using electric ovens"}
  - id: satisfaction             # Tables 5.2 and 5.3 (0 = low, 5 = high)
    when: after
    scale: {min: 0, max: 5, labels: {0: low, 5: high}}
    items:
      - {id: easiness, text: "Easiness of task"}
      - {id: agreeable, text: "How agreeable the product was"}
      - {id: frustration, text: "Frustration while using the product"}
      - {id: clarity, text: "Clarity and simplicity of use"}
simulate:
  run_config: ../sim/oven-study.yaml   # the study's sim rig: 15 Hz, rendering off
  participants_per_group: 10
  seed: 1
  # Answers after Tables 5.2 (A, B) and 5.3 (C); slips after Table 5.1 (one error in a
  # few tasks); the virtual group turns no real knob and is a little slower.
  skills:
    A: {read_s: [4, 1], step_s: [1.2, 0.3], slip_p: 0.10, knob_overshoot_detents: [2, 1], knob_detents_per_s: 6,
        answers: {easiness: [4.0, 0.67], agreeable: [3.8, 0.79], frustration: [1.4, 0.70], clarity: [4.5, 0.53]}}
    B: {read_s: [4, 1], step_s: [1.8, 0.5], slip_p: 0.10, knob_overshoot_detents: [3, 1.5], knob_detents_per_s: 4,
        answers: {easiness: [4.5, 0.71], agreeable: [3.4, 0.52], frustration: [1.4, 0.52], clarity: [4.0, 0.67]}}
    C: {read_s: [4, 1], step_s: [1.5, 0.4], slip_p: 0.08, knob_overshoot_detents: [2, 1], knob_detents_per_s: 6,
        answers: {easiness: [4.4, 0.52], agreeable: [4.0, 0.67], frustration: [1.2, 0.42], clarity: [4.4, 0.52]}}
