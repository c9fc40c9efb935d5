<?xml version="1.0" encoding="UTF-8"?>
<!-- The detection experiment (experiment_detect.xml: radar noise sigma_s = 0.2 m, sigma_dv = 0.1 m/s,
     the four detectors with the thresholds that kept the attack-free baseline quiet over noise
     seeds 1-20) with a mitigation on v2: when the V2X cross-check alarms, v2 switches to a fallback
     (docs/mitigation.md). The attack keeps running on v2's radar after the switch.
       acc-attack run scenarios/paper/experiment_mitigate.xml (option) attacks scenarios/paper/attacks/case5.xml
     `acc-attack reproduce scenarios/paper` runs every case with each of the four actions and
     without mitigation (report.md, section Mitigation). -->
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
    <!-- Switch when the cross-check alarms; stay at least 10 s; back after 5 s without alarm. -->
    <mitigation detector="crosscheck" action="fusion" hold="10" clean="5">
        <takeover reactionTime="1.5" v0="30" T="1.5" s0="2" a="1.4" b="2" delta="4" decelMax="9"/>
        <conservative extraGap="10" extraTimeGap="1"/>
        <fusion beacon="crosscheck" lookback="2" leaderAccel="2" sigmas="3"/>
        <brake decel="2" speed="0"/>
    </mitigation>
</experiment>
