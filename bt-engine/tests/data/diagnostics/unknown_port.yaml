trees:
  Main:
    Repeat:
      num_cycle: 3
      children: [AlwaysSuccess]
