<?xml version="1.0" encoding="UTF-8"?>
<!-- The platoon of 8 under PATH's CACC (Rajamani eq. 7.39; docs/laws.md, "PATH"): p0 drives
     issue 23's profile (25 m/s, braking at 1 m/s^2 to 15 m/s from 30 s, back to 25 m/s from
     70 s) and sends V2V beacons; p1-p7 run SUMO's MSCFModel_CC defaults (C1 0.5, xi 1,
     omegaN 0.2, constant spacing 5 m: minGap + 5 = 7.5 m at every speed) on the radar's gap,
     the predecessor's beacon and the platoon leader's (p0's) beacon (every 0.1 s, no latency,
     no loss). They start 20.5 m apart and close in to 7.5 m. -->
<experiment>
    <sumo config="platoon.sumocfg" step-length="0.1" end="150"/>
    <controller id="path" model="PATH" c1="0.5" xi="1" omegaN="0.2" constSpacing="5" minGap="2.5"
                accelMax="3" decelMax="9" speedMax="30" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="path"/>
    <profile vehicles="p0" beacons="true"
             speed="25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="20" asvEnd="150" referenceSpeed="25"/>
</experiment>
