# Two humans, two cups: each walks to their own cup and waits to be served.
name: two-humans
family: two-at-once   # a fixed member of this scene family (docs/scenarios.md)
duration_s: 60
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.42, 0.0], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.6, -0.25], jitter: [0.02, 0.02] }
  - { name: "cup#2", kind: cup, at: [0.6, 0.25], jitter: [0.02, 0.02] }
humans:
  - id: 1
    start: [3.6, -1.9]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#1" }
      - grab: { object: "cup#1" }
      - wait_until_filled: { object: "cup#1", particles: 40, timeout_s: 25.0 }
  - id: 2
    start: [3.8, 2.0]
    script:
      - wait: { seconds: 4.0 }
      - approach: { object: "cup#2", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#2" }
      - grab: { object: "cup#2" }
      - wait_until_filled: { object: "cup#2", particles: 40, timeout_s: 25.0 }
