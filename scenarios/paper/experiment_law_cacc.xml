<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's experiment with SUMO 1.15's CACC law (MSCFModel_CACC, SUMO's default gains;
     docs/laws.md) as vehicle 2's controller. Vehicle 1 sends V2V beacons (its speed and
     acceleration every 0.1 s, no latency, no loss: SUMO's CACC), so vehicle 2 drives in
     cooperative gap control; the attack cases falsify its radar. Same actuator limits and
     radar range as experiment.xml. -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="cacc" model="CACC" tau="1.0" minGap="2.5" length="5" tauCACCToACC="1.0"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="v2" controller="cacc"/>
    <profile vehicles="v1" speed="21" beacons="true"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
