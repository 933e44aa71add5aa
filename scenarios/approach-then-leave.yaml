# A human walks to the island as if to take the cup, hesitates and walks away without it.
name: approach-then-leave
family: approach-leave   # a fixed member of this scene family (docs/scenarios.md)
duration_s: 30
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.03, 0.03] }
humans:
  - id: 1
    start: [3.6, -1.8]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.3 }
      - wait: { seconds: 2.0 }
      - walk_to: { x: 3.6, y: 1.8, speed: 0.5 }
