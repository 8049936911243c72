<?xml version="1.0" encoding="UTF-8"?>
<!-- Two delivery vans on the 4x4 grid of grid.net.xml. van0 launches drone_a while it drives
     (t = 5 s, see delivery.cosim.pbtxt), then parks on C0C1 where the drone comes back to it.
     van1 parks on B3B2 first, launches drone_b there at t = 8 s and waits for it. -->
<routes>
  <vType id="van" vClass="delivery" length="6.0" maxSpeed="13.9" accel="2.0" decel="4.5" sigma="0"/>
  <vehicle id="van0" type="van" depart="0" departSpeed="0">
    <route edges="A0B0 B0C0 C0C1 C1C2 C2C3"/>
    <stop lane="C0C1_0" endPos="50" duration="200" parking="true"/>
  </vehicle>
  <vehicle id="van1" type="van" depart="0" departSpeed="0">
    <route edges="A3B3 B3B2 B2B1 B1B0"/>
    <stop lane="B3B2_0" endPos="40" duration="200" parking="true"/>
  </vehicle>
</routes>
