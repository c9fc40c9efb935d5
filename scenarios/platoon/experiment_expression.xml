<?xml version="1.0" encoding="UTF-8"?>
<!-- experiment.xml with a researcher's own CACC written as an expression: the predecessor-
     following CACC a = ka al + kv dv + ks (s - s0 - h v) with acceleration feed-forward from the
     beacon (the form of Ploeg et al. 2011 and Milanes et al. 2014's CACC, one predecessor), and
     an ACC fallback with a 1.2 s time gap when no beacon arrives. Unlike SUMO's CACC it reads the
     beacon's acceleration, so attacks/v2v_accel.xml (a falsified leaderAccel) moves it. -->
<experiment>
    <sumo config="platoon.sumocfg" step-length="0.1" end="150"/>
    <controller id="cacc" model="expression"
                accel="ka*al + kv*dv + ks*(s - s0 - h*v)"
                fallback="ks*(s - s0 - 1.2*v) + kv*dv"
                parameters="ka=0.8 kv=0.7 ks=0.2 s0=2.5 h=0.6"
                accelMax="3" decelMax="9" speedMax="30" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="cacc"/>
    <profile vehicles="p0" beacons="true"
             speed="25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="20" asvEnd="150" referenceSpeed="25"/>
</experiment>
