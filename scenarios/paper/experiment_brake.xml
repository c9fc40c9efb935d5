<?xml version="1.0" encoding="UTF-8"?>
<!-- experiment_detect.xml (radar noise, the four detectors on v2) with the surrogate safety
     measures of experiment_safety.xml and an emergency brake of the leader (issue 31; reproduce's
     Safety section, docs/metrics.md#safety-under-an-emergency-brake).
     The brake: v1 brakes at 8 m/s^2 (about 0.8 g, a hard emergency stop on dry asphalt) from
     150 s, after the ramps of the attack cases (offset_shrink is at full strength from 140 s),
     from 21 m/s down to 10 m/s, then holds 10 m/s. v1's vType (paper.rou.xml) has decel="2" and
     emergencyDecel="2.5": the probe is not limited by them (docs/experiments.md#probe), as a
     human driver's emergency stop is not limited by SUMO's defaults for car following. Down to
     10 m/s, not to a standstill: the paper's OVRV (k1 = 0.02, k2 = 0.13, decelMax 2.5) hits a
     leader braking to a standstill even without attack and even at 1 m/s^2 (measured), so a
     stop tells no attack apart; a brake to 10 m/s the attack-free string survives (min TTC
     4.27 s), a brake to 7 m/s it does not.
       acc-attack run scenarios/paper/experiment_brake.xml (option) attacks scenarios/paper/attacks/offset_shrink.xml -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <detector id="consistency" type="consistency" window="1" sigma="0.3" drift="0.5" threshold="8"/>
    <detector id="kalman" type="kalman" sigmaSpacing="0.2" sigmaRelativeSpeed="0.1" accelNoise="0.5"
              window="1" falseAlarm="1e-9"/>
    <detector id="rdc" type="rdc" window="1" threshold="0.5"/>
    <detector id="crosscheck" type="crosscheck" rate="10" latency="0.1" beaconNoise="0.1" sigma="0.15"
              drift="1" threshold="10"/>
    <safety ttc="3" drac="3" pet="2" range="100"/>
    <probe vehicles="v1" at="150" decel="8" until="10"/>
</experiment>
