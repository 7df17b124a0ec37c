name: paradigms
rules:
- kind: asp
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: asp
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters:
    dissociation_rate: 0.1
  label: asp_dissociation
- kind: none
  rates:
  - 0.0
  parameters: null
  label: ''
- kind: oracle
  rates:
  - 1.0
  parameters: null
  label: ''
- kind: hebbian
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: rescorla_wagner
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: ico
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: three_factor
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: rescorla_wagner_touch
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: rescorla_wagner_s
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
- kind: asp_touch_target
  rates:
  - 0.03
  - 0.1
  - 0.3
  parameters: null
  label: ''
paradigms:
- acquisition
- extinction
- savings
- blocking
- overshadowing
- overshadowing_salient
- latent_inhibition
- conditioned_inhibition
- contingency_degradation
- second_order
- simultaneous_pairing
- trace
- overexpectation
- overexpectation_blocked
- partial_reinforcement
- reversal
- placebo
networks: 8
seeds: 4
hidden: 6
train_steps: 1500
jitter: 0.2
phase_length: 1.0
blank_steps: true
margin: 5.0
report_rate: 1
figure_rules:
- asp
- asp_dissociation
- rescorla_wagner
- ico
- hebbian
robot: sweeps/paradigms_robot
reversal: sweeps/reversal_robot
sensitivity:
- phase_length: 0.5
- phase_length: 2.0
- jitter: 0.0
- jitter: 0.4
- blank_steps: false
- hidden: 12
base_seed: 0
