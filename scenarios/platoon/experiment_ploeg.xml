<?xml version="1.0" encoding="UTF-8"?>
<!-- The platoon of 8 under Plexe's Ploeg CACC (docs/laws.md, "Ploeg"): p0 drives issue 23's
     profile (25 m/s, braking at 1 m/s^2 to 15 m/s from 30 s, back to 25 m/s from 70 s) and
     sends V2V beacons; p1-p7 run Ploeg et al.'s controller with SUMO's MSCFModel_CC defaults
     (h 0.5 s, kp 0.2, kd 0.7; spacing minGap + 2 m + h v, 17 m at 25 m/s) on the radar and the
     acceleration in the beacon of the vehicle ahead (every 0.1 s, no latency, no loss). -->
<experiment>
    <sumo config="platoon.sumocfg" step-length="0.1" end="150"/>
    <controller id="ploeg" model="Ploeg" ploegH="0.5" ploegKp="0.2" ploegKd="0.7" minGap="2.5"
                accelMax="3" decelMax="9" speedMax="30" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="ploeg"/>
    <profile vehicles="p0" beacons="true"
             speed="25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="20" asvEnd="150" referenceSpeed="25"/>
</experiment>
