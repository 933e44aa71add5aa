# A human passes the island 0.9 m from the cup without stopping: never next to it.
name: pass-by
family: pass-by   # a fixed member of this scene family (docs/scenarios.md)
duration_s: 20
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], jitter: [0.02, 0.02], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.6, -0.15], jitter: [0.02, 0.02] }
humans:
  - id: 1
    start: [1.5, -3.0]
    script:
      - walk_to: { x: 1.5, y: 3.0, speed: 0.6 }
