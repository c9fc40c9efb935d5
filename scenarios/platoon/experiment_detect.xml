<?xml version="1.0" encoding="UTF-8"?>
<!-- experiment.xml with radar noise and the four detectors of scenarios/paper/experiment_detect.xml
     (same noise, same thresholds) on every CACC vehicle, and the beacon plausibility detector
     (F2MD's checks on the beacons the law receives; docs/detection.md, "Beacon plausibility"):
     it alarms at the first failed check. The cross-check detector reads the
     beacons the CACC law receives (the V2V channel's link: beaconRate 10, beaconLatency 0, no
     noise), after a V2V attack: a falsified beacon reaches it too (docs/laws.md, "V2V"). So it
     has no rate, latency or beaconNoise of its own here: given and different from the law's
     link, they are refused (docs/detection.md).
     A CACC platoon of 8 (docs/laws.md, "CACC platoon"): p0 drives issue 23's profile (25 m/s,
     braking at 1 m/s^2 to 15 m/s from 30 s, back to 25 m/s from 70 s) and sends V2V beacons;
     p1-p7 run SUMO 1.15's CACC law (tau 0.6 s) on the radar spacing and the beacon of the
     vehicle ahead (every 0.1 s, no latency, no loss: SUMO's CACC). Attack files: attacks/v2v.xml
     (a falsified beacon), attacks/radar.xml (a falsified radar); experiment_detect.xml adds
     noise and the four detectors. -->
<experiment>
    <sumo config="platoon.sumocfg" step-length="0.1" end="150"/>
    <controller id="cacc" model="CACC" tau="0.6" minGap="2.5" length="5" tauCACCToACC="1.0"
                accelMax="3" decelMax="9" speedMax="30" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="cacc"/>
    <profile vehicles="p0" beacons="true"
             speed="25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="20" asvEnd="150" referenceSpeed="25"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <detector id="consistency" type="consistency" window="1" sigma="0.3" drift="0.5" threshold="8"/>
    <detector id="kalman" type="kalman" sigmaSpacing="0.2" sigmaRelativeSpeed="0.1" accelNoise="0.5"
              window="1" falseAlarm="1e-9"/>
    <detector id="rdc" type="rdc" window="1" threshold="0.5"/>
    <detector id="crosscheck" type="crosscheck" sigma="0.15" drift="1" threshold="10"/>
    <detector id="plausibility" type="plausibility" window="1" threshold="0"/>
</experiment>
