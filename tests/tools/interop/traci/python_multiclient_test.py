#!/usr/bin/env python3
"""Two unmodified Python traci clients drive utm_traci_testserver --num-clients 2 with
setOrder, as with SUMO: every simulationStep waits for both clients, and within a step the
client with the lower order runs its commands first. Then one client vanishes mid-step
(socket closed without close()) and the other keeps stepping.

usage: python_multiclient_test.py PATH/TO/utm_traci_testserver
"""
import subprocess
import sys
import threading
import time

import traci

STEPS = 30


def main():
    proc = subprocess.Popen([sys.argv[1], "--port", "0", "--num-clients", "2", "--drones", "3"],
                            stdout=subprocess.PIPE, text=True)
    port = int(proc.stdout.readline().split()[1])
    errors = []
    seen = {1: [], 2: []}

    def client(order):
        try:
            conn = traci.connect(port, host="127.0.0.1")
            conn.setOrder(order)
            for step in range(1, STEPS + 1):
                if order == 1 and step == 10:
                    # Runs before client 2's commands of this step: client 2 sees it.
                    conn.vehicle.moveToXY("d0", "", 0, 111.0, 222.0, keepRoute=2)
                conn.simulationStep()
                seen[order].append((conn.simulation.getTime(), conn.vehicle.getPosition("d0")))
            if order == 2:
                # Vanish while client 1 waits for this client's step: drop the socket.
                conn._socket.close()
                conn._socket = None
                return
            t0 = time.time()
            for _ in range(10):
                conn.simulationStep()
            if time.time() - t0 > 5:
                errors.append("client 1 was stalled after client 2 vanished")
            conn.close()
        except Exception as e:  # report in the main thread
            errors.append("client %d: %r" % (order, e))

    threads = [threading.Thread(target=client, args=(o,)) for o in (2, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    if any(t.is_alive() for t in threads):
        proc.kill()
        raise AssertionError("clients hung")
    assert not errors, errors
    times1 = [t for t, _ in seen[1]]
    times2 = [t for t, _ in seen[2]]
    assert times1 == times2, "both clients must see the same step times"
    assert all(abs(t - 0.1 * (i + 1)) < 1e-9 for i, t in enumerate(times1)), times1
    # After step 9, client 1 reads d0, then moves it and requests step 10; only then does
    # client 2 run its reads of the same round, so it sees the move.
    assert seen[1][8][1] != (111.0, 222.0), seen[1][8]
    assert seen[2][8][1] == (111.0, 222.0), seen[2][8]
    assert seen[1][7][1] == seen[2][7][1], "same state in the same round"
    assert proc.wait(timeout=10) == 0
    print("python multi-client: OK")


if __name__ == "__main__":
    main()
