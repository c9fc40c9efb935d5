<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's experiment with the linear constant-time-gap law a = ks (s - s0 - h v) + kv dv
     (Gunter et al. 2021) as vehicle 2's controller, with a 1.2 s time gap and the gains of a
     commercial-ACC-like calibration (ks = 0.1, kv = 0.5) instead of seed Table 2's (with which
     linear is OVRV exactly). Same actuator limits and radar range as experiment.xml. -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="linear" model="linear" ks="0.1" kv="0.5" s0="5" h="1.2"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="linear"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
