trees:
  Main:
    Sequence:
      children:
        - AlwaysSuccess
       - AlwaysFailure
