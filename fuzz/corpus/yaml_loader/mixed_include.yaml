main_tree: Main
include: [included.xml]
trees:
  Main:
    SubTree: { ID: Inner }
