"""A pyzmq (libzmq) Groot2 client that drives a breakpoint and a forced result.

usage: groot2_client.py PORT breakpoint NODE [--trace FILE] [--wait S]
                                                (insert, N on SUB, the tick holds, U, resumes)
       groot2_client.py PORT force NODE COUNTER     (a forced FAILURE on NODE stops COUNTER)
       groot2_client.py PORT force-until-gone NODE  (a forced FAILURE on NODE, kept alive by
                                                     heartbeats until the server goes away)
       groot2_client.py PORT refused NODE           (a forced FAILURE is refused with an error frame)

It finds NODE's uid in the FULLTREE XML, reads the tick count — the main tree's blackboard
entry `counter`, or with `--trace FILE` the last `tick_end` of a `hoi-bt run --trace` file
(flushed at every tick) — to see ticks stop and resume, prints one JSON line of what it
measured and exits 1 on a failed check. `--wait S`: how long to wait for the breakpoint's N
(default 5 s).
"""

import json
import random
import struct
import sys
import time
import xml.etree.ElementTree as ET

import msgpack
import zmq


class Client:
    def __init__(self, port):
        self.ctx = zmq.Context()
        self.req = self.ctx.socket(zmq.REQ)
        self.req.setsockopt(zmq.RCVTIMEO, 5000)
        self.req.setsockopt(zmq.LINGER, 0)
        self.req.connect(f"tcp://127.0.0.1:{port}")
        self.sub = self.ctx.socket(zmq.SUB)
        self.sub.setsockopt(zmq.RCVTIMEO, 5000)
        self.sub.setsockopt(zmq.LINGER, 0)
        self.sub.setsockopt(zmq.SUBSCRIBE, b"")
        self.sub.connect(f"tcp://127.0.0.1:{port + 1}")

    def ask(self, kind, body=None):
        rid = random.getrandbits(32)
        frames = [struct.pack("<BBI", 2, ord(kind), rid)]
        if body is not None:
            frames.append(body if isinstance(body, bytes) else body.encode())
        self.req.send_multipart(frames)
        reply = self.req.recv_multipart()
        if reply[0] == b"error":
            return None, reply[1].decode()
        assert len(reply[0]) == 22, reply[0]
        assert reply[0][:6] == frames[0], (reply[0][:6], frames[0])
        return reply[1:], None

    def tree(self):
        (xml,), _ = self.ask("T")
        return ET.fromstring(xml.decode())

    def blackboard(self, name):
        (payload,), _ = self.ask("B", name)
        return msgpack.unpackb(payload)


def uid_of(root, name):
    for e in root.iter():
        if e.get("name") == name and e.get("_uid"):
            return int(e.get("_uid"))
    raise SystemExit(f"no node named {name} in the served XML")


def hook(uid, mode, status):
    return json.dumps({"enabled": True, "uid": uid, "mode": mode, "once": False,
                       "desired_status": status, "position": 0})


def check(ok, what, report):
    report.setdefault("checks", []).append(what)
    if not ok:
        report["failed"] = what
        print(json.dumps(report))
        sys.exit(1)


def last_tick(trace):
    tick = None
    with open(trace, encoding="utf-8") as f:
        for line in f:
            if '"tick_end"' in line:
                try:
                    tick = json.loads(line)["tick"]
                except ValueError:
                    pass  # a line being written
    return tick


def option(args, name, default=None):
    if name in args:
        i = args.index(name)
        value = args[i + 1]
        del args[i:i + 2]
        return value
    return default


def main():
    args = sys.argv[1:]
    trace = option(args, "--trace")
    wait_s = float(option(args, "--wait", "5"))
    port, action, node = int(args[0]), args[1], args[2]
    c = Client(port)
    root = c.tree()
    main_id = root.find("BehaviorTree").get("ID")
    uid = uid_of(root, node)
    report = {"action": action, "node": node, "uid": uid, "main": main_id}
    time.sleep(0.3)  # let the SUB subscription reach the server
    if trace:
        ticks = lambda: last_tick(trace)
    else:
        ticks = lambda: c.blackboard(main_id)[main_id]["counter"]
    if action == "breakpoint":
        _, err = c.ask("I", hook(uid, 0, "SKIPPED"))
        check(err is None, "I accepted", report)
        report["inserted_at_tick"] = ticks()
        # Wait for the N, asking something now and then: a silent client is a lost one after
        # the server's heartbeat (5 s), and losing it disables the hook.
        c.sub.setsockopt(zmq.RCVTIMEO, 1000)
        deadline = time.monotonic() + wait_s
        while True:
            try:
                n = c.sub.recv_multipart()
                break
            except zmq.Again:
                check(time.monotonic() < deadline, "N within --wait", report)
                c.ask("D")  # any request is a heartbeat
        report["N"] = [n[0].hex(), n[1].decode()]
        check(n[0][:2] == b"\x02N" and n[1] == str(uid).encode(), "N names the node", report)
        time.sleep(0.1)
        held = ticks()
        time.sleep(0.5)
        later = ticks()
        report["held"] = [held, later]
        check(held == later, "the tick count holds at the breakpoint", report)
        _, err = c.ask("U", json.dumps({"uid": uid, "desired_status": "SKIPPED", "position": 0,
                                         "remove_when_done": True}))
        check(err is None, "U accepted", report)
        time.sleep(0.3)
        resumed = ticks()
        report["resumed"] = resumed
        check(resumed > later, "ticks resume after U", report)
        (dump,), _ = c.ask("D")
        check(dump == b"[]", "the hook is gone", report)
    elif action == "force":
        counter = sys.argv[4]
        _, err = c.ask("I", hook(uid, 1, "FAILURE"))
        check(err is None, "a forced FAILURE is accepted", report)
        time.sleep(0.3)
        before = c.blackboard(main_id)[main_id]
        time.sleep(0.5)
        after = c.blackboard(main_id)[main_id]
        report[counter] = [before[counter], after[counter]]
        report["ticks"] = [before["counter"], after["counter"]]
        check(after["counter"] > before["counter"], "the tree keeps ticking", report)
        check(after[counter] == before[counter], f"{counter} stops", report)
        _, err = c.ask("A")
        check(err is None, "A accepted", report)
    elif action == "force-until-gone":
        _, err = c.ask("I", hook(uid, 1, "FAILURE"))
        check(err is None, "a forced FAILURE is accepted", report)
        report["inserted_at_tick"] = ticks() if trace else None
        print(json.dumps(report), flush=True)
        c.req.setsockopt(zmq.RCVTIMEO, 2000)
        beats = 0
        while True:
            time.sleep(1.0)
            try:
                c.ask("D")  # any request is a heartbeat
                beats += 1
            except zmq.Again:
                break
        report["heartbeats"] = beats
    elif action == "refused":
        _, err = c.ask("I", hook(uid, 1, "FAILURE"))
        report["error"] = err
        check(err is not None and "--groot-hooks" in err, "a forced FAILURE is refused", report)
    else:
        raise SystemExit(f"unknown action {action}")
    print(json.dumps(report))


if __name__ == "__main__":
    main()
