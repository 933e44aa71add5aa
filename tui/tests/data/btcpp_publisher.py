"""A BehaviorTree.CPP 4 process with a Groot2Publisher (PyPI's behaviortreepy wraps the C++
library), for `hoi-bt monitor`'s test: the tree of TREE.xml (btcpp_tree.xml: a main tree
calling a SubTree twice), ticked at 50 Hz until killed. Usage: python btcpp_publisher.py
TREE.xml PORT"""

import sys
import time

import behaviortreepy as bt


def main() -> None:
    with open(sys.argv[1], encoding="utf-8") as f:
        xml = f.read()
    port = int(sys.argv[2])
    factory = bt.BehaviorTreeFactory()
    tree = factory.create_tree_from_text(xml)
    publisher = bt.Groot2Publisher(tree, port)
    print(f"serving on {port}", flush=True)
    while True:
        tree.tick_once()
        time.sleep(0.02)
    del publisher


if __name__ == "__main__":
    main()
