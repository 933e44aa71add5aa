# The pour goal is out of the arm's reach: the cup stands at the island's far corner, about
# 0.96 m from the robot's base axis (the Panda reaches about 0.85 m), and the human holds it
# there. The robot may grab the bottle, but it can never tilt it over that cup: the tree must
# put the bottle back, try once more, give the cup up (`goal unreachable`) and end in FAILURE.
name: unreachable-cup
duration_s: 70
objects:
  - { name: bottle, kind: liquid_bottle, at: [0.45, 0.15], liquid: 400 }
  - { name: "cup#1", kind: cup, at: [0.85, -0.45], jitter: [0.0, 0.0] }
humans:
  - id: 1
    start: [3.6, -1.8]
    script:
      - approach: { object: "cup#1", distance: 0.5, speed: 0.3 }
      - reach: { object: "cup#1" }
      - grab: { object: "cup#1" }
      - wait: { seconds: 60.0 }
