#!/usr/bin/env python3
"""Drives utm_traci_testserver with SUMO's own Python traci client (unmodified, from
sumo-tools): 100 steps with position3D checked against the LinearBackend trajectory, moveToXY,
the utm.external switch, vehicle and simulation subscriptions, error replies, close.

usage: python_client_test.py PATH/TO/utm_traci_testserver
"""
import math
import subprocess
import sys

import traci
import traci.constants as tc
from traci.exceptions import TraCIException

DT = 0.1
DRONES = 10
TOL = 1e-9


def start(server, *args):
    proc = subprocess.Popen([server, "--port", "0", "--drones", str(DRONES), "--dt", str(DT)]
                            + list(args), stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline().split()
    assert line and line[0] == "LISTENING", line
    return proc, int(line[1])


def start_of(i):
    return (10.0 * i, -5.0 * i, 20.0 + 2.0 * (i % 5))


def velocity_of(i):
    return (1.0 + 0.1 * i, 0.5 - 0.05 * i, 0.1 * (i % 3) - 0.1)


def depart_step(i):
    return i % 3 + 1


def arrive_step(i):
    return depart_step(i) + 40 + i if i % 7 == 1 else None


def expected(i, step, anchor=None, anchor_step=None):
    p0 = anchor if anchor is not None else start_of(i)
    s0 = anchor_step if anchor_step is not None else depart_step(i)
    v = velocity_of(i)
    return tuple(p0[k] + v[k] * (step * DT - s0 * DT) for k in range(3))


def close_enough(a, b):
    return all(abs(x - y) <= TOL * max(1.0, abs(y)) for x, y in zip(a, b)) and len(a) == len(b)


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def main():
    proc, port = start(sys.argv[1])
    try:
        version = traci.init(port)
        check(version[0] == 20, "TraCI version %s" % (version,))
        check(traci.simulation.getDeltaT() == DT, "deltaT")
        check(traci.simulation.getTime() == 0.0, "initial time")
        check(traci.vehicle.getIDCount() == 0, "no vehicle before the first step")

        traci.simulation.subscribe([tc.VAR_TIME, tc.VAR_DEPARTED_VEHICLES_IDS,
                                    tc.VAR_ARRIVED_VEHICLES_IDS, tc.VAR_MIN_EXPECTED_VEHICLES])
        departed, arrived = [], []
        moved = {}  # drone index -> (anchor position, anchor step)
        held = None  # (index, position) of the externally controlled drone
        sub_checked = 0
        for step in range(1, 101):
            traci.simulationStep()
            sim = traci.simulation.getSubscriptionResults()
            check(abs(sim[tc.VAR_TIME] - step * DT) < 1e-9, "subscribed time at step %d" % step)
            departed += sim[tc.VAR_DEPARTED_VEHICLES_IDS]
            arrived += sim[tc.VAR_ARRIVED_VEHICLES_IDS]
            check(abs(traci.simulation.getTime() - step * DT) < 1e-9, "time")
            if step == 1:
                traci.vehicle.subscribe("d0", [tc.VAR_POSITION3D, tc.VAR_SPEED, tc.VAR_ANGLE])
                first = traci.vehicle.getSubscriptionResults("d0")
                check(close_enough(first[tc.VAR_POSITION3D], start_of(0)), "immediate sub result")
            elif traci.vehicle.getSubscriptionResults("d0"):
                res = traci.vehicle.getSubscriptionResults("d0")
                check(close_enough(res[tc.VAR_POSITION3D], expected(0, step)),
                      "subscribed position3D of d0 at step %d: %s" % (step, res))
                check(abs(res[tc.VAR_SPEED] - math.hypot(*velocity_of(0))) < 1e-9, "sub speed")
                sub_checked += 1
            ids = traci.vehicle.getIDList()
            for vid in ids:
                i = int(vid[1:])
                pos = traci.vehicle.getPosition3D(vid)
                if held is not None and held[0] == i:
                    want = held[1]
                elif i in moved:
                    want = expected(i, step, *moved[i])
                else:
                    want = expected(i, step)
                check(close_enough(pos, want),
                      "position3D of %s at step %d: %s != %s" % (vid, step, pos, want))
                check(close_enough(traci.vehicle.getPosition(vid), want[:2]), "2D position")
            alive = [i for i in range(DRONES) if depart_step(i) <= step and
                     (arrive_step(i) is None or arrive_step(i) > step)]
            check(sorted(ids) == sorted("d%d" % i for i in alive),
                  "id list at step %d: %s" % (step, ids))
            check(traci.vehicle.getIDCount() == len(alive), "id count")
            if step == 50:
                traci.vehicle.moveToXY("d2", "", 0, 500.0, 600.0, angle=45.0, keepRoute=2)
                z = expected(2, step)[2]
                check(close_enough(traci.vehicle.getPosition3D("d2"), (500.0, 600.0, z)),
                      "moveToXY read back")
                check(traci.vehicle.getAngle("d2") == 45.0, "moveToXY angle")
                moved[2] = ((500.0, 600.0, z), step)
            if step == 60:
                check(traci.vehicle.getParameter("d4", "utm.external") == "0", "policy first")
                traci.vehicle.setParameter("d4", "utm.external", "1")
                check(traci.vehicle.getParameter("d4", "utm.external") == "1", "external")
                traci.vehicle.moveToXY("d4", "", 0, -30.0, 40.0)
                held = (4, (-30.0, 40.0, expected(4, step)[2]))
            if step == 80:
                traci.vehicle.setParameter("d4", "utm.external", "0")
                moved[4] = (held[1], step)
                held = None
        check(sub_checked == 99, "vehicle subscription results after 99 steps: %d" % sub_checked)
        check(sorted(departed) == sorted("d%d" % i for i in range(DRONES)), "departed ids")
        check(sorted(arrived) == ["d1", "d8"], "arrived ids %s" % arrived)
        check(traci.simulation.getMinExpectedNumber() == DRONES - 2, "min expected number")
        check(traci.vehicle.getTypeID("d0") == "quadcopter", "type id")
        check(traci.vehicle.getRouteID("d3") == "route_d3", "route id")

        # Errors are answered, the connection stays usable.
        for bad in (lambda: traci.vehicle.getAcceleration("d0"),  # unsupported variable
                    lambda: traci.vehicle.getPosition3D("nope"),  # unknown vehicle
                    lambda: traci.vehicle.moveToXY("d0", "", 0, 1e9, 0.0),  # rejected pose
                    lambda: traci.lane.getIDList()):  # unsupported command (domain)
            try:
                bad()
                raise AssertionError("expected a TraCIException")
            except TraCIException:
                pass

        # Unsubscribe d0: no more results.
        traci.vehicle.unsubscribe("d0")
        traci.simulationStep()
        check(not traci.vehicle.getSubscriptionResults("d0"), "unsubscribed")

        # Step to a target time, and a vehicle subscription with begin/end window.
        traci.vehicle.subscribe("d3", [tc.VAR_POSITION3D], begin=12.0, end=12.5)
        traci.simulationStep(11.85)  # steps until time >= target, as SUMO: 11.9
        check(not traci.vehicle.getSubscriptionResults("d3"), "before begin")
        check(abs(traci.simulation.getTime() - 11.9) < 1e-9, "step to 11.85")
        traci.simulationStep(12.3)
        check(abs(traci.simulation.getTime() - 12.3) < 1e-9, "step to 12.3")
        check(traci.vehicle.getSubscriptionResults("d3"), "inside window")
        traci.simulationStep(13.0)
        check(not traci.vehicle.getSubscriptionResults("d3"), "after end")
        traci.close()
        check(proc.wait(timeout=10) == 0, "server exit status")
        print("python traci client: OK (%d vehicle subscription checks)" % sub_checked)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


if __name__ == "__main__":
    main()
