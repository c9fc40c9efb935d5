<?xml version="1.0" encoding="UTF-8"?>
<!-- The platoon of 8 under Segata's Flatbed controller (docs/laws.md, "Flatbed"): p0 drives
     issue 23's profile (25 m/s, braking at 1 m/s^2 to 15 m/s from 30 s, back to 25 m/s from
     70 s) and sends V2V beacons; p1-p7 run SUMO's MSCFModel_CC defaults (ka 2.4, kv 0.6,
     kp 12, h 4, d 5: minGap + 5 = 7.5 m at equal speeds) on the radar's gap, the predecessor's
     and the platoon leader's (p0's) beacon speeds and their own acceleration, behind Plexe's
     default engine lag (actuatorLag 0.5 s = SUMO's tauEngine; without it the controller is
     unstable at 0.1 s steps). They start 20.5 m apart and close in to 7.5 m. -->
<experiment>
    <sumo config="platoon.sumocfg" step-length="0.1" end="150"/>
    <controller id="flatbed" model="Flatbed" flatbedKa="2.4" flatbedKv="0.6" flatbedKp="12"
                flatbedH="4" flatbedD="5" minGap="2.5" actuatorLag="0.5"
                accelMax="3" decelMax="9" speedMax="30" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="flatbed"/>
    <profile vehicles="p0" beacons="true"
             speed="25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="20" asvEnd="150" referenceSpeed="25"/>
</experiment>
