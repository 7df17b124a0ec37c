name: tune
# aspjax-tune (docs/tune.md): the sensitivity matrix S of Eq. 5, which the paper leaves to
# "the designer's judgment", searched by 8 independent runs of Sep-CMA-ES (evosax) side by
# side, and each search's matrix tested against Table 1, the uniform matrix, itself with
# the distractor rows zeroed and AR 0 on arenas of the family never trained on, over 5
# reflex networks x 20 random starts per held-out arena. Fixed before any run: training on
# the corridor and horseshoe layouts (narrow with deep dead ends, wide with shallow ones),
# 6 new random starts per layout every generation; the test on the bay layout (the paper
# sweep's arena, and its narrow/shallow opposite); fitness = the mean over a candidate's
# trials of log((1 + collisions + contact seconds) / metres driven) at AR 0.1, so that a
# trapping start weighs as a few ordinary ones; two distractor inputs (random 2-s bursts,
# unrelated to collisions) present throughout, so the search can learn, or avoid,
# superstitions. Sized to run in under 30 minutes on 2 cores (docs/tune.md).
experiment:
  start_poses: []
  random_starts: 20      # per held-out geometry
  networks: 5            # reflex networks (training seeds 0-4) crossed with the starts: the held-out units
  rates: [0.0, 0.1]      # the held-out test: every matrix at the training rate, Table 1 at AR 0
  seeds: 1
  duration: 300.0
  clamp: true
  train: {hidden: 10, seed: 0, steps: 4000}
  world: {slip_noise: 0.1, sonar_noise: 0.1}
  distractors: {count: 2, burst: 2.0, probability: 0.25}
  rule: {kind: asp}
  base_seed: 0
  record_every: 25       # held-out traces every 0.8 s (the superstition measures read them)
  chunk_seconds: 60.0
training:
  geometries:
    - {arena: corridor, corridor_width: 0.55, dead_end_depth: 0.3}
    - {arena: corridor, corridor_width: 0.9, dead_end_depth: 0.1}
    - {arena: horseshoe, corridor_width: 0.55, dead_end_depth: 0.3}
    - {arena: horseshoe, corridor_width: 0.9, dead_end_depth: 0.1}
  starts: 6              # per geometry, new every generation and for every search
  seeds: 1
  duration: 60.0
  rate: 0.1
  contact_weight: 1.0
search:
  strategy: sep_cma_es
  searches: 8
  population: 16
  generations: 40
  sigma: 0.2
  initial: 0.5
  search_rate: false
heldout:
  geometries:
    - {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3}
    - {arena: bay, corridor_width: 0.55, dead_end_depth: 0.1}
