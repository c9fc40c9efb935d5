<?xml version="1.0" encoding="UTF-8"?>
<!-- Freeway scenario (issue 6): 9 km, 3 lanes, on-ramp at km 2.2, 4000 + 600 veh/h of IDM humans.
     A seeded 20 % of all departures (main.* and ramp.*) become OVRV ACC vehicles: acc-attack
     switches their vType to "acc" (freeway.rou.xml). The road is empty at 0 s and the first
     vehicles reach the end after about 350 s, so attack windows start at 300 s.
     Swap the attack file with acc-attack run's attacks option (e.g. attacks/stealthy.xml;
     attacks/: baseline, stealthy, outside_c, periodic, random, trigger; campaign.xml goes with
     experiment_campaign.xml). Throughput: induction loops det_end_0..2 at km 8.5 (freeway.det.xml). -->
<experiment>
    <sumo config="freeway.sumocfg" step-length="0.1" end="900" seed="1"/>
    <!-- seed Table 2; sensorRange is the 200 m default: beyond it the ACC cruises at speedMax. -->
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="200" supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/baseline.xml"/>
    <output trajectories="acc" period="1"/>
</experiment>
