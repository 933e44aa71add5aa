# The same tree as demo.xml, in the hoi-bt/1 YAML form (a test checks that both load to
# equal definitions): a guarded task that repeats. TestAction/TestCondition are the
# engine's scripted testing aids.
main_tree: Main
trees:
  Main:
    Repeat:
      num_cycles: 3
      children:
        - ReactiveSequence:
            name: guarded_task
            children:
              - TestCondition: { id: human_present, value: "{human_present}" }
              - Fallback:
                  name: serve_or_wait
                  children:
                    - SubTree: { ID: Serve, _autoremap: true }
                    - TestAction: { id: wait, running: 2 }

  Serve:
    Sequence:
      name: serve
      children:
        - TestAction: { id: grab, running: 3 }
        - TestAction: { id: pour, running: 5 }
        - Inverter:
            children:
              - AlwaysFailure
