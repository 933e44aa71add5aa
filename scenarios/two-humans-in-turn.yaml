# Two humans one after the other (for `--bb serve_forever=true`): the first walks to cup#1,
# takes hold of it, waits to be served and leaves with it; the second comes later for cup#2.
name: two-humans-in-turn
family: two-in-turn   # a fixed member of this scene family (docs/scenarios.md)
duration_s: 70
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.02, 0.02] }
  - { name: "cup#2", kind: cup, at: [0.42, -0.32], jitter: [0.02, 0.02] }
humans:
  - id: 1
    start: [3.6, -1.9]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#1" }
      - grab: { object: "cup#1" }
      - wait_until_filled: { object: "cup#1", particles: 40, timeout_s: 8.0 }
      - wait: { seconds: 6.0 }   # until the robot has tilted the bottle back
      - retract
      - walk_to: { x: 3.6, y: -3.0, speed: 0.6 }
  - id: 2
    start: [3.8, -2.6]
    script:
      - wait: { seconds: 24.0 }
      - approach: { object: "cup#2", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#2" }
      - grab: { object: "cup#2" }
      - wait_until_filled: { object: "cup#2", particles: 40, timeout_s: 10.0 }
      - wait: { seconds: 6.0 }   # until the robot has tilted the bottle back
      - retract
      - walk_to: { x: 3.8, y: -3.2, speed: 0.6 }
