# The default scenario: a human walks to the island, takes hold of the cup, waits until the robot
# has poured and withdrawn the bottle, brings the cup to their chest and leaves with it.
name: approach-grab
family: take-one   # a fixed member of this scene family (docs/scenarios.md)
duration_s: 45
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.03, 0.03] }
humans:
  - id: 1
    start: [3.6, -1.8]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#1" }
      - grab: { object: "cup#1" }
      - wait_until_filled: { object: "cup#1", particles: 40, timeout_s: 25.0 }
      - wait: { seconds: 6.0 }   # until the robot has tilted the bottle back
      - retract
      - walk_to: { x: 3.6, y: 1.5, speed: 0.5 }
