trees:
  Main:
    Repeat: { num_cycles: "three", children: [AlwaysSuccess] }
