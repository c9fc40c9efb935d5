<?xml version="1.0" encoding="UTF-8"?>
<!-- Plexe's sinusoidal-leader platoon (docs/platoon.md): 8 vehicles, p0 at 100 km/h, from 10 s
     100 km/h +- 10 km/h at 0.2 Hz (27.78 +- 2.78 m/s, peak acceleration 3.49 m/s^2), sending
     beacons; p1-p7 run Santini et al.'s Consensus (docs/laws.md "Consensus": SUMO's MSCFModel_CC defaults b 1800, K 460, h 0.8 s, d 15 m, on the predecessor's beacon), actuatorLag 0.5 s (Plexe's tauEngine), departing at its equilibrium spacing (consensus.rou.xml).
     reproduce scenarios/platoon runs every sine/experiment_*.xml (a new controller: add its
     experiment_LAW.xml and LAW.rou.xml here) without attack and under jam/*.xml. -->
<experiment>
    <sumo config="sine.sumocfg" additional="consensus.rou.xml" step-length="0.1" end="80"/>
    <controller id="consensus" model="Consensus" consensusB="1800" consensusK="460" consensusH="0.8" consensusD="15" minGap="2.5" actuatorLag="0.5"
                accelMax="5" decelMax="9" speedMax="36" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="consensus"/>
    <profile vehicles="p0" beacons="true"
             speed="100/3.6 + (10/3.6)*sin(2*_pi*0.2*max(t - 10, 0))"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="40" asvEnd="80" referenceSpeed="27.7778"/>
    <safety ssm="false"/>
</experiment>
