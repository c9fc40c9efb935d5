<?xml version="1.0" encoding="UTF-8"?>
<!-- The freeway with radar noise and the four detectors of experiment_detect.xml (600 s, every ACC
     vehicle), and a mitigation on every ACC vehicle: when its V2X cross-check alarms, it switches
     to a fallback (docs/mitigation.md). Lane changes give a vehicle a new leader: the detectors
     restart their track, and the fusion fallback re-anchors its spacing there (counted in
     summary.json mitigation.fusion.reanchors).
       acc-attack run scenarios/freeway/experiment_mitigate.xml (option) attacks scenarios/freeway/attacks/outside_c.xml
     The price of false alarms, each action against none over 20 noise seeds:
       acc-attack sweep scenarios/freeway/study_mitigate_price.xml (option) out out/freeway_price (option) jobs 2 -->
<experiment>
    <sumo config="freeway.sumocfg" step-length="0.1" end="600" seed="1"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="200" supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/baseline.xml"/>
    <output trajectories="acc" period="1"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <detector id="consistency" type="consistency" window="1" sigma="0.3" drift="0.5" threshold="8"/>
    <detector id="kalman" type="kalman" sigmaSpacing="0.2" sigmaRelativeSpeed="0.1" accelNoise="3"
              window="1" falseAlarm="1e-9"/>
    <detector id="rdc" type="rdc" window="1" threshold="0.5"/>
    <detector id="crosscheck" type="crosscheck" rate="10" latency="0.1" beaconNoise="0.1" sigma="0.15"
              drift="1" threshold="10"/>
    <mitigation detector="crosscheck" action="fusion" hold="10" clean="5">
        <takeover reactionTime="1.5" v0="30" T="1.5" s0="2" a="1.4" b="2" delta="4" decelMax="9"/>
        <conservative extraGap="10" extraTimeGap="1"/>
        <fusion beacon="crosscheck" lookback="2" leaderAccel="2" sigmas="3"/>
        <brake decel="2" speed="0"/>
    </mitigation>
</experiment>
