main_tree: Main
trees:
  Main:
    Sequence:
      children:
        - AlwaysSuccess
        - Fallbak:
            children: [AlwaysFailure]
