<?xml version="1.0" encoding="UTF-8"?>
<!-- The platoon of 8 under Plexe's Consensus controller (docs/laws.md, "Consensus"): p0 drives
     issue 23's profile (25 m/s, braking at 1 m/s^2 to 15 m/s from 30 s, back to 25 m/s from
     70 s) and sends V2V beacons; p1-p7 run Santini et al.'s consensus law with SUMO's
     MSCFModel_CC defaults for the vehicle behind a platoon's head (b 1800, K 460, h 0.8 s,
     15 m; spacing 15 m + h v, 35 m at 25 m/s) on the radar's gap and the speed in the beacon of
     the vehicle ahead (every 0.1 s, no latency, no loss). They start 20.5 m apart and open up. -->
<experiment>
    <sumo config="platoon.sumocfg" step-length="0.1" end="150"/>
    <controller id="consensus" model="Consensus" consensusB="1800" consensusK="460"
                consensusH="0.8" consensusD="15" minGap="2.5"
                accelMax="3" decelMax="9" speedMax="30" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="consensus"/>
    <profile vehicles="p0" beacons="true"
             speed="25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="20" asvEnd="150" referenceSpeed="25"/>
</experiment>
