# One human, two cups next to each other: the human stands next to both and takes hold of
# cup#2 (the nearer one); the robot must pour into that one (trees/pour-two-cups.xml).
name: two-cups
family: cups   # a fixed member of this scene family (docs/scenarios.md)
duration_s: 45
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.75, -0.4], jitter: [0.02, 0.02] }
  - { name: "cup#2", kind: cup, at: [0.52, -0.18], jitter: [0.02, 0.02] }
humans:
  - id: 1
    start: [3.6, -1.8]
    script:
      - approach: { object: "cup#2", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#2" }
      - grab: { object: "cup#2" }
      - wait_until_filled: { object: "cup#2", particles: 40, timeout_s: 25.0 }
      - wait: { seconds: 6.0 }   # until the robot has tilted the bottle back
      - retract
      - walk_to: { x: 3.6, y: 1.5, speed: 0.5 }
